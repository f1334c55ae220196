"""Populations (docs/POPULATIONS.md): ``results/population.md`` and ``results/population.json``
are what :mod:`pschema.report.population` writes, byte for byte, and the figures meet issue
25's bars: a robot-taught learner learns touching and its word on at least 18 of 20 seeds, and
its words command it as well as a script-taught learner's do (within the stated margin)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pschema.report.population import MARGIN, NOISE, write_population
from tests.reproduction.conftest import assert_as_committed, written_by

pytestmark = pytest.mark.reproduction
FILES = ("population.md", "population.json")


@pytest.fixture(scope="module")
def written(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    return written_by(tmp_path_factory, write_population, executor="process", jobs=2)


def test_population_results_are_what_the_code_writes_byte_for_byte(written):
    out, _ = written
    assert_as_committed(out, FILES)
    assert (out / "population.png").stat().st_size > 0


def test_a_robot_taught_learner_learns_touching_its_word_and_obeys_as_the_script_taught(written):
    _, fig = written
    p = fig["paired"]
    assert p["learners"] == 20
    assert p["robot_taught"]["touching_and_word"] >= 18
    assert p["script_taught"]["commands"]["mean"] - p["robot_taught"]["commands"]["mean"] \
        <= MARGIN
    assert fig == json.loads((written[0] / "population.json").read_text())


def test_every_noise_level_has_agreement_over_at_least_five_generations(written):
    _, fig = written
    assert set(fig["noise"]) == {f"{p:g}" for p in NOISE}
    for lv in fig["noise"].values():
        rows = lv["generations"]
        assert [r["generation"] for r in rows] == list(range(len(rows)))
        assert len(rows) >= 6  # generation 0 and five taught by robots
        assert rows[0]["agreement_with_g0"]["mean"] > 0
