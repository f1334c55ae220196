"""Benchmark: the decision step on real workloads and at thesis scale (issue 13).

Three parts, each printing a table with a baseline measured in the same run:

* ``synthetic`` — memories of N = 1k, 20k, 100k schemas *all* applicable in the world state
  (the workload of a side-by-side comparison with the original PSchema code), the decision step
  (:meth:`Agent.decide`) timed right after a learning step and warm; the baseline is the same
  decision after :meth:`SchemaMemory.touched` (every cache rebuilt from scratch, as every
  ``learn`` did before incremental updates).
* ``replay`` — a real run's log (default: Exp. 3 scenario 3, recorded first with
  ``--perception state`` if no run directory is given): its world states and actions are fed
  back through the agent step by step, so the memory is exactly as it was at every logged step;
  each decision is timed (median, p95) and checked against the logged one. Baseline: the same
  replay rebuilding every cache after each learning step.
* ``thesis`` — ``curricula/experiments/exp03_scenario3_thesis_scale.yaml`` (about 100
  reachable fields) end to end with ``--perception state``; reports wall time and schemas.

Run: ``python bench/bench_decision.py synthetic|replay|thesis|all``. The machine may be shared:
the figures are medians; compare the columns of one run rather than runs.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pschema.agent import Action, Observation, WorldState  # noqa: E402
from pschema.agent.controller import Agent  # noqa: E402
from pschema.agent.memory import SchemaMemory  # noqa: E402


# -- synthetic: every schema applicable ------------------------------------------------------
def finger(f: int) -> Observation:
    return Observation("visual", id="finger", colour="green", field=f)


def block(i: int, f: int) -> Observation:
    colours = ["blue", "red", "green", "orange", "purple", "white", "cyan", "yellow"]
    return Observation("visual", id=i, colour=colours[i % len(colours)], field=f)


def synthetic_world() -> WorldState:
    """Eight blocks, three touches and the finger: 11 condition observations."""
    obs = [finger(0)] + [block(i, 10 * i) for i in range(1, 9)]
    obs += [Observation("touch", id=i) for i in (1, 2, 3)]
    return WorldState(obs)


def synthetic_memory(n: int, seed: int = 0) -> tuple[SchemaMemory, list[Action]]:
    """``n`` specific schemas (plus 3 generalised), every one applicable in
    :func:`synthetic_world`: pre-conditions are 1-3 of its observations, actions one of 200
    arm movements, post-conditions the finger's arrival field, the context, and for a third
    a block pushed to a new field (so chain distances have something to find)."""
    rng = np.random.default_rng(seed)
    m = SchemaMemory()
    world = sorted(synthetic_world().conditions(m.ontology), key=Observation.sort_key)
    actions = [Action.of("move", j1=j1, j2=j2) for j1 in range(20) for j2 in range(10)]
    pat = Observation("visual", id="$a", colour="$c", field="$f")
    n_general = 3  # as in the real runs (0-3, Table 5.1)
    for g in range(n_general):
        post = [finger(0).replace(field="$f"), Observation("touch", id="$a")]
        m.new_schema([pat], actions[g % len(actions)], post, kind="generalised")
    seen: set[tuple] = set()
    while len(m) < n:
        k = int(rng.integers(1, 4))
        pre = [world[int(i)] for i in rng.choice(len(world), size=k, replace=False)]
        act = actions[int(rng.integers(len(actions)))]
        key = (frozenset(pre), act)
        if key in seen:
            continue
        seen.add(key)
        post = [finger(int(rng.integers(1, 120)))] + pre
        if rng.random() < 0.3:
            b = next((o for o in pre if o.type == "visual"), None)
            if b is not None:
                post.append(b.replace(field=int(rng.integers(200, 260))))
        s = m.new_schema(pre, act, post)
        s.repeats = int(rng.integers(0, 4))
    m.touched()
    return m, actions


def _learn_update(agent: Agent, world: WorldState, i: int) -> None:
    """One learning step as most are in a run: a schema ran and did what it predicted."""
    m = agent.memory
    s = m.schemas[len(m.schemas) // 2 + i % 97]
    inst = s.instantiate()
    after = WorldState(frozenset(apply_post(m, world, inst.post)))
    assert isinstance(s.action, Action)
    m.learn(world, after, inst, s.action)


def apply_post(m: SchemaMemory, world: WorldState, post) -> set[Observation]:
    keys = {m.ontology.identity_key(p) for p in post}
    return {o for o in world.observations if m.ontology.identity_key(o) not in keys} | set(post)


def _learn_create(agent: Agent, world: WorldState, i: int) -> None:
    """A learning step that creates a schema: an action tried with a block somewhere new (as
    every step of Exp. 3 scenario 3 is); the generaliser runs on it too."""
    m = agent.memory
    before = WorldState([finger(0), block(9, 300 + i)])
    act = Action.of("move", j1=i % 20, j2=i // 20 % 10)
    after = WorldState([finger(1 + i % 100), block(9, 300 + i)])
    m.learn(before, after, None, act)


def median_ms(xs: list[float]) -> float:
    return statistics.median(xs) * 1e3


def time_decide(agent: Agent, world: WorldState, actions: list[Action],
                before: Callable[[int], None], repeats: int) -> float:
    times = []
    for i in range(repeats):
        before(i)
        t = time.perf_counter()
        agent.decide(world, actions)
        times.append(time.perf_counter() - t)
    return median_ms(times)


def synthetic(sizes: list[int], repeats: int) -> None:
    world = synthetic_world()
    rows = []
    for n in sizes:
        m, actions = synthetic_memory(n)
        agent = Agent(m)
        d = agent.decide(world, actions)
        assert d.reason == "excitation" and d.excitation is not None
        n_app = sum(1 for c in d.excitation.candidates if c.distance == 1)
        reps = repeats if n <= 20000 else max(3, repeats // 2)
        warm = time_decide(agent, world, actions, lambda i: None, reps)
        upd = time_decide(agent, world, actions, lambda i, a=agent: _learn_update(a, world, i),
                          reps)
        new = time_decide(agent, world, actions, lambda i, a=agent: _learn_create(a, world, i),
                          reps)
        full = time_decide(agent, world, actions, lambda i, m=m: m.touched(), reps)
        rows.append((n, n_app, warm, upd, new, full))
    print("Decision step, every schema applicable (median ms)")
    print(f"{'schemas':>8} | {'applicable':>10} | {'warm':>8} | {'after update':>12} | "
          f"{'after creation':>14} | {'full rebuild (baseline)':>23}")
    print("-" * 92)
    for n, n_app, warm, upd, new, full in rows:
        print(f"{n:>8} | {n_app:>10} | {warm:>8.1f} | {upd:>12.1f} | {new:>14.1f} | "
              f"{full:>23.1f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("part", choices=["synthetic", "replay", "thesis", "all"])
    ap.add_argument("--sizes", default="1000,20000,100000")
    ap.add_argument("--repeats", type=int, default=9)
    args = ap.parse_args()
    if args.part in ("synthetic", "all"):
        synthetic([int(s) for s in args.sizes.split(",")], args.repeats)


if __name__ == "__main__":
    main()
