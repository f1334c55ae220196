"""When each babble stage of a curriculum saturates, over seeds (issue 23).

Runs only the curriculum's ``mode: babble`` stages (the stages before the first other one),
state perception unless ``--perception`` says otherwise, one process per seed, and prints per
stage how many seeds ended it by saturation (``end.saturation.map_growth``) and the
distribution (min / median / max) of the babbles it took, with the budget it had. ``--set``
overrides the curriculum as ``pschema run --set`` does (e.g. a budget:
``stages.0.end.max_steps=9000``). ``--json FILE`` keeps every seed's stage rows and the babble
at which each field was made (from the run's ``/smc/map`` log), to study other saturation rules.

``--rule`` prints each stage's budget by the rule the official iCub's curricula set them with
(docs/BODY.md "Babble budgets"): :data:`BUDGET_FACTOR` times the slowest saturation over the
seeds measured, rounded up to :data:`BUDGET_ROUND` babbles. Measure with no cap in reach (every
stage's ``max_steps`` raised far above, e.g. 30000): a stage that ran to its cap on some seed
has no slowest saturation, and the rule says so instead of giving a budget.

    nice -n 10 .venv/bin/python bench/babble_saturation.py curricula/icub_official_stacking.yaml \\
        --seeds 0-19 --jobs 2 [--set KEY=VALUE ...] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

#: the budget rule: a babble stage's budget is this many times its slowest saturation ...
BUDGET_FACTOR = 2
#: ... rounded up to a multiple of this many babbles
BUDGET_ROUND = 1000


def budget_by_rule(saturated_at: list[int], capped: int) -> int | None:
    """The budget the rule gives a stage that saturated at ``saturated_at`` babbles on the
    seeds measured (``capped``: how many seeds ran to the measurement's cap instead); None when
    a seed did not saturate (the slowest saturation is not known)."""
    if capped or not saturated_at:
        return None
    return -(-BUDGET_FACTOR * max(saturated_at) // BUDGET_ROUND) * BUDGET_ROUND


def _seeds(text: str) -> list[int]:
    out: list[int] = []
    for part in text.split(","):
        a, _, b = part.partition("-")
        out.extend(range(int(a), int(b or a) + 1))
    return out


def run_seed(path: str, seed: int, perception: str, overrides: list[str]) -> dict[str, Any]:
    """One seed's babble stages: per stage name, steps, end reason, budget, field times."""
    from pschema.report import checks
    from pschema.run.api import execute, prepare

    job = prepare(Path(path), seed=seed, perception=perception, overrides=overrides)
    stages = []
    for st in job.curriculum.stages:
        if str(getattr(st.mode, "value", st.mode)) != "babble":
            break
        stages.append(st)
    job.curriculum = job.curriculum.model_copy(update={"stages": stages})
    t0 = time.process_time()
    with tempfile.TemporaryDirectory() as d:
        run = checks.Run(execute(job, Path(d)).run_dir)
        cpu = time.process_time() - t0
        rows = run.summary["stages"]
        fields: dict[str, list[int]] = {}
        where: dict[str, list[list[float]]] = {}
        start, prev = {}, 0
        for r in rows:  # the global step at which each stage began
            start[r["stage"]] = prev
            prev += int(r["steps"])
        names = [r["stage"] for r in rows]
        for m in run.messages("/smc/map"):
            if m["kind"] == "field":
                name = names[int(m["stage"])] if isinstance(m["stage"], int) else m["stage"]
                fields.setdefault(name, []).append(int(m["step"]) - start[name])
                where.setdefault(name, []).append(m["sensor"])
    return {"seed": seed, "cpu_s": cpu,
            "stages": [{"stage": r["stage"], "steps": int(r["steps"]), "end_reason": r["end_reason"],
                        "budget": int(st.end.max_steps), "fields": fields.get(r["stage"], []),
                        "sensor": where.get(r["stage"], [])}
                       for r, st in zip(rows, stages, strict=False)]}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("curriculum")
    ap.add_argument("--seeds", default="0-19")
    ap.add_argument("--perception", default="state")
    ap.add_argument("--set", dest="overrides", action="append", default=[])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--json", type=Path)
    ap.add_argument("--rule", action="store_true", help="print each stage's budget by the rule")
    a = ap.parse_args(argv)
    seeds = _seeds(a.seeds)
    t0 = time.time()
    with ProcessPoolExecutor(a.jobs) as pool:
        res = list(pool.map(run_seed, [a.curriculum] * len(seeds), seeds,
                            [a.perception] * len(seeds), [a.overrides] * len(seeds)))
    wall = time.time() - t0
    print(f"{a.curriculum} seeds {a.seeds} {a.perception} {' '.join(a.overrides)}")
    for i, first in enumerate(res[0]["stages"]):
        rows = [r["stages"][i] for r in res if len(r["stages"]) > i]
        sat = [r["steps"] for r in rows if r["end_reason"] == "saturation"]
        capped = [s for r, s in zip(rows, (x["seed"] for x in res), strict=False)
                  if r["end_reason"] != "saturation"]
        spread = (f"min {min(sat)} median {statistics.median(sat):g} max {max(sat)}" if sat else "-")
        print(f"  {first['stage']:28s} saturated {len(sat)}/{len(rows)} ({spread}); "
              f"budget {first['budget']}; at budget: {capped}")
        if a.rule:
            b = budget_by_rule(sat, len(capped))
            print(f"  {'':28s} budget by the rule ({BUDGET_FACTOR} x the slowest, rounded up to "
                  f"{BUDGET_ROUND}): {b if b is not None else 'none: a seed ran to its cap'}")
    cpu = [r["cpu_s"] for r in res]
    print(f"  CPU s per seed (babble stages): mean {statistics.mean(cpu):.1f} max {max(cpu):.1f}; "
          f"wall {wall:.0f} s")
    if a.json:
        a.json.write_text(json.dumps({"curriculum": a.curriculum, "overrides": a.overrides,
                                      "runs": res}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
