"""Benchmark: sweep throughput — runs per minute of ``make tables``' jobs (issue 28).

The jobs of the chosen table keys (``pschema.report.tables.plan_jobs``: state perception,
seeds 0..n-1) run on the process pool, once with this code and once with a baseline copy
(``--baseline-code DIR``, e.g. a ``git archive`` of main), alternating A B A B so that a
change in the machine's load falls on both. Each measurement is a fresh interpreter (as
``make tables`` is), run from the code's folder. Reported: medians of wall seconds, runs per
minute (wall), and CPU seconds per run (the interpreter and its pool workers: what the load
of other processes does not inflate as much).

``--executor ray`` runs the same jobs as Ray tasks: on a local instance started by the run, or
on the cluster at ``--ray-address`` (e.g. a head started apart with ``ray start --head``,
docs/SCALING.md); the CPU column then counts only the driver (the cluster's workers are not
its children).

``--keys plan --seeds N``: the jobs of ``make tables``' first sweep (``tables.plan_everything``:
every section, rendered and state) whose seed is below N — with N = 1 one job of each of its
~50 kinds.

``--tables N``: instead, ``make tables`` itself on a fixed subset of its plan — every section
with ``--seeds N --seeds-long 1 --seeds-literal 1`` (the populations keep their sizes) —
written to a fresh folder per measurement; after the runs, every file the two codes wrote is
compared byte for byte (``versions.json`` apart: it names the code's own version).

Run: ``python bench/bench_throughput.py --baseline-code /tmp/base [--keys table_5_3,table_5_4]
[--seeds 4] [--repeats 3] [--jobs 2] [--executor process|ray] [--ray-address HOST:PORT]
[--tables N]``.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

_CHILD = """
import json, sys, tempfile
from dataclasses import replace
from pathlib import Path
from pschema.report import tables
from pschema.run.launchers import run_jobs
keys, seeds, jobs = sys.argv[1].split(","), int(sys.argv[2]), int(sys.argv[3])
executor, address = sys.argv[4], sys.argv[5] or None
with tempfile.TemporaryDirectory() as d:
    if keys == ["plan"]:  # make tables' first sweep, each kind of job on its seeds < n
        specs = [s for s in tables.plan_everything(seeds, 1, 1) if s.seed < seeds]
    else:
        specs = tables.plan_jobs(Path(d), {k: (tables.CURRICULA[k], seeds) for k in keys})
    # every run into this measurement's folder (plan_everything's specs name the system's temp
    # folder: a run found completed there would be taken, not made)
    specs = [replace(s, out_dir=str(Path(d) / "runs" / s.key)) for s in specs]
    outs = run_jobs(specs, executor, jobs=jobs, ray_address=address)
    print(json.dumps({"runs": len(outs), "ok": sum(o.status == "COMPLETED" for o in outs)}))
"""


def one(code: Path, keys: str, seeds: int, jobs: int, executor: str = "process",
        address: str = "", tables: int = 0, out: Path | None = None) -> dict[str, float]:
    if tables:
        assert out is not None
        argv = ["-m", "pschema.report.tables", "--seeds", str(tables), "--seeds-long", "1",
                "--seeds-literal", "1", "--out", str(out), "--jobs", str(jobs),
                "--executor", executor]
    else:
        argv = ["-c", _CHILD, keys, str(seeds), str(jobs), executor, address]
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    r = subprocess.run([sys.executable, *argv], cwd=code,
                       env={**os.environ, "PYTHONPATH": str(code), "MUJOCO_GL": "egl"},
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"{code}: the measurement failed:\n{r.stderr[-3000:]}")
    wall = time.perf_counter() - t
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    if tables:  # the runs make tables made: its progress lines ("[k/n] key STATUS")
        runs = sum(1 for line in r.stderr.splitlines() if line.startswith("["))
        return {"runs": runs, "wall": wall, "cpu": cpu}
    got = json.loads(r.stdout.strip().splitlines()[-1])
    assert got["ok"] == got["runs"], f"{code}: {got['runs'] - got['ok']} runs failed"
    return {"runs": got["runs"], "wall": wall, "cpu": cpu}


def differing(a: Path, b: Path) -> list[str]:
    """The files of two ``make tables`` outputs that are not byte-identical (or in one only)."""
    names = {p.relative_to(a) for p in a.rglob("*") if p.is_file()}
    names |= {p.relative_to(b) for p in b.rglob("*") if p.is_file()}
    return sorted(str(n) for n in names if n.name != "versions.json" and (
        not (a / n).is_file() or not (b / n).is_file()
        or (a / n).read_bytes() != (b / n).read_bytes()))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline-code", type=Path, default=None)
    ap.add_argument("--keys", default="table_5_3,table_5_4")
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--executor", default="process", choices=("process", "ray"))
    ap.add_argument("--ray-address", default="", help="a running cluster (default: a local "
                    "instance per measurement)")
    ap.add_argument("--tables", type=int, default=0, metavar="N",
                    help="time make tables itself with --seeds N (see above)")
    a = ap.parse_args()
    codes = [("this code", ROOT)] + ([("baseline", a.baseline_code)] if a.baseline_code else [])
    got: dict[str, list[dict[str, float]]] = {name: [] for name, _ in codes}
    with tempfile.TemporaryDirectory(prefix="bench-throughput-") as tmp:
        for r in range(a.repeats):
            for i, (name, code) in enumerate(codes):
                out = Path(tmp) / f"{i}-{r}"
                got[name].append(one(code, a.keys, a.seeds, a.jobs, a.executor, a.ray_address,
                                     a.tables, out))
                m = got[name][-1]  # each measurement as it is made (a long run can be cut)
                print(f"  {name}: {int(m['runs'])} runs, {m['wall']:.1f} s wall, "
                      f"{m['cpu']:.1f} s CPU, load {os.getloadavg()[0]:.1f}", flush=True)
        if a.tables and a.baseline_code:
            diff = differing(Path(tmp) / "0-0", Path(tmp) / "1-0")
            print(f"results: {len(diff)} files differ between this code and the baseline"
                  + (": " + ", ".join(diff[:20]) if diff else " (byte-identical)"))
    where = (f"the process pool ({a.jobs} workers)" if a.executor == "process" else
             f"Ray ({a.ray_address or f'a local instance, {a.jobs} CPUs'})")
    what = (f"make tables --seeds {a.tables} --seeds-long 1 --seeds-literal 1" if a.tables
            else f"{a.keys} x {a.seeds} seeds")
    print(f"Sweep throughput: {what} on {where}; medians of {a.repeats}")
    print(f"{'code':>10} | {'runs':>4} | {'wall s':>7} | {'runs/min':>8} | {'CPU s/run':>9}")
    print("-" * 52)
    for name, _ in codes:
        rows = got[name]
        wall = statistics.median(r["wall"] for r in rows)
        cpu = statistics.median(r["cpu"] / r["runs"] for r in rows)
        n = int(rows[0]["runs"])
        print(f"{name:>10} | {n:>4} | {wall:>7.1f} | {60 * n / wall:>8.1f} | {cpu:>9.2f}")
    if a.baseline_code:
        w = [statistics.median(r["wall"] for r in got[n]) for n, _ in codes]
        c = [statistics.median(r["cpu"] / r["runs"] for r in got[n]) for n, _ in codes]
        print(f"\nthis code vs baseline: {w[1] / w[0]:.2f}x runs/min (wall), "
              f"{c[1] / c[0]:.2f}x less CPU per run")


if __name__ == "__main__":
    main()
