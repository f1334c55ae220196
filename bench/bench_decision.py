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
# ``--code DIR`` runs the benchmark against another copy of pschema (e.g. a ``git archive`` of
# the commit before incremental indexes): the baseline of the replay, measured the same way
CODE = Path(sys.argv[sys.argv.index("--code") + 1]) if "--code" in sys.argv else ROOT
sys.path.insert(0, str(CODE))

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
    arm movements (600 above 40k schemas), post-conditions the finger's arrival field, the context, and for a third
    a block pushed to a new field (so chain distances have something to find)."""
    rng = np.random.default_rng(seed)
    m = SchemaMemory()
    world = sorted(synthetic_world().conditions(m.ontology), key=Observation.sort_key)
    # 231 contexts (1-3 of the 11 observations) x 200 actions give 46,200 distinct schemas: a
    # larger memory needs a larger repertoire (600 actions for 100k)
    j2s = 10 if n <= 40000 else 30
    actions = [Action.of("move", j1=j1, j2=j2) for j1 in range(20) for j2 in range(j2s)]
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
        def nothing(i: int) -> None:
            pass

        def update(i: int, a: Agent = agent) -> None:
            _learn_update(a, world, i)

        def create(i: int, a: Agent = agent) -> None:
            _learn_create(a, world, i)

        def rebuild(i: int, m: SchemaMemory = m) -> None:
            m.touched()

        warm = time_decide(agent, world, actions, nothing, reps)
        upd = time_decide(agent, world, actions, update, reps)
        new = time_decide(agent, world, actions, create, reps)
        full = time_decide(agent, world, actions, rebuild, reps)
        rows.append((n, n_app, warm, upd, new, full))
    print("Decision step, every schema applicable (median ms)")
    print(f"{'schemas':>8} | {'applicable':>10} | {'warm':>8} | {'after update':>12} | "
          f"{'after creation':>14} | {'full rebuild (baseline)':>23}")
    print("-" * 92)
    for n, n_app, warm, upd, new, full in rows:
        print(f"{n:>8} | {n_app:>10} | {warm:>8.1f} | {upd:>12.1f} | {new:>14.1f} | "
              f"{full:>23.1f}")


# -- replay: a real run's memory and world states ----------------------------------------------
def _world(msg) -> WorldState:
    return WorldState(Observation(o.type, dict(o.props)) for o in msg.observations)


def replay_times(run_dir: Path, *, rebuild: bool, limit: int | None) -> tuple[list[float], int, int]:
    """Feed a run's logged world states and actions back through a fresh agent: time every
    play decision with the memory as it was at that step, then learn from the logged outcome.
    ``rebuild`` makes every cache rebuild from scratch after each learning step (the old path).
    Returns (decision times, decisions matching the log, decisions)."""
    from pschema.agent.observation import action_from_json
    from pschema.body.registry import make_embodiment
    from pschema.log.reader import read_log
    from pschema.run.api import prepare
    from pschema.run.events import ActionMsg, WorldStateMsg
    from pschema.run.loop import memory_config

    job = prepare(run_dir / "config.resolved.yaml")
    cur = job.curriculum
    log = read_log(run_dir / "log.mcap", topics=["/world/state", "/agent/action"])
    seed = int(log.metadata.get("seed", cur.seed))
    body = make_embodiment(cur.robot.scene, dict(cur.robot.params), "state", seed)
    repertoire = body.actions()
    stage_actions = {
        st.name: (set(st.constraints.actions) if st.constraints.actions is not None else None)
        for st in cur.stages
    }
    memory = SchemaMemory(body.ontology, memory_config(cur))
    planner = cur.agent.planner
    agent = Agent(memory, max_depth=planner.max_depth, max_expansions=planner.max_expansions)
    worlds: dict[tuple[int, str], WorldStateMsg] = {}
    for w in log.messages("/world/state", WorldStateMsg):
        worlds[(w.step, w.phase)] = w
    times: list[float] = []
    same = 0
    for a in log.messages("/agent/action", ActionMsg):
        if limit is not None and a.step > limit:
            break
        before, after = _world(worlds[(a.step, "before")]), _world(worlds[(a.step, "after")])
        if a.reason != "goal":
            t = time.perf_counter()
            d = agent.decide(before, repertoire, stage_actions.get(a.stage))
            times.append(time.perf_counter() - t)
            got = (d.instance.schema.id, dict(d.instance.binding)) if d.instance else (None, {})
            same += got == (a.schema_id, a.binding)
        prim = action_from_json(a.action.model_dump())
        inst = None if a.schema_id is None else memory.schemas[a.schema_id].instantiate(a.binding)
        memory.learn(before, after, inst, prim)  # type: ignore[arg-type]
        if rebuild:
            memory.touched()
    return times, same, len(times)


def _record_scenario3(out: Path) -> Path:
    import subprocess

    subprocess.run(
        [sys.executable, "-m", "pschema", "run", str(ROOT / "curricula/experiments/exp03_scenario3.yaml"),
         "--seed", "0", "--perception", "state", "--out", str(out), "--quiet"],
        check=True, env={**__import__("os").environ, "PYTHONPATH": str(CODE)},
    )
    return sorted(out.glob("*/*/log.mcap"))[-1].parent


def pct(xs: list[float], q: float) -> float:
    return float(np.percentile(np.asarray(xs), q)) * 1e3


def replay(run_dir: Path | None, limit: int | None, baseline_code: Path | None) -> None:
    if run_dir is None:
        run_dir = _record_scenario3(Path("/tmp/pschema_bench_decision"))
    rows = []
    for label, rebuild in (("incremental", False), ("rebuild every cache after learning", True)):
        times, same, n = replay_times(run_dir, rebuild=rebuild, limit=limit)
        rows.append((label, n, same, statistics.median(times) * 1e3, pct(times, 95),
                     max(times) * 1e3, sum(times)))
    if baseline_code is not None:
        import json
        import subprocess

        r = subprocess.run(
            [sys.executable, __file__, "replay-json", "--run", str(run_dir), "--code",
             str(baseline_code)] + (["--limit", str(limit)] if limit else []),
            check=True, capture_output=True, text=True,
        )
        times, same, n = json.loads(r.stdout.strip().splitlines()[-1])
        rows.append((f"code at {baseline_code}", n, same, statistics.median(times) * 1e3,
                     pct(times, 95), max(times) * 1e3, sum(times)))
    print(f"Replay of {run_dir} (decision step per logged play step, ms)")
    print(f"{'path':>36} | {'decisions':>9} | {'as logged':>9} | {'median':>7} | {'p95':>7} | "
          f"{'max':>8} | {'total s':>7}")
    print("-" * 100)
    for label, n, same, med, p95, mx, tot in rows:
        print(f"{label:>36} | {n:>9} | {same:>9} | {med:>7.2f} | {p95:>7.2f} | {mx:>8.1f} | "
              f"{tot:>7.1f}")


# -- thesis scale: Exp. 3 scenario 3 with ~100 reachable fields ---------------------------------
def _thesis_run(code: Path, out: Path, max_steps: int | None) -> dict[str, object]:
    """One end-to-end run of the thesis-scale curriculum with the pschema at ``code``."""
    import json
    import os
    import resource
    import subprocess

    cur = ROOT / "curricula/experiments/exp03_scenario3_thesis_scale.yaml"
    cmd = [sys.executable, "-m", "pschema", "run", str(cur), "--perception", "state", "--out",
           str(out), "--quiet"]
    if max_steps is not None:
        cmd += ["--set", f"stages.0.end.max_steps={max_steps}"]
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    # from the code's folder: ``python -m`` puts the working directory ahead of PYTHONPATH
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, cwd=code,
                   env={**os.environ, "PYTHONPATH": str(code)})
    wall = time.perf_counter() - t
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    run = sorted(out.glob("*/*/summary.json"))[-1]
    summary = json.loads(run.read_text())
    counts = summary["memory_counts"]
    return {"steps": int(summary["steps"]), "schemas": counts["schemas"], "generalised": counts["generalised"],
            "wall": wall, "cpu": cpu}


def thesis(out: Path, baseline: Path | None, max_steps: int | None) -> None:
    import shutil

    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)
    runs = [("this code", CODE)] + ([("baseline", baseline)] if baseline else [])
    rows = [(name, _thesis_run(code, out / name.replace(" ", "_"), max_steps))
            for name, code in runs]
    cap = f", first {max_steps} steps" if max_steps else ""
    print(f"Thesis-scale Exp. 3 scenario 3 (state perception, end to end{cap})")
    print(f"{'code':>10} | {'steps':>6} | {'schemas':>7} | {'generalised':>11} | {'wall s':>7} | "
          f"{'CPU s':>7} | thesis schemas")
    print("-" * 78)
    for name, r in rows:
        print(f"{name:>10} | {r['steps']:>6} | {r['schemas']:>7} | {r['generalised']:>11} | "
              f"{r['wall']:>7.1f} | {r['cpu']:>7.1f} | 19244")
    print("(wall time depends on the machine's load; CPU time is what the run itself used)")


# -- whole step: learn + decide, both kinds of learning step, and the rebuild (issue 28) -------
def step_memory(n: int) -> tuple[SchemaMemory, list[Action]]:
    """:func:`synthetic_memory` plus each action's result in the empty context (what babbling
    leaves, Fig. 3.10): an action tried in a new context then has a simplest context, so the
    generaliser runs Alg. 3 over the whole similar set, as in Exp. 3."""
    m, actions = synthetic_memory(n)
    for k, a in enumerate(actions):
        m.new_schema([], a, [finger(1 + k % 100)])
    return m, actions


def _learn_create_known(agent: Agent, actions: list[Action], i: int) -> None:
    """A creation in a new context (block 9 somewhere never seen) with a known action, which
    lands the finger where it does in the empty context."""
    k = (7 * i) % len(actions)
    before = WorldState([finger(0), block(9, 300 + i)])
    after = WorldState([finger(1 + k % 100), block(9, 300 + i)])
    agent.memory.learn(before, after, None, actions[k])


def step_times(sizes: list[int], repeats: int, create_sizes: list[int] | None,
               load_sizes: list[int] | None = None) -> list[dict]:
    """Per size: medians (wall and CPU ms) of a warm decision, a whole step with an update, a
    whole step with a creation in a new context, and a full rebuild (``touched()`` then the
    decision that rebuilds every index); a load at the sizes in ``load_sizes`` (None: all)."""
    return [_step_row(n, repeats, create_sizes is None or n in create_sizes,
                      load_sizes is None or n in load_sizes) for n in sizes]


def _step_row(n: int, repeats: int, with_create: bool, with_load: bool = True) -> dict:
    world = synthetic_world()
    m, actions = step_memory(n)
    agent = Agent(m)
    agent.decide(world, actions)
    reps = repeats if n <= 20000 else max(3, repeats // 2)
    row: dict = {"n": n}

    def timed(name: str, fn: Callable[[int], None], k: int) -> None:
        wall, cpu = [], []
        for i in range(k):
            t, c = time.perf_counter(), time.process_time()
            fn(i)
            wall.append(time.perf_counter() - t)
            cpu.append(time.process_time() - c)
        row[name] = (median_ms(wall), median_ms(cpu))

    def warm(i: int) -> None:
        agent.decide(world, actions)

    def update(i: int) -> None:
        _learn_update(agent, world, i)
        agent.decide(world, actions)

    def create(i: int) -> None:
        _learn_create_known(agent, actions, i)
        agent.decide(world, actions)

    def rebuild(i: int) -> None:
        m.touched()
        agent.decide(world, actions)

    timed("warm", warm, reps)
    timed("update", update, reps)
    if with_create:
        timed("create", create, reps)
    timed("rebuild", rebuild, max(3, reps // 3))
    if with_load:
        row["load"] = _load_times(m, lambda a: a.decide(world, actions), max(3, reps // 3))
    return row


def _load_times(m: SchemaMemory, decide: Callable[[Agent], object], k: int,
                agent_kw: dict | None = None) -> tuple[float, float]:
    """Median CPU ms of loading ``m`` from the file the code saves (``persist.load_memory``:
    read, parse, check — the checksum of a file this code wrote, where the code has one, else
    the whole validation — and make the memory), and of the first decision on it: every object
    new, nothing cached."""
    import tempfile

    from pschema.agent import persist

    objs, first = [], []
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "memory.json"
        persist.save_memory(m, path)
        for _ in range(k):
            c = time.process_time()
            agent = Agent(persist.load_memory(path), **(agent_kw or {}))
            c1 = time.process_time()
            decide(agent)
            objs.append(c1 - c)
            first.append(time.process_time() - c1)
    # CPU: the file to a memory / the first decision (every index built from scratch)
    return median_ms(objs), median_ms(first)


# -- a real run's memory: load, rebuild and decide (issue 28) -----------------------------------
def rebuild_times(run_dir: Path, repeats: int) -> dict:
    """On the memory a real run saved (``memory.json``) and the world of its last logged play
    step: the decision warm and right after a learning step (the last logged step learnt again
    from a copy), a full rebuild (``touched()`` + decision) and a load (JSON to memory +
    decision). Median (wall, CPU) ms."""
    import copy
    import json

    from pschema.agent import persist
    from pschema.agent.observation import action_from_json
    from pschema.log.reader import read_log
    from pschema.run.api import prepare
    from pschema.run.events import ActionMsg, WorldStateMsg

    job = prepare(run_dir / "config.resolved.yaml")
    cur = job.curriculum
    planner = cur.agent.planner
    kw = {"max_depth": planner.max_depth, "max_expansions": planner.max_expansions}
    data = json.loads((run_dir / "memory.json").read_text())
    log = read_log(run_dir / "log.mcap", topics=["/world/state", "/agent/action"])
    worlds = {(w.step, w.phase): w for w in log.messages("/world/state", WorldStateMsg)}
    last = [a for a in log.messages("/agent/action", ActionMsg) if a.reason != "goal"][-1]
    before = _world(worlds[(last.step, "before")])
    after = _world(worlds[(last.step, "after")])
    base = persist.memory_from_json(data)
    agent = Agent(base, **kw)
    agent.excite(before)
    row: dict = {"n": len(base), "run": str(run_dir)}

    def timed(name: str, prep: Callable[[], Agent], k: int) -> None:
        wall, cpu = [], []
        for _ in range(k):
            a = prep()
            t, c = time.perf_counter(), time.process_time()
            a.excite(before)
            wall.append(time.perf_counter() - t)
            cpu.append(time.process_time() - c)
        row[name] = (median_ms(wall), median_ms(cpu))

    def warm() -> Agent:
        return agent

    def learnt() -> Agent:
        a = copy.deepcopy(agent)  # caches as after a learning step: learn the last step again
        inst = None if last.schema_id is None else a.memory.schemas[last.schema_id].instantiate(
            last.binding)
        a.memory.learn(before, after, inst, action_from_json(last.action.model_dump()))  # type: ignore[arg-type]
        return a

    def rebuilt() -> Agent:
        agent.memory.touched()
        return agent

    timed("warm", warm, repeats)
    timed("learnt", learnt, repeats)
    timed("rebuild", rebuilt, repeats)
    row["load"] = _load_times(base, lambda a: a.excite(before), repeats, kw)
    return row


def rebuild(run_dir: Path, repeats: int, baseline: Path | None) -> None:
    import json
    import subprocess

    runs = [("this code", rebuild_times(run_dir, repeats))]
    if baseline is not None:
        r = subprocess.run(
            [sys.executable, __file__, "rebuild-json", "--code", str(baseline), "--run",
             str(run_dir.resolve()), "--repeats", str(repeats)],
            check=True, capture_output=True, text=True, cwd=baseline,
        )
        runs.append((f"baseline {baseline}", json.loads(r.stdout.strip().splitlines()[-1])))
    print(f"A real run's memory ({runs[0][1]['n']} schemas, {run_dir}): median ms, wall / CPU")
    cols = [("warm", "warm decision"), ("learnt", "decision after learning"),
            ("rebuild", "touched() + decision"), ("load", "load: file->memory / 1st (CPU)")]
    print(f"{'code':>24} | " + " | ".join(f"{c:>25}" for _, c in cols))
    print("-" * (27 + 28 * len(cols)))
    for name, row in runs:
        cells = [f"{row[k][0]:>11.1f} / {row[k][1]:>11.1f}" for k, _ in cols]
        print(f"{name[-24:]:>24} | " + " | ".join(cells))


def step(sizes: list[int], repeats: int, baseline: Path | None, baseline_create: list[int],
         load_sizes: list[int] | None = None) -> None:
    import json
    import subprocess

    proc = None
    if baseline is not None:
        # the baseline measured at the same time, in its own process (CPU times are per
        # process; on a shared machine both then see the same load)
        proc = subprocess.Popen(
            [sys.executable, __file__, "step-json", "--code", str(baseline), "--sizes",
             ",".join(map(str, sizes)), "--repeats", str(repeats), "--create-sizes",
             ",".join(map(str, baseline_create))]
            + (["--load-sizes", ",".join(map(str, load_sizes))] if load_sizes else []),
            stdout=subprocess.PIPE, text=True, cwd=baseline,
        )
    runs = [("this code", step_times(sizes, repeats, None, load_sizes))]
    if proc is not None:
        out, _ = proc.communicate()
        if proc.returncode:
            raise SystemExit(f"baseline failed ({proc.returncode})")
        runs.append((f"baseline {baseline}", json.loads(out.strip().splitlines()[-1])))
    print("Whole step (learn + decide), every schema applicable: median ms, wall / CPU")
    cols = [("warm", "warm decision"), ("update", "step: update"),
            ("create", "step: creation, known action"), ("rebuild", "full rebuild + decision"),
            ("load", "load: file->memory / 1st decision (CPU)")]
    print(f"{'code':>24} | {'schemas':>7} | " + " | ".join(f"{c:>29}" for _, c in cols))
    print("-" * (38 + 32 * len(cols)))
    for name, rows in runs:
        for row in rows:
            cells = []
            for key, _ in cols:
                v = row.get(key)
                cells.append(f"{'not run':>29}" if v is None else f"{v[0]:>15.1f} / {v[1]:>11.1f}")
            print(f"{name[-24:]:>24} | {row['n']:>7} | " + " | ".join(cells))
    print("(baseline creation steps only at the sizes given by --baseline-create-sizes: "
          "its Alg. 3 search is quadratic in the similar set)")


# -- the peer scenario: the full ranking after learn() at N = 800 (issue 28) ------------------
def ranking_times(n: int, repeats: int, creations: int = 12) -> dict:
    """The workload Dev-PSchema is timed on: ``n`` schemas, every one applicable, plus the
    generalised schemas ``creations`` creation steps in new contexts make (~400 generalised
    instances at n = 800, most reached by chains). Per repeat a learning step (an update) then
    the full ranking: :meth:`Agent.excite` and its sorted :attr:`Excitation.candidates`
    (median wall / CPU ms of each part and of both)."""
    world = synthetic_world()
    m, actions = step_memory(n)
    agent = Agent(m)
    for i in range(creations):
        _learn_create_known(agent, actions, i)
    assert agent.excite(world).candidates  # warm: every instance and sweep cached
    parts: dict[str, tuple[list[float], list[float]]] = {
        k: ([], []) for k in ("excite", "candidates", "ranking")}
    n_cand = n_general = 0
    for i in range(repeats):
        _learn_update(agent, world, i)
        t, c = time.perf_counter(), time.process_time()
        ex = agent.excite(world)
        t1, c1 = time.perf_counter(), time.process_time()
        cands = ex.candidates
        t2, c2 = time.perf_counter(), time.process_time()
        for k, (w, cpu) in (("excite", (t1 - t, c1 - c)), ("candidates", (t2 - t1, c2 - c1)),
                            ("ranking", (t2 - t, c2 - c))):
            parts[k][0].append(w)
            parts[k][1].append(cpu)
        n_cand = len(cands)
        n_general = sum(1 for x in cands if m.schemas[x.schema_id].generalised)
    row: dict = {"n": len(m), "n_candidates": n_cand, "generalised_instances": n_general}
    for k, (w, cpu) in parts.items():
        row[k] = (median_ms(w), median_ms(cpu))
    return row


def ranking(n: int, repeats: int, baseline: Path | None) -> None:
    import json
    import subprocess

    runs = [("this code", ranking_times(n, repeats))]
    if baseline is not None:
        r = subprocess.run(
            [sys.executable, __file__, "ranking-json", "--code", str(baseline), "--sizes",
             str(n), "--repeats", str(repeats)],
            check=True, capture_output=True, text=True, cwd=baseline,
        )
        runs.append((f"baseline {baseline}", json.loads(r.stdout.strip().splitlines()[-1])))
    print("Full ranking after learn(), every schema applicable: median ms, wall / CPU")
    cols = [("excite", "excite()"), ("candidates", "sorted candidates"),
            ("ranking", "full ranking")]
    print(f"{'code':>24} | {'schemas':>7} | {'cands':>5} | {'gen.':>4} | "
          + " | ".join(f"{c:>19}" for _, c in cols))
    for name, row in runs:
        cells = [f"{row[k][0]:>8.2f} / {row[k][1]:>8.2f}" for k, _ in cols]
        print(f"{name[-24:]:>24} | {row['n']:>7} | {row['n_candidates']:>5} | "
              f"{row['generalised_instances']:>4} | " + " | ".join(cells))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("part", nargs="?", default="step",
                    choices=["synthetic", "replay", "thesis", "step", "rebuild", "ranking", "all",
                             "replay-json", "step-json", "rebuild-json", "ranking-json"],
                    help="which benchmark (default: step, the whole agent step; `make bench`)")
    ap.add_argument("--sizes", default="1000,20000,100000")
    ap.add_argument("--repeats", type=int, default=9)
    ap.add_argument("--run", type=Path, default=None, help="run directory to replay")
    ap.add_argument("--limit", type=int, default=None, help="replay only up to this step")
    ap.add_argument("--baseline-code", type=Path, default=None,
                    help="also replay with this copy of pschema (e.g. the previous commit)")
    ap.add_argument("--code", type=Path, default=None, help=argparse.SUPPRESS)
    ap.add_argument("--out", type=Path, default=Path("/tmp/pschema_bench_thesis"))
    ap.add_argument("--max-steps", type=int, default=None,
                    help="thesis: stop both runs after this many steps (the baseline is slow)")
    ap.add_argument("--create-sizes", default=None, help=argparse.SUPPRESS)
    ap.add_argument("--baseline-create-sizes", default="1000",
                    help="step: sizes at which the baseline times a creation step")
    ap.add_argument("--load-sizes", default=None,
                    help="step: sizes at which the load column is timed (default: all)")
    args = ap.parse_args()
    load_sizes = [int(x) for x in args.load_sizes.split(",")] if args.load_sizes else None
    if args.part == "step-json":
        import json

        cs = [int(x) for x in args.create_sizes.split(",")] if args.create_sizes else None
        print(json.dumps(step_times([int(x) for x in args.sizes.split(",")], args.repeats, cs,
                                    load_sizes)))
        return
    if args.part in ("ranking", "ranking-json"):
        import json

        n = int(args.sizes.split(",")[0]) if args.sizes != ap.get_default("sizes") else 800
        if args.part == "ranking-json":
            print(json.dumps(ranking_times(n, args.repeats)))
        else:
            ranking(n, args.repeats, args.baseline_code)
        return
    if args.part == "step":
        step([int(x) for x in args.sizes.split(",")], args.repeats, args.baseline_code,
             [int(x) for x in args.baseline_create_sizes.split(",")], load_sizes)
        return
    if args.part in ("rebuild", "rebuild-json"):
        import json

        if args.run is None:
            raise SystemExit("rebuild needs --run RUN_DIR (a run directory with memory.json)")
        if args.part == "rebuild-json":
            print(json.dumps(rebuild_times(args.run, args.repeats)))
        else:
            rebuild(args.run, args.repeats, args.baseline_code)
        return
    if args.part == "replay-json":
        import json

        times, same, n = replay_times(args.run, rebuild=False, limit=args.limit)
        print(json.dumps([times, same, n]))
        return
    if args.part in ("synthetic", "all"):
        synthetic([int(s) for s in args.sizes.split(",")], args.repeats)
    if args.part in ("replay", "all"):
        replay(args.run, args.limit, args.baseline_code)
    if args.part in ("thesis", "all"):
        thesis(args.out, args.baseline_code, args.max_steps)


if __name__ == "__main__":
    main()
