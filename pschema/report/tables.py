"""``make tables``: rerun the thesis's curricula over seeds and write results/ (ours vs thesis).

A result that holds for one seed is an anecdote, so every table and experiment is run over
seeds 0-19 (Exp. 3 scenario 3, a minute a run, over seeds 0-2) with state perception through
the sweep executors (:func:`pschema.run.launchers.run_jobs`), and each cell reports seed 0's
value, the mode, mean ± sd and how many seeds equal the thesis. The files are
byte-deterministic — no timings, timestamps or machine paths — so CI regenerates them and
fails if they differ from the committed ``results/`` (``tests/reproduction``).

Writes ``results/table_5_{1,2,3,4}.md``, ``results/experiments.md`` (each experiment's thesis
check, :mod:`pschema.report.checks`, per seed), ``results/summary.json`` and
``results/versions.json`` (the Python and package versions that produced them, and the hash of
``requirements.lock``, so a byte difference can be traced to a version).

Every section's runs are shared (:func:`pschema.run.launchers.shared_runs`): a job recurring
across sections runs once, on one pool for the whole of ``make tables``, and the jobs of every
section are run first in one sweep (:func:`plan_everything`); ``--runs DIR`` keeps them, so
a ``make tables`` stopped midway and run again with the same ``--runs`` resumes.

Usage: ``python -m pschema.report.tables [--out results] [--seeds 20] [--seeds-long 3]
[--executor process] [--jobs N] [--runs DIR]``
"""

from __future__ import annotations

import argparse
import contextlib
import json
import shutil
import statistics
import sys
import tempfile
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pschema.curriculum.thesis import load_thesis_results
from pschema.report import checks
from pschema.run.launchers import JobOutcome, JobSpec, run_jobs

ROOT = Path(__file__).resolve().parents[2]
EXP_DIR = ROOT / "curricula" / "experiments"
CURRICULA = {
    "table_5_3": ROOT / "curricula" / "adept_progression.yaml",
    "table_5_4": ROOT / "curricula" / "icub_stacking.yaml",
    "scenario_1": EXP_DIR / "exp03_scenario1.yaml",
    "scenario_2": EXP_DIR / "exp03_scenario2.yaml",
    "scenario_3": EXP_DIR / "exp03_scenario3.yaml",
}
#: the curricula whose runs take minutes (Exp. 3 scenario 3: thousands of actions)
LONG = {"scenario_3"}
PLACING = ("place", "move")
METRICS = ("schemas", "generalised", "actions")


def experiment_curricula() -> dict[str, Path]:
    """Every experiment curriculum with a thesis check (Exp. 3 is Tables 5.1/5.2)."""
    return {p.stem: p for p in sorted(EXP_DIR.glob("exp*.yaml")) if p.stem in checks.CHECKS}


# ---------------------------------------------------------------------------- running


@dataclass
class Sweep:
    """The runs of one curriculum over seeds, analysed as they finish."""

    key: str
    seeds: list[int]
    outcomes: list[JobOutcome] = field(default_factory=list)
    #: per seed: whatever the analysis of that run produced
    facts: dict[int, dict[str, Any]] = field(default_factory=dict)


def plan_jobs(out: Path, keys: dict[str, tuple[Path, int]],
              ablations: Sequence[str] = ()) -> list[JobSpec]:
    """State-perception jobs for seeds 0..n-1 of each curriculum (all validated first)."""
    from pschema.run.sweep import plan_sweep

    specs = []
    for key, (path, n) in keys.items():
        for s in plan_sweep(path, seeds=n, perception="state", ablations=ablations).specs:
            if ablations and s.variant == "base":
                continue  # with ablations, only the ablated variant (the base is run apart)
            specs.append(JobSpec(f"{key}/seed-{s.seed}", key, s.config_yaml, s.source, s.seed,
                                 s.perception, str(out / key)))
    return specs


def analyse(key: str, run_dir: Path) -> dict[str, Any]:
    """What the tables need from one finished run (read from its directory)."""
    run = checks.Run(run_dir)
    facts: dict[str, Any] = {"rows": run.summary["stages"]}
    cid = run.summary["curriculum"]
    if cid in checks.FORMS:
        facts["forms"] = {name: checks.outcome(f, run) for name, f in checks.FORMS[cid].items()}
    if key.startswith("scenario_"):
        facts["placements"] = placements_needed(run)
    if key in checks.CHECKS:
        facts["check"] = checks.outcome(checks.CHECKS[key], run)
    if key in ("table_5_3", "table_5_4"):
        facts.update(stage_facts(run))
    if key in checks.READINGS:
        facts["readings"] = {n: checks.outcome(f, run) for n, f in checks.READINGS[key].items()}
    if key == "exp11_sentences":
        facts["sentences"] = checks.sentence_acts(run)
    return facts


def stage_facts(run: checks.Run) -> dict[str, Any]:
    """From a progression's log: per stage, the stage step at which its first generalised
    schema appeared (None: none did), the touches, grasps and stacks it perceived, and
    whether a stacking schema (one predicting ``stacked``, Fig. 5.44) was learnt."""
    start: dict[str, int] = {}
    gen_step: dict[str, int | None] = {}
    rates: dict[str, dict[str, int]] = {}
    for m in run.messages("/curriculum/stage"):
        if m["event"] == "start":
            start[m["stage"]] = int(m["step"])
            gen_step.setdefault(m["stage"], None)
            rates.setdefault(m["stage"], {"touch": 0, "grasp": 0, "stacked": 0, "acts": 0})
    for m in run.messages("/agent/schemas"):
        st = m["stage"]
        if m["kind"] == "generalised" and st in start and gen_step.get(st) is None:
            gen_step[st] = int(m["step"]) - start[st] + 1
    for m in run.messages("/world/state"):
        if m["phase"] != "after" or m["stage"] not in rates:
            continue
        kinds = {o["type"] for o in m["observations"]
                 if o["type"] != "touch" or o["props"].get("id") != "hand"}
        r = rates[m["stage"]]
        r["acts"] += 1
        r["touch"] += "touch" in kinds
        r["grasp"] += "holding" in kinds
        r["stacked"] += "stacked" in kinds
    stack = any(o.type == "stacked" for s in run.memory.schemas for o in s.predicted())
    return {"gen_step": gen_step, "rates": rates, "stacking_schema": stack}


def _todo(seeds: int, seeds_long: int, keys: Sequence[str] | None = None
          ) -> dict[str, tuple[Path, int]]:
    """{key: (curriculum, seeds)} of :func:`run_all`."""
    todo = {k: (p, seeds_long if k in LONG else seeds) for k, p in CURRICULA.items()}
    todo.update({k: (p, seeds) for k, p in experiment_curricula().items()})
    if keys is not None:
        todo = {k: v for k, v in todo.items() if k in keys}
    return todo


def run_all(
    seeds: int = 20, seeds_long: int = 3, *, executor: str = "process", jobs: int | None = None,
    keys: Sequence[str] | None = None, runs_dir: Path | None = None,
    progress: Callable[[str], None] | None = None, ablations: Sequence[str] = (),
) -> dict[str, Sweep]:
    """Run every table's and experiment's curriculum over its seeds; analyse each run."""
    todo = _todo(seeds, seeds_long, keys)
    tmp = None if runs_dir is not None else tempfile.mkdtemp(prefix="pschema-tables-")
    out = runs_dir if runs_dir is not None else Path(str(tmp))
    try:
        specs = plan_jobs(out, todo, ablations)
        # the longest jobs first, so a pool is not left waiting on one at the end
        specs.sort(key=lambda s: s.variant not in LONG)
        sweeps = {k: Sweep(k, list(range(n))) for k, (_, n) in todo.items()}

        def done(o: JobOutcome, n: int, total: int) -> None:
            if progress is not None:
                progress(f"[{n}/{total}] {o.key} {o.status}" + (f": {o.error}" if o.error else ""))

        outcomes = run_jobs(specs, executor, jobs=jobs, progress=done)
        ok = [o for o in outcomes if o.status == "COMPLETED" and o.run_dir is not None]
        # reading logs and memories is a few hundred ms a run: spread it like the runs
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=jobs or 2) as pool:
            facts = dict(zip((o.key for o in ok), pool.map(
                analyse, [o.variant for o in ok], [Path(str(o.run_dir)) for o in ok],
                chunksize=4), strict=True))
        for o in outcomes:
            sw = sweeps[o.variant]
            sw.outcomes.append(o)
            sw.facts[o.seed] = facts.get(o.key) or {"failed": o.error or o.status}
        return sweeps
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)


# ---------------------------------------------------------------------------- measures


def placements_needed(run: checks.Run) -> dict[str, Any]:
    """Table 5.2, measured from the memory: the placements made up to the one after which
    every reachable field is covered by a touching schema — a specific one for that field, or
    the generalised one, whose instances cover every field the finger has been seen in.

    Returns ``{"needed": n | None, "total": placements, "covered": k, "fields": m}``; ``needed``
    is None when the run ends with a field still uncovered.
    """
    mem = run.memory
    created: dict[int, int] = {}
    for m in run.messages("/agent/schemas"):
        if m["kind"] in ("created", "generalised", "counter_example") and m.get("schema_id") is not None:
            created.setdefault(int(m["schema_id"]), int(m["step"]))
    acts = [m for m in run.messages("/caregiver/event") if m["response"] in PLACING
            and m["detail"].get("location", "").startswith("near-")]
    steps = sorted({int(m["step"]) for m in run.messages("/world/state")})
    fields = set(_reachable_fields(run, acts))
    finger = {o.get("field") for s in mem.schemas for o in s.predicted()
              if o.type == "visual" and o.get("id") == "finger"}
    events: list[tuple[int, set[Any]]] = []
    for s in checks.touching_schemas(mem) + _specific_touching(mem):
        objs = checks._objects(s.pre)
        if not objs:
            continue
        f = objs[0].get("field")
        cover = (fields & finger) if isinstance(f, str) and f.startswith("$") else {f}
        events.append((created.get(s.id, steps[-1] if steps else 0), cover))
    events.sort(key=lambda e: e[0])
    covered: set[Any] = set()
    when = None
    for step, cover in events:
        covered |= cover & fields
        if covered >= fields:
            when = step
            break
    # a caregiver event is logged with the step of the action it followed: those before the
    # covering action (step < when) are the placements it took
    needed = None if when is None else sum(1 for a in acts if int(a["step"]) < when)
    return {"needed": needed, "total": len(acts), "covered": len(covered), "fields": len(fields)}


def _specific_touching(mem: Any) -> list[Any]:
    return [s for s in mem.specific() if any(o.type == "touch" for o in s.predicted())]


def _reachable_fields(run: checks.Run, acts: list[dict[str, Any]]) -> list[Any]:
    """The fields of every reachable place of the run's scene, as the run perceives them."""
    params = run.config.get("robot", {}).get("params", {}) or {}
    if not params.get("object_fields"):
        from pschema.body.registry import make_embodiment

        body = make_embodiment("adept", dict(params), "state", int(run.summary["seed"]))
        try:
            return [loc.label for loc in body.locations("reachable")]
        finally:
            close = getattr(body, "close", None)
            if callable(close):
                close()
    # fields made where the block is seen: the field it is seen in after each placement
    out = []
    by_step = {m["step"]: m for m in run.messages("/world/state") if m["phase"] == "before"}
    for a in acts:
        ws = by_step.get(int(a["step"]) + 1)
        if ws is None:
            continue
        for o in ws["observations"]:
            if o["type"] == "visual" and o["props"].get("id") not in ("finger", None):
                out.append(o["props"].get("field"))
    return out


# ---------------------------------------------------------------------------- formatting


def _md(cols: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    lines = ["| " + " | ".join(cols) + " |", "|" + "|".join("---" for _ in cols) + "|"]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def dist(values: Sequence[float]) -> str:
    """``mean ± sd`` (population sd; one value: ± 0)."""
    if not values:
        return "-"
    m = statistics.fmean(values)
    sd = statistics.pstdev(values) if len(values) > 1 else 0.0
    return f"{m:.1f} ± {sd:.1f}"


def mode(values: Sequence[Any]) -> Any:
    """The most common value (the smallest of those tied)."""
    if not values:
        return "-"
    c = Counter(values)
    top = max(c.values())
    return min(v for v, n in c.items() if n == top)


def cell_stats(values: dict[int, Any], thesis: Any | None) -> list[str]:
    """[seed 0, mode, mean ± sd, seeds equal to the thesis] for one table cell."""
    vals = [values[s] for s in sorted(values)]
    nums = [float(v) for v in vals if isinstance(v, (int, float))]
    same = "-" if thesis is None else f"{sum(1 for v in vals if v == thesis)}/{len(vals)}"
    return [str(values.get(0, "-")), str(mode(vals)), dist(nums), same]


def _completed(sw: Sweep) -> dict[int, dict[str, Any]]:
    return {s: f for s, f in sorted(sw.facts.items()) if "failed" not in f}


def _failed_note(sw: Sweep) -> str:
    bad = {s: f["failed"] for s, f in sorted(sw.facts.items()) if "failed" in f}
    return "" if not bad else "\nRuns that failed: " + "; ".join(
        f"seed {s}: {why}" for s, why in bad.items()) + "\n"


def _header(sw: Sweep) -> str:
    n = len(sw.seeds)
    return (f"Seeds 0-{n - 1} ({n} runs), state perception. Each cell: seed 0's value, the mode, "
            "mean ± sd over the seeds, and how many seeds equal the thesis.\n\n")


# ---------------------------------------------------------------------------- tables


#: the cells of a progression table that are inputs, not outcomes: what initial learning
#: counts is the repertoire (the Adept's joint grid; the iCub's learnt reaches + press, grasp,
#: release), and every later count includes it
INPUT_CELLS = {("initial learning", "schemas"), ("initial learning", "actions")}


def dist_range(values: Sequence[float]) -> str:
    """``mean ± sd (min-max)`` over seeds."""
    if not values:
        return "-"
    lo, hi = min(values), max(values)
    span = f"{lo:g}" if lo == hi else f"{lo:g}-{hi:g}"
    return f"{dist(values)} ({span})"


def rise(n: float) -> str:
    return "+" if n > 0 else ("=" if n == 0 else "-")


def thesis_pattern(trows: Sequence[dict[str, Any]]) -> list[tuple[str, str, str]]:
    """Which counts rise in which stage in the thesis: ``[(stage, schemas, generalised)]``
    with ``+`` (rises over the stage before) or ``=``; the first stage against zero."""
    out, prev = [], {"schemas": 0, "generalised": 0}
    for t in trows:
        out.append((t["stage"], rise(t["schemas"] - prev["schemas"]),
                    rise(t["generalised"] - prev["generalised"])))
        prev = t
    return out


def seed_pattern(rows: Sequence[dict[str, Any]], stages: Sequence[str]) -> list[tuple[str, str, str]] | None:
    """A run's pattern over the thesis's stages (None if a stage is missing)."""
    named = {r["stage"]: r for r in rows}
    if any(st not in named for st in stages):
        return None
    out, prev = [], {"schemas": 0, "generalised": 0}
    for st in stages:
        r = named[st]
        out.append((st, rise(r["schemas"] - prev["schemas"]),
                    rise(r["generalised"] - prev["generalised"])))
        prev = r
    return out


def progression_table(sw: Sweep, table: str) -> tuple[str, dict[str, Any]]:
    """Table 5.3 / 5.4 from saturation-ended stages: per stage, the distribution over seeds of
    each cumulative count and of its increment over the stage before, each cell marked input
    or outcome; the step at which each stage's generalisation appeared; the thesis's per-stage
    pattern (which counts rise in which stage) and on how many seeds it holds; how each stage
    ended; touch, grasp and stack rates."""
    thesis = load_thesis_results()[table]
    trows = thesis["rows"]
    stages = [t["stage"] for t in trows]
    runs = _completed(sw)
    n = len(sw.seeds)
    by_name = {s: {r["stage"]: r for r in f["rows"]} for s, f in runs.items()}
    parts = [f"# Table {table[6:].replace('_', '.')}: {thesis['caption']}\n\n",
             f"Seeds 0-{n - 1} ({n} runs), state perception; each run seed babbles its own body "
             "(`robot.params.smc_seed` unset) and every stage after initial learning ends when "
             "learning in it has saturated (`end.saturation.window`, §2.2) or on its budget, "
             "never on the schema counted here. Each cell: mean ± sd (min-max) over the seeds. "
             "**input**: set by the body or the scene (the repertoire initial learning "
             "exercises: the Adept's joint grid, the iCub's learnt reaches + press, grasp, "
             "release); **outcome**: what learning produced. 'schemas' excludes generalised "
             "schemas (as in the thesis).\n\n"]
    for metric in METRICS:
        rows = []
        # actions count from the end of the stages the thesis does not count (the Adept's
        # blind motor babbling, appendix A.1)
        prev: dict[int, float] = {s: float(_actions_before(f["rows"], stages[0]))
                                  if metric == "actions" else 0.0 for s, f in runs.items()}
        for t in trows:
            st = t["stage"]
            vals = {s: float(by_name[s][st][metric]) for s in runs if st in by_name[s]}
            inc = {s: v - prev.get(s, 0.0) for s, v in vals.items()}
            kind = "input" if (st, metric) in INPUT_CELLS else "outcome"
            rows.append([st, t[metric], dist_range(list(vals.values())),
                         dist_range(list(inc.values())), kind])
            prev = vals
        parts.append(f"**{metric}** (cumulative, and the increment in the stage)\n\n" + _md(
            ["stage", "thesis", "ours", "increment", "cell"], rows) + "\n")
    # the step (within the stage) at which its first generalised schema appeared
    rows = []
    for st in stages:
        steps = [runs[s].get("gen_step", {}).get(st) for s in runs]
        got = [float(v) for v in steps if v is not None]
        ends = Counter(by_name[s][st]["end_reason"] for s in runs if st in by_name[s])
        length = [float(by_name[s][st]["steps"]) for s in runs if st in by_name[s]]
        rows.append([st, dist_range(got), f"{len(got)}/{len(runs)}", dist_range(length),
                     ", ".join(f"{k} {v}" for k, v in sorted(ends.items()))])
    parts.append("**when each stage's generalisation appeared, and how the stage ended** "
                 "(outcomes)\n\n" + _md(
                     ["stage", "step of its first generalisation", "seeds generalising",
                      "stage length (steps)", "ended by"], rows) + "\n")
    # touch, grasp, stack rates: the fraction of a stage's acts after which each was perceived
    rows = []
    for st in stages:
        cells = []
        for what in ("touch", "grasp", "stacked"):
            fr = [r["rates"][st][what] / r["rates"][st]["acts"] for r in runs.values()
                  if st in r.get("rates", {}) and r["rates"][st]["acts"]]
            cells.append(dist_range([round(100 * v, 1) for v in fr]))
        rows.append([st, *cells])
    parts.append("**touch, grasp and stack rates** (% of the stage's acts after which the "
                 "robot felt a block, held one, saw a stack; over seeds, each place a "
                 "continuous draw where the curriculum says `random_place`)\n\n" + _md(
                     ["stage", "touch %", "grasp %", "stacked %"], rows) + "\n")
    want = thesis_pattern(trows)
    pattern_ok = [s for s, f in runs.items() if seed_pattern(f["rows"], stages) == want]
    misses = {s: seed_pattern(f["rows"], stages) for s, f in runs.items() if s not in pattern_ok}

    def exact(f: dict[str, Any]) -> bool:
        named = {r["stage"]: r for r in f["rows"]}
        return all(t["stage"] in named and (named[t["stage"]]["schemas"],
                                            named[t["stage"]]["generalised"])
                   == (t["schemas"], t["generalised"]) for t in trows)

    n_exact = sum(1 for f in runs.values() if exact(f))
    summary: dict[str, Any] = {"seeds": n, "pattern": len(pattern_ok),
                               "schemas_and_generalised_exact": n_exact}
    shown = "; ".join(f"{st}: schemas {a}, generalised {b}" for st, a, b in want)
    lines = [f"- The thesis's per-stage pattern ({shown}): **{len(pattern_ok)}/{n}** seeds"
             + ("" if not misses else " (misses: " + "; ".join(
                 f"seed {s}: " + (", ".join(f"{st} {a}{b}" for (st, a, b), w in
                                            zip(p, want, strict=True) if (st, a, b) != w)
                                  if p else "a stage missing") for s, p in misses.items())
                + ")") + ".",
             f"- The thesis's exact schema and generalised counts in every stage: "
             f"**{n_exact}/{n}** seeds (the counts include the repertoire, an input)."]
    forms: dict[str, list[int]] = {}
    for s, f in runs.items():
        for name, why in f.get("forms", {}).items():
            forms.setdefault(name, [])
            if why is None:
                forms[name].append(s)
    for name, ok in forms.items():
        fails = {s: runs[s]["forms"][name] for s in runs if s not in ok}
        lines.append(f"- Generalised {name} in the thesis's form: **{len(ok)}/{n}** seeds"
                     + ("" if not fails else " (misses: " + "; ".join(
                         f"seed {s}: {w}" for s, w in fails.items()) + ")") + ".")
        summary[f"form {name}"] = len(ok)
    if table == "table_5_4":
        stacked = [s for s, f in runs.items() if f.get("stacking_schema")]
        lines.append(f"- A stack formed and a stacking schema was learnt (Fig. 5.44), blocks "
                     f"at continuous random places: **{len(stacked)}/{n}** seeds.")
        summary["stack_formed"] = len(stacked)
    parts.append("\n".join(lines) + "\n" + _failed_note(sw)
                 + "\nHow the stages end, how bodies and places vary, and where ours differs "
                 "from the thesis: `docs/REPRODUCTION.md`. Regenerate with `make tables`.\n")
    return "".join(parts), summary


def _actions_before(rows: list[dict[str, Any]], first: str) -> int:
    """Cumulative actions at the end of the stages that precede the stage named ``first``."""
    n = 0
    for r in rows:
        if r["stage"] == first:
            return n
        n = int(r["actions"])
    return 0


def table_5_1(sweeps: dict[str, Sweep]) -> tuple[str, dict[str, Any]]:
    thesis = {(r["scenario"], r["platform"]): r for r in load_thesis_results()["table_5_1"]["rows"]}
    rows = [["1 (physical robot)", thesis[(1, "physical")]["schemas"], "-", "-", "-", "-", "-"]]
    means: dict[int, float] = {}
    summary: dict[str, Any] = {}
    for n in (1, 2, 3):
        sw = sweeps[f"scenario_{n}"]
        runs = _completed(sw)
        last = {s: f["rows"][-1] for s, f in runs.items()}
        sch = {s: r["schemas"] for s, r in last.items()}
        gen = {s: r["generalised"] for s, r in last.items()}
        act = {s: r["actions"] for s, r in last.items()}
        means[n] = statistics.fmean(sch.values()) if sch else 0.0
        rows.append([f"{n} (simulated robot, {len(sw.seeds)} seeds)",
                     thesis[(n, "simulated")]["schemas"], sch.get(0, "-"), dist(list(sch.values())),
                     dist(list(gen.values())), mode(list(gen.values())),
                     dist(list(act.values()))])
        summary[f"scenario_{n}"] = {"schemas_mean": round(means[n], 1), "seeds": len(sw.seeds)}
    order = means[1] < means[2] < means[3]
    ratio = means[3] / means[1] if means[1] else 0.0
    t1, t3 = thesis[(1, "simulated")]["schemas"], thesis[(3, "simulated")]["schemas"]
    text = (
        "# Table 5.1: The number of schemas produced in each Exp. 3 scenario\n\n"
        "State perception; scenarios 1 and 2 over seeds 0-19, scenario 3 (thousands of "
        "actions a run) over the seeds given.\n\n"
        + _md(["scenario", "schemas (thesis)", "schemas seed 0", "schemas mean ± sd",
               "generalised mean ± sd", "generalised mode", "actions mean ± sd"], rows)
        + f"\nOrdering scenario 1 < 2 < 3 (means): **{order}**; scenario 3 / scenario 1 = "
        f"{ratio:.1f} (thesis {t3 / t1:.1f}).\n\n"
        "Our Adept scene has 111 joint configurations, 52 reachable and 22 far fields; the "
        "thesis's simulator had about 100 fields, hence its larger counts "
        "(`docs/REPRODUCTION.md`). Regenerate with `make tables`.\n")
    summary["ordering"] = order
    return text, summary


def table_5_2(sweeps: dict[str, Sweep]) -> tuple[str, dict[str, Any]]:
    thesis = {(r["scenario"], r["platform"]): r for r in load_thesis_results()["table_5_2"]["rows"]}
    rows = [["1 (physical robot)", thesis[(1, "physical")]["placements"], "-", "-", "-", "-", "-"]]
    summary: dict[str, Any] = {}
    for n in (1, 2, 3):
        sw = sweeps[f"scenario_{n}"]
        runs = _completed(sw)
        pl = {s: f["placements"] for s, f in runs.items()}
        needed = {s: p["needed"] for s, p in pl.items() if p["needed"] is not None}
        complete = f"{len(needed)}/{len(sw.seeds)}"
        fields = mode([p["fields"] for p in pl.values()])
        rows.append([f"{n} (simulated robot)", thesis[(n, "simulated")]["placements"],
                     pl[0]["needed"] if 0 in pl else "-", mode(list(needed.values())),
                     dist(list(needed.values())), complete, fields])
        summary[f"scenario_{n}"] = {"needed_mode": mode(list(needed.values())),
                                    "complete": len(needed)}
    text = (
        "# Table 5.2: Object placements needed before a complete representation\n\n"
        + _md(["scenario", "placements (thesis)", "needed seed 0", "needed mode",
               "needed mean ± sd", "seeds complete", "reachable fields"], rows)
        + "\n'Needed' is measured from each run's memory: the number of placements made up to "
        "the one after which every reachable field is covered by a touching schema (a specific "
        "schema for that field, or the generalised one, whose instances cover every field the "
        "finger has been seen in); 'complete' counts the runs in which that happens. Our Adept "
        "scene has 52 reachable fields, the thesis's simulator about 100. Regenerate with "
        "`make tables`.\n")
    return text, summary


def experiments_table(sweeps: dict[str, Sweep]) -> tuple[str, dict[str, Any]]:
    rows = []
    summary: dict[str, Any] = {}
    for key in experiment_curricula():
        if key not in sweeps:
            continue
        sw = sweeps[key]
        fails = {s: f.get("failed") or f.get("check") for s, f in sorted(sw.facts.items())
                 if f.get("failed") or f.get("check")}
        ok = len(sw.seeds) - len(fails)
        doc = (checks.CHECKS[key].__doc__ or "").strip() or _first_comment(checks.CHECKS[key])
        first = next(iter(fails.items()), None)
        label = f"{key} (demonstration)" if key in checks.DEMONSTRATIONS else key
        rows.append([label, doc, f"{ok}/{len(sw.seeds)}",
                     "-" if first is None else f"seed {first[0]}: {first[1]}"
                     + (f" (+{len(fails) - 1} more)" if len(fails) > 1 else "")])
        summary[key] = ok
    text = ("# Experiments 1-13: the thesis's statement checked on every seed\n\n"
            "Each experiment's curriculum over seeds 0-19 (state perception); the check is the "
            "one in `pschema/report/checks.py`, also run by the test suite on seeds 0-4.\n\n"
            + _md(["curriculum", "what the thesis states (the check)", "seeds passing",
                   "first miss"], rows)
            + "\nRegenerate with `make tables`.\n")
    return text, summary


def _first_comment(f: Callable[..., Any]) -> str:
    import inspect

    said: list[str] = []
    for line in inspect.getsource(f).splitlines()[1:]:
        s = line.strip()
        if not s.startswith("#"):
            break
        said.append(s.lstrip("# "))
    return " ".join(said).replace("|", "/")


def write_all(sweeps: dict[str, Sweep], out: Path) -> dict[str, Any]:
    """Write every results file from the sweeps; return the summary written to summary.json."""
    out.mkdir(parents=True, exist_ok=True)
    summary: dict[str, Any] = {}
    for table, key in (("table_5_3", "table_5_3"), ("table_5_4", "table_5_4")):
        if key in sweeps:
            text, summary[table] = progression_table(sweeps[key], table)
            (out / f"{table}.md").write_text(text)
    if all(f"scenario_{n}" in sweeps for n in (1, 2, 3)):
        text, summary["table_5_1"] = table_5_1(sweeps)
        (out / "table_5_1.md").write_text(text)
        text, summary["table_5_2"] = table_5_2(sweeps)
        (out / "table_5_2.md").write_text(text)
    text, summary["experiments"] = experiments_table(sweeps)
    (out / "experiments.md").write_text(text)
    for name in ("table_5_1", "table_5_2", "table_5_3", "table_5_4", "experiments"):
        f = out / f"{name}.md"
        if f.exists():  # the ablation's column is a file of its own (fewer seeds)
            f.write_text(f.read_text() + LITERAL_POINTER)
    (out / "summary.json").write_text(json.dumps(summary, indent=2, sort_keys=True) + "\n")
    (out / "versions.json").write_text(json.dumps(versions(), indent=2, sort_keys=True) + "\n")
    return summary


#: the packages whose versions can change a number in results/ (the runtime dependencies, Ray)
VERSIONED = ("mujoco-core", "numpy", "opencv-python-headless", "PyOpenGL", "pydantic", "pyyaml",
             "mcap", "matplotlib", "ray", "foxglove-sdk", "typer", "rich", "jsonschema")


def versions() -> dict[str, Any]:
    """What produced results/: Python (major.minor), the installed versions of
    :data:`VERSIONED` and the sha256 of the committed ``requirements.lock`` (README, "Locked
    dependencies"). Machine-independent, so it is byte-checked with the rest."""
    import hashlib
    from importlib import metadata

    def have(name: str) -> str:
        try:
            return metadata.version(name)
        except metadata.PackageNotFoundError:
            return "not installed"

    lock = ROOT / "requirements.lock"
    return {
        "python": f"{sys.version_info.major}.{sys.version_info.minor}",
        "packages": {name.lower(): have(name) for name in VERSIONED},
        "requirements.lock sha256": (hashlib.sha256(lock.read_bytes()).hexdigest()
                                     if lock.is_file() else "no lock"),
    }


# ---------------------------------------------------------------------------- thesis_literal


LITERAL_POINTER = ("\nThe thesis_literal column of this table (every switch at its thesis-literal "
                   "reading): `results/thesis_literal.md`.\n")
LITERAL_NOTE = ("Thesis-literal column: the same curriculum with every non-thesis decision "
                "turned to its literal reading (`curricula/ablations/thesis_literal.yaml`, "
                "docs/ALGORITHMS.md \"Switches\"); mean ± sd over the same seeds.")


def _stage_values(sw: Sweep, metric: str) -> dict[str, list[float]]:
    out: dict[str, list[float]] = {}
    for _, f in sorted(_completed(sw).items()):
        for r in f["rows"]:
            if isinstance(r.get(metric), (int, float)):
                out.setdefault(r["stage"], []).append(float(r[metric]))
    return out


def literal_section(ours: Sweep, literal: Sweep, thesis_rows: Sequence[dict[str, Any]] = ()) -> str:
    """Per stage: ours and thesis_literal (schemas, generalised, actions), and the thesis."""
    trow = {r["stage"]: r for r in thesis_rows}
    cols = ["stage"] + [f"{m} {v}" for m in METRICS for v in ("ours", "thesis_literal")]
    cols.append("thesis (schemas / generalised)")
    o = {m: _stage_values(ours, m) for m in METRICS}
    li = {m: _stage_values(literal, m) for m in METRICS}
    stages = list(dict.fromkeys([*o["schemas"], *li["schemas"]]))
    if trow:  # the thesis's stages only (not the babble stages before them)
        stages = [st for st in stages if st in trow]
    rows = []
    for st in stages:
        row: list[Any] = [st]
        for m in METRICS:
            row += [dist(o[m].get(st, [])) if o[m].get(st) else "-",
                    dist(li[m].get(st, [])) if li[m].get(st) else "-"]
        t = trow.get(st, {})
        row.append(f"{t.get('schemas', '-')} / {t.get('generalised', '-')}" if t else "-")
        rows.append(row)
    failed = _failed_note(literal)
    return (f"\n## thesis_literal\n\n{LITERAL_NOTE}\n\n" + _md(cols, rows)
            + (f"\n{failed}\n" if failed else ""))


def _passes(sw: Sweep) -> str:
    runs = _completed(sw)
    ok = sum(1 for f in runs.values() if f.get("check") is None)
    return f"{ok}/{len(sw.seeds)}"


def _first_seeds(sw: Sweep, seeds: Sequence[int]) -> Sweep:
    """``sw`` restricted to ``seeds`` (ours beside thesis_literal on the same seeds)."""
    keep = set(seeds)
    return Sweep(sw.key, [s for s in sw.seeds if s in keep],
                 [o for o in sw.outcomes if o.seed in keep],
                 {s: f for s, f in sw.facts.items() if s in keep})


def _outcomes_line(ours: Sweep, literal: Sweep, trows: Sequence[dict[str, Any]],
                   stack: bool) -> str:
    """The per-stage pattern (and for Table 5.4 the stack) on how many seeds, both columns."""
    want = thesis_pattern(trows)
    stages = [t["stage"] for t in trows]

    def count(sw: Sweep) -> tuple[str, str]:
        runs = _completed(sw)
        pat = sum(1 for f in runs.values() if seed_pattern(f["rows"], stages) == want)
        st = sum(1 for f in runs.values() if f.get("stacking_schema"))
        return f"{pat}/{len(sw.seeds)}", f"{st}/{len(sw.seeds)}"

    (po, so), (pl, sl) = count(ours), count(literal)
    line = f"- The thesis's per-stage pattern: ours **{po}**, thesis_literal **{pl}** seeds."
    if stack:
        line += f"\n- A stacking schema learnt (Fig. 5.44): ours **{so}**, thesis_literal **{sl}**."
    return line + "\n"


def write_thesis_literal(ours: dict[str, Sweep], literal: dict[str, Sweep], out: Path) -> Path:
    """``results/thesis_literal.md``: each table's thesis_literal column beside ours, on the
    seeds thesis_literal was run on (ours restricted to them), and the experiments' passes.
    A file of its own so that the 20-seed tables are reproduced without rerunning the ablation
    (``make tables --seeds-literal``, docs/REPRODUCTION.md)."""
    thesis = load_thesis_results()
    n = max((len(sw.seeds) for sw in literal.values()), default=0)
    parts = ["# thesis_literal: every table with the thesis-literal reading of each switch\n\n"
             f"{LITERAL_NOTE} Seeds 0-{n - 1} (Exp. 3 scenario 3: the seeds given), state "
             "perception; ours is the same sweep as the tables', on the same seeds.\n"]

    def mine(key: str) -> Sweep:
        return _first_seeds(ours[key], literal[key].seeds)

    for table, key in (("table_5_3", "table_5_3"), ("table_5_4", "table_5_4")):
        if key in ours and key in literal:
            trows = thesis[table]["rows"]
            parts.append(f"\n## Table {table[6:].replace('_', '.')}\n"
                         + literal_section(mine(key), literal[key], trows)
                         .split(LITERAL_NOTE, 1)[1] + "\n" + _outcomes_line(
                             mine(key), literal[key], trows, table == "table_5_4"))
    text = ""  # Tables 5.1 and 5.2 come from the same Exp. 3 runs
    for sc in (1, 2, 3):
        k = f"scenario_{sc}"
        if k in ours and k in literal:
            text += f"\n### Scenario {sc}\n" + literal_section(mine(k), literal[k]).split(
                LITERAL_NOTE, 1)[1]
    if text:
        parts.append("\n## Tables 5.1 and 5.2 (Exp. 3 scenarios)\n" + text)
    exps = [k for k in ours if k in checks.CHECKS and k in literal]
    if exps:
        rows = [[k, _passes(mine(k)), _passes(literal[k])] for k in sorted(exps)]
        parts.append("\n## Experiments\n\n"
                     + _md(["experiment", "passes (ours)", "passes (thesis_literal)"], rows))
    parts.append("\nRegenerate with `make tables`.\n")
    out.mkdir(parents=True, exist_ok=True)
    path = out / "thesis_literal.md"
    path.write_text("".join(parts))
    return path


#: seeds of the thesis_literal column (results/thesis_literal.md): fewer than the tables' 20,
#: so that ``make tables`` and its CI check stay within their time (docs/REPRODUCTION.md)
SEEDS_LITERAL = 5


def run_literal(seeds: int = SEEDS_LITERAL, seeds_long: int = 3, **kw: Any) -> dict[str, Sweep]:
    """Every table's and experiment's curriculum with ``--ablate thesis_literal``."""
    return run_all(seeds, min(seeds, seeds_long), ablations=["thesis_literal"], **kw)


def run_control(seeds: int = 20, **kw: Any) -> dict[str, Sweep]:
    """Exp. 11 with ``--ablate no_words`` (its control, :func:`readings_and_control`)."""
    return run_all(seeds, keys=["exp11_sentences"], ablations=["no_words"], **kw)


def readings_and_control(ours: dict[str, Sweep], no_words: dict[str, Sweep], out: Path) -> None:
    """Append to results/experiments.md: both readings of Fig. 5.39, and Exp. 11 judged
    against its no-words control with :data:`checks.EXP11_MARGIN`."""
    f = out / "experiments.md"
    if not f.exists():
        return
    text = ""
    for key in checks.READINGS:
        if key not in ours:
            continue
        runs = _completed(ours[key])
        rows = [[name, f"{sum(1 for r in runs.values() if r['readings'][name] is None)}"
                 f"/{len(ours[key].seeds)}"] for name in checks.READINGS[key]]
        text += f"\n## {key}: both readings\n\n" + _md(["reading", "seeds passing"], rows)
    key = "exp11_sentences"
    if key in ours and key in no_words:
        w = [r["sentences"] for r in _completed(ours[key]).values()]
        c = [r["sentences"] for r in _completed(no_words[key]).values()]
        res = checks.exp11_against_control(w, c)
        rows = [[k, f"{v['words']:.2f}", f"{v['no_words']:.2f}", f"{v['margin']:+.2f}",
                 "yes" if v["pass"] else "no"] for k, v in res.items()]
        text += (f"\n## Exp. 11 against its no-words control (margin {checks.EXP11_MARGIN})\n\n"
                 + _md(["sentence", "share acting on the named object", "no_words",
                        "difference", "words matter"], rows))
    if text:
        f.write_text(f.read_text() + text)


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pschema.report.tables", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=ROOT / "results")
    ap.add_argument("--seeds", type=int, default=20, help="seeds per curriculum (default 20)")
    ap.add_argument("--seeds-long", type=int, default=3,
                    help="seeds for Exp. 3 scenario 3 (default 3: about a minute a run)")
    ap.add_argument("--seeds-literal", type=int, default=SEEDS_LITERAL,
                    help=f"seeds of the thesis_literal column (default {SEEDS_LITERAL})")
    ap.add_argument("--runs", type=Path, default=None,
                    help="keep the run directories here (default: a temporary folder)")
    ap.add_argument("--executor", default="process", choices=("serial", "process", "ray"))
    ap.add_argument("--jobs", type=int, default=None)
    a = ap.parse_args(argv)
    from pschema.run.launchers import shared_runs

    # every section's runs into one place: a job that recurs across sections (Table 5.4's and
    # the agreement's state runs, Exp. 8-11 in the tables and the language figures, the
    # Adept's progression in Table 5.3 and its babbling figure) is run once, and one pool (or
    # Ray instance) serves every section (issue 28)
    # with --runs the shared runs are kept there: a make tables stopped midway, run again
    # with the same --runs, takes every run that completed from the folder
    with contextlib.ExitStack() as stack:
        shared_dir = (a.runs / "shared" if a.runs is not None else Path(stack.enter_context(
            tempfile.TemporaryDirectory(prefix="pschema-tables-runs-"))))
        shared = stack.enter_context(shared_runs(shared_dir))
        if a.executor != "serial":
            # every job known before any runs, longest first, so no section waits on another's
            # tail (the later ones find their runs done)
            todo = plan_everything(a.seeds, a.seeds_long, a.seeds_literal)
            run_jobs(todo, a.executor, jobs=a.jobs,
                     progress=lambda o, n, total: print(
                         f"[{n}/{total}] {o.key} {o.status}" + (f": {o.error}" if o.error else ""),
                         file=sys.stderr))
        _sections(a)
        print(f"{shared.ran} runs made, {shared.reused} reused", file=sys.stderr)
    print(f"wrote {a.out}", file=sys.stderr)
    return 0


def plan_everything(seeds: int, seeds_long: int, seeds_literal: int) -> list[JobSpec]:
    """The jobs of every section of ``make tables`` that do not wait on another's result (all
    but the populations' later generations, whose teachers are the earlier ones), each once,
    the longest kinds first (rendered perception, then Exp. 3 scenario 3)."""
    from pschema.report import (
        agreement,
        classifier,
        language,
        perturb,
        population,
        smc,
        translation,
    )
    from pschema.run.launchers import job_identity
    from pschema.run.sweep import plan_sweep

    work = Path(tempfile.gettempdir())  # not used: the shared runs have their own folder
    specs = plan_jobs(work, _todo(seeds, seeds_long))
    specs += language.plan_curricula(tuple(language.CURRICULA), range(seeds), work)
    specs += smc.plan_adept(range(seeds), work)
    specs += plan_jobs(work, _todo(seeds, seeds_long, ["exp11_sentences"]), ["no_words"])
    lit = _todo(seeds_literal, min(seeds_literal, seeds_long))
    specs += plan_jobs(work, lit, ["thesis_literal"])
    specs += perturb.plan_perturbations(PERTURB_SEEDS, work)
    specs += translation.plan_translation(list(range(seeds)), work)
    specs += classifier.plan(list(range(seeds)), work)
    specs += agreement.plan_agreement(range(seeds), agreement.MAKE_TABLES_LONG_SEEDS,
                                      agreement.MAKE_TABLES_OTHER_SEEDS, work)
    for n, first in ((population.POPULATION, 0), (population.PAIRED, 1000)):  # generation 0
        specs += plan_sweep(population.CURRICULUM, seeds=n, first_seed=first,
                            perception="state").specs
    seen: set[str] = set()
    unique = []
    for s in specs:
        i = job_identity(s)
        if i not in seen:
            seen.add(i)
            unique.append(s)
    unique.sort(key=lambda s: (s.perception != "rendered", s.variant not in LONG))
    return unique


#: the seeds of results/perturbations.md (:func:`pschema.report.perturb.write_perturbations`)
PERTURB_SEEDS = (0, 1)


def _sections(a: argparse.Namespace) -> None:
    sweeps = run_all(a.seeds, a.seeds_long, executor=a.executor, jobs=a.jobs, runs_dir=a.runs,
                     progress=lambda line: print(line, file=sys.stderr))
    write_all(sweeps, a.out)
    # every language figure (Fig. 5.30-5.41) from Exp. 8-11 runs over the same seeds, each
    # against its no_words control
    from pschema.report.language import write_language

    write_language(a.out, range(a.seeds), executor=a.executor, jobs=a.jobs)
    # the Adept's babbling curve (2011 paper, Fig. 3) and the elbow release-timing study
    from pschema.report.smc import write_smc

    write_smc(a.out, range(a.seeds), executor=a.executor, jobs=a.jobs)
    # both readings of Fig. 5.39, and Exp. 11 against its no-words control (same seeds)
    control = run_control(a.seeds, executor=a.executor, jobs=a.jobs)
    readings_and_control(sweeps, control, a.out)
    # every table's thesis-literal column (curricula/ablations/thesis_literal.yaml), on fewer
    # seeds: results/thesis_literal.md
    literal = run_literal(a.seeds_literal, a.seeds_long, executor=a.executor, jobs=a.jobs,
                          progress=lambda line: print(line, file=sys.stderr))
    write_thesis_literal(sweeps, literal, a.out)
    # robustness of each outcome to perturbations (pschema/report/perturb.py)
    from pschema.report.perturb import write_perturbations

    write_perturbations(a.out, PERTURB_SEEDS, executor=a.executor, jobs=a.jobs)
    # Exp. 14 (§6.2.4): naming and translation through experience, against two baselines
    from pschema.report.translation import write_translation

    write_translation(a.out, range(a.seeds), executor=a.executor, jobs=a.jobs)
    # Exp. 15 (§6.2.5, issue 26): others' acts recognised through a classifier, rendered
    from pschema.report.classifier import write_classifier

    write_classifier(a.out, range(a.seeds), executor=a.executor, jobs=a.jobs)
    # the curricula again with rendered perception, compared with state's (issue 30): the
    # progressions over every seed, the other experiments over a few (agreement.py)
    from pschema.report.agreement import write_agreement

    write_agreement(a.out, range(a.seeds), executor=a.executor, jobs=a.jobs)
    # populations: robots teaching robots over generations (issue 25, docs/POPULATIONS.md)
    from pschema.report.population import write_population

    write_population(a.out, executor=a.executor, jobs=a.jobs)


if __name__ == "__main__":
    raise SystemExit(main())
