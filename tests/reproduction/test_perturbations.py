"""results/perturbations.md is what pschema/report/perturb.py produces (byte-checked, like the
tables): regenerate it and compare with the committed file."""

from pathlib import Path

import pytest

from pschema.report.perturb import write_perturbations

REPO = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.reproduction


def test_perturbations_md_is_reproduced_byte_for_byte(tmp_path):
    committed = REPO / "results" / "perturbations.md"
    assert committed.exists(), "results/perturbations.md missing: run `make tables`"
    made = write_perturbations(tmp_path)
    assert made.read_bytes() == committed.read_bytes()
