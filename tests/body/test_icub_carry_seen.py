"""Carrying a block over another at continuous places, the iCub sees the hand (with the block it
holds, §5.6.1) in the lower block's gaze cell wherever some point over that block's top face is
seen there (``raised_reach: over_seen``, docs/ALGORITHMS.md; §4.2.1, §5.13, Fig. 5.44)."""

from __future__ import annotations

import numpy as np
import pytest

from pschema.agent.observation import Action, Observation
from pschema.body.registry import make_embodiment
from pschema.body.scene import BLOCK_HALF
from tests.carrying import carry_blue_to_red

#: (grasped block's place, lower block's place), drawn at random over the reachable table
#: (body probe, seed 0's body). The lower blocks of the first two lie near their cell's far edge:
#: straight over them, or within half a block's half-width of that, the held block is seen one
#: gaze cell further; further over the top face, towards the eye, it is seen in their cell.
NEAR_FAR_EDGE = [((0.0884, 0.1711), (0.2743, 0.1698)), ((-0.0844, 0.3037), (0.2193, 0.3871))]
#: an ordinary pair: straight over the lower block the held block is seen in its cell
ORDINARY = ((0.3004, 0.3645), (0.0495, 0.36))
#: the lower block ~1° from its cell's far edge: no point over its top face is seen in its cell
NO_POINT = ((-0.1566, 0.1692), (0.201, 0.3969))


@pytest.fixture(scope="module")
def icub():
    return make_embodiment("icub", {"depth": True}, "state", 0)


def _carry(e, pair):
    """Grasp blue at the first place, put red at the second, reach to red's cell holding blue;
    returns (blue's offset from red in the plane, the hand's cells seen, red's cell seen)."""
    lb, lr = (e.location_at(*xy) for xy in pair)
    assert lb is not None and lr is not None and lb.reachable and lr.reachable
    e.raised_reach, e.hand_when_holding = "over_seen", "with_object"
    carry_blue_to_red(e, lb, lr)
    a, b = e.physics.object_pos("blue"), e.physics.object_pos("red")
    visual = e.perceive().of_type("visual")
    hand = [(o.get("x"), o.get("y")) for o in visual if o.get("id") == "hand"]
    red = [(o.get("x"), o.get("y")) for o in visual if o.get("colour") == "red"]
    assert red == [lr.label]
    return (a - b)[:2], hand, lr.label


def _over_top_face(off) -> bool:
    return bool(np.all(np.abs(off) <= BLOCK_HALF - 0.004 + 1e-3))


@pytest.mark.parametrize("pair", [*NEAR_FAR_EDGE, ORDINARY])
def test_held_block_over_the_other_is_seen_in_its_cell(icub, pair):
    # what the robot sees confirms "over it": the hand (seen at the held block) in the lower
    # block's cell, the held block over its top face, and released it rests on it (§5.13)
    off, hand, cell = _carry(icub, pair)
    assert hand == [cell]
    assert _over_top_face(off), off
    icub.execute(Action.of("release"))
    assert Observation("stacked", top=1, bottom=2) in icub.perceive()


def test_near_far_edge_the_held_block_moves_off_straight_above(icub):
    # the places above are ones where a point within half a block's half-width of straight
    # above is not enough (the pre-issue-22f search): the held block lands further off
    for pair in NEAR_FAR_EDGE:
        off, _, _ = _carry(icub, pair)
        assert float(np.hypot(*off)) > BLOCK_HALF / 2, (pair, off)


def test_where_no_point_over_the_top_face_is_seen_in_the_cell_straight_over_it(icub):
    # the residual case (docs/ALGORITHMS.md): seen one cell further, straight over the block
    off, hand, cell = _carry(icub, NO_POINT)
    assert float(np.hypot(*off)) < 1e-3
    assert hand != [cell]
    icub.execute(Action.of("release"))
    assert Observation("stacked", top=1, bottom=2) in icub.perceive()
