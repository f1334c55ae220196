from __future__ import annotations

from pathlib import Path

import pytest


@pytest.fixture(scope="package")
def touch_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real run of Exp. 1 (learning to touch), state perception, seed 0."""
    from pschema.run.api import execute, prepare

    out = tmp_path_factory.mktemp("runs")
    return execute(prepare(Path("exp01_touch"), perception="state"), out).run_dir
