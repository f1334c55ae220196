"""Robots from installed model packages (issue 23; docs/BODY.md "Robots from model packages"):
the official iCub (icub-models URDF) and dm_control's Kinova Jaco, composed with our table,
blocks and cameras through MjSpec; the gaze learner's names come from the spec."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from pschema.body.models import MissingModelPackage, package_file
from pschema.body.registry import make_embodiment
from pschema.curriculum.loader import load_curriculum

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.rendered
@pytest.mark.parametrize("scene", ["icub_official", "jaco"])
def test_scene_check_passes_and_renders_a_robot_from_a_model_package(scene: str, tmp_path: Path) -> None:
    import cv2

    from pschema.run.scenecheck import check_robot

    r = check_robot(scene, tmp_path)
    assert r.warnings == []
    assert r.reachable, "the hand touches blocks on the table"
    assert r.license and r.source and r.model  # shown by scene check
    assert any("marker" in a for a in r.added)  # what the spec adds, said so
    assert r.images
    for img in r.images:
        png = cv2.imread(img)
        assert png is not None and png.std() > 10  # a rendered scene, not a blank frame


def test_the_official_icubs_eyes_hands_and_gaze_names_come_from_its_spec() -> None:
    body = make_embodiment("icub_official", {}, "state", 0)
    names = body.gaze_names  # type: ignore[attr-defined]
    assert names.head == ("neck_yaw", "neck_pitch") and names.eyes == ("eye_pan", "eye_tilt")
    assert names.arm == ("r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw", "r_elbow")
    # the URDF's own joints plus the two eye joints the spec adds (32 + 2 + 5 blocks' free joints)
    assert body.model.njnt == 32 + 2 + 3  # type: ignore[attr-defined]
    reaches = body.smc.reaches  # type: ignore[attr-defined]
    assert any(r.reachable for r in reaches) and any(not r.reachable for r in reaches)
    # a reach moves the official arm's hand to the spot its reach field was learnt for
    r = next(r for r in reaches if r.reachable)
    from pschema.agent.observation import Action

    body.execute(Action.of("reach", x=r.gaze[0], y=r.gaze[1]))
    assert np.linalg.norm(body.end_effector() - r.hand) < 0.005  # type: ignore[attr-defined]


def test_the_torso_moves_during_arm_babbling_only_when_its_group_is_lifted() -> None:
    from pschema.body.scene import BLOCK_HALF
    from pschema.body.smc import ArmStage, Learner

    body = make_embodiment("icub_official", {}, "state", 0)
    ln = Learner(body.model, body.params, 0, body.hover, BLOCK_HALF, names=body.gaze_names)  # type: ignore[attr-defined]
    ln.table = body.table  # type: ignore[attr-defined]
    ln.pose()
    adr = [ln.extra[n][0] for n in ("torso_yaw", "torso_pitch")]
    torso: list[np.ndarray] = []
    real = ln.hand_cell  # where a babble sees the hand (the torso posed for it)
    ln.hand_cell = lambda *a, **k: (torso.append(ln.d.qpos[adr].copy()), real(*a, **k))[1]  # type: ignore[method-assign]
    st = ArmStage(ln, body.smc.eye, np.array(ln.head_rest))  # type: ignore[attr-defined]
    rest = ln.m.qpos0[adr]  # the torso's posture (robot.yaml model.posture: pitched 20 deg)
    assert np.allclose(np.degrees(rest), [0.0, 20.0])
    st.lift(["shoulder", "elbow"])  # the torso constrained
    for _ in range(30):
        st.step()
    assert torso and all(np.all(t == rest) for t in torso)
    torso.clear()
    st.lift(["shoulder", "elbow", "torso"])
    for _ in range(30):
        st.step()
    assert torso and all(np.all(t != rest) for t in torso)
    assert np.all(ln.d.qpos[adr] == rest)  # back at rest after each babble


def test_a_missing_model_package_is_one_line_naming_the_extra() -> None:
    with pytest.raises(MissingModelPackage) as exc:
        package_file("no-such-robot-models", "robot.urdf", "myrobot")
    msg = str(exc.value)
    assert "\n" not in msg and "pschema[models]" in msg and "no-such-robot-models" in msg


def test_robot_scene_path_is_relative_to_the_curriculum_file(tmp_path: Path, monkeypatch) -> None:
    (tmp_path / "work").mkdir()
    shutil.copytree(ROOT / "scenes" / "planar3", tmp_path / "work" / "myarm")
    shutil.copytree(ROOT / "scenes" / "common", tmp_path / "work" / "common")
    cur = tmp_path / "work" / "arm.yaml"
    cur.write_text("id: arm\nrobot: {scene: ./myarm, perception: state, objects: [blue]}\n"
                   "stages:\n  - name: babble\n    end: {all_actions_tried: true, max_steps: 3}\n")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)  # no ./myarm here: a cwd-relative path would not be found
    c = load_curriculum(cur)
    assert Path(c.robot.scene) == (tmp_path / "work" / "myarm").resolve()
    assert len(make_embodiment(c.robot.scene, {}, "state", 0).actions()) == 105


def test_list_scenes_shows_the_licence_and_source_of_a_model_package_robot() -> None:
    from pschema.cli.listing import entries

    rows = dict(entries("scenes"))
    assert "CC-BY-SA-4.0" in rows["icub_official"] and "icub-models" in rows["icub_official"]
    assert "dm-control" in rows["jaco"] and "license" not in rows["icub"]


# -- the official iCub at its table (scenes/icub_official/robot.yaml; docs/BODY.md) -----------


def _official_body():
    return make_embodiment("icub_official", {"smc_seed": 0}, "state", 0)


def test_the_official_icub_leans_towards_the_table_and_its_undriven_joints_hold_still() -> None:
    """model.posture bakes the torso's 20 deg lean in (the joint reads its real angle); over
    many reaches the joints no motion drives stay put (before: the eyes' weight pitched the
    torso 11 deg forward within a run and the hand missed every block)."""
    import math

    body = _official_body()
    m, d = body.model, body.data  # type: ignore[attr-defined]
    torso = [int(m.joint(n).qposadr[0]) for n in ("torso_pitch", "torso_roll", "torso_yaw")]
    assert np.allclose(d.qpos[torso], [math.radians(20.0), 0.0, 0.0])
    head = d.xpos[m.body("head").id]
    assert head[1] > 0.0, "leaning forward, the head is over the table (y > 0)"
    for _ in range(3):
        for a in body.actions():
            body.execute(a)
    assert np.allclose(d.qpos[torso], [math.radians(20.0), 0.0, 0.0], atol=math.radians(0.5))


def test_the_official_icubs_head_babbles_within_its_neck_limits_and_ours_as_before() -> None:
    from pschema.body.scene import BLOCK_HALF
    from pschema.body.smc import Learner, SaccadeStage

    body = _official_body()
    ln = Learner(body.model, body.params, 0, body.hover, BLOCK_HALF, names=body.gaze_names)  # type: ignore[attr-defined]
    st = SaccadeStage(ln, "head")
    m = body.model  # type: ignore[attr-defined]
    lims = np.degrees(m.jnt_range[[m.joint(n).id for n in ("neck_yaw", "neck_pitch")]])
    lo, hi = lims[:, 0], lims[:, 1]
    moves = []
    real = ln.pose
    ln.pose = lambda head_deg=None, eye_deg=(0.0, 0.0), arm=None: (  # type: ignore[method-assign]
        moves.append(head_deg) if head_deg is not None else None, real(head_deg, eye_deg, arm))[1]
    for _ in range(200):
        st.step()
    moves_a = np.array(moves)
    assert len(moves_a) >= 200
    assert np.all(moves_a[:, 1] >= lo[1] - 1e-9), "neck pitch below its limit"  # -40 deg: rest
    assert np.all(moves_a[:, 1] <= hi[1] + 1e-9) and np.all(np.abs(moves_a[:, 0]) <= 45.0 + 1e-9)
    assert moves_a[:, 1].max() > -40.0 + 20.0  # it does babble: upwards from its limit
    ours = make_embodiment("icub", {}, "state", 0)
    ln2 = Learner(ours.model, ours.params, 0, ours.hover, BLOCK_HALF, names=ours.gaze_names)  # type: ignore[attr-defined]
    assert SaccadeStage(ln2, "head")._range is None  # our iCub's babbling is unchanged


def test_the_official_icub_touches_blocks_put_at_continuous_places_over_its_reachable_table() -> None:
    """Blocks at continuous random places over the table (as ``at: random_place``): the
    reachable region holds the distinct gaze cells the stacking curriculum's caregiver needs
    (touch 2, grasp 2, stack 2 reachable, point 2 unreachable; each a cell not used before),
    and a reach to the cell a block is seen in touches it."""
    from pschema.agent.observation import Action

    body = _official_body()
    x0, x1, y0, y1 = body.table  # type: ignore[attr-defined]
    rng = np.random.default_rng(7)
    cells: dict[bool, set] = {True: set(), False: set()}
    touched = tried = 0
    for _ in range(3000):
        loc = body.location_at(float(rng.uniform(x0, x1)), float(rng.uniform(y0, y1)))  # type: ignore[attr-defined]
        if loc is None:
            continue
        cells[loc.reachable].add(loc.label)
        if not loc.reachable or tried >= 30:
            continue
        body.reset(0)
        body.place("blue", loc)
        body.execute(Action.of("reach", x=loc.label[0], y=loc.label[1]))
        tried += 1
        touched += body.touching() == "blue"  # type: ignore[attr-defined]
    assert len(cells[True]) >= 6 and len(cells[False]) >= 2, {k: len(v) for k, v in cells.items()}
    assert tried == 30 and touched >= 27, f"touched {touched} of {tried}"



def _pointing_cells(ln, eye, rest) -> dict:
    """Gaze cells whose line of sight meets the table beyond the arm's reach but passes
    through it above the pointing height, each with the arm's rest as the babbled sample."""
    import math

    p = ln.p
    step, (a0, a1), (e0, e1) = float(p["gaze_step_deg"]), p["gaze_az_limits_deg"], p["gaze_el_limits_deg"]
    x0, x1, y0, y1 = ln.table
    out = {}
    for az in np.arange(a0, a1 + 1e-9, step):
        for el in np.arange(e0, e1 + 1e-9, step):
            cell = (round(float(az), 2), round(float(el), 2))
            o, d = ln.gaze_ray(np.array(cell), rest)
            if d[2] >= -1e-3:
                continue
            spot = o + (ln.block_half - o[2]) / d[2] * d
            over = spot + np.array([0.0, 0.0, ln.hover - ln.block_half])
            if not (x0 + 0.03 <= spot[0] <= x1 - 0.03 and y0 + 0.05 <= spot[1] <= y1 - 0.03) \
                    or np.linalg.norm(over - ln.shoulder) <= 0.97 * ln.reach_len:
                continue
            rel = o - ln.shoulder
            b = rel @ d
            disc = b * b - (rel @ rel - (0.97 * ln.reach_len) ** 2)
            if disc > 0 and (o + (-b + math.sqrt(disc)) * d)[2] >= ln.hover + 0.02:
                out[cell] = [np.array(ln.names.arm_rest)]
    return out


def test_the_official_icub_points_along_every_gaze_line_its_arm_reaches_into() -> None:
    """§4.2.3: a pointing reach goes as far as the arm allows along the gaze direction. The
    official arm's joint limits (elbow >= 15 deg, shoulder roll >= 0, shoulder axes not meeting
    at one point) let the hand get to the arm's length (0.97 of its links' offsets) only in a
    few directions: before, the IK to that point ended 2-57 mm short and the cell got no
    pointing reach (22 of 34 on seed 0); now the hand goes to the farthest point on the gaze
    line it reaches, and is seen in the cell."""
    from pschema.body.scene import BLOCK_HALF
    from pschema.body.smc import Learner

    body = _official_body()
    ln = Learner(body.model, body.params, 0, body.hover, BLOCK_HALF, names=body.gaze_names)  # type: ignore[attr-defined]
    ln.table = body.table  # type: ignore[attr-defined]
    eye, rest = body.smc.eye, body.smc.rest  # type: ignore[attr-defined]
    cells = _pointing_cells(ln, eye, rest)
    assert len(cells) >= 20
    reaches = {r.gaze: r for r in ln.link_reaches(eye, rest, cells)}
    assert all(not r.reachable for r in reaches.values())
    missing = sorted(set(cells) - set(reaches))
    assert len(missing) <= len(cells) // 10, missing
    for cell, r in reaches.items():
        o, d = ln.gaze_ray(np.array(cell), rest)
        off = (r.hand - o) - ((r.hand - o) @ d) * d
        assert np.linalg.norm(off) < 0.003, cell  # on the gaze line
        assert np.linalg.norm(r.hand - ln.shoulder) <= 0.97 * ln.reach_len + 0.003


@pytest.mark.parametrize("seed", [0, 8])
def test_the_official_icubs_arm_babbling_saturates_within_its_budgets(seed: int) -> None:
    """LCAS §2.2: each arm stage ends when little novel input is found — no new gaze cell in
    900 babbles (curricula/icub_official_stacking.yaml) — before its budget (the curriculum's;
    4500 and 6000 when this test was written, now set by their rule, docs/BODY.md "Babble budgets").
    Uniform over the official arm's wide joint ranges the hand is unseen in ~78 % of babbles
    and some cells are seen once in 10 000, so the map kept growing and a stage ran to its
    budget (seed 0's first stage, seed 8's second); ``gaze.arm_babble: around_seen`` babbles
    every other movement near the last one whose hand was seen."""
    from pschema.body.scene import BLOCK_HALF
    from pschema.body.smc import ArmStage, Learner, SaccadeStage

    body = _official_body()
    ln = Learner(body.model, body.params, seed, body.hover, BLOCK_HALF, names=body.gaze_names, agree=True)  # type: ignore[attr-defined]
    ln.table = body.table  # type: ignore[attr-defined]
    eye = SaccadeStage(ln, "eye")
    for _ in range(2000):
        eye.step()
    eye.finish()
    arm = ArmStage(ln, eye.map, np.array(ln.head_rest))
    stages = {s.name: s for s in load_curriculum(ROOT / "curricula/icub_official_stacking.yaml").stages}
    for name in ("reaching, elbow constrained", "reaching, elbow released"):
        end = stages[name].end
        joints, budget = [str(getattr(j, "value", j)) for j in stages[name].constraints.joints or []], end.max_steps
        window = end.saturation.map_growth.window  # type: ignore[union-attr]
        arm.lift(joints)
        growth: list[bool] = []
        while len(growth) < budget and (len(growth) < window or any(growth[-window:])):
            growth.append(any(e.kind == "field" for e in arm.step()))
        assert len(growth) < budget, f"{joints}: still growing after {budget} babbles ({len(arm.seen)} cells)"
        arm.finish()
    # the saturated arm links reaches the caregiver can place blocks at (seed 8: 18 after
    # gaze.reach_raised drops the cells where the hand cannot be raised a block's height)
    assert any(r.reachable for r in arm.reaches)


def test_the_official_icub_links_reaches_only_where_its_arm_can_carry_a_block_over_another() -> None:
    """``gaze.reach_raised`` (the official iCub): nearest its body the arm reaches the table
    with the elbow near its 106 deg limit and cannot raise the hand a block's height above it;
    before, those cells were reachable places, and a block carried to one was pushed against
    the other (the held block 2-3 cm off, not lifted: no stack). Now every reach within reach
    also raises; our iCub links every cell its hand reaches, as before."""
    from pschema.body.scene import BLOCK_HALF
    from pschema.body.smc import Learner

    body = _official_body()
    assert body.gaze_names.reach_raised  # type: ignore[attr-defined]
    ln = Learner(body.model, body.params, 0, body.hover, BLOCK_HALF, names=body.gaze_names)  # type: ignore[attr-defined]
    near = [r for r in body.smc.reaches if r.reachable]  # type: ignore[attr-defined]
    assert len(near) >= 15
    for r in near:
        _, err = ln.ik(r.q, r.hand + np.array([0.0, 0.0, 2 * BLOCK_HALF]))
        assert err <= 2e-3, (r.gaze, err)
    assert not make_embodiment("icub", {}, "state", 0).gaze_names.reach_raised  # type: ignore[attr-defined]
