"""The caregiver's visible arm (pschema.body.other, docs/OBSERVING.md) really touches, grasps,
pushes and moves blocks; state and rendered perception report the same."""

from __future__ import annotations

import numpy as np
import pytest

from pschema.body.registry import make_embodiment

pytestmark = pytest.mark.rendered


@pytest.fixture(scope="module")
def bodies():
    return {m: make_embodiment("icub", {}, m, 0) for m in ("state", "rendered")}


def _scene(body):
    for n in body.present_objects():
        body.remove(n)
    locs = body.locations("reachable")
    body.place("red", locs[3])
    body.place("blue", locs[8])
    return locs


def _seen(body):
    return sorted(str(o) for o in body.perceive().observations)


@pytest.mark.parametrize("act,felt", [
    ("touch", ["touch(by=other, id=2)"]),
    ("grasp", ["holding(by=other, id=2)", "touch(by=other, id=2)"]),
])
def test_the_hand_on_a_block_is_perceived_alike_in_both_modes(bodies, act, felt):
    got = {}
    for mode, body in bodies.items():
        _scene(body)
        body.other_agent_act(act, "red")
        got[mode] = _seen(body)
        body.other_agent_act("withdraw", "red")
    assert got["state"] == got["rendered"]
    for f in felt:
        assert f in got["state"]
    assert any(o.startswith("visual(id=other_hand") for o in got["state"])


def test_the_arm_is_seen_by_the_robots_eye_only_when_it_acts(bodies):
    body = bodies["rendered"]
    _scene(body)
    idle = body.camera_images()["left_eye"].astype(int)
    body.other_agent_act("touch", "red")
    acting = body.camera_images()["left_eye"].astype(int)
    body.other_agent_act("withdraw", "red")
    after = body.camera_images()["left_eye"].astype(int)
    assert (np.abs(acting - idle).sum(axis=2) > 30).sum() > 30  # arm, fingers and palm
    assert np.array_equal(after, idle)


def test_a_push_slides_the_block_towards_the_robot_by_contact(bodies):
    body = bodies["state"]
    _scene(body)
    p0 = body.physics.object_pos("red").copy()
    body.other_agent_act("push", "red")
    d = body.physics.object_pos("red") - p0
    assert d[1] < -0.04 and abs(d[0]) < 0.01
    assert abs(body.physics.object_pos("red")[2] - p0[2]) < 0.005  # still on the table


def test_a_move_carries_the_block_to_another_place(bodies):
    body = bodies["state"]
    locs = _scene(body)
    body.other_agent_act("move", "blue", to=locs[5].xyz)
    assert np.allclose(body.physics.object_pos("blue")[:2], locs[5].xyz[:2], atol=0.005)
    assert not any("by=other" in o for o in _seen(body))  # the hand withdrew
