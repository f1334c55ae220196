"""Benchmark: one full excitation pass, a decision step and a 3-step plan on large memories.

Builds synthetic memories (1k, 10k, 20k, 100k schemas; mixed specific and generalised, 3–6
observations each, properties drawn from small pools so values are reused as in a real run)
and a 10-observation world state, then prints the median time of:

* one full excitation pass over every schema and instantiation (indexed, as the agent runs it)
  next to a direct, unindexed transcription of Alg. 1 in the same run, with the speed-up;
* a decision step (excitation with chain distances + selection);
* planning a 3-step goal (point, touch, grasp) on an iCub-like memory.

Targets (issues 2 and 3): pass ≤ 20 ms at 20k schemas, no worse than linear 10k → 100k;
decision ≤ 50 ms and 3-step plan ≤ 50 ms at 20k. Run: ``python bench/bench_excitation.py``.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pschema.agent import Action, Observation, TargetAction, WorldState  # noqa: E402
from pschema.agent.controller import Agent  # noqa: E402
from pschema.agent.excitation import excite_direct  # noqa: E402
from pschema.agent.memory import SchemaMemory  # noqa: E402

GRID = [float(v) for v in range(-45, 50, 5)]  # 19 gaze values
COLOURS = ["red", "green", "blue", "yellow2", "purple", "orange", "cyan", "white"]


def hand(x: float, y: float) -> Observation:
    return Observation("visual", id="hand", colour="yellow", x=x, y=y)


def obj(i: int, x: float, y: float, reachable: bool = True) -> Observation:
    return Observation("visual", id=i, colour=COLOURS[i % len(COLOURS)], x=x, y=y,
                       reachable=reachable)


def build_memory(n: int, seed: int = 0) -> SchemaMemory:
    """A memory of ``n`` schemas: ~0.2% generalised, the rest specific, 3–6 observations."""
    rng = np.random.default_rng(seed)
    m = SchemaMemory()
    words = [Observation("word", word=w) for w in ("touch", "grasp", "drop", "this", "is", "red")]

    def pick() -> float:
        return GRID[int(rng.integers(len(GRID)))]

    # the generalised touching, pointing and grasping schemas (Fig. 5.3, 5.10, 5.14)
    pat = Observation("visual", id="$a", colour="$c", x="$x", y="$y", reachable=True)
    far = Observation("visual", id="$a", colour="$c", x="$x", y="$y", reachable=False)
    hpat = Observation("visual", id="hand", colour="yellow", x="$x", y="$y")
    general = [
        ([pat], TargetAction((hpat,)), [pat, hpat, Observation("touch", id="$a")]),
        ([far], TargetAction((hpat,)),
         [Observation("visual", id="$a", colour="$c", x=15.0, y=20.0, reachable=True), hpat]),
        ([pat, Observation("touch", id="$a")], Action.of("grasp"),
         [pat, hpat, Observation("holding", id="$a")]),
    ]
    n_general = max(len(general), n // 500)
    while len(m) < n:
        i = len(m)
        if i < n_general:
            pre, act, post = general[i % len(general)]
            if i >= len(general):  # further generalised shapes with a concrete colour
                pre = [p.replace(colour=COLOURS[i % len(COLOURS)]) if p.type == "visual"
                       and p.get("id") != "hand" else p for p in pre]
                post = [p.replace(colour=COLOURS[i % len(COLOURS)]) if p.type == "visual"
                        and p.get("id") != "hand" else p for p in post]
            m.new_schema(pre, act, post, kind="generalised")
            continue
        x, y = pick(), pick()
        n_pre = int(rng.integers(1, 3))
        pre = []
        for _ in range(n_pre):
            oid = int(rng.integers(1, 9))
            pre.append(obj(oid, pick(), pick(), bool(rng.random() < 0.8)))
        if rng.random() < 0.3:
            pre.append(Observation("touch", id=pre[0].get("id")))
        act = Action.of("reach", x=x, y=y) if rng.random() < 0.9 else Action.of(
            ["grasp", "press", "release"][int(rng.integers(3))])
        # a reach moves the hand; what was on the table stays; sometimes it is felt
        post = [hand(x, y)] + [o for o in pre if o.type == "visual"]
        if rng.random() < 0.5 and not any(o.type == "touch" for o in pre):
            post.append(Observation("touch", id=pre[0].get("id")))
        post = post[: max(1, 6 - len(pre))]
        s = m.new_schema(pre, act, post)
        s.repeats = int(rng.integers(0, 5))
        if rng.random() < 0.05:
            for w in rng.choice(words, size=2, replace=False):
                s.associations[w] = s.associations.get(w, 0) + 1
                m.schema_assoc_totals[w] = m.schema_assoc_totals.get(w, 0) + 1
    for o in list({o for s in m.schemas[:2000] for o in s.pre})[:500]:
        m.attention[o] = int(rng.integers(1, 6))
    m.touched()
    return m


def world_state() -> WorldState:
    obs = [hand(0.0, 0.0)]
    obs += [obj(i, GRID[2 * i], GRID[-2 * i], i != 3) for i in range(1, 6)]
    obs += [Observation("touch", id=1), Observation("touch", id=2)]
    obs += [Observation("word", word="touch"), Observation("word", word="red")]
    return WorldState(obs)


def direct_pass(m: SchemaMemory, world: WorldState) -> float:
    """Alg. 1 as written: every schema, every instantiation, scored by the plain loops."""
    wlist = world.sorted()
    cond = world.conditions(m.ontology)
    best = 0.0
    for s in m.schemas:
        insts = s.instances(cond) if s.generalised else [s.instantiate()]
        for inst in insts:
            d = 1 if inst.pre <= cond else 0
            e, _ = excite_direct(m, inst, wlist, d if d else 1)
            best = max(best, e if d else 0.0)
    return best


def timed(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="1000,10000,20000,100000")
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    world = world_state()
    rows = []
    for n in sizes:
        m = build_memory(n)
        m.excite(world)  # build the index once, as the agent does between changes
        indexed = timed(lambda m=m: m.excite(world), args.repeats)
        reps = args.repeats if n <= 20000 else 1
        direct = timed(lambda m=m: direct_pass(m, world), max(1, reps // 3))
        agent = Agent(m)
        agent.decide(world, [])
        decide = timed(lambda a=agent: a.decide(world, []), args.repeats)
        goal_world = WorldState([hand(0.0, 0.0), obj(7, GRID[3], GRID[4], reachable=False)])
        plan = agent.plan(goal_world, [Observation("holding", id=7)])
        assert plan and len(plan.steps) == 3, plan
        planning = timed(
            lambda a=agent, g=goal_world: a.plan(g, [Observation("holding", id=7)]), args.repeats
        )
        rows.append((n, indexed, direct, decide, planning))
    print("Excitation, decision and planning (median of repeats, seconds → ms)")
    print(f"{'schemas':>8} | {'pass (indexed)':>14} | {'pass (direct Alg.1)':>19} | "
          f"{'speed-up':>8} | {'decision step':>13} | {'3-step plan':>11}")
    print("-" * 90)
    for n, ind, dirc, dec, pl in rows:
        print(f"{n:>8} | {ind * 1e3:>11.2f} ms | {dirc * 1e3:>16.1f} ms | {dirc / ind:>7.0f}x | "
              f"{dec * 1e3:>10.2f} ms | {pl * 1e3:>8.2f} ms")
    by = {r[0]: r for r in rows}
    if 10000 in by and 100000 in by:
        growth = by[100000][1] / by[10000][1]
        print(f"\n10k → 100k indexed pass grows {growth:.1f}x for 10x the schemas "
              f"({'sub-linear or linear' if growth <= 10.5 else 'SUPER-LINEAR'})")
    if 20000 in by:
        _, ind, _, dec, pl = by[20000]
        ok = lambda v, t: "ok" if v <= t else "MISSED"  # noqa: E731
        print(f"targets at 20k: pass {ind*1e3:.1f} ms ≤ 20 ms {ok(ind, .02)}; "
              f"decision {dec*1e3:.1f} ms ≤ 50 ms {ok(dec, .05)}; "
              f"plan {pl*1e3:.1f} ms ≤ 50 ms {ok(pl, .05)}")


if __name__ == "__main__":
    main()
