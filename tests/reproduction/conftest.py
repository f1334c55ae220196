"""The sweep every reproduction test shares: ``make tables``'s runs of every table's and
experiment's curriculum on seeds 0-19 (Exp. 3 scenario 3 on seeds 0-2), state perception."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

import pytest

from pschema.report import tables

RESULTS = Path(__file__).resolve().parents[2] / "results"


@pytest.fixture(scope="session")
def sweeps() -> dict[str, tables.Sweep]:
    return tables.run_all(20, 3, executor="process", jobs=2)


def written_by(tmp_path_factory: pytest.TempPathFactory, write: Callable[..., dict[str, Any]],
               *args: Any, **kw: Any) -> tuple[Path, dict[str, Any]]:
    """``write(out, *args, **kw)`` into a fresh folder: (the folder, what it returned)."""
    out = tmp_path_factory.mktemp("results")
    return out, write(out, *args, **kw)


def assert_as_committed(out: Path, names: Iterable[str]) -> None:
    """Each file ``names`` the code wrote into ``out`` is the committed ``results/`` one, byte
    for byte."""
    for name in names:
        committed = RESULTS / name
        assert committed.is_file(), f"results/{name} is not committed: run `make tables`"
        assert committed.read_bytes() == (out / name).read_bytes(), (
            f"results/{name} differs from what the code produces now: run `make tables`")
