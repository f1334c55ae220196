"""Robots as data: robot.yaml specs, the generic embodiment, planar3, ``pschema scene check``."""

from __future__ import annotations

import shutil
from pathlib import Path

import cv2
import numpy as np
import pytest

from pschema.agent import TargetAction
from pschema.agent.persist import load_memory
from pschema.body.registry import make_embodiment
from pschema.body.spec import load_robot_spec, spec_of
from pschema.cli import main
from pschema.curriculum import config_hash, load_curriculum
from pschema.errors import CurriculumError, EmbodimentError, UsageError
from pschema.run.api import execute, prepare

ROOT = Path(__file__).resolve().parents[2]


def _user_robot(tmp_path: Path, name: str = "myarm", source: str = "planar3") -> Path:
    """A copy of a shipped robot in a user's folder (with the shared includes it needs)."""
    shutil.copytree(ROOT / "scenes" / source, tmp_path / name)
    if not (tmp_path / "common").exists():
        shutil.copytree(ROOT / "scenes" / "common", tmp_path / "common")
    return tmp_path / name


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))


# -- the spec ------------------------------------------------------------------------------


def test_a_spec_error_names_its_file_line_column_and_the_closest_key(tmp_path):
    d = _user_robot(tmp_path)
    _edit(d / "robot.yaml", "  keep_out:", "  keep_outt:")
    with pytest.raises(CurriculumError) as exc:
        load_robot_spec(d / "robot.yaml")
    line = next(i for i, t in enumerate((d / "robot.yaml").read_text().splitlines(), 1) if "keep_outt" in t)
    assert f"robot.yaml:{line}:3: body.keep_outt: unknown key 'keep_outt'; did you mean 'keep_out'?" in str(exc.value)


def test_a_parameter_reference_must_be_declared(tmp_path):
    d = _user_robot(tmp_path)
    _edit(d / "robot.yaml", "radius_px: $field_radius_px", "radius_px: $field_radius")
    with pytest.raises(CurriculumError, match=r"perception\.fields\.radius_px: unknown parameter '\$field_radius'; did you mean 'field_radius_px'"):
        load_robot_spec(d / "robot.yaml")


def test_spec_parameters_are_the_defaults_and_robot_params_override_them():
    spec = spec_of("planar3")
    assert spec.defaults()["grid_step_deg"] == 20.0 and "objects" in spec.defaults()
    coarse = make_embodiment("planar3", {"grid_step_deg": 40.0}, "state", 0)
    fine = make_embodiment("planar3", {}, "state", 0)
    assert 0 < len(coarse.actions()) < len(fine.actions())
    with pytest.raises(UsageError, match="unknown planar3 scene parameter 'grid_stp_deg'; did you mean 'grid_step_deg'"):
        make_embodiment("planar3", {"grid_stp_deg": 40.0}, "state", 0)


def test_the_adept_and_icub_take_their_parameters_from_their_spec(tmp_path):
    # the robots see the spec's defaults: a user's copy with a coarser grid has fewer moves
    d = _user_robot(tmp_path, "adept2", "adept")
    shutil.copy(ROOT / "scenes" / "adept" / "robot.xml", d / "robot.xml")
    _edit(d / "robot.yaml", "grid_step_deg: {default: 10.0", "grid_step_deg: {default: 20.0")
    coarse = make_embodiment(str(d), {}, "state", 0)
    shipped = make_embodiment("adept", {}, "state", 0)
    assert len(shipped.actions()) == 111 and 0 < len(coarse.actions()) < 111


def test_a_shipped_robot_copied_to_a_user_folder_behaves_identically(tmp_path):
    """The same scene.xml + robot.yaml found by path give the same perceptions as by name."""
    for scene in ("adept", "icub", "planar3"):
        d = _user_robot(tmp_path, f"copy_{scene}", scene)
        runs = []
        for ref in (scene, str(d)):
            e = make_embodiment(ref, {}, "state", 3)
            e.place("blue", e.locations("reachable")[0])
            states = []
            for a in e.actions()[:15]:
                e.execute(a)
                states.append(e.perceive())
            runs.append(states)
        assert runs[0] == runs[1], scene


def test_the_config_hash_covers_the_robot_files(tmp_path):
    d = _user_robot(tmp_path)
    cur = tmp_path / "arm.yaml"
    cur.write_text(f"id: arm\nrobot: {{scene: {d}, perception: state, objects: [blue]}}\n"
                   "stages:\n  - name: babble\n    end: {all_actions_tried: true, max_steps: 5}\n")
    a = config_hash(load_curriculum(cur))
    _edit(d / "robot.yaml", "within: 0.006", "within: 0.007")
    b = config_hash(load_curriculum(cur))
    _edit(d / "scene.xml", 'fovy="55"', 'fovy="56"')
    c = config_hash(load_curriculum(cur))
    assert len({a, b, c}) == 3


# -- the generic embodiment: planar3 (no Python) ------------------------------------------------


def test_planar3_repertoire_fields_and_spots_come_from_its_spec():
    e = make_embodiment("planar3", {}, "state", 0)
    names = {a.name for a in e.actions()}
    assert names == {"move", "press", "grasp", "release"}
    moves = [a for a in e.actions() if a.name == "move"]
    assert all(set(dict(a.params)) == {"j1", "j2", "j3"} for a in moves)
    near = e.locations("reachable")
    assert near and e.problems == []
    # after initial learning (every move seen once), each reachable spot is seen in the field
    # its label names, and some move touches a block there
    for a in moves:
        e.execute(a)
        e.perceive()
    for loc in near[:6]:
        if e.held() is None and e.place_problem("blue", loc) is not None:
            e.execute(moves[0])
        e.place("blue", loc)
        assert any(dict(o.props).get("field") == loc.label for o in e.perceive() if dict(o.props).get("id") == 1)
        for a in moves:
            e.execute(a)
            if e.touching() == "blue":
                break
        else:
            pytest.fail(f"no move touches {loc}")


def test_planar3_grasps_carries_and_stacks_with_its_gripper():
    e = make_embodiment("planar3", {}, "state", 0)
    near = e.locations("reachable")
    e.place("red", near[3])
    e.place("blue", near[10])

    def move_to(loc):
        for a in e.actions():
            if a.name == "move" and e.effector_uv.get(a) and e.survey_fields.lookup(e.effector_uv[a]) == loc.label:
                return a
        raise AssertionError(loc)

    from pschema.agent.observation import Action

    e.execute(move_to(near[10]))
    e.execute(Action.of("grasp"))
    assert e.held() == "blue"
    e.execute(move_to(near[3]))
    e.execute(Action.of("release"))
    assert e.held() is None
    assert [o for o in e.perceive() if o.type == "stacked"]


def test_planar3_holding_a_block_over_another_does_not_touch_it():
    """Fig. 5.44: holding obj. 3 over obj. 1 is not touching obj. 1; after the release it is."""
    e = make_embodiment("planar3", {}, "state", 0)
    near = e.locations("reachable")
    e.place("red", near[3])
    e.place("blue", near[10])
    by_field: dict = {}  # the configuration that made each field: the one over its spot
    for a in e.actions():
        if a.name == "move" and e.effector_uv.get(a):
            by_field.setdefault(e.survey_fields.lookup(e.effector_uv[a]), a)
    from pschema.agent.observation import Action

    e.execute(by_field[near[3].label])
    assert e.touching() == "red"  # the bare effector over red touches it
    e.execute(by_field[near[10].label])
    e.execute(Action.of("grasp"))
    e.execute(by_field[near[3].label])
    assert e.held() == "blue" and e.touching() is None
    assert not [o for o in e.perceive() if o.type == "touch"]
    e.execute(Action.of("release"))
    assert e.touching() is not None
    assert [o for o in e.perceive() if o.type == "stacked"]


@pytest.mark.parametrize("seed", [0, 1])
def test_planar3_stacks_with_the_word_drop(tmp_path, seed):
    """The iCub's stacking stage on planar3 (§5.13): 'drop', heard while holding one block over
    the other, excites the releasing schema it was associated with in initial learning; the
    release stacks the blocks and a schema predicting ``stacked`` is learnt."""
    run = execute(prepare(ROOT / "curricula/planar3_stacking.yaml", perception="state", seed=seed), tmp_path)
    assert run.status == "COMPLETED"
    stack = next(r for r in run.rows if r["stage"] == "stacking objects")
    assert stack["end_reason"] == "condition"
    memory = load_memory(run.run_dir / "memory.json")
    release = [s for s in memory.schemas if str(s.action) == "release"]
    assert any("stacked" in {o.type for o in s.predicted()} for s in release)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_planar3_learns_to_touch_and_generalises(tmp_path, seed):
    run = execute(prepare(ROOT / "curricula/planar3_touch.yaml", perception="state", seed=seed), tmp_path)
    assert run.status == "COMPLETED"
    touch = next(r for r in run.rows if r["stage"] == "learning to touch")
    assert touch["generalised"] >= 1 and touch["end_reason"] == "condition"
    memory = load_memory(run.run_dir / "memory.json")
    general = [s for s in memory.schemas if isinstance(s.action, TargetAction)]
    assert any("touch" in {o.type for o in s.predicted()} for s in general)


def test_planar3_rendered_perception_agrees_with_state():
    r = make_embodiment("planar3", {}, "rendered", 0)
    s = make_embodiment("planar3", {}, "state", 0)
    for e in (r, s):
        e.place("blue", e.locations("reachable")[2])
    for a in r.actions()[:10]:
        r.execute(a)
        s.execute(a)
        assert r.perceive() == s.perceive(), a
    r.close()


# -- pschema scene check -------------------------------------------------------------------


@pytest.mark.parametrize("scene", ["scenes/planar3", "adept", "icub"])
def test_scene_check_writes_each_camera_png_and_passes(scene, tmp_path, capsys):
    code = 0
    try:
        main(["scene", "check", str(ROOT / scene) if "/" in scene else scene, "--out", str(tmp_path)])
    except SystemExit as exc:
        code = int(exc.code or 0)
    out = capsys.readouterr().out
    pngs = sorted(tmp_path.glob("*.png"))
    assert code == 0, out
    assert len(pngs) == (2 if scene == "icub" else 1)
    for p in pngs:
        img = cv2.imread(str(p))
        assert img is not None and img.std() > 5  # a real picture, not a blank frame
    assert "actions:" in out and "reachable spots:" in out and out.strip().endswith(f"ok: {Path(scene).name}")


def test_scene_check_warns_about_a_spot_the_hand_cannot_reach(tmp_path, capsys):
    d = _user_robot(tmp_path)
    # the marker keeps its place, but touch sensing needs contact within 0.1 mm: few spots survive
    # the survey, and the warning names a configuration whose field has no touchable spot
    _edit(d / "robot.yaml", "within: 0.006", "within: 0.0001")
    with pytest.raises(SystemExit) as exc:
        main(["scene", "check", str(d), "--out", str(tmp_path / "png"), "--no-render"])
    out = capsys.readouterr().out
    assert exc.value.code == 1
    assert "warning: configuration move(" in out and "cannot touch a block seen there" in out


def test_scene_check_on_a_broken_spec_names_file_line_and_exits_2(tmp_path, capsys):
    d = _user_robot(tmp_path)
    _edit(d / "robot.yaml", "joint: wrist,", "joint: wirst,")
    with pytest.raises(SystemExit) as exc:
        main(["scene", "check", str(d), "--no-render"])
    err = capsys.readouterr().err
    assert exc.value.code == 2
    assert "robot.yaml:21:17: actions.grid.joints.2.joint: no joint 'wirst' in scene.xml; did you mean 'wrist'?" in err
    assert not np.any([p.suffix == ".png" for p in tmp_path.rglob("*")])


def test_scene_check_warns_about_a_configuration_outside_the_image(tmp_path, capsys):
    d = _user_robot(tmp_path, "adept5", "adept")
    shutil.copy(ROOT / "scenes" / "adept" / "robot.xml", d / "robot.xml")
    _edit(d / "robot.yaml", "grid_step_deg: {default: 10.0", "grid_step_deg: {default: 5.0")
    with pytest.raises(EmbodimentError, match="puts the finger outside the camera image"):
        make_embodiment(str(d), {}, "state", 0)  # a run refuses it: that field could never be learnt
    with pytest.raises(SystemExit) as exc:
        main(["scene", "check", str(d), "--no-render"])
    out = capsys.readouterr().out
    assert exc.value.code == 1
    assert "warning: configuration move(j1=2.44, j2=0.61) puts the finger outside the camera image" in out


GANTRY_XML = """<mujoco model="gantry">
  <include file="../common/visual.xml"/>
  <option timestep="0.005"/>
  <worldbody>
    <geom name="table" type="box" size="0.5 0.4 0.02" pos="0 0.4 -0.02" material="table_mat"/>
    <camera name="top" pos="0 0.4 1.0" xyaxes="1 0 0 0 1 0" fovy="60"/>
    <body name="carriage" pos="0 0 0.054">
      <joint name="x" type="slide" axis="1 0 0" range="-0.5 0.5"/>
      <geom type="box" size="0.02 0.02 0.01" class="link"/>
      <body name="arm">
        <joint name="y" type="slide" axis="0 1 0" range="0 0.8"/>
        <geom name="tip" type="sphere" size="0.012" rgba="0.9 0.1 0.9 1" group="1" contype="0" conaffinity="0"/>
      </body>
    </body>
  </worldbody>
  <include file="../common/blocks.xml"/>
</mujoco>
"""
GANTRY_SPEC = """name: gantry
description: an x-y gantry (two slide joints, metres) with a finger
params:
  table_size: {default: [1.0, 0.8], doc: the table}
actions:
  grid:
    joints:
      - {joint: x, limits_deg: [-0.3, 0.3], step_deg: 0.1}
      - {joint: y, limits_deg: [0.2, 0.6], step_deg: 0.1}
perception:
  camera: top
body:
  effector: {geom: tip, id: finger, blob: magenta}
  base: carriage
  rest_deg: {x: 0, y: -0.6}
"""


def test_a_robot_unlike_the_shipped_ones_runs_the_touch_progression_from_data_only(tmp_path, monkeypatch):
    """A two-slide gantry written here (MJCF + a 17-line spec, no Python) learns to touch."""
    shutil.copytree(ROOT / "scenes" / "common", tmp_path / "common")
    (tmp_path / "gantry").mkdir()
    (tmp_path / "gantry" / "scene.xml").write_text(GANTRY_XML)
    (tmp_path / "gantry" / "robot.yaml").write_text(GANTRY_SPEC)
    monkeypatch.chdir(tmp_path)
    e = make_embodiment("./gantry", {}, "state", 0)
    assert len(e.actions()) == 35 and str(e.actions()[0]) == "move(x=-0.3, y=0.2)"  # metres, 3 dp
    (tmp_path / "touch.yaml").write_text(
        "id: gantry_touch\nrobot: {scene: ./gantry, perception: state, objects: [blue]}\nstages:\n"
        "  - include: pschema:stages/adept_initial_learning.yaml\n"
        "  - include: pschema:stages/adept_touch.yaml\n")
    for seed in (0, 1):
        run = execute(prepare(tmp_path / "touch.yaml", seed=seed), tmp_path / f"runs{seed}")
        touch = next(r for r in run.rows if r["stage"] == "learning to touch")
        assert touch["generalised"] >= 1 and touch["end_reason"] == "condition"


def test_scenes_dir_option_finds_a_users_robot_by_name(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("PSCHEMA_SCENES", "")  # restored afterwards: --scenes extends it
    _user_robot(tmp_path / "robots", "myarm")
    cur = tmp_path / "arm.yaml"
    cur.write_text("id: arm\nrobot: {scene: myarm, perception: state, objects: [blue]}\n"
                   "stages:\n  - name: babble\n    end: {all_actions_tried: true, max_steps: 3}\n")
    with pytest.raises(SystemExit) as exc:
        main(["validate", str(cur)])
    assert exc.value.code == 2 and "unknown scene 'myarm'" in capsys.readouterr().err
    main(["validate", str(cur), "--scenes", str(tmp_path / "robots")])
    assert capsys.readouterr().out.startswith("ok: arm")
    main(["run", str(cur), "--scenes", str(tmp_path / "robots"), "--out", str(tmp_path), "--quiet"])
    assert list(tmp_path.glob("arm/*/log.mcap"))


# -- the iCub as a gaze spec -----------------------------------------------------------------


def test_the_icub_is_a_spec_over_the_gaze_machinery_and_its_sections_drive_it(tmp_path):
    from pschema.body.gaze import GazeEmbodiment

    spec = spec_of("icub")
    assert spec.hook is None and spec.perception is not None and spec.perception.gaze is not None
    stereo = make_embodiment("icub", {"depth": True}, "state", 0)
    assert isinstance(stereo, GazeEmbodiment)
    # without perception.stereo the robot has one eye and objects carry no reachable flag
    d = _user_robot(tmp_path, "mono", "icub")
    _edit(d / "robot.yaml", "  stereo: {camera: right_eye, reachable: $depth}\n", "")
    mono = make_embodiment(str(d), {"depth": True}, "state", 0)
    assert [c.name for c in mono.cameras()] == ["left_eye"] and len(stereo.cameras()) == 2
    loc = stereo.locations("reachable")[0]
    for e in (mono, stereo):
        e.place("blue", loc)
    blue = {id(e): next(o for o in e.perceive().of_type("visual") if o.get("id") == 1) for e in (mono, stereo)}
    assert blue[id(stereo)].get("reachable") is True
    assert "reachable" not in dict(blue[id(mono)].props)
    # body.keep_out_boxes: a torso reaching further forward refuses the spot
    d2 = _user_robot(tmp_path, "big_torso", "icub")
    _edit(d2 / "robot.yaml", "half_x: 0.12, max_y: 0.1", "half_x: 2.0, max_y: 1.0")
    big = make_embodiment(str(d2), {}, "state", 0)
    assert big.place_problem("blue", loc) == (
        f"cannot place blue at ({loc.xyz[0]:.3f}, {loc.xyz[1]:.3f}): inside the robot (its torso)")
    assert stereo.place_problem("red", stereo.locations("reachable")[1]) is None


def test_a_spec_with_both_a_grid_and_gaze_reaches_is_refused_at_its_line(tmp_path):
    d = _user_robot(tmp_path, "both", "icub")
    _edit(d / "robot.yaml", "  gripper: {press: true",
          "  grid: {joints: [{joint: elbow, limits_deg: [0, 10], step_deg: 10}]}\n  gripper: {press: true")
    with pytest.raises(CurriculumError, match=r"robot\.yaml:\d+:\d+: actions: declare exactly one of actions\.grid"):
        load_robot_spec(d / "robot.yaml")


# -- the hand: what lifts a held block is the spec's choice (gripper.lift) ---------------------


def _grasp_offset(e) -> float:
    """The held block's height over the effector right after a grasp on a placed block."""
    from pschema.agent.observation import Action

    loc = e.locations("reachable")[0]
    e.place("blue", loc)
    next(a for a in e.actions() if a.name in ("move", "reach")  # the first move touching it
         and (e.execute(a) or e.touching() == "blue"))
    e.execute(Action.of("grasp"))
    assert e.held() == "blue"
    return float(e.physics.object_pos("blue")[2] - e.end_effector()[2])


def test_gripper_lift_grasp_hangs_the_held_block_a_block_height_up_and_reach_does_not(tmp_path):
    """``lift: grasp`` (a grid robot's default) hangs the grasped block one block height (+ 3 mm)
    over where it was taken; ``lift: reach`` is refused without a raised reach to lift it."""
    from pschema.body.scene import BLOCK_HALF

    lifted = _grasp_offset(make_embodiment("planar3", {}, "state", 0))
    d = _user_robot(tmp_path, "flat", "planar3")
    _edit(d / "robot.yaml", "grasp: virtual,", "grasp: virtual, lift: reach,")
    with pytest.raises(CurriculumError, match=r"robot\.yaml:\d+:\d+: actions\.gripper\.lift: gripper\.lift: reach needs actions\.reach"):
        load_robot_spec(d / "robot.yaml")
    _edit(d / "robot.yaml", "lift: reach,", "lift: grasp,")
    assert _grasp_offset(make_embodiment(str(d), {}, "state", 0)) == pytest.approx(lifted)
    assert lifted > 2 * BLOCK_HALF - 0.005  # not where it was taken, at the effector


def test_a_gaze_robot_lifts_with_its_reach_unless_its_spec_says_grasp(tmp_path):
    at_hand = _grasp_offset(make_embodiment("icub", {}, "state", 0))
    d = _user_robot(tmp_path, "grasp_lift", "icub")
    _edit(d / "robot.yaml", "grasp: virtual,", "grasp: virtual, lift: grasp,")
    hung = _grasp_offset(make_embodiment(str(d), {}, "state", 0))
    from pschema.body.hand import GRASP_LIFT_GAP
    from pschema.body.scene import BLOCK_HALF

    assert hung - max(at_hand, 0.0) == pytest.approx(2 * BLOCK_HALF + GRASP_LIFT_GAP, abs=1e-6)
