"""Schema creation, outcome tracking and excitation against the thesis figures (§3.4, §3.5)."""

from pschema.agent import Action, Observation, WorldState
from pschema.agent.memory import SchemaMemory

from .toyworld import TOUCH, ToyAdept, finger, hand, iobj, new_agent, obj, play_step, reach


def test_fig_3_9_object_in_field_4_creates_exactly_the_shown_schema():
    m = SchemaMemory()
    move = Action.of("move", j1=0.43, j2=0.84)
    m.learn(WorldState([finger(1)]), WorldState([finger(4)]), None, move)
    assert [str(o) for o in m.schemas[0].predicted()] == [str(finger(4))]
    world = WorldState([finger(1), obj(1, 4)])
    ex = m.excite(world)
    assert ex.selected is not None and ex.selected.schema_id == 0
    events = m.learn(world, WorldState([finger(4), obj(1, 4), TOUCH]), m.instance_of(ex.selected), move)
    assert [e.kind for e in events if e.kind != "association"] == ["created"]
    new = m.schemas[1]
    assert set(new.pre) == {obj(1, 4)}
    assert new.action == move
    assert set(new.predicted()) == {obj(1, 4), finger(4), TOUCH}
    assert not new.generalised
    # the basic schema is untouched: the context differed from its (empty) pre-conditions
    assert set(m.schemas[0].predicted()) == {finger(4)}


def test_fig_5_1_remembered_reach_is_most_excited_by_an_object_at_its_location():
    agent = new_agent()
    m = agent.memory
    spots = [(35.0, -66.0), (10.0, 20.0), (-5.0, 40.0), (20.0, 60.0)]
    here = hand(0.0, 0.0)
    for x, y in spots:
        m.learn(WorldState([here]), WorldState([hand(x, y)]), None, reach(x, y))
        here = hand(x, y)
    world = WorldState([here, iobj(1, 35.0, -66.0)])
    ex = m.excite(world)
    top = m.schemas[ex.selected.schema_id]
    assert top.action == reach(35.0, -66.0)
    # Fig. 5.2: executing it against the object creates the touching schema
    after = WorldState([hand(35.0, -66.0), iobj(1, 35.0, -66.0), Observation("touch", id=1)])
    m.learn(world, after, m.instance_of(ex.selected), top.action)
    t = m.schemas[-1]
    assert set(t.pre) == {iobj(1, 35.0, -66.0)}
    assert set(t.predicted()) == {iobj(1, 35.0, -66.0), hand(35.0, -66.0), Observation("touch", id=1)}


def test_initial_learning_creates_one_schema_per_configuration_without_objects():
    toy = ToyAdept(fields=[3, 8, 8, 15, 22])
    agent = new_agent()
    for _ in range(5):
        d, _ = play_step(agent, toy)
        assert d.reason == "untried"
    assert len(agent.memory) == 5
    assert all(s.pre == () for s in agent.memory.schemas)


def test_untried_action_with_no_effect_keeps_an_empty_post_condition_fig_5_42():
    m = SchemaMemory()
    w = WorldState([hand(1.0, 2.0)])
    m.learn(w, w, None, Action.of("release"))
    assert m.schemas[0].predicted() == ()
    assert m.schemas[0].pre == ()


def test_alternative_outcomes_are_tracked_and_the_most_frequent_is_predicted():
    m = SchemaMemory()
    point = Action.of("move", j1=0.87, j2=2.26)
    before = WorldState([finger(1), obj(3, 87)])
    places = [54, 54, 33, 54, 33, 33, 33]
    for _i, p in enumerate(places):
        after = WorldState([finger(87), obj(3, p)])
        inst = m.schemas[0].instantiate() if m.schemas else None
        m.learn(before, after, inst, point)
    s = m.schemas[0]
    assert len(m) == 1, "same context: outcomes are added to the existing schema"
    assert obj(3, 33) in s.predicted()  # 4 of 7
    p33, p54 = s.probability_of(obj(3, 33)), s.probability_of(obj(3, 54))
    assert abs(p33 - 4 / 7) < 1e-9 and abs(p54 - 3 / 7) < 1e-9
    assert all(0.0 <= s.probability_of(o) <= 1.0 for slot in s.slots.values() for o in slot.counts)


def test_excitation_is_divided_by_executions():
    agent = new_agent()
    m = agent.memory
    m.learn(WorldState([finger(1)]), WorldState([finger(4)]), None, Action.of("move", j1=0.1, j2=0.1))
    w = WorldState([finger(1), obj(1, 4)])
    e1 = m.excite(w).selected.excitation
    m.schemas[0].repeats = 4
    m.touched()
    e4 = m.excite(w).selected.excitation
    assert abs(e1 / e4 - 4.0) < 1e-9


def test_attention_counts_reduce_the_pull_of_familiar_observations():
    m = SchemaMemory()
    m.learn(WorldState([finger(1)]), WorldState([finger(4)]), None, Action.of("move", j1=0.1, j2=0.1))
    w = WorldState([finger(9), obj(1, 4)])
    before = m.excite(w).selected.raw
    m.attention[obj(1, 4)] = 5
    after = m.excite(w).selected.raw
    assert after < before


def test_unreachable_schema_scores_zero_without_a_chain():
    m = SchemaMemory()
    m.learn(WorldState([obj(1, 4)]), WorldState([obj(1, 4), finger(4), TOUCH]), None, Action.of("move", j1=0.1, j2=0.1))
    ex = m.excite(WorldState([finger(1), obj(1, 7)]))
    (c,) = ex.candidates
    assert c.distance == 0 and c.excitation == 0.0 and c.raw > 0


def test_counter_example_shadows_the_generalised_schema_in_its_context():
    toy = ToyAdept(fields=[4, 9, 87], far={87}, objects={}, fetch_to=[12])
    agent = new_agent()
    for _ in range(3):
        play_step(agent, toy)
    toy.objects = {1: 4}
    play_step(agent, toy)
    toy.objects = {2: 9}
    toy.colours = {2: "red"}
    play_step(agent, toy)
    g = agent.memory.generalised()
    assert len(g) == 1
    toy.objects = {3: 87}
    toy.colours = {3: "green"}
    d, _ = play_step(agent, toy)
    assert d.instance.schema.generalised  # the Adept believes it can touch it (Fig. 5.5)
    ce = agent.memory.schemas[-1]
    assert ce.kind == "counter_example" and ce.parent == g[0].id
    toy.objects = {3: 87}
    ex = agent.excite(toy.perceive())
    assert all(c.schema_id != g[0].id for c in ex.candidates if c.distance == 1)
