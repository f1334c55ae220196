"""Outcomes of a progression curriculum over many seeds: which seeds generalise touching,
pointing and grasping (and in which stage), form a stack, and how each stage ended.

The figures of docs/BODY.md "Robots from model packages" (issue 23): each seed is one run
(`pschema.run.api.execute`, the runner `pschema run` uses), its outcomes read from the run's
memory with `pschema.report.checks`:

* touching / pointing / grasping = a generalised schema of that kind
  (`checks.touching_schemas`, `checks.pointing_schemas`, `checks.grasping_schemas`), with the
  stage it was created in (the log's ``/agent/schemas`` message);
* a stack = a release schema predicting `stacked` (Fig. 5.44).

Every number printed is an outcome of the runs; nothing is fitted. Examples::

    python bench/outcomes.py curricula/jaco_stacking.yaml --seeds 0-19
    python bench/outcomes.py curricula/icub_official_stacking.yaml --seeds 100-119 --out /tmp/o
    python bench/outcomes.py curricula/jaco_touch.yaml --seeds 0-2 --perception rendered
"""

from __future__ import annotations

import argparse
import collections
import json
import sys
import tempfile
from pathlib import Path
from typing import Any

from pschema.report import checks
from pschema.run.api import execute, prepare

KINDS = {
    "touching": checks.touching_schemas,
    "pointing": lambda mem: checks.pointing_schemas(mem, generalised=True),
    "grasping": checks.grasping_schemas,
}


def seed_range(text: str) -> list[int]:
    """``"0-19"`` or ``"3"`` or ``"1,5,7"`` as a list of seeds."""
    out: list[int] = []
    for part in text.split(","):
        a, _, b = part.partition("-")
        out += list(range(int(a), int(b) + 1)) if b else [int(a)]
    return out


def created_in(run: checks.Run) -> dict[int, str]:
    """Each schema's id -> the stage it was created in (the log's ``/agent/schemas`` message:
    babble stages count babbles, not agent steps, so step counts cannot place it)."""
    return {int(m["schema_id"]): str(m["stage"]) for m in run.messages("/agent/schemas")
            if m.get("schema_id") is not None}


def outcomes(run: checks.Run) -> dict[str, Any]:
    stages = run.summary["stages"]
    where = created_in(run)
    row: dict[str, Any] = {"seed": run.summary["seed"]}
    for kind, find in KINDS.items():
        found = sorted(find(run.memory), key=lambda s: s.created_step)
        row[kind] = where.get(found[0].id, "?") if found else None
    row["stack"] = any(s.action_name == "release" and any(o.type == "stacked" for o in s.predicted())
                       for s in run.memory.schemas)
    row["ends"] = {r["stage"]: r["end_reason"] for r in stages}
    row["steps"] = {r["stage"]: r["steps"] for r in stages}
    return row


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="\n".join(__doc__.splitlines()[2:]))
    ap.add_argument("curriculum", type=Path)
    ap.add_argument("--seeds", default="0-19", help="e.g. 0-19, 100-119 or 1,5,7 (default 0-19)")
    ap.add_argument("--perception", default="state", choices=["state", "rendered"])
    ap.add_argument("--out", type=Path, default=None,
                    help="where the runs go (default: a new temporary folder)")
    ap.add_argument("--json", action="store_true", help="also print each seed's row as JSON")
    args = ap.parse_args()
    out = args.out or Path(tempfile.mkdtemp(prefix="pschema_outcomes_"))
    rows = []
    for seed in seed_range(args.seeds):
        run = checks.Run(execute(prepare(args.curriculum, seed=seed, perception=args.perception),
                                 out).run_dir)
        rows.append(outcomes(run))
        if args.json:
            print(json.dumps(rows[-1]), flush=True)
    n = len(rows)
    print(f"{args.curriculum} seeds {args.seeds} ({args.perception}), {n} runs in {out}")
    for kind in KINDS:
        where = collections.Counter(r[kind] for r in rows if r[kind])
        print(f"  {kind:>9} generalised: {sum(where.values())}/{n}"
              + (f"  (first in: {', '.join(f'{k} {v}' for k, v in where.most_common())})" if where else ""))
    print(f"  {'stack':>9} with a stacking schema: {sum(r['stack'] for r in rows)}/{n}")
    for stage in rows[0]["ends"] if rows else ():
        ends = collections.Counter(r["ends"][stage] for r in rows)
        steps = sorted(r["steps"][stage] for r in rows)
        print(f"  stage {stage!r}: ended by {dict(ends)}; steps min/median/max "
              f"{steps[0]}/{steps[len(steps) // 2]}/{steps[-1]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
