"""Recording overhead and replay speed of the MCAP log (issue 6).

1. Recording: build N synthetic steps' worth of messages (world state with 8 observations twice
   per step, excitation with 60 candidates and their contributions, action, schema event,
   caregiver act every third step) without writing them (baseline), then build and record
   them with each chunk compression. Median of repeats; bytes per step.
2. Flushing (issue 27): the same prebuilt messages recorded with the chunk closed at every
   step end (and every second), against the old behaviour (chunks closed only when full, 256 KiB)
   as the baseline in the same run: time, bytes per step, and how many messages a SIGKILL at a
   random moment would lose (messages written but not yet handed to the OS).
3. Replay: `pschema replay` of a 10,000-step log printing its timeline to /dev/null (target
   <= 5 s).

Run: .venv/bin/python bench/bench_log.py [--steps N] [--repeats R]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pschema.log.writer import Recorder  # noqa: E402
from tests.log.synth import CONFIG_YAML, METADATA, events  # noqa: E402

SIZES = {"candidates": 60, "observations": 8, "words_every": 3}


def build_only(steps: int) -> float:
    t0 = time.perf_counter()
    for _ in events(steps, **SIZES):
        pass
    return time.perf_counter() - t0


def build_and_record(steps: int, path: Path, compression: str) -> tuple[float, int]:
    t0 = time.perf_counter()
    with Recorder(
        path,
        metadata=METADATA,
        attachments={"config.resolved.yaml": CONFIG_YAML},
        compression=compression,  # type: ignore[arg-type]
    ) as rec:
        for topic, msg, t in events(steps, **SIZES):
            rec.write(topic, msg, t)
    return time.perf_counter() - t0, path.stat().st_size


def record_only(prebuilt: list[tuple[str, Any, float]], path: Path, compression: str) -> float:
    """Serialise + write already-built messages: the recorder's own cost."""
    t0 = time.perf_counter()
    with Recorder(path, metadata=METADATA, compression=compression) as rec:  # type: ignore[arg-type]
        for topic, msg, t in prebuilt:
            rec.write(topic, msg, t)
    return time.perf_counter() - t0


def record_flushing(
    prebuilt: list[tuple[str, Any, float]], path: Path, steps: bool, seconds: float | None,
) -> tuple[float, int, float]:
    """Record with ``end_step`` at every step boundary; (seconds, bytes, mean messages a kill
    at a random message would lose)."""
    lost = 0
    t0 = time.perf_counter()
    with Recorder(path, metadata=METADATA, flush_steps=steps, flush_seconds=seconds) as rec:
        step = 0
        for topic, msg, t in prebuilt:
            s = getattr(msg, "step", step)
            if s != step:
                rec.end_step()  # what the runner does when a step is complete
                step = s
            rec.write(topic, msg, t)
            lost += rec.message_count - rec.flushed_count
    return time.perf_counter() - t0, path.stat().st_size, lost / max(len(prebuilt), 1)


def icub_step_seconds() -> float | None:
    """Seconds per iCub action with state perception (the body's share of a run step)."""
    try:
        from pschema.body.registry import make_embodiment
    except ImportError:
        return None
    e = make_embodiment("icub", {}, "state", 0)
    acts = e.actions()
    t0 = time.perf_counter()
    for a in acts:
        e.execute(a)
        e.perceive()
    return (time.perf_counter() - t0) / len(acts)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--replay-steps", type=int, default=10_000)
    args = ap.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        base = statistics.median(build_only(args.steps) for _ in range(args.repeats))
        print(f"Recording {args.steps} steps (median of {args.repeats}); baseline = build only")
        prebuilt = list(events(args.steps, **SIZES))
        print(f"{'variant':<20}{'s':>8}{'us/step':>10}{'overhead':>10}{'bytes/step':>12}")
        print(f"{'build only':<20}{base:>8.3f}{base / args.steps * 1e6:>10.1f}")
        for comp in ("zstd", "lz4", "none"):
            runs = [
                build_and_record(args.steps, d / f"{comp}.mcap", comp) for _ in range(args.repeats)
            ]
            t = statistics.median(r[0] for r in runs)
            size = runs[-1][1]
            print(
                f"{'build + record ' + comp:<20}{t:>8.3f}{t / args.steps * 1e6:>10.1f}"
                f"{(t - base) / base:>10.0%}{size / args.steps:>12.0f}"
            )
            w = statistics.median(
                record_only(prebuilt, d / f"w{comp}.mcap", comp) for _ in range(args.repeats)
            )
            print(f"{'  record only ' + comp:<20}{w:>8.3f}{w / args.steps * 1e6:>10.1f}")
            if comp == "zstd":
                w_zstd = w
        print(
            f"({len(prebuilt) / args.steps:.1f} messages per step; excitation with "
            f"{SIZES['candidates']} candidates, world state with {SIZES['observations']} obs)"
        )
        print(
            "overhead = extra time of serialising + writing relative to building the messages;"
            " a real run also steps the simulator and the agent, so its share of run time is"
            " smaller."
        )
        print(f"\nFlushing (issue 27), zstd, {args.steps} steps, median of {args.repeats}; "
              "baseline = old behaviour (chunks closed only when full)")
        print(f"{'variant':<28}{'s':>8}{'us/step':>10}{'overhead':>10}{'bytes/step':>12}"
              f"{'lost at kill':>14}")
        old = None
        for label, steps, secs in (("old: full chunks only", False, None),
                                   ("every step end", True, None),
                                   ("every step end or 1 s", True, 1.0)):
            runs = [record_flushing(prebuilt, d / "f.mcap", steps, secs)
                    for _ in range(args.repeats)]
            t = statistics.median(r[0] for r in runs)
            old = t if old is None else old
            print(f"{label:<28}{t:>8.3f}{t / args.steps * 1e6:>10.1f}{(t - old) / old:>10.0%}"
                  f"{runs[-1][1] / args.steps:>12.0f}{runs[-1][2]:>11.1f} msg")
            if secs is not None:
                flush_cost = (t - old) / args.steps
        print("lost at kill = mean over every moment of messages written but not yet in a closed "
              "chunk handed to the OS")

        body = icub_step_seconds()
        if body is not None:
            rec = w_zstd / args.steps
            step = body + base / args.steps  # body + building the messages (agent not counted)
            print(
                f"iCub state-perception action: {body * 1e3:.2f} ms; recording (zstd) "
                f"{rec * 1e3:.2f} ms/step = {rec / step:.1%} of body + messages "
                f"(target <= 15%: {'ok' if rec / step <= 0.15 else 'OVER'})"
            )
            print(f"flushing every step end: +{flush_cost * 1e3:.3f} ms/step = "
                  f"{flush_cost / step:.1%} of body + messages")

        log = d / "replay.mcap"
        t0 = time.perf_counter()
        build_and_record(args.replay_steps, log, "zstd")
        print(
            f"\nReplay: {args.replay_steps}-step log written in {time.perf_counter() - t0:.1f} s,"
            f" {log.stat().st_size / 1e6:.1f} MB"
        )
        for label, extra in (
            ("timeline", []),
            ("--at last step", ["--at", str(args.replay_steps)]),
        ):
            t0 = time.perf_counter()
            with open("/dev/null", "w") as null:
                subprocess.run(
                    [sys.executable, "-m", "pschema", "replay", str(log), *extra],
                    stdout=null,
                    stderr=subprocess.PIPE,
                    check=True,
                    cwd=ROOT,
                )
            dt = time.perf_counter() - t0
            verdict = "ok" if dt <= 5.0 else "SLOW"
            print(f"pschema replay {label:<16}{dt:>7.2f} s  (target <= 5 s: {verdict})")


if __name__ == "__main__":
    main()
