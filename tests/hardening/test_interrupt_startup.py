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
