"""Sensorimotor (``mode: babble``) stages: run from YAML, end on saturation, logged, persisted."""

from __future__ import annotations

from pathlib import Path

import pytest

from pschema.agent.persist import load_body
from pschema.curriculum.models import Stage
from pschema.log import read_log
from pschema.log.plots import plot_maps
from pschema.log.timeline import timeline
from pschema.run.api import execute, prepare

BABBLE_ICUB = """
id: babble_icub
robot: {scene: icub, perception: state, params: {depth: true}, objects: [blue]}
stages:
  - name: eyes
    mode: babble
    babble: {map: eye}
    constraints: {joints: [eyes]}
    end: {saturation: {map_growth: {window: 40, fields_below: 2}}, max_steps: 3000}
  - name: arm, elbow held
    mode: babble
    babble: {map: arm}
    constraints: {joints: [eyes, head, shoulder]}
    end: {saturation: {map_growth: {window: 150}}, max_steps: 600}
  - name: arm
    mode: babble
    babble: {map: arm}
    constraints: {joints: [eyes, head, shoulder, elbow]}
    end: {saturation: {map_growth: {window: 150}}, max_steps: 1500}
  - name: reaching
    constraints: {objects: []}
    end: {all_actions_tried: true, max_steps: 100}
"""


@pytest.fixture(scope="module")
def babble_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("babble")
    (d / "c.yaml").write_text(BABBLE_ICUB)
    return execute(prepare(d / "c.yaml"), d / "runs")


def test_babble_stages_end_when_their_map_saturates(babble_run):
    rows = {r["stage"]: r for r in babble_run.rows}
    assert rows["eyes"]["end_reason"] == "saturation" and rows["eyes"]["steps"] < 3000
    assert rows["eyes"]["schemas"] == 0 and rows["eyes"]["actions"] == 0  # no schema, no act
    msgs = [e.json() for e in read_log(babble_run.run_dir / "log.mcap").entries
            if e.topic == "/smc/map"]
    eye_fields = [m for m in msgs if m["map"] == "eye" and m["kind"] == "field"]
    # the rule: fewer than 2 new fields in the last 40 babbles at the stage's last step
    last = rows["eyes"]["steps"]
    assert sum(1 for m in eye_fields if m["step"] > last - 40) < 2
    assert [m["fields"] for m in eye_fields] == list(range(1, len(eye_fields) + 1))


def test_the_reaches_the_robot_acts_with_are_the_links_it_learnt(babble_run):
    msgs = [e.json() for e in read_log(babble_run.run_dir / "log.mcap").entries
            if e.topic == "/smc/map"]
    final_stage = [m for m in msgs if m["stage"] == "arm" and m["kind"] == "link"]
    learnt = {tuple(m["sensor"]) for m in final_stage}
    acts = {(e.json()["action"]["params"]["x"], e.json()["action"]["params"]["y"])
            for e in read_log(babble_run.run_dir / "log.mcap").entries
            if e.topic == "/agent/action" and e.json()["action"]["name"] == "reach"}
    assert learnt and acts == learnt  # initial learning tried every learnt reach, no other


def test_maps_are_in_the_timeline_and_plotted(babble_run, tmp_path):
    log = read_log(babble_run.run_dir / "log.mcap")
    rows = timeline(log)
    assert any(m.startswith("eye+") for r in rows for m in r.maps)
    assert any(m.startswith("eye~") for r in rows for m in r.maps)
    assert any(m.startswith("arm=") for r in rows for m in r.maps)
    out = tmp_path / "maps.png"
    assert plot_maps(log, out) > 0 and out.stat().st_size > 10_000


def test_a_developed_body_starts_from_memory_without_babbling(babble_run, tmp_path):
    memory = babble_run.run_dir / "memory.json"
    body = load_body(memory)
    assert body is not None and body["reaches"]
    d = tmp_path
    (d / "c.yaml").write_text(BABBLE_ICUB)
    again = execute(prepare(d / "c.yaml", from_memory=memory), d / "runs")
    rows = {r["stage"]: r for r in again.rows}
    assert all(rows[s]["end_reason"] == "developed" and rows[s]["steps"] == 0
               for s in ("eyes", "arm, elbow held", "arm"))
    assert load_body(again.run_dir / "memory.json") == body  # still developed, the same maps


@pytest.mark.parametrize("stage", [
    {"name": "x", "mode": "babble"},
    {"name": "x", "babble": {"map": "eye"}},
])
def test_babble_needs_its_map_and_the_map_needs_babble_mode(stage):
    with pytest.raises(ValueError, match="babble"):
        Stage.model_validate(stage)


def test_an_unknown_map_or_joint_is_named(tmp_path: Path):
    with pytest.raises(ValueError, match="sensorimotor map"):
        Stage.model_validate({"name": "x", "mode": "babble", "babble": {"map": "eyes"}})
    with pytest.raises(ValueError, match="joint group"):
        Stage.model_validate({"name": "x", "constraints": {"joints": ["knee"]}})


def test_a_map_the_robot_does_not_have_is_refused_before_running(tmp_path: Path):
    from pschema.errors import UsageError

    bad = BABBLE_ICUB.replace("babble: {map: eye}", "babble: {map: vision}")
    (tmp_path / "c.yaml").write_text(bad)
    with pytest.raises(UsageError, match="no 'vision' map"):
        prepare(tmp_path / "c.yaml")
    no_eye = BABBLE_ICUB.replace("babble: {map: eye}", "babble: {map: head}")
    (tmp_path / "d.yaml").write_text(no_eye)
    with pytest.raises(UsageError, match="through the eye map"):
        prepare(tmp_path / "d.yaml")


# -- the Adept: vision mapped onto the babbled motor schemas ---------------------------------

_ADEPT = """
id: adept_{name}
robot: {{scene: adept, perception: state, objects: [blue]}}
stages:
{stages}
"""


def _finger_fields(tmp_path: Path, name: str, stages: str) -> dict[str, list[object]]:
    """Each motor schema's predicted finger field at the end of a run."""
    (tmp_path / f"{name}.yaml").write_text(_ADEPT.format(name=name, stages=stages))
    run = execute(prepare(tmp_path / f"{name}.yaml", seed=3), tmp_path / name)
    from pschema.agent.persist import load_memory

    mem = load_memory(run.run_dir / "memory.json")
    return {str(s.action): [o.get("field") for o in s.predicted() if o.get("id") == "finger"]
            for s in mem.schemas}


def test_vision_mapping_lays_the_fields_out_as_initial_learning_with_vision_does(tmp_path: Path):
    """§4.1.2 / appendix A.1 §VI: a field is formed when the finger is *seen* outside every
    field, so babbling blind forms none; the mapping then moves through the grid (§5.1.1).
    Each babbled schema ends up predicting the field the same move predicts when initial
    learning sees from its first step (the placement spots are surveyed from that layout)."""
    mapped = _finger_fields(tmp_path, "mapped", """
  - include: stages/adept_motor_babbling.yaml
  - include: stages/adept_vision_mapping.yaml
""".replace("stages/", str(Path(__file__).resolve().parents[2] / "curricula/stages") + "/"))
    seeing = _finger_fields(tmp_path, "seeing", """
  - name: initial learning
    constraints: {senses: [vision, touch, proprioception], objects: []}
    end: {all_actions_tried: true, max_steps: 200}
""")
    assert len(mapped) == len(seeing) == 111
    assert all(len(v) == 1 for v in mapped.values())

    def layout(fields: dict[str, list[object]]) -> set[frozenset[str]]:
        # the moves that share each field (field ids are random labels: the first field is
        # formed where babbling left the finger, which shifts the labels, not the layout)
        by: dict[object, set[str]] = {}
        for a, (f,) in fields.items():
            by.setdefault(f, set()).add(a)
        return {frozenset(v) for v in by.values()}

    assert layout(mapped) == layout(seeing)


def test_a_blind_adept_forms_no_visual_fields():
    from pschema.body.registry import make_embodiment

    body = make_embodiment("adept", {}, "state", 0)
    a, b = body.actions()[:2]
    body.vision = False
    body.execute(a)
    assert not [o for o in body.perceive().observations if o.type == "visual"]
    assert body.fields.ids == []
    body.vision = True
    body.execute(b)
    assert [o.get("id") for o in body.perceive().observations if o.type == "visual"] == ["finger"]
    assert len(body.fields.ids) == 1
