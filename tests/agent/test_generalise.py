"""Generalisation through parameterisation (§3.6, Alg. 3–7) against Fig. 5.3, 5.7, 5.10, 5.14."""

from pschema.agent import Action, Observation, TargetAction, WorldState

from .toyworld import ToyAdept, hand, iobj, new_agent, play_step, reach

GRASP, PRESS, RELEASE = Action.of("grasp"), Action.of("press"), Action.of("release")


def icub_memory(spots, **cfg):
    agent = new_agent(**cfg)
    m = agent.memory
    here = hand(0.0, 0.0)
    for x, y in spots:
        m.learn(WorldState([here]), WorldState([hand(x, y)]), None, reach(x, y))
        here = hand(x, y)
    m.learn(WorldState([here]), WorldState([here]), None, PRESS)
    m.learn(WorldState([here]), WorldState([here, Observation("touch", id="hand")]), None, GRASP)
    m.learn(WorldState([here]), WorldState([here]), None, RELEASE)
    return agent, here


def touch_at(m, here, o, x, y):
    """The robot reaches to (x, y) where object ``o`` is and feels it (Fig. 5.2)."""
    before = WorldState([here, o])
    ex = m.excite(before)
    inst = m.instance_of(ex.selected)
    assert inst.action == reach(x, y) or isinstance(inst.action, TargetAction)
    after = WorldState([hand(x, y), o, Observation("touch", id=o.get("id"))])
    return m.learn(before, after, inst, reach(x, y)), hand(x, y)


def test_fig_5_3_icub_touching_generalises_after_two_placements():
    spots = [(35.0, -66.0), (10.0, 20.0), (-5.0, 40.0)]
    agent, here = icub_memory(spots)
    m = agent.memory
    _, here = touch_at(m, here, iobj(1, 35.0, -66.0, "red"), 35.0, -66.0)
    assert m.generalised() == [], "one placement is not enough evidence"
    _, here = touch_at(m, here, iobj(3, 10.0, 20.0, "green"), 10.0, 20.0)
    (g,) = m.generalised()
    assert [str(o) for o in g.pre] == ["visual(colour=$c, id=$a, x=$x, y=$y)"]
    assert isinstance(g.action, TargetAction)
    assert [str(o) for o in g.action.target] == ["visual(colour=yellow, id=hand, x=$x, y=$y)"]
    assert {str(o) for o in g.predicted()} == {
        "visual(colour=$c, id=$a, x=$x, y=$y)",
        "visual(colour=yellow, id=hand, x=$x, y=$y)",
        "touch(id=$a)",
    }


def test_fig_5_3_adept_field_form_generalises_after_two_placements():
    toy = ToyAdept(fields=[4, 9, 12, 30])
    agent = new_agent()
    for _ in range(4):
        play_step(agent, toy)
    toy.objects, toy.colours = {1: 4}, {1: "blue"}
    play_step(agent, toy)
    toy.objects, toy.colours = {2: 12}, {2: "red"}
    play_step(agent, toy)
    (g,) = agent.memory.generalised()
    assert [str(o) for o in g.pre] == ["visual(colour=$c, field=$x, id=$a)"]
    assert [str(o) for o in g.action.target] == ["visual(colour=green, field=$x, id=finger)"]
    assert {str(o) for o in g.predicted()} == {
        "visual(colour=$c, field=$x, id=$a)",
        "visual(colour=green, field=$x, id=finger)",
        "touch()",
    }


def test_same_block_moved_still_lifts_its_identity_fig_5_3():
    # Alg. 6 lifts a pre-condition value that reappears in the post-conditions whether or not
    # the examples share it: the Adept's block moved between places gives Fig. 5.3's "Object $a"
    toy = ToyAdept(fields=[4, 9, 12])
    agent = new_agent()
    for _ in range(3):
        play_step(agent, toy)
    for f in (4, 12):
        toy.objects = {1: f}
        play_step(agent, toy)
    (g,) = agent.memory.generalised()
    assert [str(o) for o in g.pre] == ["visual(colour=$c, field=$x, id=$a)"]


def test_fig_5_7_reachability_stays_concrete_in_the_touching_schema():
    spots = [(35.0, -66.0), (10.0, 20.0), (48.52, 16.03)]
    agent, here = icub_memory(spots)
    m = agent.memory
    _, here = touch_at(m, here, iobj(1, 35.0, -66.0, "red", True), 35.0, -66.0)
    _, here = touch_at(m, here, iobj(3, 10.0, 20.0, "green", True), 10.0, 20.0)
    (g,) = m.generalised()
    assert [str(o) for o in g.pre] == ["visual(colour=$c, id=$a, reachable=True, x=$x, y=$y)"]
    # an unreachable object does not excite it (§5.3.2): its pre-conditions do not bind
    far = WorldState([here, iobj(3, 48.52, 16.03, "green", False)])
    assert g.bindings(far.conditions(m.ontology)) == []


def _point(m, here, o_far, x, y, arrive):
    """Reach towards an unreachable object; the caregiver fetches it to ``arrive`` (§5.3)."""
    before = WorldState([here, o_far])
    ex = m.excite(before)
    inst = m.instance_of(ex.selected)
    o_near = iobj(o_far.get("id"), *arrive, o_far.get("colour"), True)
    after = WorldState([hand(x, y), o_near])
    m.learn(before, after, inst, reach(x, y))
    return hand(x, y), inst


def test_fig_5_10_icub_pointing_generalises_with_the_arrival_place_concrete():
    spots = [(35.0, -66.0), (10.0, 20.0), (48.52, 16.03), (20.38, 55.62), (14.0, 76.12)]
    agent, here = icub_memory(spots)
    m = agent.memory
    _, here = touch_at(m, here, iobj(1, 35.0, -66.0, "red", True), 35.0, -66.0)
    _, here = touch_at(m, here, iobj(3, 10.0, 20.0, "green", True), 10.0, 20.0)
    here, inst = _point(m, here, iobj(3, 48.52, 16.03, "green", False), 48.52, 16.03, (14.0, 76.12))
    assert inst.action == reach(48.52, 16.03), "the basic reach is what gets excited (Fig. 5.8)"
    p1 = m.schemas[-1]
    assert {str(o) for o in p1.predicted()} == {
        "visual(colour=green, id=3, reachable=True, x=14.0, y=76.12)",
        "visual(colour=yellow, id=hand, x=48.52, y=16.03)",
    }  # Fig. 5.9
    here, _ = _point(m, here, iobj(1, 20.38, 55.62, "red", False), 20.38, 55.62, (14.0, 76.12))
    gens = m.generalised()
    assert len(gens) == 2
    point = gens[-1]
    assert [str(o) for o in point.pre] == ["visual(colour=$c, id=$a, reachable=False, x=$x, y=$y)"]
    assert {str(o) for o in point.predicted()} == {
        "visual(colour=$c, id=$a, reachable=True, x=14.0, y=76.12)",
        "visual(colour=yellow, id=hand, x=$x, y=$y)",
    }


def test_fig_5_14_grasping_generalises_and_keeps_its_parameterless_action():
    spots = [(35.0, -66.0), (10.0, 20.0)]
    agent, here = icub_memory(spots)
    m = agent.memory
    for oid, colour, (x, y) in [(1, "red", spots[0]), (3, "green", spots[1])]:
        o = iobj(oid, x, y, colour)
        before = WorldState([hand(x, y), o, Observation("touch", id=oid)])
        grasp_schema = m.find((), GRASP)
        inst = grasp_schema.instantiate()
        after = WorldState([hand(x, y), o, Observation("holding", id=oid)])
        m.learn(before, after, inst, GRASP)
    (g,) = [s for s in m.generalised() if s.action == GRASP]
    assert g.action == GRASP
    assert {str(o) for o in g.pre} == {"visual(colour=$c, id=$a, x=$x, y=$y)", "touch(id=$a)"}
    assert {str(o) for o in g.predicted()} == {
        "visual(colour=$c, id=$a, x=$x, y=$y)",
        "visual(colour=yellow, id=hand, x=$x, y=$y)",
        "holding(id=$a)",
    }


def test_fig_5_14_grasps_sharing_a_coordinate_by_chance_still_lift_it():
    # Alg. 6 needs the value in the pre- and post-conditions, not a difference between the
    # examples: two grasps at the same x still give Fig. 5.14's "$x"
    spots = [(-32.0, -64.0), (-32.0, -48.0)]
    agent, here = icub_memory(spots)
    m = agent.memory
    for oid, colour, (x, y) in [(1, "blue", spots[0]), (3, "green", spots[1])]:
        o = iobj(oid, x, y, colour, True)
        before = WorldState([hand(x, y), o, Observation("touch", id=oid)])
        inst = m.find((), GRASP).instantiate()
        m.learn(before, WorldState([hand(x, y), o, Observation("holding", id=oid)]), inst, GRASP)
    (g,) = [s for s in m.generalised() if s.action == GRASP]
    assert {str(o) for o in g.pre} == {
        "visual(colour=$c, id=$a, reachable=True, x=$x, y=$y)", "touch(id=$a)"}
    assert "visual(colour=yellow, id=hand, x=$x, y=$y)" in {str(o) for o in g.predicted()}


def test_fig_5_10_arrival_sharing_a_coordinate_with_one_far_place_stays_concrete():
    # the second far place shares x with the arrival place: the relation pre.x == arrival.x
    # does not hold in the first example, so the arrival keeps its concrete place (§3.6)
    spots = [(35.0, -66.0), (10.0, 20.0), (48.52, 16.03), (14.0, 55.62), (14.0, 76.12)]
    agent, here = icub_memory(spots)
    m = agent.memory
    _, here = touch_at(m, here, iobj(1, 35.0, -66.0, "red", True), 35.0, -66.0)
    _, here = touch_at(m, here, iobj(3, 10.0, 20.0, "green", True), 10.0, 20.0)
    here, _ = _point(m, here, iobj(3, 48.52, 16.03, "green", False), 48.52, 16.03, (14.0, 76.12))
    here, _ = _point(m, here, iobj(1, 14.0, 55.62, "red", False), 14.0, 55.62, (14.0, 76.12))
    point = m.generalised()[-1]
    assert [str(o) for o in point.pre] == ["visual(colour=$c, id=$a, reachable=False, x=$x, y=$y)"]
    assert {str(o) for o in point.predicted()} == {
        "visual(colour=$c, id=$a, reachable=True, x=14.0, y=76.12)",
        "visual(colour=yellow, id=hand, x=$x, y=$y)",
    }


def test_adept_cannot_generalise_pointing_because_counter_examples_raise_the_evidence_bar():
    """§5.3.1: every far field is a failed prediction of the generalised touching schema, so Υ
    grows while Ω stays 0 and eq. 3.1's evidence threshold (1 + Υ) stays one above the number
    of pointing examples. No special case: the thresholds do it."""
    near = [4, 9, 12, 30, 41]
    far = [87, 5, 63, 18, 77, 29]  # random, non-contiguous ids
    toy = ToyAdept(fields=near + far, far=set(far), fetch_to=[54])
    toy.fields.append(54)
    agent = new_agent()
    for _ in range(len(toy.fields)):
        play_step(agent, toy)
    for oid, f in [(1, 4), (2, 12)]:
        toy.objects, toy.colours = {oid: f}, {oid: "blue" if oid == 1 else "red"}
        play_step(agent, toy)
    m = agent.memory
    assert len(m.generalised()) == 1
    for f in far:
        toy.objects, toy.colours = {3: f}, {3: "green"}
        d, _ = play_step(agent, toy)
        assert d.instance.schema.generalised
    pointing = [s for s in m.schemas if s.kind == "counter_example"]
    assert len(pointing) == len(far)
    assert len(m.generalised()) == 1, "no generalised pointing schema on the Adept"
    assert m.omega == 0 and m.upsilon == len(far)
    assert m.evidence_threshold() == 1 + len(far)


def test_generalisation_switched_off_creates_only_specific_schemas():
    toy = ToyAdept(fields=[4, 9, 12])
    agent = new_agent(generalisation=False)
    for _ in range(3):
        play_step(agent, toy)
    for oid, f in [(1, 4), (2, 9), (3, 12)]:
        toy.objects = {oid: f}
        play_step(agent, toy)
    assert agent.memory.generalised() == []
    assert len(agent.memory) == 6
