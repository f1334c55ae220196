"""Observing others (§3.8, Exp. 13) and simple sentences (Exp. 11, Fig. 5.38–5.41)."""

from pschema.agent import Observation, WorldState
from pschema.agent.interpret import explain, predict_goal

from .test_chain import developed_icub_world
from .toyworld import hand, iobj, run_goal, word


def test_fig_5_46_another_agents_touch_is_explained_by_the_generalised_touching_schema():
    agent, toy, touch_g, _, grasp_g = developed_icub_world()
    o = iobj(3, -3.24, 80.70, "green", True)
    before = WorldState([hand(0.0, 0.0), o])
    other = Observation("visual", id="other_hand", colour="pink", x=-3.24, y=80.70)
    after = WorldState([hand(0.0, 0.0), o, other, Observation("touch", id=3, by="other")])
    ex = explain(agent.memory, before, after)
    assert ex and ex[0].schema_id == touch_g.id
    assert dict(ex[0].instance.binding)["$x"] == -3.24


def test_fig_5_47_touching_is_predicted_to_lead_to_grasping():
    agent, toy, touch_g, _, grasp_g = developed_icub_world()
    toy.objects, toy.colours[3] = {3: (-5.0, 40.0)}, "green"
    gr, _ = run_goal(agent, toy, [Observation("holding", id=3)])
    assert gr.achieved(toy.perceive())
    assert (touch_g.id, grasp_g.id) in agent.memory.useful_chains
    assert predict_goal(agent.memory, touch_g.id) == [(touch_g.id, grasp_g.id)]


def _exp11():
    """A developed memory with 'touch' taught on touching and 'red'/'green' as names."""
    agent, toy, touch_g, _, grasp_g = developed_icub_world()
    m = agent.memory
    # touching is far more familiar than grasping (Exp. 11's premise)
    # ...at the very places the objects will be (per-instantiation counts, §3.6)
    for (oid, colour), pos in zip([(1, "red"), (3, "green")] * 3,
                                  [(18.86, 78.79), (21.35, 75.94)] * 3, strict=False):
        toy.objects, toy.colours[oid] = {oid: pos}, colour
        toy.words = ["touch"]
        toy.hand_at = (0.0, 0.0)
        before = toy.perceive()
        inst = touch_g.instances(before.conditions(m.ontology))[0]
        for st in agent.resolve(inst, before).steps:
            toy.execute(st.action)
        m.learn(before, toy.perceive(), inst, st.action)
        toy.words = []
    for colour, oid in [("red", 1), ("green", 3)]:
        for x, y in [(1.0, 70.0), (12.0, 60.0), (-8.0, 75.0)]:
            m.hear(WorldState([hand(0.0, 0.0), iobj(oid, x, y, colour, True), word(colour)]))
    toy.objects = {1: (18.86, 78.79), 3: (21.35, 75.94)}
    toy.colours.update({1: "red", 3: "green"})
    toy.hand_at, toy.words = (0.0, 0.0), []
    return agent, toy, touch_g, grasp_g


def _scores(agent, toy, words):
    toy.words = words
    ex = agent.excite(toy.perceive())
    out = {}
    for c in ex.candidates:
        b = dict(c.binding)
        if "$a" in b:
            out[(c.schema_id, b["$a"])] = c.excitation
    return out


def test_fig_5_38_touch_excites_both_touch_instantiations_equally():
    agent, toy, touch_g, _ = _exp11()
    s = _scores(agent, toy, ["touch"])
    assert abs(s[(touch_g.id, 1)] - s[(touch_g.id, 3)]) < 1e-9


def test_fig_5_39_red_makes_the_red_grasp_instantiation_most_excited():
    agent, toy, touch_g, grasp_g = _exp11()
    s = _scores(agent, toy, ["red"])
    red_grasp = s[(grasp_g.id, 1)]
    assert red_grasp > max(s[(grasp_g.id, 3)], s[(touch_g.id, 1)], s[(touch_g.id, 3)])


def test_fig_5_40_5_41_touch_plus_colour_selects_the_matching_touch_instantiation():
    agent, toy, touch_g, _ = _exp11()
    red = _scores(agent, toy, ["touch", "red"])
    assert red[(touch_g.id, 1)] > red[(touch_g.id, 3)]
    green = _scores(agent, toy, ["touch", "green"])
    assert green[(touch_g.id, 3)] > green[(touch_g.id, 1)]
    plain = _scores(agent, toy, ["touch"])
    assert red[(touch_g.id, 1)] > plain[(touch_g.id, 1)]
    assert green[(touch_g.id, 3)] > plain[(touch_g.id, 3)]
