"""Actions per second for each robot in both perception modes (one action = physics until self-motion
stops + perception, §4.3). Targets: >= 25 actions/s rendered, >= 80 actions/s state.

Run: .venv/bin/python bench/bench_body.py [--repeats 5]
"""

from __future__ import annotations

import argparse
import statistics
import time

from pschema.body.registry import make_embodiment

TARGET = {"rendered": 25.0, "state": 80.0}


def actions_per_second(scene: str, mode: str, repeats: int) -> float:
    e = make_embodiment(scene, {}, mode, 0)
    locs = e.locations("any")
    for name, loc in zip(e.object_names(), [locs[0], locs[len(locs) // 2], locs[-1]], strict=False):
        e.place(name, loc)
    acts = e.actions()
    rates = []
    for _ in range(repeats):
        t = time.perf_counter()
        for a in acts:
            e.execute(a)
            e.perceive()
        rates.append(len(acts) / (time.perf_counter() - t))
    return statistics.median(rates)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    print(f"{'robot':<8}{'perception':<12}{'actions/s':>10}{'target':>8}  ok")
    for scene in ("adept", "icub"):
        for mode in ("rendered", "state"):
            r = actions_per_second(scene, mode, args.repeats)
            print(f"{scene:<8}{mode:<12}{r:>10.1f}{TARGET[mode]:>8.0f}  {'yes' if r >= TARGET[mode] else 'NO'}")


if __name__ == "__main__":
    main()
