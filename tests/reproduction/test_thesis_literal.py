"""results/thesis_literal.md — every table with each switch at its thesis-literal reading,
beside ours on the same seeds — is what the code produces (byte-checked, like the tables). The
ablation runs on fewer seeds than the tables (``tables.SEEDS_LITERAL``, docs/REPRODUCTION.md);
ours comes from the session's 20-seed sweep (conftest.py)."""

from __future__ import annotations

from pathlib import Path

import pytest

from pschema.report import tables

pytestmark = pytest.mark.reproduction
RESULTS = Path(__file__).resolve().parents[2] / "results"


def test_thesis_literal_md_is_reproduced_byte_for_byte(sweeps, tmp_path):
    committed = RESULTS / "thesis_literal.md"
    assert committed.is_file(), "results/thesis_literal.md missing: run `make tables`"
    literal = tables.run_literal(tables.SEEDS_LITERAL, 3, executor="process", jobs=2)
    made = tables.write_thesis_literal(sweeps, literal, tmp_path)
    assert made.read_bytes() == committed.read_bytes(), (
        "results/thesis_literal.md differs from what the code produces now: run `make tables`")
