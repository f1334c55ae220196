"""A Ctrl-C while the command line is still importing (before ``pschema.cli.main`` handles
signals itself): ``Error: interrupted``, exit code 130 — as a SIGINT at a random moment of
tests/hardening/test_interrupt_run.py found it, at t-1.79 s on a loaded machine (death by
SIGINT, -2, with a traceback). The interrupt is raised by the import itself, so the test
does not depend on when a signal lands."""

from __future__ import annotations

import importlib.abc
import runpy
import sys

import pytest


class _InterruptedImport(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):  # type: ignore[no-untyped-def]
        if name == "pschema.cli":
            raise KeyboardInterrupt
        return None


def test_ctrl_c_while_the_command_line_imports_exits_130(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    for name in [m for m in sys.modules
                 if m in ("pschema.cli", "pschema.__main__") or m.startswith("pschema.cli.")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setattr(sys, "meta_path", [_InterruptedImport(), *sys.meta_path])
    try:
        with pytest.raises(SystemExit) as info:
            runpy.run_module("pschema", run_name="__main__")  # what `python -m pschema` runs
    except KeyboardInterrupt:
        pytest.fail("the Ctrl-C during the imports escaped (a traceback, death by SIGINT)")
    assert info.value.code == 130
    assert capsys.readouterr().err.strip().splitlines() == ["Error: interrupted"]


def test_the_console_script_is_the_entry_that_handles_it() -> None:
    import tomllib
    from pathlib import Path

    project = tomllib.loads((Path(__file__).parents[2] / "pyproject.toml").read_text())
    assert project["project"]["scripts"]["pschema"] == "pschema.__main__:main"


def test_an_in_process_command_gives_the_callers_sigint_handling_back(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """``pschema.cli.main`` called in-process (a test, a notebook) records Ctrl-Cs only while
    its command runs: afterwards Python's handler is back and the record is empty, so a run the
    caller starts later does not take this command's Ctrl-C for its own."""
    import os
    import signal
    import time

    import pschema.cli as cli
    from pschema.errors import SIGINT_SEEN

    def interrupted(**kw):  # type: ignore[no-untyped-def]
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(5)  # the handler raises KeyboardInterrupt before this ends

    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        monkeypatch.setattr(cli, "_register", lambda: None)
        monkeypatch.setattr(cli, "app", interrupted)
        with pytest.raises(SystemExit) as info:
            cli.main(["--version"])
        assert info.value.code == 130
        assert capsys.readouterr().err.strip().splitlines()[-1] == "Error: interrupted"
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
        assert SIGINT_SEEN == []
    finally:
        signal.signal(signal.SIGINT, old)
