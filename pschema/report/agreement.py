"""Rendered perception against state perception, measured: every thesis-table and experiment
curriculum run in both modes on the same seeds (issue 30).

The robots perceive through their cameras (``rendered``: images, OpenCV colour blobs); the
sweeps behind ``results/`` use ``state``, the projection that stands in for them. This module
runs each curriculum in both modes and compares, per seed: the table (each stage's schemas,
generalised schemas, actions, placements and how it ended — the sensorimotor babbling stages,
which take no actions, by their counts only), the verdict (an experiment's thesis check, a
progression's generalised-schema forms) and the logs (``/world/state``, ``/agent/action`` and
``/caregiver/event`` aligned by stage; where they first differ).

Writes ``perception_agreement.md`` (the full sweep, ``make tables``) or, with ``--ci``,
``perception_agreement_ci.md`` (the subset CI byte-checks, :data:`CI_SUBSET`), and the
progressions' tables from rendered runs (``table_5_3_rendered.md``, ``table_5_4_rendered.md``).
Byte-deterministic: no timings or paths.

Usage: ``python -m pschema.report.agreement [--out results] [--seeds 20] [--ci] [--keys K ...]
[--first-seed 0] [--jobs N]``
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pschema.report import checks, tables
from pschema.run.launchers import JobOutcome, JobSpec, run_jobs

MODES = ("state", "rendered")
#: what CI runs rendered (``tests/reproduction/test_perception_agreement.py``): both
#: progressions on seeds 0-3; ``make tables`` runs them on seeds 0-19 and the other curricula on
CI_KEYS = ("table_5_3", "table_5_4")
CI_SEEDS = 4
CI_SUBSET = {"keys": CI_KEYS, "seeds": CI_SEEDS}
LOG_TOPICS = ("/world/state", "/agent/action", "/caregiver/event")
PROGRESSIONS = {"table_5_3": "table_5_3", "table_5_4": "table_5_4"}


def all_curricula() -> dict[str, Path]:
    """Every thesis-table and experiment curriculum, as ``make tables`` runs them."""
    out = dict(tables.CURRICULA)
    out.update(tables.experiment_curricula())
    return out


# ---------------------------------------------------------------------------- per run


def table_of(rows: list[dict[str, Any]]) -> list[tuple[Any, ...]]:
    """The rows a table is made of. A stage that takes no action (sensorimotor babbling:
    its map is learnt from what the eyes see, so its length differs between modes while its
    counts do not) is compared by its counts, the others by how they ended too."""
    out = []
    prev = 0
    for r in rows:
        acted = int(r["actions"]) != prev
        prev = int(r["actions"])
        out.append((r["stage"], r["schemas"], r["generalised"], r["actions"], r["placements"],
                    r["end_reason"] if acted else "-"))
    return out


def verdict_of(facts: dict[str, Any]) -> Any:
    """An experiment's check outcome (None = passed) or a progression's forms' outcomes."""
    if "check" in facts:
        return facts["check"] is None
    if "forms" in facts:
        return tuple(sorted((k, v is None) for k, v in facts["forms"].items()))
    return None


def _log(run_dir: Path) -> dict[str, list[tuple[str, dict[str, Any]]]]:
    run = checks.Run(run_dir)
    by_stage: dict[str, list[tuple[str, dict[str, Any]]]] = {}
    for t in LOG_TOPICS:
        for m in run.messages(t):
            by_stage.setdefault(m["stage"], []).append((t, m))
    for msgs in by_stage.values():
        msgs.sort(key=lambda e: (e[1]["step"], LOG_TOPICS.index(e[0])))
    return by_stage


def first_difference(state_dir: Path, rendered_dir: Path) -> str | None:
    """Where two runs' logs first differ ('stage S, step k of the stage, topic: what'), or
    None. Steps are counted from each stage's first message: the babbling stages before
    may differ in length."""
    a, b = _log(state_dir), _log(rendered_dir)
    for stage in list(dict.fromkeys([*a, *b])):
        ma, mb = a.get(stage, []), b.get(stage, [])
        s0a = ma[0][1]["step"] if ma else 0
        s0b = mb[0][1]["step"] if mb else 0
        for (ta, x), (tb, y) in zip(ma, mb, strict=False):
            if ta != tb or _norm(x, s0a) != _norm(y, s0b):
                return f"{stage!r} step {int(x['step']) - s0a}, {ta}: {_what(ta, x, y)}"
        if len(ma) != len(mb):
            return f"{stage!r}: {len(ma)} messages in state, {len(mb)} rendered"
    return None


def _norm(m: dict[str, Any], s0: int) -> dict[str, Any]:
    m = dict(m)
    m["step"] = int(m["step"]) - s0
    m.pop("sim_time", None)
    return m


def _what(topic: str, x: dict[str, Any], y: dict[str, Any]) -> str:
    if topic == "/world/state":
        sa = {json.dumps(o, sort_keys=True) for o in x["observations"]}
        sb = {json.dumps(o, sort_keys=True) for o in y["observations"]}
        return (f"{x['phase']}, state sees {_obs(sa - sb)}, rendered {_obs(sb - sa)}")
    if topic == "/agent/action":
        return f"state {_act(x)}, rendered {_act(y)}"
    return f"state {x.get('response')} {x.get('detail')}, rendered {y.get('response')} {y.get('detail')}"


def _obs(items: set[str]) -> str:
    if not items:
        return "nothing else"
    out = []
    for s in sorted(items):
        o = json.loads(s)
        out.append(o["type"] + "(" + ", ".join(f"{k}={v}" for k, v in sorted(o["props"].items())) + ")")
    return " ".join(out).replace("|", "/")


def _act(m: dict[str, Any]) -> str:
    a = m["action"]
    return a["name"] + "(" + ", ".join(f"{k}={v}" for k, v in sorted(a["params"].items())) + ")"


def compare_pair(key: str, state_dir: str, rendered_dir: str) -> dict[str, Any]:
    """Analyse both runs of one seed and compare them (runs in a worker process)."""
    fs, fr = tables.analyse(key, Path(state_dir)), tables.analyse(key, Path(rendered_dir))
    return {"state": fs, "rendered": fr,
            "same_table": table_of(fs["rows"]) == table_of(fr["rows"]),
            "same_verdict": verdict_of(fs) == verdict_of(fr),
            "first_difference": first_difference(Path(state_dir), Path(rendered_dir))}


# ---------------------------------------------------------------------------- sweeping


@dataclass
class Agreement:
    """One curriculum's runs in both modes over seeds, compared seed by seed."""

    key: str
    seeds: list[int]
    pairs: dict[int, dict[str, Any]] = field(default_factory=dict)
    failed: dict[int, str] = field(default_factory=dict)


def plan(out: Path, todo: dict[str, tuple[Path, list[int]]]) -> list[JobSpec]:
    """Both modes' jobs for every curriculum and seed, all validated before any runs."""
    from pschema.run.sweep import plan_sweep

    specs = []
    for key, (path, seeds) in todo.items():
        for mode in MODES:
            for s in plan_sweep(path, seeds=len(seeds), first_seed=seeds[0], perception=mode).specs:
                specs.append(JobSpec(f"{key}/{mode}/seed-{s.seed}", key, s.config_yaml, s.source,
                                     s.seed, mode, str(out / key / mode)))
    return specs


def _todo(keys: Sequence[str] | None, seeds: Sequence[int], seeds_long: Sequence[int],
          other_seeds: Sequence[int] | None) -> dict[str, tuple[Path, list[int]]]:
    """{curriculum key: (its file, its seeds)} of :func:`run_agreement`."""
    cur = all_curricula()
    keys = list(cur) if keys is None else list(keys)
    for k in keys:
        if k not in cur:
            from pschema.errors import UnknownNameError

            raise UnknownNameError("curriculum key", k, list(cur))

    def seeds_of(k: str) -> list[int]:
        if k in tables.LONG:
            return list(seeds_long)
        if k in PROGRESSIONS or other_seeds is None:
            return list(seeds)
        return list(other_seeds)

    return {k: (cur[k], seeds_of(k)) for k in keys if seeds_of(k)}


def plan_agreement(seeds: Sequence[int] = range(20), seeds_long: Sequence[int] = range(3),
                   other_seeds: Sequence[int] | None = None, work: Path = Path(".")
                   ) -> list[JobSpec]:
    """The jobs of :func:`run_agreement` over every curriculum (both modes)."""
    return plan(work, _todo(None, seeds, seeds_long, other_seeds))


def run_agreement(
    keys: Sequence[str] | None = None, seeds: Sequence[int] = range(20), *,
    seeds_long: Sequence[int] = range(3), other_seeds: Sequence[int] | None = None,
    executor: str = "process", jobs: int | None = None, progress: Any = None,
) -> dict[str, Agreement]:
    """Run each curriculum in both modes over the seeds and compare the pairs: the
    progressions over ``seeds``, the long curricula over ``seeds_long``, the others over
    ``other_seeds`` (default ``seeds``); a curriculum given no seeds is left out."""
    todo = _todo(keys, seeds, seeds_long, other_seeds)
    tmp = Path(tempfile.mkdtemp(prefix="pschema-agreement-"))
    try:
        specs = plan(tmp, todo)
        # rendered jobs are the long ones: first, so a pool is not left waiting on one
        specs.sort(key=lambda s: (s.perception != "rendered", s.variant not in tables.LONG))

        def done(o: JobOutcome, n: int, total: int) -> None:
            if progress is not None:
                progress(f"[{n}/{total}] {o.key} {o.status}" + (f": {o.error}" if o.error else ""))

        outcomes = run_jobs(specs, executor, jobs=jobs, progress=done)
        by = {(o.variant, o.key.split("/")[1], o.seed): o for o in outcomes}
        result = {k: Agreement(k, s) for k, (_, s) in todo.items()}
        pairs = []
        for k, (_, ss) in todo.items():
            for s in ss:
                a, b = by.get((k, "state", s)), by.get((k, "rendered", s))
                bad = [f"{m}: " + ("not run" if o is None else str(o.error or o.status))
                       for m, o in (("state", a), ("rendered", b))
                       if o is None or o.status != "COMPLETED" or o.run_dir is None]
                if bad:
                    result[k].failed[s] = "; ".join(bad)
                else:
                    assert a is not None and b is not None
                    pairs.append((k, s, str(a.run_dir), str(b.run_dir)))
        with ProcessPoolExecutor(max_workers=jobs or 2) as pool:
            got = list(pool.map(compare_pair, [p[0] for p in pairs], [p[2] for p in pairs],
                                [p[3] for p in pairs]))
        for (k, s, _, _), g in zip(pairs, got, strict=True):
            result[k].pairs[s] = g
        return result
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


# ---------------------------------------------------------------------------- writing


def _span(seeds: Sequence[int]) -> str:
    s = sorted(seeds)
    if len(s) == 1:
        return str(s[0])
    return f"{s[0]}-{s[-1]}" if s == list(range(s[0], s[-1] + 1)) else ", ".join(map(str, s))


def agreement_md(result: dict[str, Agreement], title: str) -> tuple[str, dict[str, Any]]:
    rows, summary, notes = [], {}, []
    for k, ag in result.items():
        n = len(ag.seeds)
        same_t = [s for s, p in ag.pairs.items() if p["same_table"]]
        same_v = [s for s, p in ag.pairs.items() if p["same_verdict"]]
        same_l = [s for s, p in ag.pairs.items() if p["first_difference"] is None]
        differ = [s for s in sorted(ag.pairs) if not ag.pairs[s]["same_table"]]
        rows.append([k, _span(ag.seeds), f"{len(same_t)}/{n}", f"{len(same_v)}/{n}",
                     f"{len(same_l)}/{n}",
                     "-" if not differ else ", ".join(map(str, differ))])
        summary[k] = {"seeds": n, "same_table": len(same_t), "same_verdict": len(same_v),
                      "same_log": len(same_l), "failed": len(ag.failed)}
        for s in sorted(ag.pairs):
            p = ag.pairs[s]
            if p["first_difference"] is not None:
                tag = "table differs" if not p["same_table"] else "same table"
                notes.append(f"- {k} seed {s} ({tag}"
                             + ("" if p["same_verdict"] else ", verdict differs")
                             + f"): {p['first_difference']}")
        for s, why in sorted(ag.failed.items()):
            notes.append(f"- {k} seed {s}: a run failed ({why})")
    text = (f"# {title}\n\n"
            "Each curriculum run with `--perception state` (projection) and `--perception "
            "rendered` (camera images, colour blobs) on the same seeds. 'Same table': every "
            "stage's schemas, generalised schemas, actions, placements and end (the babbling "
            "stages, which take no actions, by their counts); 'same verdict': the experiment's "
            "thesis check (`pschema/report/checks.py`) or the progression's generalised-schema "
            "forms; 'same log': `/world/state`, `/agent/action` and `/caregiver/event` identical, "
            "stage by stage.\n\n"
            + tables._md(["curriculum", "seeds", "same table", "same verdict", "same log",
                          "seeds whose table differs"], rows)
            + "\n## Where the logs first differ\n\n"
            "Stage, step counted from the stage's first message (the babbling before it may "
            "differ in length), topic and what each mode saw or did.\n\n"
            + ("\n".join(notes) if notes else "Nowhere.") + "\n"
            + "\nWhy they can differ and what was done about it: `docs/BODY.md` (Perception modes), "
            "`docs/REPRODUCTION.md`. Regenerate with `make tables`.\n")
    return text, summary


def rendered_tables(result: dict[str, Agreement], out: Path) -> dict[str, Any]:
    """The progressions' tables (Tables 5.3, 5.4) from the rendered runs."""
    summary = {}
    for key, table in PROGRESSIONS.items():
        if key not in result:
            continue
        ag = result[key]
        sw = tables.Sweep(key, list(ag.seeds))
        for s in ag.seeds:
            sw.facts[s] = ag.pairs[s]["rendered"] if s in ag.pairs else {"failed": ag.failed.get(s, "?")}
        text, summary[table] = tables.progression_table(sw, table)
        text = text.replace(" runs), state perception.", " runs), rendered perception (camera "
                            "images, colour blobs; `results/perception_agreement.md` compares "
                            "them with state perception's).", 1)
        (out / f"{table}_rendered.md").write_text(text)
    return summary


def write(result: dict[str, Agreement], out: Path, ci: bool = False) -> dict[str, Any]:
    """Write the agreement file (``_ci`` for the CI subset) and, for the full sweep, the
    rendered tables; return the summary."""
    out.mkdir(parents=True, exist_ok=True)
    name = "perception_agreement_ci.md" if ci else "perception_agreement.md"
    title = ("Rendered and state perception agree: the CI subset" if ci
             else "Rendered and state perception agree: every curriculum")
    text, summary = agreement_md(result, title)
    (out / name).write_text(text)
    if not ci:
        summary["rendered_tables"] = rendered_tables(result, out)
    return summary


def ci_subset(result: dict[str, Agreement]) -> dict[str, Agreement]:
    """The part of a full sweep that CI reruns (:data:`CI_SUBSET`)."""
    keep = list(range(CI_SEEDS))
    out = {}
    for k in CI_KEYS:
        if k in result:
            ag = result[k]
            out[k] = Agreement(k, [s for s in ag.seeds if s in keep],
                               {s: p for s, p in ag.pairs.items() if s in keep},
                               {s: f for s, f in ag.failed.items() if s in keep})
    return out


#: what ``make tables`` runs in both modes beside the progressions' 20 seeds: every other
#: experiment curriculum on the same 20 seeds (their state runs are the tables' own and Exp.
#: 15's rendered ones the classifier section's, shared; another rendered one is ~1.2-2.5 s CPU
#: in a pool worker: ~5.7 min more of make tables on 2 cores, docs/PERFORMANCE.md), Exp. 3
#: scenario 3 not at all (a rendered run of it takes many minutes); the full sweep is
#: ``python -m pschema.report.agreement --seeds 20`` (docs/REPRODUCTION.md)
MAKE_TABLES_OTHER_SEEDS = range(20)
MAKE_TABLES_LONG_SEEDS = range(0)


def write_agreement(out: Path, seeds: Sequence[int] = range(20),
                    seeds_long: Sequence[int] = MAKE_TABLES_LONG_SEEDS,
                    other_seeds: Sequence[int] | None = MAKE_TABLES_OTHER_SEEDS,
                    *, executor: str = "process", jobs: int | None = None) -> dict[str, Any]:
    """``make tables``: every curriculum in both modes; the full file, the CI subset's file
    (the same runs: they are deterministic) and the rendered tables."""
    result = run_agreement(None, seeds, seeds_long=seeds_long, other_seeds=other_seeds,
                           executor=executor, jobs=jobs,
                           progress=lambda line: print(line, file=sys.stderr))
    summary = write(result, out)
    write(ci_subset(result), out, ci=True)
    return summary


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pschema.report.agreement", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=tables.ROOT / "results")
    ap.add_argument("--seeds", type=int, default=20, help="seeds per curriculum (default 20)")
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--seeds-long", type=int, default=3, help="seeds for Exp. 3 scenario 3")
    ap.add_argument("--keys", nargs="*", default=None, help="curricula (default: all)")
    ap.add_argument("--ci", action="store_true", help=f"the CI subset: {CI_SUBSET}")
    ap.add_argument("--executor", default="process", choices=("serial", "process", "ray"))
    ap.add_argument("--jobs", type=int, default=None)
    a = ap.parse_args(argv)
    if a.ci:
        keys, seeds = list(CI_KEYS), range(CI_SEEDS)
    else:
        keys, seeds = a.keys, range(a.first_seed, a.first_seed + a.seeds)
    result = run_agreement(keys, seeds, seeds_long=range(a.seeds_long), executor=a.executor,
                           jobs=a.jobs, progress=lambda line: print(line, file=sys.stderr))
    summary = write(result, a.out, ci=a.ci)
    print(json.dumps({k: v for k, v in summary.items() if k != "rendered_tables"}, indent=1),
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
