"""The chain-distance sweep's memoised lookups give exactly the plain calls' result (issue 28).

``Planner._sweep`` asks the same things of the same observations thousands of times after a
rebuild (successor states, condition states, which generalised schemas an added observation may
enable, one-pattern bindings); :class:`pschema.agent.chain._SweepMemo` answers each once. At
every step of randomised play on both toy bodies (objects moved and held, words said,
generalisation on, search bounds small enough to be hit), a planner with the memo and one with
:class:`_DirectSweepMemo` (the plain calls) sweep from the current state and from fixed probe
states: the distances must be equal, in the same order.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pschema.agent import Observation
from pschema.agent.chain import Planner, _DirectSweepMemo, _SweepMemo
from pschema.agent.controller import Agent
from pschema.agent.memory import MemoryConfig, SchemaMemory
from pschema.agent.observation import WorldState
from tests.agent.toyworld import ToyAdept, ToyICub, obj, play_step


def _same_sweeps(agent: Agent, states: list[frozenset[Observation]], max_expansions: int) -> int:
    n = 0
    for state in states:
        memo = Planner(agent.memory, max_expansions=max_expansions)
        direct = Planner(agent.memory, max_expansions=max_expansions)
        direct.sweep_memo = _DirectSweepMemo
        got, want = memo.distances(state), direct.distances(state)
        assert list(got.items()) == list(want.items())
        n += len(got)
    return n


def _conditions(agent: Agent, world: WorldState) -> frozenset[Observation]:
    onto = agent.memory.ontology
    return frozenset(o for o in world.observations if onto.is_condition(o))


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), max_expansions=st.sampled_from([3, 40, 2000]))
def test_memoised_sweep_equals_the_plain_sweep_on_the_adept(seed: int, max_expansions: int) -> None:
    rng = np.random.default_rng(seed)
    fields = [int(f) for f in rng.choice(np.arange(1, 40), size=5, replace=False)]
    world = ToyAdept(fields, far={fields[-1]}, fetch_to=[fields[0]])
    world.objects[1] = int(rng.choice(fields))
    agent = Agent(SchemaMemory(config=MemoryConfig()), max_expansions=max_expansions)
    probes = [frozenset([obj(1, f)]) for f in fields[:3]]
    found = 0
    for step in range(40):
        if rng.random() < 0.2:
            world.objects[1] = int(rng.choice(fields))
        world.words = [str(rng.choice(["touch", "blue"]))] if rng.random() < 0.3 else []
        if step % 4 == 0 or step > 30:
            found += _same_sweeps(agent, [_conditions(agent, world.perceive()), *probes],
                                  max_expansions)
        play_step(agent, world)
    assert found, "no sweep found a chain: not the case under test"


@pytest.mark.parametrize("seed", [0, 1, 2, 3])  # seeds whose play generalises (checked below)
def test_memoised_sweep_equals_the_plain_sweep_on_the_icub(seed: int) -> None:
    rng = np.random.default_rng(seed)
    spots = [(float(x), float(y)) for x in (-20, 0, 20) for y in (-10, 10)]
    world = ToyICub(spots, unreachable={spots[-1]}, fetch_to=[spots[0]])
    world.objects[1] = spots[int(rng.integers(len(spots)))]
    agent = Agent(SchemaMemory(config=MemoryConfig()), max_expansions=200)
    for step in range(50):
        if rng.random() < 0.15 and world.holding is None:
            world.objects[1] = spots[int(rng.integers(len(spots)))]
        if step % 5 == 0 or step > 40:
            _same_sweeps(agent, [_conditions(agent, world.perceive())], 200)
        play_step(agent, world)
    assert agent.memory.generalised(), "the play generalised nothing: not the case under test"


def test_one_pattern_bindings_equal_bind_all() -> None:
    """The memoised one-pattern bindings are Schema.bindings' list, in its order."""
    m = SchemaMemory()
    pat = Observation("visual", id="$a", colour="$c", field="$f")
    g = m.new_schema([pat], __import__("pschema.agent").agent.Action.of("move", j=1),
                     [pat.replace(field=3)], kind="generalised")
    memo = _SweepMemo(m.ontology, [g])
    state = frozenset([obj(1, 4), obj(2, 5, "red"), Observation("touch", id=1),
                       Observation("visual", id=3, colour="red")])
    by_type: dict[str, list[Observation]] = {}
    for o in sorted(state, key=Observation.sort_key):
        by_type.setdefault(o.type, []).append(o)
    for _ in range(2):  # the second time from the memo
        got = memo.bindings(g, by_type)
        want = g.bindings(state)
        assert got == want and [list(b) for b in got] == [list(b) for b in want]
    assert len(got) == 2
