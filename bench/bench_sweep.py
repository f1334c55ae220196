"""Benchmark: Exp. 3 scenario 3 (state perception) and ``make tables`` with the process pool.

Prints a table of median wall times against the targets of issue 7 (scenario 3 <= 10 min,
``make tables`` <= 15 min on the 2-core dev machine). As the baseline in the same run, the four
short thesis curricula (Tables 5.3/5.4, Exp. 3 scenarios 1-2) are timed with the serial
executor and with the process pool.

The long items run once by default (a scenario 3 run takes several minutes; ``--repeats N``
for more); the short baseline runs ``--short-repeats`` times (default 3).
Run: ``python bench/bench_sweep.py`` (``--quick`` for the baseline only).
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pschema.report import tables  # noqa: E402
from pschema.run.launchers import run_jobs  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SHORT = ("table_5_3", "table_5_4", "scenario_1", "scenario_2")


def timed(fn, repeats: int) -> list[float]:  # type: ignore[no-untyped-def]
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--short-repeats", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="baseline only")
    a = ap.parse_args()
    rows: list[tuple[str, int, float, str, str]] = []
    extra: list[str] = []
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        for ex in ("serial", "process"):
            def short(ex: str = ex) -> None:
                specs = tables.plan_jobs(tmp / f"short-{ex}-{time.time_ns()}", SHORT)
                assert all(o.status == "COMPLETED" for o in run_jobs(specs, ex, jobs=2))
            ts = timed(short, a.short_repeats)
            rows.append((f"4 short curricula, {ex}", len(ts), statistics.median(ts), "-", ""))
        if not a.quick:
            got: dict[str, object] = {}

            def s3() -> None:
                outs = tables.run_all(tmp / f"s3-{time.time_ns()}", executor="serial",
                                      keys=("scenario_3",))
                got["row"] = outs["scenario_3"].rows[-1]
            ts = timed(s3, a.repeats)
            med = statistics.median(ts)
            rows.append(("Exp. 3 scenario 3 (state)", len(ts), med, "600", _ok(med, 600)))
            r = got["row"]
            extra.append(f"scenario 3: {r['schemas']} schemas, {r['generalised']} generalised, "  # type: ignore[index]
                         f"{r['actions']} actions, {r['placements']} placements")  # type: ignore[index]

            def make_tables() -> None:
                subprocess.run([sys.executable, "-m", "pschema.report.tables", "--out",
                                str(tmp / "results"), "--runs", str(tmp / "runs"),
                                "--executor", "process"], check=True, cwd=ROOT,
                               stderr=subprocess.DEVNULL)
            ts = timed(make_tables, a.repeats)
            med = statistics.median(ts)
            rows.append(("make tables (--executor process)", len(ts), med, "900",
                         _ok(med, 900)))
    print(f"{'item':38} {'repeats':>7} {'median s':>9} {'target s':>9}  ok")
    for name, n, med, target, ok in rows:
        print(f"{name:38} {n:7d} {med:9.1f} {target:>9}  {ok}")
    base = {r[0]: r[2] for r in rows}
    s, p = base["4 short curricula, serial"], base["4 short curricula, process"]
    print(f"\nbaseline: process pool vs serial on the short curricula: {s / p:.2f}x")
    for line in extra:
        print(line)


def _ok(seconds: float, target: float) -> str:
    return "yes" if seconds <= target else "NO"


if __name__ == "__main__":
    main()
