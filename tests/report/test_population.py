"""Population measures (pschema.report.population): a learner's lexicon, agreement, and
Exp. 11-style commands in the learner's own words; generations as jobs (pschema.run.population)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from pschema.agent.persist import load_memory
from pschema.report import population as P
from pschema.run.population import run_generations, teacher_index

os.environ.setdefault("MUJOCO_GL", "egl")


@pytest.fixture(scope="module")
def two_generations(tmp_path_factory: pytest.TempPathFactory) -> P.Population:
    return run_generations(P.CURRICULUM, generations=1, population=2, noise=0.0,
                           out=tmp_path_factory.mktemp("gens"), executor="serial")


def test_a_script_taught_learner_maps_each_word_to_what_it_was_taught_for(
        two_generations: P.Population) -> None:
    m = two_generations.learners[0][0]
    lex = P.lexicon(load_memory(Path(m.run_dir) / "memory.json"))
    assert {w: r for w, (r, _) in lex.items()} == {
        "touch": P.TOUCHING, "red": "object:red", "green": "object:green",
        "drop": "action:release"}


def test_each_robot_taught_learner_has_a_teacher_of_the_generation_before(
        two_generations: P.Population) -> None:
    g0, g1 = two_generations.learners
    assert [m.teacher for m in g0] == [None, None]
    assert [m.teacher for m in g1] == [teacher_index(0, 1, i, 2) for i in range(2)]
    assert [m.seed for m in g0 + g1] == [0, 1, 2, 3]
    for m in g1:
        cfg = (Path(m.run_dir) / "config.resolved.yaml").read_text()
        assert str((Path(g0[m.teacher].run_dir) / "memory.json").resolve()) in cfg


def test_commands_in_the_learners_own_words_are_obeyed_and_in_words_it_lacks_are_not(
        two_generations: P.Population) -> None:
    m = two_generations.learners[1][0]
    run = Path(m.run_dir)
    mem = load_memory(run / "memory.json")
    lex = P.lexicon(mem)
    scene = P.command_scene(run)
    assert P.command_results(mem, lex, scene) == [True, True, True]
    # swap the names of the blocks: 'touch red' now says green's word, and is not obeyed
    swapped = dict(lex)
    swapped["red"], swapped["green"] = lex["green"], lex["red"]
    assert P.command_results(mem, swapped, scene) == [True, False, False]
    assert P.command_results(mem, {}, scene) == [False, False, False]


def test_agreement_counts_the_reference_words_mapped_alike() -> None:
    ref = {"touch": P.TOUCHING, "red": "object:red", "drop": "action:release", "green": "x"}
    lex = {"touch": (P.TOUCHING, 1.0), "red": ("object:green", 0.5), "new": ("object:red", 0.5)}
    assert P.agreement(lex, ref) == 0.25
    assert P.pair_agreement(lex, {"touch": (P.TOUCHING, 0.9)}) == pytest.approx(1 / 3)
    assert P.reference([]) == {}


def test_a_generation_of_learners_needs_a_population() -> None:
    from pschema.errors import UsageError

    with pytest.raises(UsageError):
        run_generations(P.CURRICULUM, generations=1, population=0, noise=0.0,
                        out=Path("unused"))
    with pytest.raises(UsageError):
        run_generations(P.CURRICULUM, generations=1, population=1, noise=1.5,
                        out=Path("unused"))
