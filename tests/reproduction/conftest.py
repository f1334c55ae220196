"""The sweep every reproduction test shares: ``make tables``'s runs of every table's and
experiment's curriculum on seeds 0-19 (Exp. 3 scenario 3 on seeds 0-2), state perception.

Every run of these tests goes through one shared-runs context (issue 28,
:func:`pschema.run.launchers.shared_runs`), as in ``make tables``: a job recurring across
tests (Exp. 8-11 in the tables and the language figures, the agreement's state runs, Exp. 11's
no-words control) runs once, and one process pool serves every test."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from pschema.report import tables
from pschema.run.launchers import shared_runs


@pytest.fixture(scope="session", autouse=True)
def _shared_runs(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    with shared_runs(tmp_path_factory.mktemp("shared-runs")):
        yield


@pytest.fixture(scope="session")
def sweeps() -> dict[str, tables.Sweep]:
    return tables.run_all(20, 3, executor="process", jobs=2)
