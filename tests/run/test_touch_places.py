"""Issue 23: where the iCub's caregiver puts a block in the touch stage.

Touching did not generalise within the touch stage on some seeds because of where red was put:
against the hand that had just touched blue (felt before the robot acted: official iCub seed
107), or where an eye sees it cut by the image border, the hand over it out of the image (seeds
102, 108). And the thesis's experimenter moves the touched object "into two or three further
positions" (§5.4.1): ``--ablate touch_two_further`` moves the touch stage's red once more
after it is touched.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pschema.agent import Action
from pschema.body.protocol import Location
from pschema.body.scene import BLOCK_HALF

ROOT = Path(__file__).resolve().parents[2]


def _hand_over_a_spot(body) -> np.ndarray:
    """Reach to the first reachable spot with nothing there: the hand hovers over the table."""
    body.reset(0)
    spot = body.locations("reachable")[0]
    body.execute(Action.of("reach", x=spot.label[0], y=spot.label[1]))
    return body.data.geom_xpos[body.hand_geom].copy()


def _beside_the_hand(body, hand: np.ndarray, felt: bool) -> Location:
    """A place next to the hand that the old test (the hand overlapping the block) allowed:
    against the hand (``felt``) or a little further off."""
    for d in (np.arange(0.024, 0.034, 0.001) if felt else np.arange(0.045, 0.08, 0.005)):
        for sx, sy in ((1, 1), (-1, 1), (1, -1), (-1, -1)):
            loc = body.location_at(float(hand[0] + sx * d), float(hand[1] + sy * d))
            if loc is not None and body.place_problem("blue", loc) is None \
                    and body.felt_at("blue", loc) == felt:
                return loc
    raise AssertionError(f"no place beside the hand with felt={felt}")


def test_felt_at_is_the_touch_sensor_on_the_block_put_there(icub):
    hand = _hand_over_a_spot(icub)
    against = _beside_the_hand(icub, hand, felt=True)
    off = _beside_the_hand(icub, hand, felt=False)
    icub.place("blue", against)  # allowed: the hand is not where the block goes
    assert icub.touching() == "blue"  # but the robot feels it, without having acted
    icub.remove("blue")
    icub.place("blue", off)
    assert icub.touching() is None
    icub.remove("blue")


def test_the_caregiver_puts_no_block_against_the_robots_hand(icub, care, monkeypatch):
    hand = _hand_over_a_spot(icub)
    against = _beside_the_hand(icub, hand, felt=True)
    off = _beside_the_hand(icub, hand, felt=False)
    offered = iter([against, off])
    monkeypatch.setattr(icub, "location_at", lambda x, y: next(offered))
    got = care(icub)._choose("random_place", "reachable", "blue")
    assert got is off  # the draw against the hand is skipped, as one on another block is


def _cut_by_the_border(body) -> list[tuple[float, float]]:
    """Table points whose block the caregiver could be offered by its centre alone (in a
    reach's gaze cell by a blob's tolerance) although an eye sees it cut by the image border."""
    x0, x1, y0, y1 = body.table
    out = []
    body.params["place_seen_whole"] = False
    try:
        for x in np.arange(x0 + BLOCK_HALF, x1 - BLOCK_HALF, 0.01):
            for y in np.arange(y0 + BLOCK_HALF, y1 - BLOCK_HALF, 0.01):
                loc = body.location_at(float(x), float(y))
                if loc is not None and not body._seen_whole(loc.xyz):
                    out.append((float(x), float(y)))
    finally:
        body.params["place_seen_whole"] = True
    return out


def test_a_block_the_eyes_see_cut_by_the_image_border_is_not_a_place(icub):
    icub.reset(0)
    cut = _cut_by_the_border(icub)
    assert cut, "the body has no such places: the test says nothing"
    assert all(icub.location_at(x, y) is None for x, y in cut)
    # the rest of the work area is still offered
    assert icub.location_at(*icub.locations("reachable")[0].xyz[:2]) is not None


def test_official_icub_seed_2_generalises_touching_in_the_touch_stage_with_two_further_positions(tmp_path):
    """Seed 2 of the official iCub misses with one further position (touching generalises in the
    pointing stage): red lies at its gaze cell's far edge, so the hand over it is seen one cell
    further and red's touching schema cannot generalise with blue's. Moved once more when
    touched (``--ablate touch_two_further``, §5.4.1 "two or three further positions"), red's
    next place gives a third example, and touching generalises in the stage, which still ends
    on saturation."""
    from pschema.report import tables
    from pschema.report.checks import Run
    from pschema.run.api import execute, prepare

    def run_seed_2(ablations):
        res = execute(prepare(ROOT / "curricula/icub_official_stacking.yaml", seed=2,
                              perception="state", ablations=ablations),
                      tmp_path / ("_".join(ablations) or "own"))
        return Run(res.run_dir)

    run = run_seed_2(["touch_two_further"])
    assert tables.stage_facts(run)["gen_step"]["learning to touch"] is not None
    touch = next(r for r in run.summary["stages"] if r["stage"] == "learning to touch")
    assert touch["end_reason"] == "saturation"  # the stage still ends on saturation
    acts = [m for m in run.messages("/caregiver/event") if m["stage"] == "learning to touch"]
    # blue placed, removed; red placed, then moved once when touched (§5.4.1)
    assert [a["response"] for a in acts] == ["place", "remove", "place", "move"]
    # the curriculum's own reading (blue, then red): the miss this test is about
    assert tables.stage_facts(run_seed_2([]))["gen_step"]["learning to touch"] is None
