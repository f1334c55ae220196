"""Rendered perception (camera images, colour blobs) equals state perception (projection) where
the progressions look: a finger touching a block, a hand carrying a block over another (issue 30).
"""

from __future__ import annotations

import pytest

from pschema.agent.observation import Action
from pschema.body.registry import make_embodiment

pytestmark = pytest.mark.rendered


def _pair(robot: str, params: dict, seed: int):
    return (make_embodiment(robot, dict(params), "state", seed),
            make_embodiment(robot, dict(params), "rendered", seed))


@pytest.mark.parametrize("seed", [0, 3])
def test_a_block_the_finger_touches_is_seen_in_the_same_field_rendered_and_state(seed):
    # The finger marker hid the top of the block it touched, moving the block's blob ~0.6 px:
    # at 8 of the 52 spots the block was seen in the neighbouring field (seed 100 of the Adept
    # progression then learnt no pointing schema), and at 2 the spot was on a field's edge
    state, rendered = _pair("adept", {"objects": ["blue"]}, seed)
    for body in (state, rendered):  # initial learning: every configuration makes its field
        body.reset(seed)
        for c in body.configs:
            body.execute(c.action)
            body.perceive()
    aside = next(c.action for c in state.configs if c.pointing)  # raised, clear of every spot
    differ = []
    for loc in state.locations("reachable"):
        seen = []
        for body in (state, rendered):
            body.execute(aside)
            body.place("blue", loc)
            body.execute(body.field_config[loc.label])
            seen.append(body.perceive())
        if seen[0] != seen[1]:
            differ.append((loc.name, seen[0], seen[1]))
        # and the block is seen where the finger touching it is (the touching schema, Fig. 5.3)
        fields = {o.get("field") for o in seen[1] if o.type == "visual"}
        assert len(fields) == 1, (loc.name, seen[1])
    assert differ == []


def test_the_hand_carrying_a_block_is_seen_at_the_reach_it_made_rendered_and_state():
    # Carrying a block, the raised reach went to the first point of its gaze cell along the
    # line of sight: on the cell's edge, where the rendered hand blob was seen in the next cell
    # (the iCub then never saw itself over the lower block and formed no stack)
    params = {"objects": ["blue", "red"], "depth": True, "forget_after": 0.0}
    state, rendered = _pair("icub", params, 0)
    near = state.locations("reachable")
    pick = near[0]
    reaches = [a for a in state.actions() if a.name == "reach"]
    targets = [a for a in reaches if state._reach[a].reachable]
    differ, off = [], []
    for target in targets:
        seen = []
        for body in (state, rendered):
            body.reset(0)
            body.place("blue", pick)
            body.execute(Action.of("reach", x=pick.label[0], y=pick.label[1]))
            body.execute(Action.of("grasp"))
            assert body.held() == "blue"
            body.execute(target)
            seen.append(body.perceive())
        if seen[0] != seen[1]:
            differ.append((target, seen[0], seen[1]))
        hand = [o for o in seen[1] if o.type == "visual" and o.get("id") == "hand"]
        if not hand or (hand[0].get("x"), hand[0].get("y")) != (dict(target.params)["x"], dict(target.params)["y"]):
            off.append((target, hand))
    assert differ == []
    assert off == []


def test_without_depth_only_the_left_eye_is_rendered_and_perception_is_the_same():
    # the right eye serves the stereo ``reachable`` flag only: without depth nothing reads it,
    # so rendered perception renders one eye a step (issue 30), and sees what it saw with two
    from pschema.body import gaze

    body = make_embodiment("icub", {"depth": False, "objects": ["blue", "red"]}, "rendered", 0)
    locs = body.locations("reachable")
    body.place("blue", locs[0])
    body.place("red", locs[len(locs) // 2])
    rendered_eyes = []
    real = gaze.layered_blobs

    def counting(renderer, cam, data, blocks, markers):
        rendered_eyes.append(cam.name)
        return real(renderer, cam, data, blocks, markers)

    gaze.layered_blobs = counting
    try:
        got = []
        for a in body.actions()[:6]:
            body.execute(a)
            got.append(body.perceive())
            both = body.stereo, body.eyes
            body.stereo = True  # as before: every eye rendered, the flag left off the objects
            pixels = body._pixels()
            body.stereo = both[0]
            assert len(pixels) == 2
    finally:
        gaze.layered_blobs = real
    assert set(rendered_eyes) == {body.eyes[0].name, body.eyes[1].name}
    # perceive itself: the left eye only
    rendered_eyes.clear()
    gaze.layered_blobs = counting
    try:
        body.perceive()
    finally:
        gaze.layered_blobs = real
    assert rendered_eyes == [body.eyes[0].name]
    state = make_embodiment("icub", {"depth": False, "objects": ["blue", "red"]}, "state", 0)
    state.place("blue", locs[0])
    state.place("red", locs[len(locs) // 2])
    want = []
    for a in state.actions()[:6]:
        state.execute(a)
        want.append(state.perceive())
    assert [w.sorted() for w in got] == [w.sorted() for w in want]
