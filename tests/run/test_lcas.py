"""Issue 22 part A: stages end as LCAS says (§2.2), bodies vary with the run seed, objects at
continuous places the robot reaches to."""

from __future__ import annotations

from pathlib import Path

import pytest

from pschema.body.registry import make_embodiment
from pschema.curriculum.models import Stage
from pschema.errors import UsageError
from pschema.run.api import execute, prepare
from pschema.run.loop import lcas_saturated

# ------------------------------------------------------------------------- the saturation rule


def test_saturated_after_window_steps_without_learning():
    assert not lcas_saturated([True, False, False], [None] * 3, 3)
    assert lcas_saturated([True, False, False, False], [None] * 4, 3)
    assert not lcas_saturated([False, False], [None] * 2, 3)  # fewer steps than the window
    assert not lcas_saturated([False, False, True], [None] * 3, 2)  # learnt in the window


def test_excitation_below_running_needs_every_window_step_below_the_mean_before_it():
    learnt = [False] * 5
    assert lcas_saturated(learnt, [1.0, 1.0, 0.5, 0.4, 0.3], 3, below_running=True)
    # one step of the window back up to the running level: not habituated
    assert not lcas_saturated(learnt, [1.0, 1.0, 0.5, 1.0, 0.3], 3, below_running=True)
    assert not lcas_saturated(learnt, [1.0, 1.0, 0.5, None, 0.3], 3, below_running=True)


def test_saturation_window_is_validated():
    Stage.model_validate({"name": "s", "end": {"saturation": {"window": 5}}})
    with pytest.raises(ValueError, match="excitation_below_running needs window"):
        Stage.model_validate({"name": "s", "end": {"saturation": {
            "no_new_schema_for": 3, "excitation_below_running": True}}})
    with pytest.raises(ValueError, match="window"):
        Stage.model_validate({"name": "s", "end": {"saturation": {"window": 0}}})


PLAY = """
id: lcas_play
robot: {scene: adept, perception: state, objects: [blue]}
stages:
  - include: stages/adept_initial_learning.yaml
  - name: touch
    constraints: {objects: [blue]}
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_unused, region: reachable}}
    end: {saturation: {window: 4}, max_steps: 60}
"""


def test_a_play_stage_ends_window_steps_after_its_last_learning(tmp_path: Path):
    (tmp_path / "c.yaml").write_text(PLAY)
    import shutil

    shutil.copytree(Path(__file__).resolve().parents[2] / "curricula" / "stages",
                    tmp_path / "stages")
    run = execute(prepare(tmp_path / "c.yaml"), tmp_path / "runs")
    row = run.rows[-1]
    assert row["end_reason"] == "saturation" and row["steps"] < 60
    from pschema.log import read_log

    learnt = [e.json()["step"] for e in read_log(run.run_dir / "log.mcap").entries
              if e.topic == "/agent/schemas" and e.json()["stage"] == "touch"
              and e.json()["kind"] in ("created", "generalised")]
    last_step = max(e.json()["step"] for e in read_log(run.run_dir / "log.mcap").entries
                    if e.topic == "/agent/action" and e.json()["stage"] == "touch")
    assert learnt and last_step - max(learnt) == 4


# ------------------------------------------------------------------------- bodies vary


BODY = """
id: lcas_body
robot: {scene: icub, perception: state, params: PARAMS, objects: [blue]}
stages:
  - name: eyes
    mode: babble
    babble: {map: eye}
    constraints: {joints: [eyes]}
    end: {saturation: {map_growth: {window: 40, fields_below: 2}}, max_steps: 400}
"""


def _eye_fields(tmp_path: Path, seed: int, params: str) -> list[list[float]]:
    d = tmp_path / f"{seed}-{abs(hash(params))}"
    d.mkdir()
    (d / "c.yaml").write_text(BODY.replace("PARAMS", params))
    run = execute(prepare(d / "c.yaml", seed=seed), d / "runs")
    from pschema.log import read_log

    return [e.json()["sensor"] for e in read_log(run.run_dir / "log.mcap").entries
            if e.topic == "/smc/map" and e.json()["kind"] == "field"]


def test_babbling_draws_from_the_run_seed_unless_smc_seed_pins_it(tmp_path: Path):
    a, b = _eye_fields(tmp_path, 0, "{}"), _eye_fields(tmp_path, 1, "{}")
    assert a and b and a != b  # each run seed its own body
    p0, p1 = _eye_fields(tmp_path, 0, "{smc_seed: 5}"), _eye_fields(tmp_path, 1, "{smc_seed: 5}")
    assert p0 == p1 and p0 != a  # pinned: every run babbles the same body


# ------------------------------------------------------------------------- places and reaches


def test_random_place_is_continuous_in_the_region_and_a_new_gaze_cell_each_time(icub, care):
    care = care(icub)
    spots = {loc.xyz for loc in icub.locations("any")}
    got = [care._choose("random_place", "reachable", "blue") for _ in range(6)]
    assert all(loc is not None and loc.reachable for loc in got)
    assert not any(loc.xyz in spots for loc in got)  # not surveyed reach spots
    assert len({loc.label for loc in got}) == 6  # a location not used before
    far = care._choose("random_place", "unreachable", "blue")
    assert far is not None and not far.reachable
    # a far place is one the robot can point at: a pointing reach for its cell
    assert tuple(far.label) in {r.gaze for r in icub._reach.values() if not r.reachable}
    # the reachable ones lie in the work area: a learnt reach for their gaze cell
    cells = {r.gaze for r in icub._reach.values() if r.reachable}
    assert all(tuple(loc.label) in cells for loc in got)


def test_random_place_on_a_body_without_continuous_places_is_a_clear_error(care):
    adept = make_embodiment("adept", {}, "state", 0)
    try:
        with pytest.raises(UsageError, match="no continuous places"):
            care(adept)._choose("random_place", "reachable", "blue")
    finally:
        adept.close()


def _offset_place(body):
    """A reachable spot moved 36 mm (more than the hand's radius + half a block: the hand at
    the spot does not touch it), still seen in the same gaze cell."""
    from pschema.body.protocol import Location

    for loc in body.locations("reachable"):
        for dx, dy in ((0.036, 0), (-0.036, 0), (0, 0.036), (0, -0.036)):
            moved = body.location_at(loc.xyz[0] + dx, loc.xyz[1] + dy)
            if moved is not None and moved.label == loc.label and moved.reachable:
                return loc, Location("moved", moved.xyz, moved.label, True)
    raise AssertionError("no spot can be moved 36 mm within its cell")


def test_the_robot_reaches_the_block_it_sees_not_its_cell_centre(icub):
    spot, moved = _offset_place(icub)
    from pschema.agent import Action

    reach = Action.of("reach", x=spot.label[0], y=spot.label[1])
    results = {}
    for seen in (True, False):
        icub.params["reach_seen"] = seen
        icub.reset(0)
        icub.place("blue", moved)
        icub.execute(reach)
        results[seen] = icub.touching()
        hand = [o for o in icub.perceive().observations if o.get("id") == "hand"]
        if seen:  # the hand is seen in the block's cell, as the touching schema predicts
            assert [(o.get("x"), o.get("y")) for o in hand] == [tuple(spot.label)]
    icub.params["reach_seen"] = True
    assert results[True] == "blue"
    assert results[False] is None  # the learnt cell centre misses a block 36 mm away
