"""The switchable extensions of chapter 6: Alg. 9 (§6.2.1) and conditional parameters (§6.2.2)."""

from pschema.agent import Action, Observation, WorldState

from .test_chain import FAR, NEAR
from .toyworld import ToyICub, new_agent, play_step

PUSH = Action.of("push")


def _push_from(m, starts, end=9):
    for f in starts:
        before = WorldState([Observation("visual", id=1, field=f)])
        after = WorldState([Observation("visual", id=1, field=end)])
        inst = None
        existing = m.find(before.conditions(m.ontology), PUSH)
        if existing is not None:
            inst = existing.instantiate()
        m.learn(before, after, inst, PUSH)


def test_alg9_drops_a_precondition_that_takes_any_value_for_the_same_result():
    agent = new_agent(drop_preconditions=True, removal_threshold=2)
    m = agent.memory
    _push_from(m, [3, 5, 7])
    assert m.find([], PUSH) is None, "three examples are not more than the threshold of 2"
    _push_from(m, [11])
    simpler = m.find([], PUSH)
    assert simpler is not None
    assert set(simpler.predicted()) == {Observation("visual", id=1, field=9)}


def test_alg9_is_off_by_default():
    agent = new_agent()
    _push_from(agent.memory, [3, 5, 7, 11, 13])
    assert agent.memory.find([], PUSH) is None


def _icub_without_depth(**cfg):
    """Touching learnt on near objects, then far objects make it fail (no depth sense)."""
    toy = ToyICub(spots=NEAR + FAR, unreachable=set(FAR), depth=False, fetch_to=[(14.0, 76.12)])
    agent = new_agent(**cfg)
    for _ in range(len(toy.repertoire())):
        play_step(agent, toy)
    for oid, colour, pos in [(1, "red", NEAR[0]), (3, "green", NEAR[2])]:
        toy.objects, toy.colours[oid] = {oid: pos}, colour
        play_step(agent, toy)
    for oid, colour, pos in [(4, "blue", FAR[0]), (5, "pink", FAR[2])]:
        toy.objects, toy.colours[oid] = {oid: pos}, colour
        play_step(agent, toy)
    return agent


def test_conditional_parameters_restrict_touching_to_where_it_worked():
    agent = _icub_without_depth(conditional_parameters=True)
    m = agent.memory
    conditioned = [s for s in m.generalised() if s.conditions]
    assert conditioned, [str(s) for s in m.generalised()]
    g = conditioned[0]
    var, (op, threshold) = next(iter(g.conditions.items()))
    near_y = {y for _, y in NEAR[:3]}
    far_y = {FAR[0][1], FAR[2][1]}
    # the threshold separates the places touching worked from those it failed
    assert var in ("$x", "$y")
    far_obj = Observation("visual", colour="blue", id=4, x=FAR[0][0], y=FAR[0][1])
    assert g.bindings(frozenset({far_obj})) == []
    near_obj = Observation("visual", colour="red", id=1, x=NEAR[0][0], y=NEAR[0][1])
    assert g.bindings(frozenset({near_obj}))
    assert near_y and far_y and op in ("<", ">")


def test_conditional_parameters_are_off_by_default():
    agent = _icub_without_depth()
    assert not any(s.conditions for s in agent.memory.schemas)
