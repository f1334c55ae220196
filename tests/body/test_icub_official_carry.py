"""Carrying a block over another on the official iCub (scenes/icub_official; issue 23): holding,
the hand and the block it holds are perceived in the gaze field of the reach the arm made
(``perception.gaze.held_seen_at: reach_field``, §4.2.2, Fig. 5.44), so reaching to the lower
block's cell the robot sees them there — over continuous place pairs of its whole reachable
table, where its eyes (0.29 m over the table) see the raised block up to ~5° further along the
line of sight, in another cell or out of view (docs/BODY.md "icub_official")."""

from __future__ import annotations

import numpy as np
import pytest

from pschema.agent.observation import Action
from pschema.body.registry import make_embodiment
from pschema.body.scene import BLOCK_HALF
from tests.carrying import carry_blue_to_red


@pytest.fixture(scope="module")
def official():
    return make_embodiment("icub_official", {"depth": True, "smc_seed": 0}, "state", 0)


def _pairs(body, n: int, seed: int = 7) -> list:
    """``n`` (grasped block's place, lower block's place) drawn uniformly over the table, both
    reachable and in different cells (the caregiver's ``random_place``, Exp. 12)."""
    rng = np.random.default_rng(seed)
    x0, x1, y0, y1 = body.table
    out: list = []
    while len(out) < n:
        a, b = (body.location_at(rng.uniform(x0, x1), rng.uniform(y0, y1)) for _ in range(2))
        if a and b and a.reachable and b.reachable and a.label != b.label and \
                np.hypot(a.xyz[0] - b.xyz[0], a.xyz[1] - b.xyz[1]) > 3 * BLOCK_HALF:
            out.append((a, b))
    return out


def _carry(body, pair):
    """Grasp blue at the first place, put red at the second, reach to red's cell holding blue;
    returns (blue's cells seen, the hand's cells seen, blue's offset from red in the plane)."""
    carry_blue_to_red(body, *pair)
    visual = body.perceive().of_type("visual")
    cells = lambda who: [(o.get("x"), o.get("y")) for o in visual if who(o)]  # noqa: E731
    off = (body.physics.object_pos("blue") - body.physics.object_pos("red"))[:2]
    return cells(lambda o: o.get("colour") == "blue"), cells(lambda o: o.get("id") == "hand"), off


def test_the_held_block_carried_to_the_lower_blocks_cell_is_seen_there_and_stacks(official):
    # §5.13: "when the robot holds the first object over the second we say 'drop'"; Fig. 5.44:
    # the held object and the hand at the lower object's gaze — what the robot perceives
    # confirms the reach, and released over its top face the block rests on the other
    assert official.gaze_spec.held_seen_at == "reach_field"
    for pair in _pairs(official, 16):
        blue, hand, off = _carry(official, pair)
        assert blue == [pair[1].label] and hand == [pair[1].label], (pair, blue, hand)
        assert bool(np.all(np.abs(off) <= BLOCK_HALF - 0.004 + 1e-3)), (pair, off)
        official.execute(Action.of("release"))
        stacked = official.perceive().of_type("stacked")
        assert [(o.get("top"), o.get("bottom")) for o in stacked] == [(1, 2)], pair


def test_seen_by_the_eye_the_held_block_is_in_another_cell_at_some_place_pairs(official):
    # the other reading (``held_seen_at: eye``): the eyes see the raised block one cell further
    # or not at all where the lower block lies near its cell's far edge — the carry parallax
    try:
        official.gaze_spec = official.gaze_spec.model_copy(update={"held_seen_at": "eye"})
        elsewhere = [pair for pair in _pairs(official, 16) if _carry(official, pair)[0] != [pair[1].label]]
    finally:
        official.gaze_spec = official.gaze_spec.model_copy(update={"held_seen_at": "reach_field"})
    assert elsewhere
