"""The Adept arm in MuJoCo: joint grid, visual fields, touching and pointing (§4.1, §5.1.1, §5.3.1)."""

from __future__ import annotations

import pytest

from pschema.agent.observation import Action, Observation
from pschema.body.protocol import Location
from pschema.errors import EmbodimentError


def _finger_field(ws):
    return next(o.get("field") for o in ws.of_type("visual") if o.get("id") == "finger")


def test_initial_learning_gives_111_configurations_and_22_pointing_fields(adept_rendered):
    e = adept_rendered
    e.reset(0)
    near, far = set(), set()
    for a in e.actions():
        e.execute(a)
        (far if e.config.pointing else near).add(_finger_field(e.perceive()))
    assert len(e.actions()) == 111  # Table 5.3: 111 schemas from 111 actions
    assert len(far) == 22 and not (far & near)  # Table 5.3: 22 specific pointing schemas
    assert len(near) >= 40


def test_the_finger_reaches_each_grid_configuration(adept_state):
    e = adept_state
    e.reset(0)
    for a in e.actions():
        e.execute(a)
        got = e.data.qpos[e.qadr]
        assert got == pytest.approx(e._by_action[a].joints, abs=1e-9)
        assert e.camera.project(e.data, e.data.geom_xpos[e.effector_geom])[0] == pytest.approx(e.effector_uv[a], abs=1e-6)


def _learn(e):
    e.reset(0)
    for a in e.actions():
        e.execute(a)
        e.perceive()


@pytest.mark.parametrize("mode", ["state", "rendered"])
def test_block_at_reachable_location_is_touched_by_the_configuration_of_its_field(mode, adept_state, adept_rendered):
    e = adept_state if mode == "state" else adept_rendered
    _learn(e)
    by_field = e.field_config  # the configuration whose finger made the field (initial learning)
    for loc in e.locations("reachable"):  # every spot: a block there is seen in its field (§5.2)
        e.place("blue", loc)
        obj = next(o for o in e.perceive().of_type("visual") if o.get("id") == 1)
        assert obj.get("field") == loc.label
        e.execute(by_field[loc.label])
        ws = e.perceive()
        assert Observation("touch") in ws, loc
        assert _finger_field(ws) == loc.label
        assert e.physics.object_pos("blue")[:2] == pytest.approx(loc.xyz[:2], abs=1e-3)  # not pushed
        e.remove("blue")


def test_block_beyond_the_envelope_is_not_touched_but_shares_the_raised_fingers_field(adept_rendered):
    e = adept_rendered
    _learn(e)
    pointing = [a for a in e.actions() if e._by_action[a].pointing]
    for loc in e.locations("unreachable")[::3]:
        e.place("green", loc)
        e.execute(next(p for p in pointing if e.fields.finger(e.effector_uv[p]) == loc.label))
        ws = e.perceive()
        assert Observation("touch") not in ws
        assert Observation("visual", id=3, colour="green", field=loc.label) in ws
        assert _finger_field(ws) == loc.label
        assert e.pointed_at() == "green"
        e.remove("green")


def test_rendered_and_state_perception_agree_on_layouts(adept_state, adept_rendered):
    import numpy as np

    rng = np.random.default_rng(7)
    _learn(adept_state)
    _learn(adept_rendered)
    locs = adept_state.locations("any")
    for _ in range(6):
        picks = rng.choice(len(locs), size=3, replace=False)
        acts = adept_state.actions()
        a = acts[int(rng.integers(len(acts)))]
        states = []
        for e in (adept_state, adept_rendered):
            for o in e.present_objects():
                e.remove(o)
            for name, i in zip(["blue", "red", "green"], picks, strict=False):
                e.place(name, locs[int(i)])
            states.append(e.perceive())
            e.execute(a)
            states.append(e.perceive())
        assert states[0] == states[2] and states[1] == states[3]
        assert len(states[0].of_type("visual")) == 4


def test_other_agent_touch_is_perceived(adept_rendered):
    e = adept_rendered
    _learn(e)
    loc = e.locations("reachable")[3]
    e.place("red", loc)
    e.other_agent_touch("red")
    ws = e.perceive()
    assert Observation("touch", id=2, by="other") in ws
    assert Observation("visual", id="other_hand", field=loc.label) in ws


def test_action_outside_the_repertoire_is_refused(adept_state):
    with pytest.raises(EmbodimentError, match="not in the adept repertoire"):
        adept_state.execute(Action.of("move", j1=9.0, j2=9.0))


@pytest.mark.parametrize(
    ("xyz", "why"),
    [((0.0, 0.0, 0.02), "inside the robot"), ((0.0, 5.0, 0.02), "off the table"), ((2.0, 0.5, 0.02), "off the table")],
)
def test_placing_inside_the_robot_or_off_the_table_is_refused(adept_state, xyz, why):
    with pytest.raises(EmbodimentError, match=why):
        adept_state.place("blue", Location("x", xyz, 0, False))
