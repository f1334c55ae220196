"""Alg. 3's memoised search gives exactly what Alg. 3 transcribed gives (issue 28).

:func:`generalise` memoises its search (Alg. 6 by the other schema's property names, rejected
trial signatures, Alg. 7 answers kept across creations with the prediction they were computed
from, binding-independent checks first). At every learning step of randomised play, a deep copy
of the memory learns the same step with :func:`generalise_direct` (every similar schema tried,
every trial tested against every similar schema) and the two memories must agree on every event
and every schema, byte for byte of their JSON.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from pschema.agent import Observation, TargetAction, WorldState
from pschema.agent import generalise as gen
from pschema.agent.controller import Agent
from pschema.agent.matching import bind_all, first_binding
from pschema.agent.memory import MemoryConfig, SchemaMemory
from pschema.agent.schema import Schema
from tests.agent.toyworld import ToyAdept, ToyICub, finger, iobj, move, obj


def _events(events) -> list[tuple]:
    return [(e.kind, e.schema_id, repr(e.detail)) for e in events]


def _memory_json(m: SchemaMemory) -> list[dict]:
    return [s.to_json() for s in m.schemas]


def _learn_both(agent: Agent, before, after, inst, action, monkeypatch) -> list:
    """Learn one step with the memoised search and, on a copy, with Alg. 3 transcribed."""
    ref = copy.deepcopy(agent.memory)
    ref.satisfies_cache.clear()
    ref_inst = None if inst is None else ref.schemas[inst.schema.id].instantiate(
        dict(inst.binding))
    fast_keep = gen.keep_relations_fast

    def checked_keep(post, concrete, pre, other, plan=None, bindings=None):
        # each shortcut of the search against the function it stands for, on every call
        out = fast_keep(post, concrete, pre, other, plan, bindings)
        assert out == gen.keep_relations(post, concrete, pre, other)
        return out

    with monkeypatch.context() as mp:
        mp.setattr(gen, "keep_relations_fast", checked_keep)
        got = agent.memory.learn(before, after, inst, action)
    with monkeypatch.context() as mp:
        mp.setattr(gen, "generalise", gen.generalise_direct)
        want = ref.learn(before, after, ref_inst, action)
    assert _events(got) == _events(want)
    assert _memory_json(agent.memory) == _memory_json(ref)
    return got


def _play(agent: Agent, world, monkeypatch) -> list:
    before = world.perceive()
    d = agent.decide(before, world.repertoire())
    if d.instance is None:
        world.execute(d.primitive)
        return _learn_both(agent, before, world.perceive(), None, d.primitive, monkeypatch)
    res = agent.resolve(d.instance, before)
    # a toy world where the planner finds no chain to the selected schema's context is not a
    # case of the learning step under test (seed=96, n_fields=4, n_objects=2, Adept): skip it
    assume(res.ok)
    for s in res.steps:
        world.execute(s.action)
    return _learn_both(agent, before, world.perceive(), d.instance, res.steps[-1].action,
                       monkeypatch)


@settings(max_examples=10, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 10_000), n_fields=st.integers(3, 8), n_objects=st.integers(1, 3),
       icub=st.booleans(), lift=st.booleans(), keep=st.booleans())
def test_memoised_generalisation_equals_alg3_transcribed(
    seed: int, n_fields: int, n_objects: int, icub: bool, lift: bool, keep: bool,
    monkeypatch: pytest.MonkeyPatch
) -> None:
    # the mechanism switches that change Alg. 6 (lift_booleans) and the post-conditions kept
    # (keep_relations) must change both paths alike (docs/ALGORITHMS.md "Switches")
    rng = np.random.default_rng(seed)
    colours = ["blue", "red", "green"]
    world: ToyAdept | ToyICub
    if icub:
        spots = [(float(5 * i), float(-5 * i)) for i in range(n_fields)]
        world = ToyICub(spots, unreachable={spots[-1]}, fetch_to=[spots[0]])
        place = lambda: spots[int(rng.integers(len(spots)))]  # noqa: E731
    else:
        fields = [int(f) for f in rng.choice(np.arange(1, 40), size=n_fields, replace=False)]
        world = ToyAdept(fields, far={fields[-1]}, fetch_to=[fields[0]])
        place = lambda: fields[int(rng.integers(len(fields)))]  # noqa: E731
    agent = Agent(SchemaMemory(world.ontology() if hasattr(world, "ontology") else None,
                               MemoryConfig(lift_booleans=lift, keep_relations=keep)))
    made = 0
    for step in range(60):
        if step % 4 == 0 or rng.random() < 0.2:  # the caregiver places a block somewhere new
            oid = int(rng.integers(1, n_objects + 1))
            world.objects[oid] = place()
            world.colours[oid] = colours[int(rng.integers(len(colours)))]
        events = _play(agent, world, monkeypatch)
        made += sum(e.kind == "generalised" for e in events)
    # the search must have had something to do: generalised schemas were made
    assert made == len(agent.memory.generalised())


def _reach_memory(n_contexts: int, seed: int = 0) -> tuple[SchemaMemory, list]:
    """An Exp. 3-like memory: each action's result in the empty context, then the same actions
    in contexts with one block (the bench's 'creation in a new context with a known action')."""
    rng = np.random.default_rng(seed)
    m = SchemaMemory()
    acts = [move(i) for i in range(6)]
    for i, a in enumerate(acts):
        m.learn(WorldState([finger(0)]), WorldState([finger(10 + i)]), None, a)
    for c in range(n_contexts):
        a = acts[int(rng.integers(len(acts)))]
        f = 100 + c
        i = acts.index(a)
        m.learn(WorldState([finger(0), obj(c % 3 + 1, f)]),
                WorldState([finger(10 + i), obj(c % 3 + 1, f)]), None, a)
    return m, acts


def test_creations_in_new_contexts_equal_alg3_transcribed(monkeypatch) -> None:
    """Many creations of known actions in new contexts (large similar sets, trial signatures
    recurring across creations): both searches make the same schemas."""
    m, acts = _reach_memory(0)
    agent = Agent(m)
    rng = np.random.default_rng(3)
    for c in range(40):
        a = acts[int(rng.integers(len(acts)))]
        f = 200 + c
        oid = int(rng.integers(1, 4))
        before = WorldState([finger(0), obj(oid, f)])
        after = WorldState([finger(10 + acts.index(a)), obj(oid, f)])
        _learn_both(agent, before, after, None, a, monkeypatch)
    assert m.generalised(), "the scenario must generalise"


def test_cached_satisfaction_follows_a_changed_prediction() -> None:
    """An Alg. 7 answer kept for a test schema is recomputed when that schema's prediction
    changes: the count equals the direct count before and after."""
    m, acts = _reach_memory(12)
    s0 = next(s for s in m.schemas if s.pre and s.action == acts[0])
    pat = Observation("visual", id="$a", colour="$c", field="$f")
    target = TargetAction((finger(10),))
    trial = Schema(-1, [pat], target, [finger(10), pat], ontology=m.ontology,
                   kind="generalised")
    sig = (frozenset([pat]), target, frozenset([finger(10), pat]))
    similar = gen.similar_schemas(m, s0)

    def direct() -> int:
        return sum(1 for t in similar if gen.satisfies(trial, t))

    before = m.satisfies_cache.count(sig, trial, similar)
    assert before == direct() and before >= 1
    # s0's block now ends elsewhere (its reach still arrives at the target): the binding-free
    # checks still pass, only Alg. 7 proper says it no longer satisfies the trial
    (block,) = s0.pre
    for _ in range(3):
        s0.record([finger(10), block.replace(field=999)])
    m.changed(s0)
    after = m.satisfies_cache.count(sig, trial, similar)
    assert after == direct() == before - 1


def test_first_binding_is_bind_alls_first() -> None:
    rng = np.random.default_rng(1)
    pats = [Observation("visual", id="$a", colour="$c", x="$x", y=3.0),
            Observation("touch", id="$a")]
    for _ in range(200):
        state = {iobj(int(rng.integers(1, 4)), float(rng.integers(0, 3)), 3.0,
                      str(rng.choice(["red", "blue"]))) for _ in range(int(rng.integers(0, 4)))}
        state |= {Observation("touch", id=int(rng.integers(1, 4)))
                  for _ in range(int(rng.integers(0, 3)))}
        for ps in (pats, pats[:1], pats[::-1]):
            allb = bind_all(ps, state)
            assert first_binding(ps, state) == (allb[0] if allb else None)


def test_keep_relations_fast_equals_keep_relations() -> None:
    """Fig. 5.10's case, randomised: a post-condition lifted only because its value equals a
    pre-condition's is put back when the other example does not show the relation. The fast
    form (first binding only, memoised per context over many other schemas) gives what
    ``keep_relations`` gives for every other schema."""
    rng = np.random.default_rng(5)
    pat = Observation("visual", id="$a", colour="$c", field="$f")
    onto = SchemaMemory().ontology
    pat2 = Observation("visual", id="$a", colour="blue", field="$f")
    put_back = differ = 0
    for _ in range(30):
        f = int(rng.integers(1, 6))
        concrete = (obj(1, f, "red"), finger(f + 10))
        post = [pat, finger(f + 10)]
        plan = gen._post_plan(post, concrete)
        bindings: dict = {}
        bindings2: dict = {}
        for j in range(20):
            oid, g = int(rng.integers(1, 4)), int(rng.integers(1, 6))
            lands = [g, f, int(rng.integers(1, 6))][int(rng.integers(3))]
            other = Schema(j, [obj(oid, g, "red")], move(1), [obj(oid, lands, "red"),
                                                                  finger(g + 10)],
                           ontology=onto)
            want = gen.keep_relations(post, concrete, [pat], other)
            assert gen.keep_relations_fast(post, concrete, [pat], other, plan, bindings) == want
            assert gen.keep_relations_fast(post, concrete, [pat], other) == want
            # the plan's memo by context is kept for one set of pre-conditions: other
            # pre-conditions with the same plan are bound afresh
            want2 = gen.keep_relations(post, concrete, [pat2], other)
            assert gen.keep_relations_fast(post, concrete, [pat2], other, plan, bindings2) == want2
            assert gen.keep_relations_fast(post, concrete, [pat], other, plan, bindings) == want
            put_back += want != post
            differ += want2 != want
    assert put_back > 0, "the case where a value is put back must occur"
    assert differ > 0, "the two sets of pre-conditions must give different answers"
