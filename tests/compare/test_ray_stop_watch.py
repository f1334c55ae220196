"""How a Ctrl-C reaches a running Ray task (``pschema.run.launchers._StopWatch``): each stop
the sweep's flag counts is one SIGINT to the task's main thread, none arrives after the job
closed its watch, and a job that starts after a stop is never run. A stand-in for ``ray``
(``ray.get`` returns what the flag's method returned) keeps this test off a real cluster; the
real path is tests/hardening/test_interrupt_sweep.py[ray]."""

from __future__ import annotations

import signal
import sys
import time
import types
from collections.abc import Iterator
from pathlib import Path

import pytest

from pschema.errors import SIGINT_SEEN
from pschema.run import launchers
from pschema.run.launchers import JobSpec, _StopFlag, _StopWatch, run_job


class _Method:
    def __init__(self, fn):  # type: ignore[no-untyped-def]
        self.remote = fn


class _Flag:
    """A :class:`_StopFlag` as a Ray handle looks: ``flag.count.remote()``."""

    def __init__(self) -> None:
        self.inner = _StopFlag()
        self.count = _Method(self.inner.count)
        self.stop = _Method(self.inner.stop)


@pytest.fixture(autouse=True)
def fake_ray(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    # Python's own SIGINT handler for these interrupts, and the record of SIGINTs left as it
    # was: an in-process `pschema` command earlier in the session leaves its handler, which
    # records each SIGINT in pschema.errors.SIGINT_SEEN, and a run started later would take
    # that record for a Ctrl-C of its own
    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    seen = list(SIGINT_SEEN)
    fake = types.ModuleType("ray")
    fake.get = lambda value, timeout=None: value  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "ray", fake)
    monkeypatch.setattr(_StopWatch, "POLL", 0.01)
    monkeypatch.setattr(launchers, "_STOP", False)
    yield
    signal.signal(signal.SIGINT, before)
    SIGINT_SEEN[:] = seen


def _wait_for_interrupt(seconds: float = 20.0) -> bool:
    deadline = time.monotonic() + seconds
    try:
        while time.monotonic() < deadline:
            time.sleep(0.01)
    except KeyboardInterrupt:
        return True
    return False


def test_each_stop_is_one_sigint_to_the_main_thread_and_none_after_close() -> None:
    flag = _Flag()
    watch = _StopWatch(flag)
    assert not watch.first()
    watch.start()
    assert not _wait_for_interrupt(0.3)  # no stop yet: nothing arrives
    flag.stop.remote()
    assert _wait_for_interrupt()  # the first stop
    assert not _wait_for_interrupt(0.3)  # only one for one stop
    flag.stop.remote()
    assert _wait_for_interrupt()  # a second Ctrl-C: a second SIGINT
    watch.close()
    flag.stop.remote()
    assert not _wait_for_interrupt(0.5)  # closed: the job is over, nothing more
    watch.thread.join(timeout=5)
    assert not watch.thread.is_alive()
    assert not SIGINT_SEEN  # Python's handler: nothing recorded for a later run to see


def test_a_job_that_starts_after_a_stop_is_cancelled_without_a_run(tmp_path: Path) -> None:
    flag = _Flag()
    flag.stop.remote()
    spec = JobSpec("base/seed-0", "base", "not: a curriculum", "x.yaml", 0, "state",
                   str(tmp_path / "out"))
    out = run_job(spec, flag)
    assert out.status == "CANCELLED" and out.run_dir is None
    assert not (tmp_path / "out").exists()
    assert launchers._STOP  # and the worker starts no other job
