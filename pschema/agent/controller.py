"""The decision layer: what to do next in play and goal modes (§3.4, §3.3, §5.6–5.8).

Pure: the run loop (``pschema.run``) executes the primitive actions chosen here on an
embodiment and feeds the world states back. Nothing here knows which robot it drives.
"""

from __future__ import annotations

from collections.abc import Collection, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pschema.agent.chain import Plan, Planner
from pschema.agent.excitation import no_chains
from pschema.agent.memory import Excitation, SchemaMemory
from pschema.agent.observation import Action, Observation, TargetAction, WorldState
from pschema.agent.schema import Instance


@dataclass
class Decision:
    """What the agent chose: a schema instance (or a never-tried primitive) and why."""

    instance: Instance | None
    primitive: Action | None  # set for a never-tried action (initial learning, §5.1)
    excitation: Excitation | None
    reason: str  # untried | excitation | bored | chain | goal

    @property
    def schema_id(self) -> int | None:
        return None if self.instance is None else self.instance.schema.id


@dataclass
class Resolution:
    """The primitive actions that carry out one instance; target actions go via a plan."""

    steps: list[Instance]
    plan: Plan | None = None
    #: the schema instance actually carried out (and learnt about): the selected one, or the
    #: first schema of the chain that leads to its pre-conditions (§3.3, Alg. 1 distance > 1)
    executed: Instance | None = None

    @property
    def ok(self) -> bool:
        return bool(self.steps)


@dataclass
class Agent:
    """SchemaMemory + intrinsic motivation + planner (docs/ARCHITECTURE.md §2)."""

    memory: SchemaMemory
    planner: Planner = field(init=False)
    max_depth: int = 4
    max_expansions: int = 2000
    use_chains: bool = True
    #: how a tie for the highest excitation is broken (the thesis does not say, §3.4): "first"
    #: keeps the first schema in memory order (a scan's maximum), "seeded" draws among the
    #: tied candidates from ``tie_seed`` (its own stream: no other draw changes),
    #: "seeded_bindings" draws only among the tied bindings of the selected schema (which
    #: object), the older schema winning a tie between schemas
    ties: str = "first"
    tie_seed: int = 0

    def __post_init__(self) -> None:
        if self.ties not in ("first", "seeded", "seeded_bindings"):
            raise ValueError(f"ties must be 'first', 'seeded' or 'seeded_bindings', "
                             f"not {self.ties!r}")
        self.planner = Planner(
            self.memory, max_depth=self.max_depth, max_expansions=self.max_expansions
        )
        self._tie_rng = np.random.default_rng([self.tie_seed, 0x7469])  # "ti"

    def _break_tie(self, ex: Excitation) -> None:
        """Seeded tie-breaking: the selection is drawn among the equally excited candidates
        (so a tie between two blocks does not go to the alphabetically first colour)."""
        tied = ex.tied()
        if self.ties == "seeded_bindings":
            sid = ex.selected.schema_id  # type: ignore[union-attr]
            tied = [c for c in tied if c.schema_id == sid]
        if len(tied) > 1:
            ex.selected = tied[int(self._tie_rng.integers(len(tied)))]

    # -- play (§3.4) -----------------------------------------------------------------------
    def excite(self, world: WorldState, actions: Collection[str] | None = None) -> Excitation:
        dist = (lambda m, st: self.planner.distances(st)) if self.use_chains else no_chains
        return self.memory.excite(world, actions=actions, distance=dist)

    def decide(
        self,
        world: WorldState,
        repertoire: Sequence[Action],
        actions: Collection[str] | None = None,
    ) -> Decision:
        """Pick the next schema: a primitive never tried *in this context* first (no schema
        with it applies here: "an action which would cause a new schema to be created would be
        considered more exciting", 2010 paper), else the most excited one.

        When nothing is excited the agent is 'bored' (§3.4.1) and runs the least-executed
        applicable schema, so play never stalls.
        """
        cond = world.conditions(self.memory.ontology)
        for a in repertoire:
            if (actions is None or a.name in actions) and not self.memory.tried_in(a, cond):
                return Decision(None, a, None, "untried")
        ex = self.excite(world, actions)
        if ex.selected is not None and self.ties != "first":
            self._break_tie(ex)
        if ex.selected is not None:
            return Decision(self.memory.instance_of(ex.selected), None, ex, "excitation")
        applicable = [c for c in ex.candidates if c.distance == 1]
        if applicable:
            c = min(
                applicable,
                key=lambda c: (self.memory.schemas[c.schema_id].executions, c.schema_id, c.binding),
            )
            return Decision(self.memory.instance_of(c), None, ex, "bored")
        for a in repertoire:
            if actions is None or a.name in actions:
                return Decision(None, a, ex, "bored")
        return Decision(None, None, ex, "nothing available")

    def resolve(self, inst: Instance, world: WorldState, _depth: int = 0) -> Resolution:
        """Turn an instance into primitive steps; a target action is planned for with its
        parent schema excluded (Fig. 3.12), recursively for nested targets.

        A selected schema whose pre-conditions do not hold now (chain distance > 1, Alg. 1)
        is never acted out of context: its excitation came from the chain that reaches it
        ("making the entire series of actions required ... interesting", §3.3), so the
        first schema of that chain is carried out instead (``Resolution.executed``); the
        next decision re-evaluates from the state it produced (§3.3: "during the execution of
        a chain the robot evaluates the success of the predictions").
        """
        if _depth == 0:
            cond = world.conditions(self.memory.ontology)
            if not set(inst.pre) <= cond:
                return self._towards(inst, world)
        if isinstance(inst.action, Action):
            return Resolution([inst], executed=inst)
        if _depth > self.max_depth:
            return Resolution([])
        plan = self.planner.plan(world, inst.action.target, exclude={inst.schema.id})
        if plan and not plan.steps:
            # The target already holds (e.g. the hand is already there): still act, with the
            # simplest schema that achieves it from here.
            direct = self._direct(world, inst.action.target, exclude={inst.schema.id})
            return Resolution([direct] if direct is not None else [], plan, inst)
        if not plan:
            return Resolution([], plan)
        steps: list[Instance] = []
        for st in plan.steps:
            sub = self.memory.schemas[st.schema_id].instantiate(dict(st.binding))
            if isinstance(sub.action, TargetAction):
                r = self.resolve(sub, world, _depth + 1)
                if not r.ok:
                    return Resolution([], plan)
                steps.extend(r.steps)
            else:
                steps.append(sub)
        return Resolution(steps, plan, inst)

    def _towards(self, inst: Instance, world: WorldState) -> Resolution:
        """The first step of a chain from ``world`` to ``inst``'s pre-conditions (§3.3)."""
        plan = self.planner.plan(world, list(inst.pre), exclude={inst.schema.id})
        if not plan or not plan.steps:
            return Resolution([], plan)
        first = plan.steps[0]
        sub = self.memory.schemas[first.schema_id].instantiate(dict(first.binding))
        r = self.resolve(sub, world, 1)
        if not r.ok:
            return Resolution([], plan)
        return Resolution(r.steps, plan, sub)

    def _direct(
        self, world: WorldState, target: Sequence[Observation], exclude: Collection[int]
    ) -> Instance | None:
        state = world.conditions(self.memory.ontology)
        best: tuple[tuple[float, int, int], Instance] | None = None
        for s in self.planner.relevant(target, exclude):
            if isinstance(s.action, TargetAction):
                continue
            for i in s.instances(state):
                if not set(target) <= set(i.post):
                    continue
                p = min((i.probability(t) for t in target), default=1.0)
                key = (-p, len(s.pre), s.id)
                if best is None or key < best[0]:
                    best = (key, i)
        return None if best is None else best[1]

    # -- goals (§3.3, §5.6–5.8) ------------------------------------------------------------
    def plan(self, world: WorldState | Iterable[Observation], goal: Iterable[Observation]) -> Plan:
        return self.planner.plan(world, list(goal))

    def record_useful_chain(self, schema_ids: Sequence[int]) -> None:
        """Remember a chain that achieved a goal (used to predict others' goals, §3.8)."""
        chain = tuple(schema_ids)
        if len(chain) >= 1 and chain not in self.memory.useful_chains:
            self.memory.useful_chains.append(chain)


@dataclass
class GoalRun:
    """Executes a goal: plan, then per step re-check and instantiate from the *real* state,
    re-planning from the current state on a mismatch (§5.7, §5.8)."""

    agent: Agent
    goal: tuple[Observation, ...]
    plan: Plan | None = None
    cursor: int = 0
    replans: int = 0
    max_replans: int = 5
    executed: list[int] = field(default_factory=list)
    log: list[dict[str, Any]] = field(default_factory=list)

    def achieved(self, world: WorldState) -> bool:
        return all(Planner._holds(g, frozenset(world.observations)) for g in self.goal)

    def next_step(self, world: WorldState) -> Instance | None:
        """The next instance to execute, bound against the real state; None when done/failed."""
        if self.achieved(world):
            return None
        cond = world.conditions(self.agent.memory.ontology)
        if self.plan is None:
            self.plan = self.agent.plan(world, self.goal)
            self.cursor = 0
            self.log.append({"event": "plan", "plan": self.plan.to_json()})
        if self.plan and self.cursor < len(self.plan.steps):
            st = self.plan.steps[self.cursor]
            s = self.agent.memory.schemas[st.schema_id]
            insts = s.instances(cond)
            if insts:
                # prefer the binding the plan predicted, else the real state's first binding
                for inst in insts:
                    if inst.binding == st.binding:
                        return inst
                return insts[0]
        if self.replans >= self.max_replans:
            return None
        self.replans += 1
        self.plan = self.agent.plan(world, self.goal)
        self.cursor = 0
        self.log.append({"event": "replan", "plan": self.plan.to_json()})
        if not self.plan or not self.plan.steps:
            return None
        st = self.plan.steps[0]
        insts = self.agent.memory.schemas[st.schema_id].instances(cond)
        return insts[0] if insts else None

    def advance(self, inst: Instance) -> None:
        self.executed.append(inst.schema.id)
        if self.plan and self.cursor < len(self.plan.steps):
            if self.plan.steps[self.cursor].schema_id == inst.schema.id:
                self.cursor += 1
            else:
                self.plan = None  # executed something off-plan: plan again next time

    def finish(self, world: WorldState) -> bool:
        ok = self.achieved(world)
        if ok and self.executed:
            self.agent.record_useful_chain(self.executed)
        return ok
