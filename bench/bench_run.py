"""Benchmark: the two thesis progressions end to end, and the cost of recording them.

Prints, per curriculum and perception mode, the median wall time of a full run (target: each
progression ≤ 60 s with rendered perception, issue 5), and for the iCub progression the time
with and without the MCAP recorder (target: recording overhead ≤ 15 %, issue 6) with the log's
bytes per step. Run: ``python bench/bench_run.py [--repeats N]``.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pschema.body.registry import make_embodiment  # noqa: E402
from pschema.log.writer import Recorder  # noqa: E402
from pschema.run.api import execute, prepare  # noqa: E402
from pschema.run.loop import NullSink, Runner  # noqa: E402

CURRICULA = ["curricula/adept_progression.yaml", "curricula/icub_stacking.yaml"]


def run_once(path: str, perception: str, record: bool, out: Path) -> tuple[float, int, int]:
    """(seconds, steps, log bytes) of one run with or without the recorder."""
    job = prepare(ROOT / path, perception=perception)
    cur = job.curriculum
    body = make_embodiment(cur.robot.scene, dict(cur.robot.params), perception, job.seed)
    log = out / f"{cur.id}-{perception}-{record}-{time.perf_counter_ns()}.mcap"
    sink = Recorder(log, metadata={"seed": "0"}) if record else NullSink()
    runner = Runner(cur, body, seed=job.seed, sink=sink)
    t = time.perf_counter()
    try:
        runner.run()
    finally:
        if record:
            sink.close()  # type: ignore[union-attr]
    dt = time.perf_counter() - t
    return dt, runner.state.step, log.stat().st_size if record else 0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as d:
        out = Path(d)
        print(f"Progressions end to end via `pschema run` machinery (median of {args.repeats})")
        print(f"{'curriculum':<28} {'perception':<10} {'run (s)':>8} {'steps':>6} {'target':>8}")
        for path in CURRICULA:
            for perception in ("rendered", "state"):
                times = []
                steps = 0
                for _ in range(args.repeats):
                    t = time.perf_counter()
                    res = execute(prepare(ROOT / path, perception=perception), out / "runs")
                    times.append(time.perf_counter() - t)
                    steps = sum(r["steps"] for r in res.rows)
                med = statistics.median(times)
                target = "≤ 60 s" if perception == "rendered" else ""
                ok = " ok" if perception != "rendered" or med <= 60 else " MISSED"
                print(f"{Path(path).stem:<28} {perception:<10} {med:>8.2f} {steps:>6} "
                      f"{target:>8}{ok if target else ''}")
        print()
        print("Recording overhead on the iCub progression (runner only, median of repeats)")
        print(f"{'perception':<10} {'no log (s)':>10} {'with log (s)':>12} {'overhead':>9} "
              f"{'bytes/step':>10}")
        for perception in ("state", "rendered"):
            base = [run_once(CURRICULA[1], perception, False, out)[0] for _ in range(args.repeats)]
            rec = [run_once(CURRICULA[1], perception, True, out) for _ in range(args.repeats)]
            b = statistics.median(base)
            r = statistics.median(x[0] for x in rec)
            steps, size = rec[0][1], rec[0][2]
            over = (r - b) / b * 100
            print(f"{perception:<10} {b:>10.3f} {r:>12.3f} {over:>8.1f}% {size / steps:>10.0f}"
                  f"   (target ≤ 15 %{' ok' if over <= 15 else ' MISSED'})")


if __name__ == "__main__":
    main()
