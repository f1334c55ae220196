"""The simplified iCub in MuJoCo: SMC reaches, grasp/stack, stereo reachability, memory (§4.2, §5.1.2)."""

from __future__ import annotations

import numpy as np
import pytest

from pschema.agent.observation import GONE, Action, Observation
from pschema.body.registry import make_embodiment


@pytest.fixture(scope="module")
def icubs():
    return {m: make_embodiment("icub", {"depth": True}, m, 0) for m in ("state", "rendered")}


def _reach(loc):
    return Action.of("reach", x=loc.label[0], y=loc.label[1])


def test_initial_repertoire_is_47_reaches_and_press_grasp_release(icubs):
    acts = icubs["state"].actions()
    assert len(acts) == 50  # Table 5.4: 50 schemas from 50 actions
    assert sum(a.name == "reach" for a in acts) == 47
    assert acts[-3:] == [Action.of("press"), Action.of("grasp"), Action.of("release")]
    e = icubs["state"]
    assert len(e.locations("reachable")) >= 6 and len(e.locations("unreachable")) >= 6


@pytest.mark.parametrize("mode", ["state", "rendered"])
def test_icub_grasps_lifts_and_stacks_one_block_on_another(icubs, mode):
    e = icubs[mode]
    e.reset(0)
    near = e.locations("reachable")
    e.place("blue", near[2])
    e.place("red", near[5])
    e.execute(_reach(near[2]))
    ws = e.perceive()
    assert Observation("touch", id=1) in ws
    hand = next(o for o in ws.of_type("visual") if o.get("id") == "hand")
    blue = next(o for o in ws.of_type("visual") if o.get("id") == 1)
    assert (hand.get("x"), hand.get("y")) == (blue.get("x"), blue.get("y")) == near[2].label
    e.execute(Action.of("grasp"))
    assert Observation("holding", id=1) in e.perceive() and e.held() == "blue"
    e.execute(_reach(near[5]))
    assert e.physics.object_pos("blue")[2] > 0.06  # lifted clear of the red block
    e.execute(Action.of("release"))
    ws = e.perceive()
    assert Observation("stacked", top=1, bottom=2) in ws
    assert e.held() is None


def test_grasp_on_nothing_is_felt_as_touching_the_hand(icubs):
    e = icubs["state"]
    e.reset(0)
    e.execute(Action.of("grasp"))
    assert Observation("touch", id="hand") in e.perceive()


def test_reaching_beyond_reach_points_along_the_gaze(icubs):
    e = icubs["rendered"]
    e.reset(0)
    far = e.locations("unreachable")[1]
    e.place("green", far)
    e.execute(_reach(far))
    ws = e.perceive()
    assert Observation("visual", id=3, colour="green", x=far.label[0], y=far.label[1], reachable=False) in ws
    assert Observation("visual", id="hand", colour="yellow", x=far.label[0], y=far.label[1]) in ws
    assert not ws.of_type("touch") and e.pointed_at() == "green"


def test_rendered_and_state_perception_agree(icubs):
    import numpy as np

    rng = np.random.default_rng(3)
    locs = icubs["state"].locations("any")
    acts = icubs["state"].actions()
    for _ in range(5):
        picks = rng.choice(len(locs), 3, replace=False)
        a = acts[int(rng.integers(len(acts)))]
        got = []
        for e in icubs.values():
            e.reset(0)
            for name, i in zip(["blue", "red", "green"], picks, strict=False):
                e.place(name, locs[int(i)])
            got.append(e.perceive())
            e.execute(a)
            got.append(e.perceive())
        assert got[0] == got[2] and got[1] == got[3]
        assert len([o for o in got[0].of_type("visual") if o.get("id") != "hand"]) == 3


def test_removed_object_is_remembered_then_reported_gone(icubs):
    e = icubs["state"]
    e.reset(0)
    e.place("red", e.locations("reachable")[0])
    seen = next(o for o in e.perceive().of_type("visual") if o.get("id") == 2)
    e.remove("red")
    assert seen in e.perceive()  # short-term memory
    e.physics.settle(max_steps=1)
    e.data.time += 1.5
    ws = e.perceive()
    assert Observation(GONE, of="visual", id=2) in ws
    assert not e.perceive().of_type(GONE)


def _carry_to(e, lb, lr, raised: str):
    """Grasp blue at ``lb``, put red at ``lr``, reach to red's gaze cell carrying blue."""
    e.reset(0)
    e.raised_reach = raised
    e.place("blue", lb)
    e.execute(_reach(lb))
    e.execute(Action.of("grasp"))
    assert e.held() == "blue"
    e.place("red", lr)
    e.execute(_reach(lr))
    a, b = e.physics.object_pos("blue"), e.physics.object_pos("red")
    return float(np.hypot(a[0] - b[0], a[1] - b[1])), e._gaze_of_point(e._hand())


def _places_gaze_cell_leaves_off(e):
    """(lower place, place reached to, the hand's cell) at continuous random places where
    raising the hand inside the gaze cell (``gaze_cell``) leaves the held block over 3 cm off
    the other (elsewhere the cell's point is over the block: the switches agree)."""
    rng = np.random.default_rng(0)
    x0, x1, y0, y1 = e.table
    lb = next(loc for loc in e.locations("reachable"))
    for _ in range(400):
        lr = e.location_at(float(rng.uniform(x0, x1)), float(rng.uniform(y0, y1)))
        if lr is None or not lr.reachable or lr.label == lb.label or np.hypot(
                lr.xyz[0] - lb.xyz[0], lr.xyz[1] - lb.xyz[1]) < 0.08:
            continue
        off_cell, hand_cell = _carry_to(e, lb, lr, "gaze_cell")
        if off_cell > 0.03:
            yield lb, lr, hand_cell


def test_carrying_a_block_over_another_raised_reach_switch(icubs):
    # continuous places where raising the hand inside the gaze cell leaves the held block
    # 2-5 cm towards the eye (the eyes look down obliquely): over_block brings it over the
    # block seen there, gaze_cell (ours) keeps the hand in the cell, off the block

    from pschema.body.gaze import OVER_TOLERANCE

    e = icubs["state"]
    found = 0
    for lb, lr, hand_cell in _places_gaze_cell_leaves_off(e):
        assert hand_cell == lr.label  # gaze_cell: the hand stays in the cell reached to
        over, _ = _carry_to(e, lb, lr, "over_block")
        assert over <= OVER_TOLERANCE + 0.003, (lr, over)
        e.execute(Action.of("release"))
        assert Observation("stacked", top=1, bottom=2) in e.perceive()
        found += 1
        if found == 2:
            break
    e.raised_reach = "over_seen"  # the default again (the fixture is shared)
    assert found == 2, "no place where the two switches differ"


def test_carrying_over_seen_puts_the_held_block_over_the_other_where_the_hand_is_seen(icubs):
    # ours (over_seen + with_object, §5.6.1 "the hand and object in the same location", §5.13
    # "holds the first object over the second"): at the places where the hand's point in the
    # cell leaves the held block off the other, the held block goes over its top face, and the
    # hand — perceived with the block it holds — is seen in the lower block's cell, as in Fig. 5.44
    from pschema.body.scene import BLOCK_HALF

    e = icubs["state"]
    found = 0
    for lb, lr, _ in _places_gaze_cell_leaves_off(e):
        e.hand_when_holding = "own_blob"
        over, _ = _carry_to(e, lb, lr, "over_seen")
        assert over <= np.hypot(BLOCK_HALF, BLOCK_HALF) - 0.004, (lr, over)  # over its top face
        if e._gaze_of_point(e.physics.object_pos("blue")) != lr.label:
            continue  # every point over the other is seen in the next cell here
        e.hand_when_holding = "with_object"
        seen = [o for o in e.perceive().of_type("visual") if o.get("id") == "hand"]
        assert [(o.get("x"), o.get("y")) for o in seen] == [lr.label]
        e.execute(Action.of("release"))
        assert Observation("stacked", top=1, bottom=2) in e.perceive()
        found += 1
        if found == 2:
            break
    e.raised_reach, e.hand_when_holding = "over_seen", "with_object"  # the defaults again
    assert found == 2, "no place where the switches differ"
