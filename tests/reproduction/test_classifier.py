"""Reproduction of Exp. 15 (§6.2.5, docs/OBSERVING.md): ``results/classifier_ci.md`` and
``.json`` are what :mod:`pschema.report.classifier` writes from its CI seeds, byte for byte
(``results/classifier.*``, 20 seeds, are written by ``make tables`` the same way), and the
held-out recognition beats chance and the memory alone."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pschema.report.classifier import CI_SEEDS, write_classifier
from tests.reproduction.conftest import RESULTS, assert_as_committed, written_by

pytestmark = [pytest.mark.reproduction, pytest.mark.rendered]


@pytest.fixture(scope="module")
def written(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    return written_by(tmp_path_factory, write_classifier, range(CI_SEEDS), ci=True,
                      executor="process", jobs=2)


def test_classifier_results_are_what_the_code_writes_byte_for_byte(written):
    out, _ = written
    assert_as_committed(out, ("classifier_ci.md", "classifier_ci.json"))


def test_held_out_recognition_beats_chance_and_the_memory_alone(written):
    _, fig = written
    assert set(fig) == {"seeds", "classes", "heldout_accuracy", "chance", "memory_only"}
    assert fig["seeds"] == CI_SEEDS and fig["classes"] == ["grasp", "reach"]
    assert fig["heldout_accuracy"] > max(fig["chance"], fig["memory_only"])
    full = json.loads((RESULTS / "classifier.json").read_text())
    assert full["seeds"] == 20
    assert full["heldout_accuracy"] > max(full["chance"], full["memory_only"])
