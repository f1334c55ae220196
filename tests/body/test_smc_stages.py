"""The iCub's stepwise sensorimotor learners (pschema.body.smc, issue: babbling as stages)."""

from __future__ import annotations

import numpy as np
import pytest

from pschema.body import smc
from pschema.body.camera import Renderer
from pschema.body.registry import make_embodiment
from pschema.body.scene import BLOCK_HALF


@pytest.fixture(scope="module")
def icub():
    return make_embodiment("icub", {}, "state", 0)


def _learner(body, seed=0, rendered=False):
    r = Renderer(body.model, 160, 120) if rendered else None
    ln = smc.Learner(body.model, body.params, seed, body.hover, BLOCK_HALF, renderer=r,
                     stimulus="red" if rendered else None)
    ln.table = body.table
    return ln


def _saccade_error(ln, fm, n=60, seed=5):
    """Mean distance (px) from the fovea of a stimulus after a saccade made with the map."""
    rng = np.random.default_rng(seed)
    errs = []
    for _ in range(n):
        p = rng.uniform((20, 15), (140, 105))
        ln.pose()
        o, d = ln.cam.ray(ln.d, p)
        x = o + (BLOCK_HALF - o[2]) / d[2] * d if d[2] < 0 else o + 1.5 * d
        ln.pose(eye_deg=tuple(fm.lookup(p)))
        errs.append(float(np.linalg.norm(ln.cam.project(ln.d, x)[0] - ln.centre)))
    ln.pose()
    return float(np.mean(errs))


def test_eye_babbling_learns_saccades_that_fixate_and_correction_on_error_improves_them(icub):
    ln = _learner(icub)
    st = smc.SaccadeStage(ln, "eye")
    grew = [len(st.step()) for _ in range(900)]
    assert sum(grew) == len(st.map) > 100  # each event is one new field
    before = _saccade_error(ln, st.map)
    events = st.finish()
    after = _saccade_error(ln, st.map)
    assert events and all(e.kind == "corrected" for e in events)
    assert after < before and after < 2.0  # lands within 2 px of the fovea


def test_elbow_constraint_holds_the_elbow_and_lifting_it_grows_the_reach_map(icub):
    ln = _learner(icub)
    eye = ln.learn_saccades("eye", 900, (45.0, 38.0))
    arm = smc.ArmStage(ln, eye, np.array(smc.Learner.HEAD_REST_DEG))
    arm.constrain(True)
    for _ in range(800):
        arm.step()
    held = {round(float(q[2]), 6) for qs in arm.seen.values() for q in qs}
    assert held == {round(float(arm.held[2]), 6)}
    constrained = len(arm.seen)
    arm.constrain(False)
    for _ in range(1500):
        arm.step()
    assert len(arm.seen) > constrained
    links = arm.finish()
    assert links and len(links) == len(arm.reaches) <= len(arm.seen)
    for r in arm.reaches:  # each link reaches: the hand is seen in the linked gaze cell
        hand = ln.hand_at(r.q)
        g = ln.gaze_of(eye, np.array(smc.Learner.HEAD_REST_DEG), hand)
        step = float(icub.params["gaze_step_deg"])
        assert smc.quantise(g, step, icub.params["gaze_az_limits_deg"],
                            icub.params["gaze_el_limits_deg"]) == r.gaze


def test_learn_is_the_stepwise_stages_run_on_fixed_budgets(icub):
    smc._CACHE.clear()
    got = smc.learn(icub.model, icub.params, 3, icub.hover, BLOCK_HALF, icub.table)
    ln = _learner(icub, seed=3)
    eye = smc.SaccadeStage(ln, "eye")
    for _ in range(900):
        eye.step()
    eye.finish()
    head = smc.SaccadeStage(ln, "head")
    for _ in range(300):
        head.step()
    head.finish()
    arm = smc.ArmStage(ln, eye.map, got.rest)
    for _ in range(int(icub.params["babble_samples"])):
        arm.step()
    arm.finish()
    assert np.array_equal(np.array(got.eye.outputs), np.array(eye.map.outputs))
    assert [r.gaze for r in got.reaches] == [r.gaze for r in arm.reaches]


def test_rendered_babbling_finds_stimulus_and_hand_where_state_projects_them(icub):
    state, rendered = _learner(icub), _learner(icub, rendered=True)
    rng = np.random.default_rng(1)
    seen = 0
    for _ in range(40):
        m = rng.uniform(-1, 1, 2) * np.array((40.0, 30.0))
        for ln in (state, rendered):
            ln.pose(eye_deg=tuple(m))
        x = state.fovea_point()
        for ln in (state, rendered):
            ln.pose()
        a, b = state.sense_point(x), rendered.sense_point(x)
        if a is not None and b is not None:
            seen += 1
            assert np.linalg.norm(a - b) < 1.5
    assert seen > 20
    hands = 0
    for _ in range(60):
        q = rng.uniform(state.arm_lo, state.arm_hi)
        h = state.hand_at(q)
        rendered.hand_at(q)
        a, b = state.sense_hand(h), rendered.sense_hand(h)
        if a is not None and b is not None:
            hands += 1
            assert np.linalg.norm(a - b) < 1.5
    assert hands > 5


def test_learnt_maps_round_trip_through_json(icub):
    got = icub.smc
    back = smc.SMC.from_json(got.to_json())
    p = np.array([70.0, 50.0])
    assert np.allclose(back.eye.lookup(p), got.eye.lookup(p))
    assert [(r.gaze, r.reachable) for r in back.reaches] == [(r.gaze, r.reachable) for r in got.reaches]
    assert all(np.array_equal(a.q, b.q) for a, b in zip(back.reaches, got.reaches, strict=True))
