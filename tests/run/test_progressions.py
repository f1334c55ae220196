"""Acceptance of `pschema run` on the two thesis progressions (issue: pschema run).

Runs the real curricula on the real MuJoCo scenes (the Adept in rendered perception, as a user
would; the iCub in state perception, see ``icub_run``) and checks the schemas of the thesis
figures exist at the end of their stages and the per-stage pattern of Tables 5.3/5.4.
"""

import json
from pathlib import Path

import pytest

from pschema.agent import TargetAction
from pschema.agent.persist import load_memory, memory_from_json
from pschema.log import read_log
from pschema.run.api import execute, prepare

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def icub_run(tmp_path_factory):
    # state perception, as the tables are measured: with blocks at continuous places a block
    # near a gaze cell's edge is seen in one cell or the next as the held block occludes part
    # of its colour blob (rendered), which on seed 0 keeps 'drop' from being acted on
    job = prepare(ROOT / "curricula/icub_stacking.yaml", perception="state")
    return execute(job, tmp_path_factory.mktemp("runs"))


@pytest.fixture(scope="module")
def adept_run(tmp_path_factory):
    job = prepare(ROOT / "curricula/adept_progression.yaml")
    return execute(job, tmp_path_factory.mktemp("runs"))


def _snapshots(run_dir: Path) -> dict[str, object]:
    """The memory at the end of each stage, from the log's stage-end snapshots."""
    out = {}
    for e in read_log(run_dir / "log.mcap").entries:
        if e.topic == "/agent/schemas":
            j = e.json()
            if j["kind"] == "snapshot":
                out[j["stage"]] = memory_from_json(j["memory"])
    return out


def _shape(s) -> tuple[set[str], str, set[str]]:
    return ({str(o) for o in s.pre}, str(s.action), {str(o) for o in s.predicted()})


def test_icub_progression_completes_with_its_run_directory(icub_run):
    d = icub_run.run_dir
    assert icub_run.status == "COMPLETED"
    for name in ("config.resolved.yaml", "manifest.json", "memory.json", "summary.json", "log.mcap"):
        assert (d / name).is_file(), name
    manifest = json.loads((d / "manifest.json").read_text())
    assert manifest["status"] == "COMPLETED" and manifest["seed"] == 0
    assert manifest["git"].keys() >= {"commit", "dirty"} and "numpy" in manifest["versions"]
    summary = json.loads((d / "summary.json").read_text())
    assert [r["stage"] for r in summary["stages"]] == [
        "eye saccades", "head movements", "reaching, elbow constrained",
        "reaching, elbow released",  # the sensorimotor stages (pschema.run.babble)
        "initial learning", "learning to touch", "learning to point", "learning to grasp",
        "stacking objects",
    ]


def test_icub_progression_learns_fig_5_3_5_10_5_14_schemas_in_their_stages(icub_run):
    snaps = _snapshots(icub_run.run_dir)
    touch = [s for s in snaps["learning to touch"].generalised()]
    assert len(touch) == 1
    pre, act, post = _shape(touch[0])
    assert pre == {"visual(colour=$c, id=$a, reachable=True, x=$x, y=$y)"}  # Fig. 5.3/5.7
    assert act == "Target: visual(colour=yellow, id=hand, x=$x, y=$y)"
    assert "touch(id=$a)" in post
    point = [s for s in snaps["learning to point"].generalised() if s.id != touch[0].id]
    assert len(point) == 1
    pre, act, post = _shape(point[0])
    assert pre == {"visual(colour=$c, id=$a, reachable=False, x=$x, y=$y)"}  # Fig. 5.10
    (arrival,) = [o for o in point[0].predicted() if o.get("id") == "$a"]
    # the place the caregiver brings the object to stays concrete (Fig. 5.10)
    assert arrival.get("reachable") is True
    assert not str(arrival.get("x")).startswith("$") and not str(arrival.get("y")).startswith("$")
    grasp = [s for s in snaps["learning to grasp"].generalised() if s.action_name == "grasp"]
    assert len(grasp) == 1
    pre, act, post = _shape(grasp[0])
    assert act == "grasp" and "touch(id=$a)" in pre and "holding(id=$a)" in post  # Fig. 5.14


def test_icub_progression_stacks_after_hearing_drop_fig_5_44(icub_run):
    d = icub_run.run_dir
    mem = load_memory(d / "memory.json")
    stacking = [s for s in mem.schemas if any(o.type == "stacked" for o in s.predicted())]
    assert len(stacking) == 1 and stacking[0].action_name == "release"
    heard_drop_at = None
    created_at = None
    for e in read_log(d / "log.mcap").entries:
        j = e.json()
        if (e.topic == "/world/state" and j["stage"] == "stacking objects"
                and j["phase"] == "before"
                and any(o["type"] == "word" and o["props"]["word"] == "drop"
                        for o in j["observations"])):
            heard_drop_at = heard_drop_at or j["step"]
        if e.topic == "/agent/schemas" and j["kind"] == "created" and j["schema_id"] == stacking[0].id:
            created_at = j["step"]
    assert heard_drop_at is not None and created_at is not None and created_at >= heard_drop_at


def _rises(rows, stages):
    """Which counts rise in which stage: [(stage, schemas rose, generalised rose)]."""
    named = {r["stage"]: r for r in rows}
    out, prev = [], {"schemas": 0, "generalised": 0}
    for st in stages:
        r = named[st]
        out.append((st, r["schemas"] > prev["schemas"], r["generalised"] > prev["generalised"]))
        prev = r
    return out


def test_icub_progression_follows_table_5_4_pattern_from_saturation_ended_stages(icub_run):
    """The thesis's per-stage pattern (which counts rise in which stage), not its numbers:
    the stages end on saturation, so how much a count rises is an outcome."""
    rows = [r for r in icub_run.rows if r["thesis"] is not None]
    assert len(rows) == 5  # the babble stages have no thesis row
    stages = [r["stage"] for r in rows]
    assert _rises(rows, stages) == [
        ("initial learning", True, False), ("learning to touch", True, True),
        ("learning to point", True, True), ("learning to grasp", True, True),
        ("stacking objects", True, False)]
    for r in rows[1:]:
        assert r["end_reason"] in ("saturation", "max_steps"), r  # never the counted schema
    # initial learning counts the repertoire (an input): one schema per action tried
    init = rows[0]
    assert init["schemas"] == init["actions"]


def test_adept_progression_one_generalised_touch_and_one_pointing_schema_per_far_field(adept_run):
    mem = load_memory(adept_run.run_dir / "memory.json")
    gens = mem.generalised()
    assert len(gens) == 1 and isinstance(gens[0].action, TargetAction)
    assert any(o.type == "touch" for o in gens[0].predicted())
    pointing = [s for s in mem.schemas if s.kind == "counter_example"]
    far_fields = {s.pre[0].get("field") for s in pointing}
    from pschema.body.registry import make_embodiment

    body = make_embodiment("adept", {}, "state", 0)
    far = len(body.locations("unreachable"))  # the scene's far fields (an input)
    body.close()
    assert len(pointing) == far == len(far_fields)
    assert all(s.parent == gens[0].id for s in pointing)
    assert not any(o.type == "touch" for s in pointing for o in s.predicted())


def test_adept_progression_follows_table_5_3_pattern(adept_run):
    babbling, *rows = adept_run.rows
    # the joint grid (an input) is what motor babbling and initial learning count
    assert babbling["stage"] == "motor babbling" and babbling["schemas"] == rows[0]["schemas"]
    assert rows[0]["actions"] - babbling["actions"] == rows[0]["schemas"]
    assert _rises(rows, [r["stage"] for r in rows]) == [
        ("initial learning", True, False), ("learning to touch", True, True),
        ("learning to point", True, False)]
    assert rows[1]["end_reason"] in ("saturation", "max_steps")


def test_adept_motor_babbling_then_vision_mapping_keeps_the_schema_count_level(adept_run):
    """2011 paper Fig. 3: schemas with an action and nothing predicted while vision is
    constrained; once vision is lifted the finger's field is added to those same schemas."""
    snaps = _snapshots(adept_run.run_dir)
    babbled = snaps["motor babbling"].schemas
    assert babbled and all(not s.pre and not s.predicted() for s in babbled)
    mapped = snaps["initial learning"].schemas[: len(babbled)]
    assert [s.action for s in mapped] == [s.action for s in babbled]
    assert all(not s.pre and [o.get("id") for o in s.predicted()] == ["finger"] for s in mapped)


def test_perception_modes_give_the_same_progression(adept_run, tmp_path):
    job = prepare(ROOT / "curricula/adept_progression.yaml", perception="state")
    state = execute(job, tmp_path)
    a = json.loads((adept_run.run_dir / "memory.json").read_text())
    b = json.loads((state.run_dir / "memory.json").read_text())
    assert a["schemas"] and a["schemas"] == b["schemas"]
