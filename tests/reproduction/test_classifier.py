"""Reproduction of Exp. 15 (§6.2.5, docs/OBSERVING.md): ``results/classifier_ci.md`` and
``.json`` are what :mod:`pschema.report.classifier` writes from its CI seeds, byte for byte
(``results/classifier.*``, 20 seeds, are written by ``make tables`` the same way), and the
held-out recognition beats chance and the memory alone."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pschema.report.classifier import CI_SEEDS, write_classifier

pytestmark = [pytest.mark.reproduction, pytest.mark.rendered]
RESULTS = Path(__file__).resolve().parents[2] / "results"


@pytest.fixture(scope="module")
def written(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    out = tmp_path_factory.mktemp("results")
    return out, write_classifier(out, range(CI_SEEDS), ci=True, executor="process", jobs=2)


def test_classifier_results_are_what_the_code_writes_byte_for_byte(written):
    out, _ = written
    for name in ("classifier_ci.md", "classifier_ci.json"):
        committed = RESULTS / name
        assert committed.is_file(), f"results/{name} is not committed: run make tables"
        assert committed.read_bytes() == (out / name).read_bytes(), (
            f"results/{name} differs from what the code produces now")


def test_held_out_recognition_beats_chance_and_the_memory_alone(written):
    _, fig = written
    assert set(fig) == {"seeds", "classes", "heldout_accuracy", "chance", "memory_only"}
    assert fig["seeds"] == CI_SEEDS and fig["classes"] == ["grasp", "reach"]
    assert fig["heldout_accuracy"] > max(fig["chance"], fig["memory_only"])
    full = json.loads((RESULTS / "classifier.json").read_text())
    assert full["seeds"] == 20
    assert full["heldout_accuracy"] > max(full["chance"], full["memory_only"])
