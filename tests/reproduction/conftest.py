"""The sweep every reproduction test shares: ``make tables``'s runs of every table's and
experiment's curriculum on seeds 0-19 (Exp. 3 scenario 3 on seeds 0-2), state perception.

Every run of these tests goes through one shared-runs context (issue 28,
:func:`pschema.run.launchers.shared_runs`), as in ``make tables``: a job recurring across
tests (Exp. 8-11 in the tables and the language figures, the agreement's state runs, Exp. 11's
no-words control) runs once, and one process pool serves every test."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any

import pytest

from pschema.report import tables
from pschema.run.launchers import shared_runs


@pytest.fixture(scope="package", autouse=True)
def _shared_runs(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    # package scope: the context ends with this folder's last test; session-scoped, it stayed
    # active for every later test of the session (tests/run's sweeps then ran into the shared
    # folder and reused its runs)
    with shared_runs(tmp_path_factory.mktemp("shared-runs")):
        yield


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
