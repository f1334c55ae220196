"""Schema chaining and planning (§3.3): Dijkstra over predicted world states.

A vertex is a predicted world state; an edge is an applicable schema instance, whose
successor state replaces the observations of the same identity with the instance's predicted
post-conditions (docs/ALGORITHMS.md). The cost of an edge is one step plus ``-log p`` of the
*relevant* predicted observations only — those the goal asks for (§3.2.2) — so an unreliable
side effect (the pointing schema's arrival place) does not make a plan look worse than it is.

Search is bounded (depth and expansions) and restricted to schemas *relevant* to the goal,
found by regression from the goal through post- to pre-conditions. Target actions are single
edges while planning and are resolved by a sub-plan, with their parent schema excluded
(Fig. 3.12), when executed. The same machinery gives excitation its chain distances (Alg. 1).
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Collection, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from pschema.agent.matching import bind_all
from pschema.agent.observation import Observation, WorldState, is_variable

if TYPE_CHECKING:
    from pschema.agent.memory import SchemaMemory
    from pschema.agent.schema import Instance, Schema

State = frozenset[Observation]
BindingKey = tuple[tuple[str, Any], ...]


@dataclass(frozen=True)
class PlanStep:
    """One step of a plan: the schema, its binding in the *predicted* state, the prediction."""

    schema_id: int
    binding: BindingKey
    predicted_state: State

    def to_json(self) -> dict[str, Any]:
        return {"schema": self.schema_id, "binding": dict(self.binding)}


@dataclass
class Plan:
    """A chain of schemas from a state to a goal, or the reason there is none."""

    steps: list[PlanStep] = field(default_factory=list)
    cost: float = 0.0
    found: bool = True
    reason: str = ""
    expansions: int = 0
    bound_hit: str | None = None

    def __bool__(self) -> bool:
        return self.found

    @property
    def schema_ids(self) -> tuple[int, ...]:
        return tuple(s.schema_id for s in self.steps)

    def to_json(self) -> dict[str, Any]:
        return {
            "found": self.found,
            "reason": self.reason,
            "cost": self.cost,
            "expansions": self.expansions,
            "bound_hit": self.bound_hit,
            "steps": [s.to_json() for s in self.steps],
        }


def unify(a: Observation, b: Observation) -> bool:
    """Could ``a`` and ``b`` describe the same observation (variables match anything)?"""
    if a.type != b.type or len(a.props) != len(b.props):
        return False
    for (ka, va), (kb, vb) in zip(a.props, b.props, strict=True):
        if ka != kb:
            return False
        if is_variable(va) or is_variable(vb):
            continue
        if va != vb:
            return False
    return True


def apply_prediction(memory: SchemaMemory, state: State, post: Iterable[Observation]) -> State:
    """The predicted successor: post-conditions replace observations of the same identity."""
    onto = memory.ontology
    post = list(post)
    keys = {onto.identity_key(p) for p in post}
    kept = [o for o in state if onto.identity_key(o) not in keys]
    return frozenset(kept + post)


class _Index:
    """Lookup tables over the memory for fast applicability and relevance (rebuilt on change).

    ``by_pre`` maps an observation to the specific schemas needing it, ``no_pre`` lists the
    specific schemas applicable anywhere, ``posts`` maps each distinct non-self predicted
    observation to the schemas predicting it, and ``pre_obs`` is every concrete pre-condition.
    """

    def __init__(self, memory: SchemaMemory) -> None:
        self.version = memory.version
        self.by_pre: dict[Observation, list[int]] = {}
        self.no_pre: list[int] = []
        self.general: list[int] = []
        self.posts: dict[str, dict[Observation, list[int]]] = {}
        self.target_schemas: list[int] = []
        onto = memory.ontology
        for s in memory.schemas:
            if s.generalised:
                self.general.append(s.id)
            elif not s.pre:
                self.no_pre.append(s.id)
            else:
                for o in s.pre:
                    self.by_pre.setdefault(o, []).append(s.id)
            pre = set(s.pre)
            for p in s.predicted():
                if p in pre:
                    continue  # unchanged context is not an effect of the schema
                if not onto.is_self(p):
                    self.posts.setdefault(p.type, {}).setdefault(p, []).append(s.id)
                else:
                    self.posts.setdefault("__self__", {}).setdefault(p, []).append(s.id)
        # generalised effects grouped by (pool, type, property names): a concrete observation
        # can only unify with patterns of its own shape
        # ...and within a shape by the values of their concrete properties, so a concrete
        # observation finds the patterns it unifies with by dictionary lookups
        self.gen_posts: dict[
            tuple[str, str, tuple[str, ...]],
            dict[tuple[str, ...], dict[tuple[Any, ...], list[int]]],
        ] = {}
        for t, pool in self.posts.items():
            for p, ids in pool.items():
                if p.generalised:
                    shape = (t, p.type, tuple(k for k, _ in p.props))
                    names = tuple(k for k, v in p.props if not is_variable(v))
                    vals = tuple((type(v), v) for k, v in p.props if not is_variable(v))
                    by_names = self.gen_posts.setdefault(shape, {}).setdefault(names, {})
                    by_names.setdefault(vals, []).extend(ids)
        self.pre_obs = frozenset(self.by_pre)
        self.known_types = frozenset(o.type for s in memory.schemas for o in s.predicted())
        self.general_pre = [o for i in self.general for o in memory.schemas[i].pre]


class Planner:
    """Bounded Dijkstra over predicted states (§3.3)."""

    def __init__(
        self,
        memory: SchemaMemory,
        *,
        max_depth: int = 4,
        max_expansions: int = 2000,
        step_cost: float = 1.0,
    ) -> None:
        self.memory = memory
        self.max_depth = max_depth
        self.max_expansions = max_expansions
        self.step_cost = step_cost
        self._idx: _Index | None = None
        self.regression_truncated = False

    def index(self) -> _Index:
        if self._idx is None or self._idx.version != self.memory.version:
            self._idx = _Index(self.memory)
        return self._idx

    # -- relevance -------------------------------------------------------------------------
    def relevant(self, goal: Sequence[Observation], exclude: Collection[int] = ()) -> list[Schema]:
        return [self.memory.schemas[i] for i in sorted(self.levels(goal, exclude))]

    def levels(self, goal: Sequence[Observation], exclude: Collection[int] = ()) -> dict[int, int]:
        """Schemas that can contribute to ``goal`` within ``max_depth`` steps (regression).

        Returns ``{schema id: level}``, the level being the fewest steps from that schema to
        the goal. Only a schema's *effects* (predicted observations not among its
        pre-conditions) count, and pre-condition patterns are matched against non-self effects
        only (the robot's own body is never a pre-condition); goal observations may name the
        self (a target action such as 'hand at $x,$y').
        """
        idx = self.index()
        onto = self.memory.ontology
        wanted: set[Observation] = set(goal)
        chosen: dict[int, int] = {}
        frontier = list(goal)
        first = True
        for level in range(1, self.max_depth + 1):
            new_wanted: list[Observation] = []
            for w in frontier:
                pools = [w.type]
                if first and (onto.is_self(w) or w.generalised):
                    pools.append("__self__")
                for key in pools:
                    pool = idx.posts.get(key, {})
                    if not w.generalised:
                        hits = list(pool.get(w, ()))
                        shape = (key, w.type, tuple(k for k, _ in w.props))
                        wp = w.properties
                        for names, by_vals in idx.gen_posts.get(shape, {}).items():
                            vals = tuple((type(wp[n]), wp[n]) for n in names)
                            hits += by_vals.get(vals, ())
                    else:
                        hits = [i for p, ids in pool.items() if unify(p, w) for i in ids]
                    for i in hits:
                        if i in chosen or i in exclude:
                            continue
                        chosen[i] = level
                        new_wanted.extend(self.memory.schemas[i].pre)
            first = False
            frontier = [w for w in new_wanted if w not in wanted]
            wanted.update(frontier)
            if not frontier:
                break
        else:
            self.regression_truncated = bool(frontier)
            return chosen
        self.regression_truncated = False
        return chosen

    def _edges(
        self,
        state: State,
        schemas: Sequence[Schema] | None,
        suppressed: Mapping[int, set[State]],
        only_needing: Iterable[Observation] | None = None,
    ) -> list[Instance]:
        """Applicable instances in ``state``; ``schemas=None`` means every schema (indexed).

        With ``only_needing``, only specific schemas with one of those pre-conditions (and all
        generalised ones) are considered: what *became* applicable after a step.
        """
        # the body (and what it holds) never binds pre-conditions
        cond = WorldState(state).conditions(self.memory.ontology)
        if schemas is None:
            idx = self.index()
            mem = self.memory.schemas
            ids: set[int] = set()
            if only_needing is None:
                ids.update(idx.no_pre)
                keys: Iterable[Observation] = cond
            else:
                keys = only_needing
            for o in keys:
                ids.update(idx.by_pre.get(o, ()))
            ids.update(idx.general)
            schemas = [mem[i] for i in sorted(ids)]
        out: list[Instance] = []
        for s in schemas:
            for inst in s.instances(cond):
                if s.generalised and inst.pre in suppressed.get(s.id, ()):
                    continue
                out.append(inst)
        return out

    # -- planning --------------------------------------------------------------------------
    def plan(
        self,
        state: Iterable[Observation],
        goal: Iterable[Observation],
        *,
        exclude: Collection[int] = (),
    ) -> Plan:
        """A cheapest chain from ``state`` to a state containing every ``goal`` observation."""
        memory = self.memory
        onto = memory.ontology
        start: State = frozenset(o for o in state if onto.is_condition(o))
        goal = [g for g in goal]
        if not goal:
            return Plan(found=False, reason="empty goal")
        if all(self._holds(g, start) for g in goal):
            return Plan(steps=[], cost=0.0, reason="goal already holds")
        idx = self.index()
        unknown = sorted({g.type for g in goal} - idx.known_types)
        if unknown:
            return Plan(
                found=False,
                reason=f"no schema predicts observations of type {', '.join(unknown)}",
            )
        # The robot's body is never a pre-condition, so a step that changes only the self can
        # enable nothing else: it is worth taking only when the goal is about the self.
        goal_mentions_self = any(onto.is_self(g) or g.generalised for g in goal)
        suppressed = _suppressed(memory)
        counter = itertools.count()
        heap: list[tuple[float, int, int, State, list[PlanStep]]] = [
            (0.0, next(counter), 0, start, [])
        ]
        best: dict[State, float] = {start: 0.0}
        expansions = 0
        bound_hit: str | None = None
        while heap:
            cost, _, depth, st, path = heapq.heappop(heap)
            if cost > best.get(st, math.inf):
                continue
            if path and all(self._holds(g, st) for g in goal):
                return Plan(steps=path, cost=cost, expansions=expansions)
            if depth >= self.max_depth:
                bound_hit = f"max_depth={self.max_depth}"
                continue
            if expansions >= self.max_expansions:
                bound_hit = f"max_expansions={self.max_expansions}"
                break
            expansions += 1
            # a schema whose effects are k steps from the goal is useful only with k steps left
            for inst in self._edges(st, None, suppressed):
                if inst.schema.id in exclude:
                    continue
                if not goal_mentions_self and all(
                    onto.is_self(p) or p in st for p in inst.post
                ):
                    continue
                nxt = apply_prediction(memory, st, inst.post)
                if nxt == st:
                    continue
                c = cost + self.step_cost + self._risk(inst, goal)
                if c < best.get(nxt, math.inf):
                    best[nxt] = c
                    step = PlanStep(inst.schema.id, inst.binding, nxt)
                    heapq.heappush(heap, (c, next(counter), depth + 1, nxt, path + [step]))
        if bound_hit is None and self.regression_truncated:
            bound_hit = f"max_depth={self.max_depth}"
        reason = "no chain of known schemas reaches the goal"
        if bound_hit:
            reason += f" within the search bounds ({bound_hit} reached)"
        return Plan(found=False, reason=reason, expansions=expansions, bound_hit=bound_hit)

    @staticmethod
    def _holds(goal: Observation, state: State) -> bool:
        if goal.generalised:
            return any(bind_all([goal], state))
        return goal in state

    @staticmethod
    def _risk(inst: Instance, goal: Sequence[Observation]) -> float:
        # §3.2.2: only the predicted observations the goal needs weigh on the edge.
        risk = 0.0
        for p in inst.post:
            if any(unify(p, g) for g in goal):
                prob = inst.probability(p)
                risk += -math.log(prob) if prob > 0 else 50.0
        return risk

    # -- chain distances for excitation (Alg. 1) -------------------------------------------
    def distances(
        self, state: Iterable[Observation], *, exclude: Collection[int] = ()
    ) -> dict[tuple[int, BindingKey], int]:
        """Chain distance of every instance reachable from ``state`` but not applicable now.

        One breadth-first sweep per decision step (not one search per schema): an instance that
        becomes applicable after a chain of ``k`` predicted steps has distance ``k + 1``. Only
        what a step *adds* can make a new schema applicable, so each level looks up just the
        schemas needing an added observation (and the few generalised ones).
        """
        memory = self.memory
        onto = memory.ontology
        start: State = frozenset(o for o in state if onto.is_condition(o))
        suppressed = _suppressed(memory)
        idx = self.index()
        if not idx.pre_obs and not idx.general:
            return {}
        mem = memory.schemas
        general = [mem[i] for i in idx.general if i not in exclude]
        now = [i for i in self._edges(start, None, suppressed) if i.schema.id not in exclude]
        applicable_now = {i.key for i in now}
        out: dict[tuple[int, BindingKey], int] = {}
        frontier: list[tuple[State, Instance]] = [(start, i) for i in now]
        budget = self.max_expansions
        for depth in range(2, self.max_depth + 1):
            nxt_frontier: list[tuple[State, Instance]] = []
            seen_states: set[State] = set()
            for st, inst in frontier:
                adds = [p for p in inst.post if p not in st and not onto.is_self(p)]
                if not adds:
                    continue
                nxt = apply_prediction(memory, st, inst.post)
                if nxt in seen_states:
                    continue
                seen_states.add(nxt)
                budget -= 1
                if budget < 0:
                    break
                cand_ids: set[int] = set()
                for p in adds:
                    cand_ids.update(idx.by_pre.get(p, ()))
                cands = [mem[i] for i in sorted(cand_ids) if i not in exclude]
                cands += [g for g in general if any(unify(p, q) for p in adds for q in g.pre)]
                if not cands:
                    continue
                cond = WorldState(nxt).conditions(onto)
                for s in cands:
                    for inst2 in s.instances(cond):
                        if s.generalised and inst2.pre in suppressed.get(s.id, ()):
                            continue
                        k = inst2.key
                        if k in applicable_now or k in out:
                            continue
                        out[k] = depth
                        nxt_frontier.append((nxt, inst2))
            frontier = nxt_frontier
            if not frontier or budget < 0:
                break
        return out


def _suppressed(memory: SchemaMemory) -> dict[int, set[State]]:
    out: dict[int, set[State]] = {}
    for s in memory.schemas:
        if s.kind == "counter_example" and s.parent is not None:
            out.setdefault(s.parent, set()).add(frozenset(s.pre))
    return out
