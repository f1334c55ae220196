"""Chaining and planning (§3.3) and goal execution (§5.6–5.8) against Fig. 5.17–5.28."""

from pschema.agent import Action, Observation, WorldState
from pschema.agent.chain import Planner
from pschema.agent.controller import Agent
from pschema.agent.memory import SchemaMemory

from .toyworld import TOUCH, ToyAdept, ToyICub, new_agent, play_step, run_goal

GRASP = Action.of("grasp")
NEAR = [(35.0, -66.0), (10.0, 20.0), (-5.0, 40.0), (3.4, 74.95), (14.0, 76.12), (19.74, 81.98),
        (18.86, 78.79), (21.35, 75.94)]
FAR = [(48.52, 16.03), (20.38, 55.62), (60.0, 10.0)]


def developed_icub_world(depth=True):
    """Initial learning, touching (2 placements), pointing (2 far objects) and grasping."""
    toy = ToyICub(spots=NEAR + FAR, unreachable=set(FAR), depth=depth, fetch_to=[(14.0, 76.12)])
    agent = new_agent()
    for _ in range(len(toy.repertoire())):
        play_step(agent, toy)
    for oid, colour, pos in [(1, "red", NEAR[0]), (3, "green", NEAR[1])]:
        toy.objects, toy.colours[oid] = {oid: pos}, colour
        d, _ = play_step(agent, toy)
        assert d.instance.action == Action.of("reach", x=pos[0], y=pos[1]) or d.instance.schema.generalised
    for oid, colour, pos in [(3, "green", FAR[0]), (1, "red", FAR[1])]:
        toy.objects, toy.colours[oid] = {oid: pos}, colour
        play_step(agent, toy, actions={"reach"})
    for oid, colour, pos in [(1, "red", NEAR[2]), (3, "green", NEAR[5])]:
        toy.objects, toy.colours[oid] = {oid: pos}, colour
        toy.hand_at, toy.holding = pos, None
        grasp = agent.memory.find((), GRASP)
        before = toy.perceive()
        toy.execute(GRASP)
        agent.memory.learn(before, toy.perceive(), grasp.instantiate(), GRASP)
        toy.holding = None
    m = agent.memory
    touch_g = next(s for s in m.generalised() if s.action_name == "target" and any(
        o.type == "touch" for o in s.predicted()))
    point_g = next(s for s in m.generalised() if s.action_name == "target" and not any(
        o.type == "touch" for o in s.predicted()))
    grasp_g = next(s for s in m.generalised() if s.action == GRASP)
    toy.objects, toy.hand_at, toy.holding = {}, (0.0, 0.0), None
    return agent, toy, touch_g, point_g, grasp_g


def test_fig_5_20_touch_then_grasp_plan_for_holding_an_object():
    agent, toy, touch_g, _, grasp_g = developed_icub_world()
    toy.objects, toy.colours[3] = {3: (-5.0, 40.0)}, "blue"
    plan = agent.plan(toy.perceive(), [Observation("holding", id=3)])
    assert plan.schema_ids == (touch_g.id, grasp_g.id)


def test_fig_5_18_icub_generalised_pointing_then_touching():
    agent, toy, touch_g, point_g, _ = developed_icub_world()
    toy.objects, toy.colours[3] = {3: FAR[2]}, "blue"  # a never-seen far location
    plan = agent.plan(toy.perceive(), [Observation("touch", id=3)])
    assert plan.schema_ids == (point_g.id, touch_g.id)


def test_fig_5_23_to_5_25_point_touch_grasp_with_object_arriving_elsewhere():
    agent, toy, touch_g, point_g, grasp_g = developed_icub_world()
    toy.objects, toy.colours[3] = {3: FAR[1]}, "green"
    plan = agent.plan(toy.perceive(), [Observation("holding", id=3)])
    assert plan.schema_ids == (point_g.id, touch_g.id, grasp_g.id)  # Fig. 5.23
    # Fig. 5.24: the planner believes the object will arrive at the most frequent place
    predicted = plan.steps[0].predicted_state
    assert any(o.get("id") == 3 and (o.get("x"), o.get("y")) == (14.0, 76.12) for o in predicted)
    toy.fetch_to = [(3.4, 74.95)]  # ...but the caregiver puts it somewhere else
    gr, done = run_goal(agent, toy, [Observation("holding", id=3)])
    assert gr.achieved(toy.perceive())
    assert [i.schema.id for i in done] == [point_g.id, touch_g.id, grasp_g.id]
    # Fig. 5.25: the touching step was instantiated from the real state
    assert dict(done[1].binding)["$x"] == 3.4 and dict(done[1].binding)["$y"] == 74.95


def test_fig_5_27_5_28_interference_mid_plan_triggers_a_replan_with_a_second_reach():
    agent, toy, touch_g, _, grasp_g = developed_icub_world()
    toy.objects, toy.colours[3] = {3: (19.74, 81.98)}, "green"
    toy.interfere = (3, (3.4, 74.95))
    gr, done = run_goal(agent, toy, [Observation("holding", id=3)])
    assert gr.achieved(toy.perceive())
    assert [i.schema.id for i in done] == [touch_g.id, touch_g.id, grasp_g.id]
    assert gr.replans >= 1
    assert dict(done[1].binding)["$x"] == 3.4


def test_fig_5_17_adept_specific_pointing_then_generalised_touching():
    near, far = [4, 9, 12, 30, 54], [87, 5, 63]
    toy = ToyAdept(fields=near + far, far=set(far), fetch_to=[54])
    agent = new_agent()
    for _ in range(len(toy.fields)):
        play_step(agent, toy)
    for oid, f in [(1, 4), (2, 12)]:
        toy.objects, toy.colours = {oid: f}, {oid: "blue" if oid == 1 else "red"}
        play_step(agent, toy)
    for f in far:
        toy.objects, toy.colours = {3: f}, {3: "green"}
        play_step(agent, toy)
    m = agent.memory
    (touch_g,) = m.generalised()
    pointing87 = next(s for s in m.schemas if s.kind == "counter_example" and s.pre[0].get("field") == 87)
    toy.objects = {3: 87}
    plan = agent.plan(toy.perceive(), [TOUCH])
    assert plan.schema_ids == (pointing87.id, touch_g.id)
    # an unknown far field: the Adept falls back on touching and cannot see it will fail
    toy.objects = {3: 99}
    plan2 = agent.plan(WorldState([o for o in toy.perceive()] ), [TOUCH])
    assert plan2.schema_ids == (touch_g.id,)


def test_fig_3_12_target_resolution_excludes_its_parent_so_it_cannot_loop():
    agent, toy, touch_g, _, _ = developed_icub_world()
    toy.objects = {1: (10.0, 20.0)}
    world = toy.perceive()
    inst = touch_g.instances(world.conditions(agent.memory.ontology))[0]
    res = agent.resolve(inst, world)
    assert res.ok
    assert all(st.schema.id != touch_g.id for st in res.steps)
    assert [st.action for st in res.steps] == [Action.of("reach", x=10.0, y=20.0)]


def test_chain_distance_divides_excitation_and_unreachable_scores_zero():
    agent, toy, touch_g, point_g, grasp_g = developed_icub_world()
    toy.objects, toy.colours[1] = {1: (-5.0, 40.0)}, "red"
    ex = agent.excite(toy.perceive())
    grasp_cands = [c for c in ex.candidates if c.schema_id == grasp_g.id]
    assert grasp_cands and all(c.distance == 2 for c in grasp_cands)
    assert all(abs(c.excitation - c.raw / 2) < 1e-9 for c in grasp_cands)
    agent.use_chains = False
    ex2 = agent.excite(toy.perceive())
    assert all(c.schema_id != grasp_g.id or c.excitation == 0 for c in ex2.candidates)


def test_goal_with_unknown_observation_type_has_no_plan_and_says_why():
    agent, toy, *_ = developed_icub_world()
    plan = agent.plan(toy.perceive(), [Observation("juggling", id=3)])
    assert not plan and "juggling" in plan.reason


def test_search_bounds_are_configurable_and_reported():
    agent, toy, *_ = developed_icub_world()
    toy.objects, toy.colours[3] = {3: FAR[1]}, "green"
    p = Planner(agent.memory, max_depth=2).plan(toy.perceive(), [Observation("holding", id=3)])
    assert not p and "max_depth=2" in p.reason


def test_planner_probabilities_stay_within_bounds_after_many_outcomes():
    m = SchemaMemory()
    a = Action.of("move", j1=1.0, j2=1.0)
    for f in [1, 2, 2, 3, 2, 1]:
        m.learn(WorldState([Observation("visual", id=3, field=9)]),
                WorldState([Observation("visual", id=3, field=f)]),
                m.schemas[0].instantiate() if m.schemas else None, a)
    s = m.schemas[0]
    probs = [s.probability_of(o) for slot in s.slots.values() for o in slot.counts]
    assert all(0 <= p <= 1 for p in probs) and abs(sum(probs) - 1.0) < 1e-9
    assert Agent(m).plan(WorldState([Observation("visual", id=3, field=9)]),
                         [Observation("visual", id=3, field=2)])
