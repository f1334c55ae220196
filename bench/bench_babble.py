"""Seconds for the iCub's sensorimotor development: the babble stages of
``curricula/icub_stacking.yaml`` (eye, head, arm with the elbow constrained, then released,
each to saturation) in both perception modes, against the precomputed maps
(``pschema.body.smc.learn``, fixed budgets, kinematics) as the baseline in the same run.
Target: the whole rendered iCub progression, these stages included, in <= 2 minutes.

Run: .venv/bin/python bench/bench_babble.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from pschema.body import smc
from pschema.body.registry import make_embodiment
from pschema.body.scene import BLOCK_HALF
from pschema.run.api import execute, prepare

ROOT = Path(__file__).resolve().parents[1]
BABBLE = ("eye saccades", "head movements", "reaching, elbow constrained",
          "reaching, elbow released")


def precomputed(repeats: int) -> float:
    e = make_embodiment("icub", {}, "state", 0)
    times = []
    for _ in range(repeats):
        smc._CACHE.clear()
        t = time.perf_counter()
        smc.learn(e.model, e.params, 0, e.hover, BLOCK_HALF, e.table)
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def progression(mode: str, repeats: int) -> tuple[float, int]:
    """Median seconds of the whole progression, and the babble steps it took."""
    times, steps = [], 0
    for _ in range(repeats):
        with tempfile.TemporaryDirectory() as d:
            t = time.perf_counter()
            res = execute(prepare(ROOT / "curricula/icub_stacking.yaml", perception=mode), Path(d))
            times.append(time.perf_counter() - t)
            steps = sum(r["steps"] for r in res.rows if r["stage"] in BABBLE)
    return statistics.median(times), steps


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    print(f"{'what':<44}{'seconds':>9}{'babbles':>9}")
    print(f"{'precomputed maps (learn(), baseline)':<44}{precomputed(a.repeats):>9.2f}{'':>9}")
    for mode in ("state", "rendered"):
        s, n = progression(mode, a.repeats)
        ok = "ok" if mode != "rendered" or s <= 120 else "SLOW"
        print(f"{'icub_stacking, babble stages first, ' + mode:<44}{s:>9.2f}{n:>9}  {ok}")


if __name__ == "__main__":
    main()
