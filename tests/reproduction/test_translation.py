"""Reproduction of Exp. 14 (§6.2.4, docs/LANGUAGE.md): ``results/translation.md`` and
``results/translation.json`` are what :mod:`pschema.report.translation` writes from 20 seeds,
byte for byte, and the figures meet the issue's bars."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pschema.report.translation import write_translation
from tests.reproduction.conftest import assert_as_committed, written_by

pytestmark = pytest.mark.reproduction
FILES = ("translation.md", "translation.json")


@pytest.fixture(scope="module")
def written(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    return written_by(tmp_path_factory, write_translation, range(20), executor="process", jobs=2)


def test_translation_results_are_what_the_code_writes_byte_for_byte(written):
    out, _ = written
    assert_as_committed(out, FILES)


def test_naming_and_contextual_translation_beat_both_baselines(written):
    _, fig = written
    assert fig == json.loads((written[0] / "translation.json").read_text())
    assert fig["seeds"] == 20
    assert set(fig["naming"]) == {"en", "cy"}
    assert min(fig["naming"].values()) >= 0.9
    ctx = fig["contextual"]
    assert ctx["embodied"] >= 0.9
    assert ctx["embodied"] >= ctx["cooccurrence"] + 0.3
    assert ctx["embodied"] >= ctx["no_context"] + 0.3
