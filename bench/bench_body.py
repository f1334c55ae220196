"""Actions per second for each robot in both perception modes (one action = physics until self-motion
stops + perception, §4.3). Targets: >= 25 actions/s rendered, >= 80 actions/s state.

Run: .venv/bin/python bench/bench_body.py [--repeats 5] [--baseline DIR] [--runs [CURRICULUM ...]]

``--runs``: whole runs instead, runs per minute of each progression (default
``curricula/adept_progression.yaml curricula/icub_stacking.yaml``, seed 100) in both perception
modes, each run a fresh ``pschema run`` process (with ``--baseline``: the baseline's too,
alternating), as a sweep job runs it: the median wall runs/min, CPU s per run and runs per CPU
minute (the figure that survives a loaded machine), and the baseline's CPU ratio.

``--baseline DIR`` also measures a frozen copy of the code (e.g. ``git archive main pschema scenes
| tar -x -C DIR``); this code and the baseline then each run in a fresh process, alternating
repeat by repeat, and the ratio (this / baseline) is printed: the same machine load for both.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

TARGET = {"rendered": 25.0, "state": 80.0}
HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # this checkout


def scenes() -> list[str]:
    from pschema.body.registry import SCENES

    return [s for s in ("adept", "icub", "planar3") if s in SCENES]


def rate_once(scene: str, mode: str) -> float:
    from pschema.body.registry import make_embodiment

    e = make_embodiment(scene, {}, mode, 0)
    locs = e.locations("any")
    for name, loc in zip(e.object_names(), [locs[0], locs[len(locs) // 2], locs[-1]], strict=False):
        if e.place_problem(name, loc) is None:
            e.place(name, loc)
    acts = e.actions()
    for a in acts[:3]:  # warm-up (renderer, caches)
        e.execute(a)
        e.perceive()
    t = time.perf_counter()
    for a in acts:
        e.execute(a)
        e.perceive()
    rate = len(acts) / (time.perf_counter() - t)
    close = getattr(e, "close", None)
    if callable(close):
        close()
    return rate


def _child(scene: str, mode: str, baseline: str) -> float:
    """One measurement of the baseline code: this script run with ``PYTHONPATH=baseline``."""
    env = dict(os.environ, PYTHONPATH=baseline)
    r = subprocess.run([sys.executable, __file__, "--child", scene, mode], env=env, cwd=baseline,
                       capture_output=True, text=True, check=True)
    return float(json.loads(r.stdout.strip().splitlines()[-1]))


def run_minutes(curriculum: str, mode: str, code: str, seed: int = 100) -> tuple[float, float]:
    """Runs per minute (wall) of one ``pschema run`` of ``curriculum`` with the code in
    ``code``, and the CPU seconds it took (user + system of the run's process)."""
    import resource
    import tempfile

    with tempfile.TemporaryDirectory() as out:
        env = dict(os.environ, PYTHONPATH=code)
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "pschema", "run", os.path.join(code, curriculum),
                        "--seed", str(seed), "--perception", mode, "--out", out, "--quiet"],
                       env=env, cwd=code, capture_output=True, text=True, check=True)
        wall = time.perf_counter() - t
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        return 60.0 / wall, cpu


def runs_table(curricula: list[str], repeats: int, baseline: str | None) -> None:
    """Medians over ``repeats``: runs/min of wall time, CPU s per run and the runs per CPU
    minute (what a loaded machine still compares); this code and the baseline alternating."""
    head = f"{'curriculum':<34}{'perception':<12}{'runs/min':>9}{'CPU s':>8}{'runs/CPU min':>13}"
    print(head + (f"{'base CPU s':>11}{'base runs/CPU min':>18}{'ratio':>7}" if baseline else ""))
    for c in curricula:
        for mode in ("rendered", "state"):
            now, base = [], []
            for _ in range(repeats):
                now.append(run_minutes(c, mode, HERE))
                if baseline:
                    base.append(run_minutes(c, mode, baseline))
            r = statistics.median(x for x, _ in now)
            cpu = statistics.median(x for _, x in now)
            line = f"{c:<34}{mode:<12}{r:>9.2f}{cpu:>8.1f}{60.0 / cpu:>13.2f}"
            if base:
                b = statistics.median(x for _, x in base)
                line += f"{b:>11.1f}{60.0 / b:>18.2f}{b / cpu:>7.2f}"
            print(line, flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--baseline", metavar="DIR", help="a frozen copy of the code to compare with")
    ap.add_argument("--runs", nargs="*", metavar="CURRICULUM", default=None,
                    help="runs per minute of whole runs (default: both progressions)")
    ap.add_argument("--child", nargs=2, metavar=("SCENE", "MODE"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        print(json.dumps(rate_once(*args.child)))
        return
    if args.runs is not None:
        runs_table(args.runs or ["curricula/adept_progression.yaml", "curricula/icub_stacking.yaml"],
                   args.repeats if args.repeats != 5 else 1, args.baseline)
        return
    head = f"{'robot':<9}{'perception':<12}{'actions/s':>10}{'target':>8}  ok"
    print(head + (f"{'baseline':>10}{'ratio':>7}" if args.baseline else ""))
    for scene in scenes():
        for mode in ("rendered", "state"):
            now, base = [], []
            for _ in range(args.repeats):
                if args.baseline:  # both in fresh processes, alternating: the same conditions
                    now.append(_child(scene, mode, HERE))
                    if scene != "planar3":
                        base.append(_child(scene, mode, args.baseline))
                else:
                    now.append(rate_once(scene, mode))
            r = statistics.median(now)
            line = f"{scene:<9}{mode:<12}{r:>10.1f}{TARGET[mode]:>8.0f}  {'yes' if r >= TARGET[mode] else 'NO ':<3}"
            if base:
                b = statistics.median(base)
                line += f"{b:>10.1f}{r / b:>7.2f}"
            print(line, flush=True)


if __name__ == "__main__":
    main()
