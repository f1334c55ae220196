"""Incremental indexes give exactly what a full rebuild gives (issue 13).

A learning step updates the excitation index, the planner's index, the chain-distance sweep
cache and the tried-actions cache from the memory's change log instead of rebuilding them. At
every step of randomised play (objects moved, words said, generalisation on, search bounds
small enough to be hit) a deep copy of the memory is told that anything may have changed
(:meth:`SchemaMemory.touched`, a full rebuild) and everything the decision uses is compared:
raw excitation bit for bit, candidates, chain distances, tried actions and the decision.
"""

from __future__ import annotations

import copy

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pschema.agent import Observation, WorldState, excitation
from pschema.agent.chain import Planner, State, _Index
from pschema.agent.controller import Agent
from pschema.agent.excitation import (
    Candidate,
    PassTerms,
    SpecificIndex,
    excite_direct,
    excite_value,
    excite_values,
)
from pschema.agent.memory import MemoryConfig, SchemaMemory
from pschema.agent.schema import Instance
from tests.agent.toyworld import ToyAdept, obj, play_step


def _index_contents(idx: _Index) -> dict[str, object]:
    gen = {
        (shape, names, vals): frozenset(ids)
        for shape, by_names in idx.gen_posts.items()
        for names, by_vals in by_names.items()
        for vals, ids in by_vals.items()
    }
    return {
        "by_pre": {o: frozenset(ids) for o, ids in idx.by_pre.items()},
        "no_pre": frozenset(idx.no_pre),
        "general": frozenset(idx.general),
        "posts": {
            (k, p): frozenset(ids) for k, pool in idx.posts.items() for p, ids in pool.items()
        },
        "gen_posts": gen,
        "known_types": frozenset(idx.known_types),
        "suppressed": idx.suppressed,
    }


def _rebuilt(agent: Agent) -> Agent:
    fresh: SchemaMemory = copy.deepcopy(agent.memory)
    fresh.touched()
    return Agent(fresh, max_depth=agent.max_depth, max_expansions=agent.max_expansions)


def _check_same(
    agent: Agent, world: WorldState, repertoire: list, probes: list[tuple[Planner, State]]
) -> None:
    ref = _rebuilt(agent)
    # planners kept across steps, each asked about one fixed state: their reused sweeps must
    # still equal a fresh sweep after whatever was learnt elsewhere
    for planner, state in probes:
        assert planner.distances(state) == ref.planner.distances(state)
    mem, fmem = agent.memory, ref.memory
    wl = mem._exciting(world)
    raw, app, ex = mem.specific_index().evaluate(mem, wl)
    fresh_index = SpecificIndex()
    fraw, fapp, fex = fresh_index.evaluate(fmem, wl)
    assert np.array_equal(mem.specific_index().schema_ids, fresh_index.schema_ids)
    assert raw.tobytes() == fraw.tobytes()  # bit for bit
    assert np.array_equal(app, fapp) and np.array_equal(ex, fex)
    assert set(mem.specific_index().counter_examples) == set(fresh_index.counter_examples)
    cond = frozenset(o for o in wl if mem.ontology.is_condition(o))
    assert agent.planner.distances(cond) == ref.planner.distances(cond)
    assert _index_contents(agent.planner.index()) == _index_contents(ref.planner.index())
    e1, e2 = agent.excite(world), ref.excite(world)
    assert e1.candidates == e2.candidates
    # generalised instances are scored from cached instances and memoised terms: the same
    # numbers as Alg. 1 transcribed on a freshly bound instance, bit for bit
    for c in e1.candidates:
        s = mem.schemas[c.schema_id]
        if s.generalised:
            e, bd = excite_direct(mem, s._make_instance(dict(c.binding)), wl, c.distance)
            assert (e, bd.raw) == (c.excitation, c.raw), s
    assert e1.selected == e2.selected
    conds = world.conditions(mem.ontology)
    assert [mem.tried_in(a, conds) for a in repertoire] == [
        fmem.tried_in(a, conds) for a in repertoire
    ]
    d1, d2 = agent.decide(world, repertoire), ref.decide(world, repertoire)
    assert (d1.reason, d1.primitive) == (d2.reason, d2.primitive)
    assert (d1.instance.key if d1.instance else None) == (
        d2.instance.key if d2.instance else None
    )


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    seed=st.integers(0, 10_000),
    n_fields=st.integers(3, 7),
    n_objects=st.integers(1, 2),
    max_expansions=st.sampled_from([3, 40, 2000]),
    with_words=st.booleans(),
)
def test_incremental_indexes_match_a_full_rebuild(
    seed: int, n_fields: int, n_objects: int, max_expansions: int, with_words: bool
) -> None:
    rng = np.random.default_rng(seed)
    fields = [int(f) for f in rng.choice(np.arange(1, 40), size=n_fields, replace=False)]
    far = {fields[-1]} if n_fields > 3 else set()
    world = ToyAdept(fields, far=far, fetch_to=[fields[0]])
    for i in range(1, n_objects + 1):
        world.objects[i] = int(rng.choice(fields))
    agent = Agent(SchemaMemory(config=MemoryConfig()), max_expansions=max_expansions)
    probes: list[tuple[Planner, State]] = []
    for f in fields:
        for extra in ([], [Observation("touch")]):
            state = frozenset([obj(1, f), *extra])
            probes.append((Planner(agent.memory, max_expansions=max_expansions), state))
    for step in range(45):
        if rng.random() < 0.15:  # the caregiver moves a block
            oid = int(rng.integers(1, n_objects + 1))
            world.objects[oid] = int(rng.choice(fields))
        world.words = [str(rng.choice(["touch", "blue", "this"]))] if (
            with_words and rng.random() < 0.4) else []
        if step % 3 == 0 or step > 35:
            _check_same(agent, world.perceive(), world.repertoire(), probes)
        play_step(agent, world)
    _check_same(agent, world.perceive(), world.repertoire(), probes)


def test_a_changed_prediction_rewrites_only_that_row() -> None:
    """The row of a schema whose predicted outcome changes is rewritten (its old entries go to
    the dead row) and the sums equal a fresh index's."""
    m = SchemaMemory()
    a = m.new_schema([obj(1, 3)], ToyAdept([1]).repertoire()[0], [obj(1, 3), Observation("touch")])
    m.new_schema([obj(1, 4)], ToyAdept([1]).repertoire()[0], [obj(1, 5)])
    world = [obj(1, 3), Observation("touch")]
    before = m.specific_index().evaluate(m, world)[0].copy()
    for _ in range(3):
        a.record([obj(1, 5)])
    m.changed(a)
    after, _, _ = m.specific_index().evaluate(m, world)
    fresh, _, _ = SpecificIndex().evaluate(m, world)
    assert after.tobytes() == fresh.tobytes()
    assert after[0] != before[0] and after[1] == before[1]


def _check_batch(agent: Agent, world: WorldState, monkeypatch) -> int:
    """Every instance scored in one batch (:func:`excite_values`) equals it scored alone
    (:func:`excite_value`) and Alg. 1 transcribed (:func:`excite_direct`), bit for bit, at
    distances 0-3; the ranked candidates are in the order of one plain sort."""
    mem = agent.memory
    wl = mem._exciting(world)
    cond = world.conditions(mem.ontology)
    dist = agent.planner.distances(frozenset(o for o in wl if mem.ontology.is_condition(o)))
    items: list[tuple[Instance, int]] = []
    for s in mem.schemas:
        insts = s.instances(cond) if s.generalised else [s.instantiate()]
        items += [(inst, (s.id + k) % 4) for k, inst in enumerate(insts)]
    items += [(mem.schemas[sid].instantiate(dict(b)), d) for (sid, b), d in dist.items()]
    monkeypatch.setattr(excitation, "BATCH_MIN", 1)
    batched = excite_values(mem, items, PassTerms(mem, wl))
    alone = [excite_value(mem, inst, PassTerms(mem, wl), d) for inst, d in items]
    direct = [excite_direct(mem, inst, wl, d) for inst, d in items]
    assert batched == alone
    assert [(v[0].hex(), v[1].hex()) for v in batched] == [
        (e.hex(), bd.raw.hex()) for e, bd in direct]
    ex = agent.excite(world)
    ranked = ex.candidates
    plain = [Candidate(c.schema_id, c.binding, c.excitation, c.raw, c.distance) for c in ranked]
    plain.sort(key=lambda c: (-c.excitation, c.schema_id, c.binding))
    assert ranked == plain and all(type(c) is Candidate for c in ranked)
    return len(items)


@settings(max_examples=10, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 10_000), n_fields=st.integers(3, 6), with_words=st.booleans())
def test_batched_excitation_equals_each_instance_alone(
    seed: int, n_fields: int, with_words: bool, monkeypatch
) -> None:
    rng = np.random.default_rng(seed)
    fields = [int(f) for f in rng.choice(np.arange(1, 40), size=n_fields, replace=False)]
    world = ToyAdept(fields, far={fields[-1]}, fetch_to=[fields[0]])
    for i in (1, 2):
        world.objects[i] = int(rng.choice(fields))
    world.colours[2] = "red"
    agent = Agent(SchemaMemory(config=MemoryConfig()), max_expansions=200)
    scored = 0
    for step in range(40):
        if rng.random() < 0.2:
            world.objects[int(rng.integers(1, 3))] = int(rng.choice(fields))
        world.words = [str(rng.choice(["touch", "blue", "red"]))] if (
            with_words and rng.random() < 0.5) else []
        if step % 4 == 3 or step > 34:
            scored += _check_batch(agent, world.perceive(), monkeypatch)
        play_step(agent, world)
    assert scored > 0


def _spec_arrays(idx: SpecificIndex) -> dict[str, object]:
    out: dict[str, object] = {
        k: (getattr(idx, k).view.dtype.str, getattr(idx, k).view.tobytes())
        for k in ("_ids", "_exec", "_pre_len", "_post_rows", "_post_cols", "_pre_rows",
                  "_pre_cols", "_assoc_rows", "_assoc_cols", "_assoc_n")
    }
    out.update(obs=list(idx.obs), obs_ids=list(idx.obs_ids.items()), row_of=idx.row_of,
               names=idx.action_names,
               row_post=list(zip(idx._row_pred, idx._row_post_first, strict=True)),
               row_assoc=list(zip(idx._row_assoc, idx._row_assoc_first, strict=True)))
    return out


def _chain_index(idx: _Index) -> dict[str, object]:
    """Everything an _Index holds, in its order (lists, dict insertion orders)."""
    return {
        "by_pre": [(o, list(ids)) for o, ids in idx.by_pre.items()],
        "no_pre": list(idx.no_pre), "general": list(idx.general),
        "posts": [(k, [(p, list(ids)) for p, ids in pool.items()])
                  for k, pool in idx.posts.items()],
        "gen_posts": [(shape, [(names, [(vals, list(ids.items())) for vals, ids in bv.items()])
                               for names, bv in bn.items()])
                      for shape, bn in idx.gen_posts.items()],
        "known_types": idx.known_types, "structural": list(idx.structural),
        "general_pre": list(idx.general_pre), "suppressed": idx.suppressed,
        "predicted": list(idx._predicted.items()),
        "n_ids": idx.n_ids,
    }


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), n_fields=st.integers(3, 7), with_words=st.booleans())
def test_full_rebuilds_equal_schema_by_schema_indexing(
    seed: int, n_fields: int, with_words: bool
) -> None:
    """The full rebuilds made in one pass (:meth:`SpecificIndex._add_rows`, columns mapped by
    object identity first; :meth:`_Index._rebuild`, the per-schema calls inlined) hold exactly
    what indexing the schemas one by one holds — every array byte for byte, every id and
    observation order, every list and dict in its order — at every few steps of randomised
    play (objects moved, words heard, generalisation on), split into two appends or not."""
    rng = np.random.default_rng(seed)
    fields = [int(f) for f in rng.choice(np.arange(1, 40), size=n_fields, replace=False)]
    world = ToyAdept(fields, far={fields[-1]}, fetch_to=[fields[0]])
    world.objects[1] = int(rng.choice(fields))
    agent = Agent(SchemaMemory(config=MemoryConfig()))
    checked = 0
    for step in range(40):
        if rng.random() < 0.2:
            world.objects[1] = int(rng.choice(fields))
        world.words = [str(rng.choice(["touch", "blue"]))] if (
            with_words and rng.random() < 0.4) else []
        play_step(agent, world)
        if step % 5 != 4:
            continue
        mem = agent.memory
        spec = [s for s in mem.schemas if not s.generalised]
        one_by_one = SpecificIndex()
        for s in spec:
            one_by_one._add_row(s)
        whole, split = SpecificIndex(), SpecificIndex()
        whole._add_rows(spec)
        k = int(rng.integers(0, len(spec) + 1))
        split._add_rows(spec[:k])
        split._add_rows(spec[k:])
        assert _spec_arrays(whole) == _spec_arrays(one_by_one) == _spec_arrays(split)
        rebuilt, applied = _Index(), _Index()
        rebuilt._rebuild(mem)
        applied._apply(mem, range(len(mem.schemas)))
        assert _chain_index(rebuilt) == _chain_index(applied)
        checked += 1
    assert checked == 8


def _play_trace(seed: int, n_fields: int, with_words: bool, intern: bool) -> tuple[list, Agent]:
    """Randomised play; per step the decision, the full ranked candidate list and the
    learning events."""
    rng = np.random.default_rng(seed)
    fields = [int(f) for f in rng.choice(np.arange(1, 40), size=n_fields, replace=False)]
    world = ToyAdept(fields, far={fields[-1]}, fetch_to=[fields[0]])
    world.objects[1] = int(rng.choice(fields))
    memory = SchemaMemory(config=MemoryConfig())
    if not intern:
        memory.observations = lambda o: o  # type: ignore[assignment,method-assign]
    agent = Agent(memory)
    trace: list = []
    for _ in range(40):
        if rng.random() < 0.2:
            world.objects[1] = int(rng.choice(fields))
        world.words = [str(rng.choice(["touch", "blue"]))] if (
            with_words and rng.random() < 0.4) else []
        before = world.perceive()
        ranked = [(c.schema_id, c.binding, c.excitation, c.raw, c.distance)
                  for c in agent.excite(before).candidates]
        d, events = play_step(agent, world)
        got = (d.instance.schema.id, d.instance.binding) if d.instance else None
        trace.append((got, str(d.primitive), ranked,
                      [(e.kind, e.schema_id, e.detail) for e in events]))
    return trace, agent


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), n_fields=st.integers(3, 7), with_words=st.booleans())
def test_interned_observations_change_no_decision_and_are_shared(
    seed: int, n_fields: int, with_words: bool
) -> None:
    """A memory shares one object per distinct observation (``SchemaMemory.observations``):
    the same play with the interning replaced by the identity gives the same decisions, the
    same ranked candidates bit for bit, the same events and the same saved memory; and every
    observation the schemas hold is the memory's one object for its value."""
    from pschema.agent.persist import memory_to_json

    shared, a = _play_trace(seed, n_fields, with_words, intern=True)
    plain, b = _play_trace(seed, n_fields, with_words, intern=False)
    assert shared == plain
    assert memory_to_json(a.memory) == memory_to_json(b.memory)
    intern = a.memory.observations
    held = 0
    for s in a.memory.schemas:
        obs = [*s.pre, *s.pre_set, *s.associations]
        obs += [o for slot in s.slots.values() for o in slot.counts]
        assert all(intern(o) is o for o in obs)
        held += len(obs)
    assert held > len(intern) > 0  # shared: fewer objects than references


def test_the_interner_keeps_apart_what_prints_apart() -> None:
    """``1``, ``1.0``, ``True``, ``0.0`` and ``-0.0`` are equal or hash alike but are different
    observations to a log: one object per exact value, and an equal value's first object."""
    from pschema.agent.observation import Interner

    intern = Interner()
    vals = [1, 1.0, True, 0.0, -0.0, "1"]
    firsts = [intern(Observation("x", v=v)) for v in vals]
    assert len({id(o) for o in firsts}) == len(vals) == len(intern)
    for v, o in zip(vals, firsts, strict=True):
        again = intern(Observation("x", v=v))
        assert again is o and repr(again.get("v")) == repr(v) and type(again.get("v")) is type(v)
    # a schema made through a memory holds the memory's objects, one per value
    from pschema.agent import Action

    m = SchemaMemory()
    a, b = Observation("touch", id=1), Observation("touch", id=1)
    move = Action.of("move", j1=1)
    s1 = m.new_schema([a], move, [b, Observation("visual", id=2, field=3)])
    s2 = m.new_schema([b], Action.of("move", j1=2), [Observation("visual", id=2, field=3)])
    assert s1.pre[0] is a and s1.predicted()[0] is a and s2.pre[0] is a
    assert s2.predicted()[0] is s1.predicted()[1]
