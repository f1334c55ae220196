"""Mid-run checkpoints: what ``pschema run --resume`` continues from (docs/ARCHITECTURE.md).

At a stage-step boundary (a step is complete, its messages flushed, the stage goes on) the
runner hands its loop state to :class:`Checkpointer`, which pickles the whole
:class:`~pschema.run.loop.Runner` — the schema memory, the body with its MuJoCo ``MjModel`` /
``MjData`` (both picklable; a GL renderer pickles as "a renderer of this model", rebuilt on
load), the caregiver, every RNG stream (numpy ``Generator`` state), the sensorimotor learners,
the counters — and the loop's own state, with the number of log messages written so far. The
pickle is generic on purpose: a field some later change adds to the runner, the body or the
caregiver is saved without anyone listing it. Only the runner's hooks (sink, progress, the
person at the terminal, this checkpointer) are left out; the resumed process attaches its own.

A resumed run copies the recorded log's first ``messages`` messages into its new log, loads
the runner and goes on; the steps between the checkpoint and the crash are re-executed and
checked against what the log had recorded (:class:`pschema.run.api.Resume`).

Cost (docs/PERFORMANCE.md): a checkpoint is written when ``PSCHEMA_CHECKPOINT_SECONDS``
(default 5) seconds of the process's CPU time passed since the last one, and never sooner than
1 / ``MAX_OVERHEAD`` times the last one's cost (CPU) after it, so checkpoints take at most 5 %
of the run's CPU however large the memory grows; ``PSCHEMA_CHECKPOINT_STEPS=N`` writes one
every N steps instead (tests), ``PSCHEMA_CHECKPOINT_SECONDS=off`` none. CPU time, not wall
time: a crash re-executes at most that much work whatever the machine's load, and a sweep on a
loaded machine (each run's wall time stretched by the other processes) writes no more
checkpoints than on an idle one (issue 28: on wall time their share grew with the load).
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import os
import pickle
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pschema import __version__

#: the checkpoint file in a run directory (removed when the run completes)
CHECKPOINT = "checkpoint.pkl"
#: bumped when what a checkpoint holds changes shape
FORMAT = 1
DEFAULT_SECONDS = 5.0
#: the largest share of a run's wall time spent writing checkpoints
MAX_OVERHEAD = 0.05


def _now() -> float:
    """The checkpoints' clock: the process's CPU seconds (see the module docstring)."""
    return time.process_time()


class CheckpointUnusable(Exception):
    """A checkpoint that cannot be continued from (another version, a damaged file)."""


@dataclass
class Checkpoint:
    """A runner at a stage-step boundary, and how much of the log it had written."""

    step: int
    stage_index: int
    messages: int
    config_hash: str
    runner: Any  # pschema.run.loop.Runner (not imported: it imports MuJoCo-free code only)
    loop: dict[str, Any]


def policy_from_env() -> tuple[int | None, float | None]:
    """(every N steps, every S seconds) from the environment; (None, None): no checkpoints."""
    steps = os.environ.get("PSCHEMA_CHECKPOINT_STEPS")
    if steps:
        return max(1, int(steps)), None
    secs = os.environ.get("PSCHEMA_CHECKPOINT_SECONDS", str(DEFAULT_SECONDS))
    if secs.strip().lower() in ("off", "none", "no"):
        return None, None
    return None, max(0.0, float(secs))


class Checkpointer:
    """The runner's ``checkpoint`` hook: decides when, and writes ``run_dir/checkpoint.pkl``.

    Args:
        run_dir: the run directory.
        recorder: the run's :class:`~pschema.log.writer.Recorder` (flushed first, so the
            messages a checkpoint counts are on disk before it is).
        config_hash: the run's configuration hash (a resume checks it).
        every_steps / every_seconds: the policy (see the module docstring).
    """

    def __init__(self, run_dir: Path, recorder: Any, config_hash: str, *,
                 every_steps: int | None = None, every_seconds: float | None = DEFAULT_SECONDS
                 ) -> None:
        self.path = Path(run_dir) / CHECKPOINT
        self.recorder = recorder
        self.config_hash = config_hash
        self.every_steps = every_steps
        self.every_seconds = every_seconds
        self.runner: Any = None
        self._last = _now()
        self._last_cost = 0.0
        #: written so far, their total and largest wall seconds and size in bytes
        self.count = 0
        self.seconds = 0.0
        self.max_seconds = 0.0
        self.bytes = 0
        self.step: int | None = None

    def due(self, step: int) -> bool:
        if self.every_steps is not None:
            return step % self.every_steps == 0
        if self.every_seconds is None:
            return False
        wait = max(self.every_seconds, self._last_cost / MAX_OVERHEAD)
        return _now() - self._last >= wait

    def __call__(self, index: int, loop: dict[str, Any]) -> None:
        if self.runner is not None and self.due(self.runner.state.step):
            self.write(index, loop)

    def write(self, index: int, loop: dict[str, Any]) -> None:
        t0, c0 = time.perf_counter(), _now()
        self.recorder.flush()
        ck = Checkpoint(step=self.runner.state.step, stage_index=index,
                        messages=self.recorder.message_count, config_hash=self.config_hash,
                        runner=self.runner, loop=loop)
        blob = pickle.dumps({"format": FORMAT, "pschema": __version__, "code": code_digest(),
                             "checkpoint": ck}, protocol=pickle.HIGHEST_PROTOCOL)
        tmp = self.path.with_name(self.path.name + ".tmp")
        try:
            tmp.write_bytes(blob)
            os.replace(tmp, self.path)  # a kill mid-write leaves the previous checkpoint whole
        finally:
            with contextlib.suppress(FileNotFoundError):
                tmp.unlink()
        cost = time.perf_counter() - t0  # wall, for the manifest's figures
        self._last = _now()
        self._last_cost = self._last - c0
        self.count += 1
        self.seconds += cost
        self.max_seconds = max(self.max_seconds, cost)
        self.bytes = len(blob)
        self.step = ck.step

    def stats(self) -> dict[str, Any]:
        """For the manifest: how many were written, at what cost, the last one's step."""
        return {"count": self.count, "seconds": round(self.seconds, 3),
                "max_seconds": round(self.max_seconds, 3), "bytes": self.bytes,
                "last_step": self.step}

    def remove(self) -> None:
        with contextlib.suppress(FileNotFoundError):
            self.path.unlink()


@functools.cache
def code_digest() -> str:
    """sha256 of this installation's pschema sources (every ``.py`` file's path and bytes):
    a checkpoint pickles the code's objects, so it is continued only by the code that wrote
    it, even when the release number is the same."""
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for f in sorted(root.rglob("*.py")):
        h.update(f.relative_to(root).as_posix().encode() + b"\0")
        h.update(f.read_bytes() + b"\0")
    return h.hexdigest()


def load(run_dir: Path) -> Checkpoint | None:
    """The run directory's checkpoint; None if there is none.

    Raises:
        CheckpointUnusable: written by another pschema version or format, or unreadable
            (the code it pickled may have changed: the resume re-executes from the start).
    """
    path = Path(run_dir) / CHECKPOINT
    if not path.is_file():
        return None
    try:
        doc = pickle.loads(path.read_bytes())  # noqa: S301 - our own run directory's file
    except Exception as exc:  # noqa: BLE001 - any failure to unpickle means: not usable
        raise CheckpointUnusable(f"{path.name} does not load ({type(exc).__name__}: {exc})"
                                 ) from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise CheckpointUnusable(f"{path.name} has another format")
    if doc.get("pschema") != __version__:
        raise CheckpointUnusable(f"{path.name} was written by pschema {doc.get('pschema')}, "
                                 f"this is {__version__}")
    if doc.get("code") != code_digest():
        # the same release number, other code (a development checkout moved on): the objects
        # it pickled may lack what this code's classes expect
        raise CheckpointUnusable(f"{path.name} was written by other pschema code (its sources "
                                 "differ from this installation's)")
    ck = doc.get("checkpoint")
    if not isinstance(ck, Checkpoint):
        raise CheckpointUnusable(f"{path.name} holds no checkpoint")
    return ck
