"""A developed robot as the caregiver (``caregiver: {robot: memory.json}``, docs/POPULATIONS.md):
it carries out the curriculum's rules, but its words are its own — for the learner's act it
perceives (§3.8) and for what it shows — and its acts are logged on /caregiver/event."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
import yaml

from pschema.agent.persist import load_memory
from pschema.errors import CurriculumError
from pschema.log import read_log
from pschema.report.population import CURRICULUM, TOUCHING, lexicon
from pschema.run.api import execute, prepare, prepare_yaml
from pschema.run.sweep import plan_sweep

os.environ.setdefault("MUJOCO_GL", "egl")


def _resolved(**changes: object) -> dict:
    (spec,) = plan_sweep(CURRICULUM, seeds=1, perception="state").specs
    cfg = yaml.safe_load(spec.config_yaml)
    cfg.update(changes)
    return cfg


def _run(cfg: dict, out: Path, seed: int = 0) -> Path:
    job = prepare_yaml(yaml.safe_dump(cfg, sort_keys=False), seed=seed, perception="state",
                       check_scene=False)
    res = execute(job, out)
    assert res.status == "COMPLETED"
    return Path(res.run_dir)


def _says(run: Path) -> list[dict]:
    return [e.json() for e in read_log(run / "log.mcap").entries
            if e.topic == "/caregiver/event" and e.json()["response"] == "say"]


def _renamed_verb(cfg: dict, word: str) -> dict:
    """The curriculum with the verb 'touch' said (and heard) as ``word``."""
    for st in cfg["stages"]:
        if st["name"] == "learning the verb touch":
            st["constraints"]["words"] = [word]
            for r in st["caregiver"]:
                if "say" in r["do"]:
                    r["do"]["say"]["words"] = word
    return cfg


@pytest.fixture(scope="module")
def teachers(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Developed robots: one taught 'cyffwrdd' for touching, one that never heard a word."""
    tmp = tmp_path_factory.mktemp("teachers")
    welsh = _run(_renamed_verb(_resolved(), "cyffwrdd"), tmp / "welsh")
    deaf_cfg = _resolved()
    for st in deaf_cfg["stages"]:
        st["constraints"]["senses"] = [s for s in st["constraints"].get("senses", [])
                                       if s != "audio"]
    deaf = _run(deaf_cfg, tmp / "deaf")
    return {"welsh": welsh / "memory.json", "deaf": deaf / "memory.json"}


def test_the_robot_names_the_learners_touch_with_its_own_word_not_the_scripts(
        teachers: dict[str, Path], tmp_path: Path) -> None:
    learner = _run(_resolved(caregiver={"robot": str(teachers["welsh"])}), tmp_path, seed=3)
    verb = [m for m in _says(learner) if m["stage"] == "learning the verb touch"]
    assert verb, "the robot said nothing while the learner touched"
    for m in verb:
        d = m["detail"]
        assert d["teacher"] == "robot" and d["perceived"] == "act"
        assert d["scripted"] == ["touch"] and d["words"] == ["cyffwrdd"]
        assert m["trigger"] == "after_action"
    # the names it shows are its own too (it learnt them from the script: the same words)
    names = {m["detail"]["words"][0] for m in _says(learner) if m["detail"]["perceived"] == "view"}
    assert names == {"red", "green"}
    lex = lexicon(load_memory(learner / "memory.json"))
    assert lex["cyffwrdd"][0] == TOUCHING
    assert "touch" not in lex


def test_a_robot_without_words_for_what_it_sees_says_nothing(
        teachers: dict[str, Path], tmp_path: Path) -> None:
    learner = _run(_resolved(caregiver={"robot": str(teachers["deaf"])}), tmp_path)
    assert _says(learner) == []
    assert lexicon(load_memory(learner / "memory.json")) == {}
    # ... but it placed the blocks by the same rules as the script
    places = [e.json() for e in read_log(learner / "log.mcap").entries
              if e.topic == "/caregiver/event" and e.json()["response"] == "place"]
    assert len(places) >= 5


def test_a_teacher_that_always_misnames_says_another_word_it_knows(
        teachers: dict[str, Path], tmp_path: Path) -> None:
    learner = _run(_resolved(caregiver={"robot": str(teachers["welsh"]), "noise": 1.0}), tmp_path)
    says = _says(learner)
    assert says
    known = {"cyffwrdd", "red", "green", "drop"}
    for m in says:
        d = m["detail"]
        assert d["misnamed"] and d["words"][0] != d["meant"] and d["words"][0] in known


def test_a_robot_taught_run_is_deterministic(teachers: dict[str, Path], tmp_path: Path) -> None:
    cfg = _resolved(caregiver={"robot": str(teachers["welsh"]), "noise": 0.3})
    a, b = _run(cfg, tmp_path / "a", seed=5), _run(cfg, tmp_path / "b", seed=5)
    content = [[(e.topic, e.json()) for e in read_log(r / "log.mcap").entries] for r in (a, b)]
    assert content[0] == content[1]


def test_a_stage_caregiver_robot_keeps_its_rules_and_resolves_next_to_the_file(
        teachers: dict[str, Path], tmp_path: Path) -> None:
    (tmp_path / "teacher.json").write_bytes(teachers["welsh"].read_bytes())
    (tmp_path / "c.yaml").write_text(yaml.safe_dump({
        "id": "robot_stage", "robot": {"scene": "icub", "objects": ["red"],
                                       "params": {"depth": True}},
        "stages": [{"name": "shown", "mode": "observe",
                    "caregiver": {"robot": "teacher.json", "noise": 0.1, "rules": [
                        {"when": {"stage_start": True},
                         "do": {"place": {"object": "red", "at": "random"}}},
                        {"when": {"stage_start": True}, "do": {"say": {"words": "red"}}}]},
                    "end": {"max_steps": 1}}]}))
    job = prepare(tmp_path / "c.yaml", perception="state")
    (stage,) = job.curriculum.stages
    assert stage.teacher is not None and stage.teacher.noise == 0.1
    assert stage.teacher.robot == str((tmp_path / "teacher.json").resolve())
    assert [r.do.kind for r in stage.caregiver] == ["place", "say"]
    run = Path(execute(job, tmp_path / "runs").run_dir)
    (said,) = _says(run)
    assert said["detail"]["perceived"] == "view" and said["detail"]["scripted"] == ["red"]


def test_a_robot_memory_that_is_not_there_is_an_error_at_its_line(tmp_path: Path) -> None:
    (tmp_path / "c.yaml").write_text(
        "id: x\nrobot: {scene: icub, objects: [red]}\ncaregiver: {robot: nowhere.json}\n"
        "stages:\n  - {name: s, end: {max_steps: 1}}\n")
    with pytest.raises(CurriculumError) as err:
        prepare(tmp_path / "c.yaml", perception="state")
    assert "c.yaml:3:" in str(err.value) and "no robot memory at" in str(err.value)
    assert "nowhere.json" in str(err.value)


def test_the_learner_answers_a_robot_caregivers_questions_at_every_step(
        teachers: dict[str, Path], tmp_path: Path) -> None:
    # the runner's answerer is set on the robot caregiver as on the script's, and keeps
    # answering from the learner's memory step after step (not only at the stage's start)
    cfg = _resolved(caregiver={"robot": str(teachers["welsh"])})
    stage = cfg["stages"][-1]  # two blocks, observed
    stage["end"] = {"max_steps": 4}
    stage["caregiver"] = list(stage["caregiver"]) + [
        {"when": {"every": 1}, "do": {"ask": {"question": "name", "object": "red"}}}]
    run = _run(cfg, tmp_path)
    answers = [e.json() for e in read_log(run / "log.mcap").entries
               if e.topic == "/agent/answer" and e.json()["stage"] == stage["name"]]
    assert len(answers) == 4
    assert len({a["step"] for a in answers}) == 4
    # the learner was taught 'red' by the teacher (its own word for the block it showed)
    assert all(a["answer"] == "red" for a in answers), [a["answer"] for a in answers]
