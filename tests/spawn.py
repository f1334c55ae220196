"""What the tests that start a real ``python -m pschema`` process share: its environment, the
process (killed if a test leaves it running), waiting for a file it writes, and a log's
messages in write order for comparisons."""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO, Any, TypeVar

ROOT = Path(__file__).resolve().parents[1]

#: a log message as compared between runs: (topic, log time, data)
Message = tuple[str, int, bytes]

T = TypeVar("T")


def icub_play(name: str, max_steps: int, *, perception: str = "state",
              place_first: bool = True) -> str:
    """The curriculum text the run-hardening tests share: the iCub babbles, then plays with a
    blue block the caregiver moves every 3 steps (placed first unless ``place_first`` is
    false); ``id: name``, the play stage ends after ``max_steps``."""
    place = ("      - when: {stage_start: true}\n"
             "        do: {place: {object: blue, at: random_unused, region: reachable}}\n"
             if place_first else "")
    return (f"id: {name}\n"
            f"robot: {{scene: icub, perception: {perception}, objects: [blue, red]}}\n"
            "stages:\n"
            "  - name: babble\n"
            "    end: {all_actions_tried: true, max_steps: 60}\n"
            "  - name: play\n"
            "    caregiver:\n"
            f"{place}"
            "      - when: {every: 3}\n"
            "        do: {move: {object: blue, at: random_unused, region: any}}\n"
            f"    end: {{max_steps: {max_steps}}}\n")


def pschema_env(**extra: str) -> dict[str, str]:
    """This environment, with this checkout importable, plus ``extra``."""
    return dict(os.environ, PYTHONPATH=str(ROOT), **extra)


def sigint_default() -> None:
    """In the child before exec: SIGINT to its default disposition. A shell starts background
    jobs with SIGINT ignored (POSIX job control off), a child inherits that, and Python then
    installs no KeyboardInterrupt handler — a test sending Ctrl-C before pschema installs its
    own would see it ignored. The tests are about a terminal's Ctrl-C, so they start as one."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def spawn(*args: str, cwd: Path, env: dict[str, str] | None = None,
          stdout: int | IO[Any] | None = subprocess.PIPE,
          stderr: int | IO[Any] | None = subprocess.PIPE,
          stdin: int | IO[Any] | None = None) -> subprocess.Popen[str]:
    """``python -m pschema ARGS`` in ``cwd`` (text pipes by default)."""
    return subprocess.Popen([sys.executable, "-m", "pschema", *args], cwd=cwd,
                            env=env or pschema_env(), stdin=stdin, stdout=stdout,
                            stderr=stderr, text=True, preexec_fn=sigint_default)


@contextlib.contextmanager
def reaped(p: subprocess.Popen[str]) -> Iterator[subprocess.Popen[str]]:
    """The process, killed on the way out if the test left it running."""
    try:
        yield p
    finally:
        if p.poll() is None:
            p.kill()
            p.wait(timeout=60)


def wait_for(probe: Callable[[], T], *, timeout: float = 300.0, every: float = 0.01,
             alive: subprocess.Popen[str] | None = None) -> T | None:
    """Call ``probe`` until it returns something true (returned), ``timeout`` seconds pass
    or the process ``alive`` ended (None)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and (alive is None or alive.poll() is None):
        got = probe()
        if got:
            return got
        time.sleep(every)
    return None


def log_appeared(runs: Path) -> bool:
    """A run under ``runs`` has opened its log."""
    return bool(list(runs.rglob("log.mcap*")))


def messages(path: Path) -> list[Message]:
    """A log's messages in the order they were written."""
    from pschema.log import read_log

    log = read_log(path)
    return [(e.topic, e.log_time, e.data) for e in sorted(log.entries, key=lambda e: e.sequence)]
