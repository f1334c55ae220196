from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from pschema.cli import main
from tests.log.synth import record

Cli = Callable[..., tuple[int, str, str]]


@pytest.fixture
def log_path(tmp_path: Path) -> Path:
    """A finished synthetic log: 8 steps, a generalisation at step 4, camera and scene."""
    return record(tmp_path / "run" / "log.mcap", 8, images=True)


@pytest.fixture
def cli(capsys: pytest.CaptureFixture[str]) -> Cli:
    """Run ``pschema ARGS`` in-process through the real entry point; (exit code, out, err)."""

    def run(*args: str | Path) -> tuple[int, str, str]:
        capsys.readouterr()
        try:
            main([str(a) for a in args])
            code = 0
        except SystemExit as exc:
            code = int(exc.code or 0)
        out, err = capsys.readouterr()
        return code, out, err

    return run
