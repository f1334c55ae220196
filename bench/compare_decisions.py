"""Record the logs of every shipped curriculum and compare two such recordings message by message.

The check behind "same decisions" for changes to the decision step (issue 13): record before the
change, record after, compare the ``/agent/action`` and ``/agent/schemas`` messages (and, as a
stricter check, ``/agent/excitation``) byte for byte.

    python bench/compare_decisions.py record OUT_DIR [--seeds 0-4] [--python PY] [--pythonpath DIR]
        [--skip GLOB] [--jobs N]
    python bench/compare_decisions.py compare BEFORE_DIR AFTER_DIR [--all-topics]

``record`` runs ``pschema run FILE --seed S --perception state`` for each ``curricula/*.yaml`` and
``curricula/experiments/*.yaml`` of the current directory (of ``--pythonpath`` when given) into ``OUT_DIR/<stem>/s<S>/``.
``--pythonpath`` runs a frozen copy of the code (e.g. a ``git archive`` of the old commit) so the
baseline does not change while the code is edited. ``compare`` exits 1 on any difference.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from fnmatch import fnmatch
from pathlib import Path

from pschema.log.reader import read_log

TOPICS = ("/agent/action", "/agent/schemas", "/agent/excitation")


def curricula(root: Path) -> list[Path]:
    return sorted((root / "curricula").glob("*.yaml")) + sorted(
        (root / "curricula" / "experiments").glob("*.yaml")
    )


def parse_seeds(text: str) -> list[int]:
    if "-" in text:
        lo, hi = text.split("-")
        return list(range(int(lo), int(hi) + 1))
    return [int(s) for s in text.split(",")]


def record(
    out: Path, seeds: list[int], python: str, pythonpath: str | None,
    skip: list[str] = (), jobs: int = 1,  # type: ignore[assignment]
) -> int:
    env = dict(os.environ)
    env.setdefault("MUJOCO_GL", "egl")
    env.setdefault("PYOPENGL_PLATFORM", "egl")
    if pythonpath:
        env["PYTHONPATH"] = pythonpath
    todo = [
        # the curricula of the code being recorded (a frozen copy has its own)
        (f, s) for f in curricula(Path(pythonpath) if pythonpath else Path.cwd())
        if not any(fnmatch(f.stem, p) for p in skip)
        for s in seeds
        if not list((out / f.stem / f"s{s}").glob("*/*/log.mcap"))
    ]

    def one(item: tuple[Path, int]) -> bool:
        f, s = item
        dest = out / f.stem / f"s{s}"
        dest.parent.mkdir(parents=True, exist_ok=True)
        t0 = time.perf_counter()
        cmd = [python, "-m", "pschema", "run", str(f), "--seed", str(s)]
        cmd += ["--perception", "state", "--out", str(dest), "--quiet"]
        # run from the code's folder: ``python -m`` puts the working directory first on
        # sys.path, ahead of PYTHONPATH, so from a checkout it would import that checkout
        r = subprocess.run(cmd, env=env, capture_output=True, text=True, cwd=pythonpath)
        dt = time.perf_counter() - t0
        status = "ok" if r.returncode == 0 else f"exit {r.returncode}"
        print(f"{f.stem:32s} s{s}  {dt:7.1f} s  {status}", flush=True)
        if r.returncode != 0:
            print(r.stderr[-2000:], file=sys.stderr)
        return r.returncode == 0

    with ThreadPoolExecutor(max(1, jobs)) as ex:
        ok = list(ex.map(one, todo))
    return 0 if all(ok) else 1


def _log_of(run_root: Path) -> Path | None:
    logs = sorted(run_root.glob("*/*/log.mcap"))
    return logs[-1] if logs else None


def compare(before: Path, after: Path, all_topics: bool = False) -> int:
    """Compare the runs both recorded; ``all_topics``: every topic of the logs (world states,
    sensorimotor maps, caregiver events, stages too), not only the agent's."""
    diffs = 0
    rows = 0
    topics: tuple[str, ...] = TOPICS
    for d in sorted(p for p in before.glob("*/s*") if p.is_dir()):
        rel = d.relative_to(before)
        a, b = _log_of(d), _log_of(after / rel)
        if a is None or b is None:
            print(f"{rel}: missing log ({'before' if a is None else 'after'})")
            diffs += 1
            continue
        if all_topics:
            la, lb = read_log(a), read_log(b)
            names = sorted({e.topic for e in la.entries} | {e.topic for e in lb.entries})
            topics = tuple(TOPICS) + tuple(t for t in names if t not in TOPICS)
        else:
            la, lb = read_log(a, topics=TOPICS), read_log(b, topics=TOPICS)
        counts = []
        for topic in topics:
            ea = [e.data for e in la.entries if e.topic == topic]
            eb = [e.data for e in lb.entries if e.topic == topic]
            counts.append(len(ea))
            if ea != eb:
                diffs += 1
                first = next(
                    (i for i, (x, y) in enumerate(zip(ea, eb, strict=False)) if x != y),
                    min(len(ea), len(eb)),
                )
                print(f"{rel}: {topic} differs at message {first} ({len(ea)} vs {len(eb)})")
        rows += 1
        print(f"{str(rel):40s} actions {counts[0]:6d}  schema events {counts[1]:6d}  "
              f"excitation {counts[2]:6d}" + (f"  messages {sum(counts):7d} on {len(topics)} "
                                               "topics" if all_topics else ""))
    print(f"{rows} runs compared, {diffs} differences")
    return 1 if diffs else 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("record")
    r.add_argument("out", type=Path)
    r.add_argument("--seeds", default="0-4")
    r.add_argument("--python", default=sys.executable)
    r.add_argument("--pythonpath", default=None)
    r.add_argument("--skip", action="append", default=[],
                   help="curriculum stems to leave out (glob, repeatable), e.g. '*thesis_scale'")
    r.add_argument("--jobs", type=int, default=1, help="runs at once")
    c = sub.add_parser("compare")
    c.add_argument("before", type=Path)
    c.add_argument("after", type=Path)
    c.add_argument("--all-topics", action="store_true",
                   help="compare every topic of the logs, not only /agent/*")
    args = ap.parse_args()
    if args.cmd == "record":
        return record(args.out, parse_seeds(args.seeds), args.python, args.pythonpath,
                      args.skip, args.jobs)
    return compare(args.before, args.after, args.all_topics)


if __name__ == "__main__":
    raise SystemExit(main())
