"""``make tables``: rerun the thesis's curricula and write results/ (ours vs the thesis).

Runs ``adept_progression`` (Table 5.3), ``icub_stacking`` (Table 5.4) and the three Exp. 3
scenarios (Tables 5.1, 5.2) with state perception, seed 0, on a process pool; then writes
``results/table_5_{1,2,3,4}.md`` and every language figure (Fig. 5.30-5.41) from
:mod:`pschema.report.language` (Exp. 8-11 over seeds, each with its no-words control). Every file is regenerated
from the runs it names; nothing is copied from the thesis except the thesis columns.

Usage: ``python -m pschema.report.tables [--out results] [--runs runs/tables]
[--executor process] [--jobs N] [--no-figures]``
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pschema.curriculum.thesis import load_thesis_results
from pschema.run.launchers import JobOutcome, JobSpec, run_jobs

ROOT = Path(__file__).resolve().parents[2]
CURRICULA = {
    "table_5_3": ROOT / "curricula" / "adept_progression.yaml",
    "table_5_4": ROOT / "curricula" / "icub_stacking.yaml",
    "scenario_1": ROOT / "curricula" / "experiments" / "exp03_scenario1.yaml",
    "scenario_2": ROOT / "curricula" / "experiments" / "exp03_scenario2.yaml",
    "scenario_3": ROOT / "curricula" / "experiments" / "exp03_scenario3.yaml",
}
PLACING = ("place", "move", "fetch")


@dataclass
class ScenarioResult:
    """One Exp. 3 scenario: final counts and the placements its representation needed."""

    scenario: int
    schemas: int
    generalised: int
    actions: int
    placements_needed: int
    placements_total: int
    reachable_fields: int
    seconds: float
    run_dir: str


def plan_jobs(out: Path, keys: Sequence[str] = tuple(CURRICULA)) -> list[JobSpec]:
    """One state-perception, seed-0 job per curriculum (all validated before any runs)."""
    from pschema.run.sweep import plan_sweep

    specs = []
    for key in keys:
        plan = plan_sweep(CURRICULA[key], seeds=1, perception="state")
        s = plan.specs[0]
        specs.append(JobSpec(key, key, s.config_yaml, s.source, s.seed, s.perception,
                             str(out / key)))
    return specs


def run_all(
    out: Path, *, executor: str = "process", jobs: int | None = None,
    keys: Sequence[str] = tuple(CURRICULA),
) -> dict[str, JobOutcome]:
    specs = plan_jobs(out, keys)
    # the longest job first, so a pool of 2 is not left waiting on it at the end
    specs.sort(key=lambda s: s.key != "scenario_3")

    def progress(o: JobOutcome, done: int, total: int) -> None:
        print(f"[{done}/{total}] {o.key} {o.status} {o.seconds:.1f} s"
              + (f": {o.error}" if o.error else ""), file=sys.stderr)

    outs = run_jobs(specs, executor, jobs=jobs, progress=progress)
    failed = [o for o in outs if o.status != "COMPLETED"]
    if failed:
        raise RuntimeError("; ".join(f"{o.key}: {o.error}" for o in failed))
    return {o.key: o for o in outs}


def placements_needed(run_dir: Path, scenario: int) -> tuple[int, int]:
    """(placements needed, all placements) for an Exp. 3 run, read from its log.

    Scenario 1 (§5.4.1): the placements made before the generalised touching schema existed -
    once it does, touching anywhere is represented. Scenarios 2 and 3: the placements into
    reachable fields (every reachable field must be experienced; the stage ends when none is
    left). Fetches and far-field offers of the pointing stage are not counted, as in Table 5.2.
    """
    from pschema.log.reader import read_log
    from pschema.run.events import CaregiverMsg, SchemaEventMsg

    log = read_log(run_dir / "log.mcap", topics=["/caregiver/event", "/agent/schemas"])
    acts = [m for m in log.messages("/caregiver/event", CaregiverMsg) if m.response in PLACING]
    total = len(acts)
    if scenario == 1:
        gen = [m.step for m in log.messages("/agent/schemas", SchemaEventMsg)
               if m.kind == "generalised"]
        first = min(gen) if gen else None
        needed = [a for a in acts if first is None or a.step < first]
        return len(needed), total
    touch = [a for a in acts if a.response in ("place", "move") and not a.stage.endswith("point")]
    return len(touch), total


def scenario_results(outs: dict[str, JobOutcome], reachable: int) -> list[ScenarioResult]:
    res = []
    for n in (1, 2, 3):
        o = outs[f"scenario_{n}"]
        last = o.rows[-1]
        needed, total = placements_needed(Path(str(o.run_dir)), n)
        res.append(ScenarioResult(n, int(last["schemas"]), int(last["generalised"]),
                                  int(last["actions"]), needed, total, reachable, o.seconds,
                                  str(o.run_dir)))
    return res


def reachable_fields() -> int:
    from pschema.body.registry import make_embodiment

    body = make_embodiment("adept", {}, "state", 0)
    try:
        return len(body.locations("reachable"))
    finally:
        close = getattr(body, "close", None)
        if callable(close):
            close()


# ---------------------------------------------------------------------------- writers


def _md(cols: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    lines = ["| " + " | ".join(cols) + " |", "|" + "|".join("---" for _ in cols) + "|"]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def _rel(p: str) -> str:
    try:
        return str(Path(p).resolve().relative_to(ROOT))
    except ValueError:
        return p


def write_progression(path: Path, table: str, o: JobOutcome, note: str) -> None:
    thesis = load_thesis_results()[table]
    by_stage = {r["stage"]: r for r in thesis["rows"]}
    rows = []
    for r in o.rows:
        t = by_stage.get(r["stage"], {})

        def pair(k: str, r: dict[str, Any] = r, t: dict[str, Any] = t) -> str:
            if k not in t:
                return f"{r[k]} | -"
            return f"{r[k]} | {t[k]}" + ("" if r[k] == t[k] else " **(differs)**")

        rows.append([r["stage"], pair("schemas"), pair("generalised"), pair("actions"),
                     r["placements"]])
    cols = ["stage", "schemas (ours)", "schemas (thesis)", "generalised (ours)",
            "generalised (thesis)", "actions (ours)", "actions (thesis)", "placements (ours)"]
    body = _md(cols, rows)
    diff = sorted({k for r in o.rows for k in ("schemas", "generalised", "actions")
                   if k in by_stage.get(r["stage"], {}) and r[k] != by_stage[r["stage"]][k]})
    verdict = ("Every value equals the thesis's." if not diff else
               f"Differs from the thesis in: {', '.join(diff)} (see docs/REPRODUCTION.md).")
    path.write_text(
        f"# Table {table[6:].replace('_', '.')}: {thesis['caption']}\n\n"
        "Cumulative totals per stage; 'schemas' excludes generalised schemas (as in the "
        "thesis).\n\n" + body + f"\n{verdict} {note}\n\n"
        f"Run: `{_rel(str(o.run_dir))}` (state perception, seed 0, {o.seconds:.1f} s). "
        "Regenerate with `make tables`.\n"
    )


def write_table_5_1(path: Path, res: list[ScenarioResult]) -> None:
    thesis = {(r["scenario"], r["platform"]): r for r in load_thesis_results()["table_5_1"]["rows"]}
    rows = [["1 (physical robot)", "-", "-", "-", thesis[(1, "physical")]["schemas"]]]
    for r in res:
        rows.append([f"{r.scenario} (simulated robot)", r.schemas, r.generalised, r.actions,
                     thesis[(r.scenario, "simulated")]["schemas"]])
    s1, s2, s3 = (r.schemas for r in res)
    path.write_text(
        "# Table 5.1: The number of schemas produced in each Exp. 3 scenario\n\n"
        + _md(["scenario", "schemas (ours)", "generalised (ours)", "actions (ours)",
               "schemas (thesis)"], rows)
        + f"\nOrdering: scenario 1 < 2 < 3: **{s1 < s2 < s3}** (ours {s1} < {s2} < {s3}); "
        f"scenario 3 / scenario 1 = {s3 / s1:.1f} (thesis {19244 / 227:.1f}).\n\n"
        "Differences from the thesis:\n\n"
        "- Scenario 1 is the Table 5.3 progression (our Adept scene has 111 joint "
        "configurations, 52 reachable and 22 far fields); the thesis's simulator had a wider "
        "field of view and more fields (227 schemas).\n"
        f"- Scenario 3: the block is on the table from the first action, so its field is a "
        "pre-condition of every schema (§5.4.4) and each movement is re-explored with the block "
        f"in each new field: {s3} schemas in {res[2].actions} actions over "
        f"{res[2].placements_needed} reachable fields (the thesis's simulator had 100 fields, "
        "19,244 schemas). The curriculum holds no counts: the block is moved to an unused "
        "reachable field after each babbling round of 111 steps (one per joint "
        "configuration).\n\n"
        + "".join(f"Scenario {r.scenario} run: `{_rel(r.run_dir)}` ({r.seconds:.1f} s).\n"
                  for r in res)
        + "\nState perception, seed 0. Regenerate with `make tables`.\n"
    )


def write_table_5_2(path: Path, res: list[ScenarioResult]) -> None:
    thesis = {(r["scenario"], r["platform"]): r for r in load_thesis_results()["table_5_2"]["rows"]}
    rows = [["1 (physical robot)", "-", "-", thesis[(1, "physical")]["placements"]]]
    for r in res:
        rows.append([f"{r.scenario} (simulated robot)", r.placements_needed, r.placements_total,
                     thesis[(r.scenario, "simulated")]["placements"]])
    path.write_text(
        "# Table 5.2: Object placements needed before a complete representation\n\n"
        + _md(["scenario", "placements needed (ours)", "all placements incl. pointing (ours)",
               "placements (thesis)"], rows)
        + "\n'Needed' (from each run's log): scenario 1, the placements made before the "
        "generalised touching schema was formed; scenarios 2 and 3, the placements into "
        f"reachable fields - one per reachable field ({res[0].reachable_fields} in our Adept "
        "scene; the thesis's simulator had 100 fields). The pointing stage's far-field offers "
        "and fetches are listed separately, as the thesis does not count them.\n\n"
        "State perception, seed 0. Regenerate with `make tables`.\n"
    )


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pschema.report.tables", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=ROOT / "results")
    ap.add_argument("--runs", type=Path, default=ROOT / "runs" / "tables")
    ap.add_argument("--executor", default="process", choices=("serial", "process", "ray"))
    ap.add_argument("--jobs", type=int, default=None)
    ap.add_argument("--no-figures", action="store_true")
    a = ap.parse_args(argv)
    t0 = time.perf_counter()
    a.out.mkdir(parents=True, exist_ok=True)
    runs = a.runs / time.strftime("%Y%m%dT%H%M%SZ", time.gmtime())
    outs = run_all(runs, executor=a.executor, jobs=a.jobs)
    write_progression(a.out / "table_5_3.md", "table_5_3", outs["table_5_3"],
                      "The Adept learns one specific pointing schema per far field (22), as in "
                      "§5.15.")
    write_progression(a.out / "table_5_4.md", "table_5_4", outs["table_5_4"],
                      "Learning to touch, point, grasp, then stacking via 'drop' (§5.13).")
    res = scenario_results(outs, reachable_fields())
    write_table_5_1(a.out / "table_5_1.md", res)
    write_table_5_2(a.out / "table_5_2.md", res)
    ok: dict[str, Any] = {}
    summary = {"seconds": round(time.perf_counter() - t0, 1), "runs": str(runs),
               "scenarios": [r.__dict__ for r in res], "orderings": ok}
    (a.out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(f"wrote {a.out} in {summary['seconds']} s (runs in {runs})", file=sys.stderr)
    if not a.no_figures:
        # every language figure (Fig. 5.30-5.41) from Exp. 8-11 runs over seeds 0-19
        from pschema.report.language import write_language

        write_language(a.out, range(20), executor=a.executor, jobs=a.jobs)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
