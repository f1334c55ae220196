"""The sweep every reproduction test shares: ``make tables``'s runs of every table's and
experiment's curriculum on seeds 0-19 (Exp. 3 scenario 3 on seeds 0-2), state perception."""

from __future__ import annotations

import pytest

from pschema.report import tables


@pytest.fixture(scope="session")
def sweeps() -> dict[str, tables.Sweep]:
    return tables.run_all(20, 3, executor="process", jobs=2)
