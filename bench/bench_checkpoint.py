"""What mid-run checkpoints cost (pschema.run.checkpoint, docs/PERFORMANCE.md).

Runs one curriculum (state perception) for ``--steps`` steps three ways in this process —
checkpoints off (the baseline), the default policy (every 5 s, at most 5 % of the time) and one
at every step — and prints, per way: wall seconds per step, checkpoints written, their mean and
largest cost and the last one's size.

    python bench/bench_checkpoint.py --curriculum curricula/icub_stacking.yaml --steps 600
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path

from pschema.run.api import StepLimit, execute, prepare

WAYS = {"off": {"PSCHEMA_CHECKPOINT_SECONDS": "off"},
        "default (5 s, <= 5 %)": {},
        "every step": {"PSCHEMA_CHECKPOINT_STEPS": "1"}}


def one(curriculum: Path, steps: int, env: dict[str, str], out: Path) -> dict[str, float]:
    for k in ("PSCHEMA_CHECKPOINT_SECONDS", "PSCHEMA_CHECKPOINT_STEPS"):
        os.environ.pop(k, None)
    os.environ.update(env)
    job = prepare(curriculum, perception="state")
    t0 = time.perf_counter()
    try:
        res = execute(job, out, stop_after_step=steps)
        run = res.run_dir
    except StepLimit as stop:
        run = stop.run_dir
    wall = time.perf_counter() - t0
    man = json.loads((run / "manifest.json").read_text())
    ck = man.get("checkpoints") or {"count": 0, "seconds": 0.0, "max_seconds": 0.0, "bytes": 0}
    n = int(man.get("steps") or 0)
    return {"steps": n, "ms_per_step": 1000 * wall / max(1, n), "count": ck["count"],
            "mean_ms": 1000 * ck["seconds"] / max(1, ck["count"]),
            "max_ms": 1000 * ck["max_seconds"], "kb": ck["bytes"] / 1024,
            "share": ck["seconds"] / wall if wall else 0.0}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--curriculum", type=Path, default=Path("curricula/icub_stacking.yaml"))
    ap.add_argument("--steps", type=int, default=600)
    a = ap.parse_args()
    print(f"{a.curriculum} (state perception), {a.steps} steps")
    print(f"{'checkpoints':24} {'steps':>6} {'ms/step':>8} {'written':>8} {'mean ms':>8} "
          f"{'max ms':>8} {'size KB':>8} {'share':>6}")
    with tempfile.TemporaryDirectory() as d:
        for name, env in WAYS.items():
            r = one(a.curriculum, a.steps, env, Path(d) / name.split()[0])
            print(f"{name:24} {r['steps']:6d} {r['ms_per_step']:8.1f} {r['count']:8d} "
                  f"{r['mean_ms']:8.1f} {r['max_ms']:8.1f} {r['kb']:8.0f} {r['share']:6.1%}")


if __name__ == "__main__":
    main()
