"""Reproduction of Exp. 14 (§6.2.4, docs/LANGUAGE.md): ``results/translation.md`` and
``results/translation.json`` are what :mod:`pschema.report.translation` writes from 20 seeds,
byte for byte, and the figures meet the issue's bars."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pschema.report.translation import write_translation

pytestmark = pytest.mark.reproduction
RESULTS = Path(__file__).resolve().parents[2] / "results"
FILES = ("translation.md", "translation.json")


@pytest.fixture(scope="module")
def written(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    out = tmp_path_factory.mktemp("results")
    return out, write_translation(out, range(20), executor="process", jobs=2)


def test_translation_results_are_what_the_code_writes_byte_for_byte(written):
    out, _ = written
    for name in FILES:
        committed = RESULTS / name
        assert committed.is_file(), f"results/{name} is not committed: run `make tables`"
        assert committed.read_bytes() == (out / name).read_bytes(), (
            f"results/{name} differs from what the code produces now: run `make tables`")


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
