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

import numpy as np

from pschema.agent.matching import bind_all, match_one
from pschema.agent.observation import GONE, Observation, WorldState, is_variable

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
    key = onto.identity_key
    keys = {key(p) for p in post}
    return frozenset([o for o in state if key(o) not in keys] + post)


class _Index:
    """Lookup tables over the memory for fast applicability and relevance.

    ``by_pre`` maps an observation to the specific schemas needing it, ``no_pre`` lists the
    specific schemas applicable anywhere, ``posts`` maps each distinct non-self predicted
    observation to the schemas predicting it (``__self__`` for the body's), ``gen_posts`` groups
    the generalised effects by shape and concrete values, ``suppressed`` holds the contexts of
    each generalised schema's counter-examples. Id collections are dicts used as ordered sets
    (``gen_posts`` counts, as two patterns of a schema may share a key); every consumer treats
    them as sets.

    Kept up to date from the memory's change log (:meth:`SchemaMemory.changes`): a new schema
    is added, a changed one has its effects moved when what it predicts changed; a new epoch
    rebuilds. :attr:`structure` counts the changes that can alter a chain (a new schema or a
    new prediction), so results over an unchanged structure can be reused.
    """

    def __init__(self) -> None:
        self.epoch = -1
        self.cursor = 0
        self.n_ids = 0
        self.by_pre: dict[Observation, list[int]] = {}
        self.no_pre: list[int] = []
        self.general: list[int] = []
        self.posts: dict[str, dict[Observation, dict[int, None]]] = {}
        # generalised effects grouped by (pool, type, property names): a concrete observation
        # can only unify with patterns of its own shape
        # ...and within a shape by the values of their concrete properties, so a concrete
        # observation finds the patterns it unifies with by dictionary lookups
        self.gen_posts: dict[
            tuple[str, str, tuple[str, ...]],
            dict[tuple[str, ...], dict[tuple[Any, ...], dict[int, int]]],
        ] = {}
        self.known_types: set[str] = set()
        #: (schema id, is new) for every change that can alter a chain, in order
        self.structural: list[tuple[int, bool]] = []
        self.general_pre: list[Observation] = []
        self.suppressed: dict[int, set[State]] = {}
        self._predicted: dict[int, tuple[Observation, ...]] = {}
        # a schema's effects are what it predicts (``_predicted``) outside its pre-conditions
        # (which never change): moved from its predicted tuple when that changes

    @property
    def pre_obs(self) -> frozenset[Observation]:
        return frozenset(self.by_pre)

    def sync(self, memory: SchemaMemory) -> None:
        pending = memory.changes_since(self.epoch, self.cursor)
        if pending is None:
            return
        rebuild, changed = pending
        if rebuild:
            self.__init__()  # type: ignore[misc]
            self.epoch = memory.change_epoch
            self.cursor = len(memory.changes)
            self._rebuild(memory)
            return
        self.cursor = len(memory.changes)
        self._apply(memory, changed)

    def _apply(self, memory: SchemaMemory, changed: Iterable[int]) -> None:
        """Index the schemas ``changed`` (new ones added, changed ones' effects moved)."""
        onto = memory.ontology
        is_self: dict[Observation, bool] = {}  # per observation, asked once per sync
        for sid in changed:
            s = memory.schemas[sid]
            if sid >= self.n_ids:
                self.n_ids = sid + 1
                self._add(s)
            predicted = s.predicted()
            old = self._predicted.get(sid)
            if predicted == old:
                continue
            self.structural.append((sid, False))
            self._predicted[sid] = predicted
            pre = s.pre_set
            for p in old or ():  # the effects filed before, in the order they were filed
                if p not in pre:
                    self._unpost(self._pool(onto, p, is_self), p, sid)
            for p in predicted:
                self.known_types.add(p.type)
                if p in pre:
                    continue  # unchanged context is not an effect of the schema
                me = is_self.get(p)
                if me is None:
                    me = is_self[p] = onto.is_self(p)
                key = p.type if not me else "__self__"
                self._post(key, p, sid)

    def _rebuild(self, memory: SchemaMemory) -> None:
        """What :meth:`sync` does for every schema of a new epoch (:meth:`_add`, then the
        effects as :meth:`_post` files them), the same operations in the same order, with
        the per-schema calls inlined (a full rebuild visits every schema)."""
        is_self_of = memory.ontology.is_self
        is_self: dict[Observation, bool] = {}
        structural, general, general_pre = self.structural, self.general, self.general_pre
        no_pre, by_pre, suppressed = self.no_pre, self.by_pre, self.suppressed
        known, posts, predicted_of = self.known_types, self.posts, self._predicted
        gen_key, gen_posts = self._gen_key, self.gen_posts
        for sid, s in enumerate(memory.schemas):
            # _add
            structural.append((sid, True))
            pre = s.pre
            if s.generalised:
                general.append(sid)
                general_pre.extend(pre)
            elif not pre:
                no_pre.append(sid)
            else:
                for o in pre:
                    ids = by_pre.get(o)
                    if ids is None:
                        by_pre[o] = [sid]
                    else:
                        ids.append(sid)
            if s.kind == "counter_example" and s.parent is not None:
                suppressed.setdefault(s.parent, set()).add(frozenset(pre))
            # the effects (nothing is filed for a fresh index yet)
            predicted = s.predicted()
            structural.append((sid, False))
            predicted_of[sid] = predicted
            pre_set = s.pre_set
            for p in predicted:
                known.add(p.type)
                if p in pre_set:
                    continue  # unchanged context is not an effect of the schema
                me = is_self.get(p)
                if me is None:
                    me = is_self[p] = is_self_of(p)
                key = p.type if not me else "__self__"
                pool = posts.get(key)
                if pool is None:
                    pool = posts[key] = {}
                ids_p = pool.get(p)
                if ids_p is None:
                    pool[p] = {sid: None}
                else:
                    ids_p[sid] = None
                if p.generalised:
                    shape, names, vals = gen_key(key, p)
                    gids = gen_posts.setdefault(shape, {}).setdefault(names, {}).setdefault(
                        vals, {})
                    gids[sid] = gids.get(sid, 0) + 1
        self.n_ids = len(memory.schemas)

    @property
    def structure(self) -> int:
        return len(self.structural)

    def _add(self, s: Schema) -> None:
        self.structural.append((s.id, True))
        if s.generalised:
            self.general.append(s.id)
            self.general_pre.extend(s.pre)
        elif not s.pre:
            self.no_pre.append(s.id)
        else:
            for o in s.pre:
                self.by_pre.setdefault(o, []).append(s.id)
        if s.kind == "counter_example" and s.parent is not None:
            self.suppressed.setdefault(s.parent, set()).add(frozenset(s.pre))

    @staticmethod
    def _pool(onto: Any, p: Observation, is_self: dict[Observation, bool]) -> str:
        """The pool of ``posts`` an effect ``p`` is filed in (its type, or the body's)."""
        me = is_self.get(p)
        if me is None:
            me = is_self[p] = onto.is_self(p)
        return p.type if not me else "__self__"

    @staticmethod
    def _gen_key(key: str, p: Observation) -> tuple[tuple, tuple[str, ...], tuple]:
        shape = (key, p.type, tuple(k for k, _ in p.props))
        names = tuple(k for k, v in p.props if not is_variable(v))
        vals = tuple((type(v), v) for k, v in p.props if not is_variable(v))
        return shape, names, vals

    def _post(self, key: str, p: Observation, sid: int) -> None:
        self.posts.setdefault(key, {}).setdefault(p, {})[sid] = None
        if p.generalised:
            shape, names, vals = self._gen_key(key, p)
            ids = self.gen_posts.setdefault(shape, {}).setdefault(names, {}).setdefault(vals, {})
            ids[sid] = ids.get(sid, 0) + 1

    def _unpost(self, key: str, p: Observation, sid: int) -> None:
        pool = self.posts[key]
        pool[p].pop(sid, None)
        if not pool[p]:
            del pool[p]
        if p.generalised:
            shape, names, vals = self._gen_key(key, p)
            by_names = self.gen_posts[shape]
            ids = by_names[names][vals]
            ids[sid] -= 1
            if not ids[sid]:
                del ids[sid]
            if not ids:
                del by_names[names][vals]
            if not by_names[names]:
                del by_names[names]
            if not by_names:
                del self.gen_posts[shape]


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
        self._idx = _Index()
        self.regression_truncated = False
        self._dist_cache: _Sweep | None = None
        #: what the chain-distance sweep asks per observation (tests swap in
        #: :class:`_DirectSweepMemo`, the plain calls, as the reference)
        self.sweep_memo: type[_SweepMemo] = _SweepMemo

    def index(self) -> _Index:
        self._idx.sync(self.memory)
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
        suppressed = idx.suppressed
        counter = itertools.count()
        heap: list[tuple[float, int, int, State, list[PlanStep]]] = [
            (0.0, next(counter), 0, start, [])
        ]
        best: dict[State, float] = {start: 0.0}
        # per search (nothing is learnt during one): does a predicted observation unify with
        # the goal; per instance, the identities its prediction replaces and its risk
        relevant: dict[Observation, bool] = {}
        post_keys: dict[tuple[int, BindingKey], tuple[frozenset[Any], list[Observation], float]] = {}
        idkey = onto.identity_key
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
            # apply_prediction for every edge of this state: the state's identities once
            keyed = [(idkey(o), o) for o in st]
            # a schema whose effects are k steps from the goal is useful only with k steps left
            for inst in self._edges(st, None, suppressed):
                if inst.schema.id in exclude:
                    continue
                if not goal_mentions_self and all(
                    onto.is_self(p) or p in st for p in inst.post
                ):
                    continue
                ik = (inst.schema.id, inst.binding)
                pk = post_keys.get(ik)
                if pk is None:
                    pk = post_keys[ik] = (frozenset(idkey(p) for p in inst.post), list(inst.post),
                                          self._risk(inst, goal, relevant))
                nxt = frozenset([o for k, o in keyed if k not in pk[0]] + pk[1])
                if nxt == st:
                    continue
                c = cost + self.step_cost + pk[2]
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
    def _risk(
        inst: Instance, goal: Sequence[Observation], relevant: dict[Observation, bool] | None = None
    ) -> float:
        # §3.2.2: only the predicted observations the goal needs weigh on the edge.
        # ``relevant`` memoises the unify test per observation within one search (pure).
        if relevant is None:
            relevant = {}
        risk = 0.0
        for p in inst.post:
            r = relevant.get(p)
            if r is None:
                r = relevant[p] = any(unify(p, g) for g in goal)
            if r:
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
        idx = self.index()
        if not idx.by_pre and not idx.general:
            return {}
        # The sweep depends only on the schemas and what they predict, the state and the
        # bounds: reuse it between steps that changed nothing it depended on (most learning
        # steps only count; a new schema needing nothing the sweep added is never reached).
        key = (idx.epoch, start, frozenset(exclude), self.max_depth, self.max_expansions)
        c = self._dist_cache
        if c is None or c.key != key or not c.still_valid(self.memory, idx):
            c = self._dist_cache = self._sweep(key, start, frozenset(exclude), idx)
        return dict(c.out)

    def _sweep(
        self, key: tuple[Any, ...], start: State, exclude: frozenset[int], idx: _Index
    ) -> _Sweep:
        memory = self.memory
        onto = memory.ontology
        mem = memory.schemas
        suppressed = idx.suppressed
        general = [mem[i] for i in idx.general if i not in exclude]
        cond = WorldState(start).conditions(onto)
        # The instances applicable now, in schema id order (as _edges lists them). A specific
        # schema predicting nothing new here starts no chain, so only those that add something
        # are listed; which specific schemas apply, and what they add, comes from the
        # excitation index at numpy speed.
        spec = memory.specific_index()
        app = spec.applicable(spec.present(cond))
        adds_now = spec.adds(memory, spec.present(start))
        starters = [
            int(i) for i in spec.schema_ids[np.flatnonzero(app & (adds_now > 0))]
            if int(i) not in exclude
        ]
        general_now: dict[int, list[Instance]] = {}
        for g in general:
            insts = [i for i in g.instances(cond) if i.pre not in suppressed.get(g.id, ())]
            if insts:
                general_now[g.id] = insts
        applicable_general = {i.key for insts in general_now.values() for i in insts}
        row_of = spec.row_of

        frontier: list[tuple[State, Instance]] = []
        for sid in heapq.merge(starters, sorted(general_now)):
            if sid in general_now:
                frontier += [(start, i) for i in general_now[sid]]
            else:
                frontier.append((start, mem[sid].instantiate()))
        out: dict[tuple[int, BindingKey], int] = {}
        looked_up: set[Observation] = set()
        sweep = _Sweep(key, idx.structure, cond, looked_up, out)
        budget = self.max_expansions
        memo = self.sweep_memo(onto, general)
        for depth in range(2, self.max_depth + 1):
            nxt_frontier: list[tuple[State, Instance]] = []
            seen_states: set[State] = set()
            for st, inst in frontier:
                adds = [p for p in inst.post if p not in st and not onto.is_self(p)]
                if not adds:
                    continue
                nxt = memo.successor(st, inst.post)
                if nxt in seen_states:
                    continue
                seen_states.add(nxt)
                budget -= 1
                if budget < 0:
                    break
                cand_ids: set[int] = set()
                for p in adds:
                    looked_up.add(p)
                    cand_ids.update(idx.by_pre.get(p, ()))
                cands = [mem[i] for i in sorted(cand_ids) if i not in exclude]
                cands += memo.general_unifying(adds)
                if not cands:
                    continue
                cond2 = memo.conditions(nxt)
                cond2_by_type: dict[str, list[Observation]] | None = None
                keyed_at: dict[Observation, list[tuple[BindingKey, dict[str, Any]]]] = {}
                for s in cands:
                    if not s.generalised:
                        if s.pre_set <= cond2 and not (
                            (s.id, ()) in out or app[row_of[s.id]]
                        ):
                            out[(s.id, ())] = depth
                            nxt_frontier.append((nxt, s.instantiate()))
                        continue
                    sup = suppressed.get(s.id, ())
                    keyed: Iterable[tuple[BindingKey, dict[str, Any]]]
                    pat = memo.single.get(s.id)
                    if pat is not None:  # one pattern: memoised
                        if cond2_by_type is None:
                            cond2_by_type = {}
                            for o in sorted(cond2, key=Observation.sort_key):
                                cond2_by_type.setdefault(o.type, []).append(o)
                            keyed_at = {}
                        # schemas lifted to the same pattern bind the same way in one state
                        hit_k = keyed_at.get(pat)
                        if hit_k is None:
                            hit_k = keyed_at[pat] = memo.binding_keys(s, cond2_by_type)
                        keyed = hit_k
                    else:
                        keyed = [(tuple(sorted(b.items())), b) for b in s.bindings(cond2)]
                    for kb, _ in keyed:
                        k = (s.id, kb)
                        if k in out or k in applicable_general:
                            continue  # known already: no instance needed
                        inst2 = s.instance_for(kb)
                        if inst2.pre in sup:
                            continue
                        out[k] = depth
                        nxt_frontier.append((nxt, inst2))
            frontier = nxt_frontier
            if not frontier or budget < 0:
                break
        return sweep





class _SweepMemo:
    """What one chain-distance sweep asks again and again, answered once per observation.

    Each answer is the one the direct call gives (the functions are pure), in the same order:
    the successor state (:func:`apply_prediction`), the condition state
    (:meth:`WorldState.conditions`), which generalised schemas an added observation may
    enable (:func:`unify` against their pre-conditions) and, for a generalised schema with one
    pre-condition and no §6.2.2 conditions, its bindings in a state (:func:`bind_all` with a
    single pattern binds each observation of the state on its own, in sorted order).
    """

    def __init__(self, onto: Any, general: Sequence[Schema]) -> None:
        self.onto = onto
        self.general = list(general)
        self._unifying: dict[Observation, frozenset[int]] = {}
        self._base: dict[Observation, bool] = {}
        self._match: dict[Observation, dict[Observation, Any]] = {}
        self._keyed: dict[State, list[tuple[Any, Observation]]] = {}
        self._post_keys: dict[int, tuple[Any, list[Observation], set[Any]]] = {}
        #: generalised schema id -> its one pre-condition pattern (None: use Schema.bindings)
        self.single: dict[int, Observation | None] = {
            g.id: (g.pre[0] if len(g.pre) == 1 and not g.conditions and g.variables
                   else None)
            for g in self.general
        }

    def successor(self, state: State, post: Iterable[Observation]) -> State:
        """:func:`apply_prediction`; the identities of a state's observations kept per state
        (many instances are expanded from one state) and of a prediction per tuple."""
        key = self.onto.identity_key
        keyed = self._keyed.get(state)
        if keyed is None:
            keyed = self._keyed[state] = [(key(o), o) for o in state]
        hit = self._post_keys.get(id(post))
        if hit is None or hit[0] is not post:
            lst = list(post)
            hit = self._post_keys[id(post)] = (post, lst, {key(p) for p in lst})
        _, lst, keys = hit
        return frozenset([o for k, o in keyed if k not in keys] + lst)

    def conditions(self, state: State) -> State:
        onto = self.onto
        base = self._base
        attached = onto.attached(state)
        out = []
        for o in state:
            b = base.get(o)
            if b is None:
                b = base[o] = (not onto.is_self(o) and onto.is_condition(o) and o.type != GONE)
            if b and not onto.is_attached(o, attached):
                out.append(o)
        return frozenset(out)

    def general_unifying(self, adds: Sequence[Observation]) -> list[Schema]:
        hit: set[int] = set()
        for p in adds:
            ids = self._unifying.get(p)
            if ids is None:
                ids = self._unifying[p] = frozenset(
                    g.id for g in self.general if any(unify(p, q) for q in g.pre))
            hit |= ids
        return [g for g in self.general if g.id in hit] if hit else []

    def bindings(
        self, s: Schema, by_type: Mapping[str, Sequence[Observation]]
    ) -> list[dict[str, Any]]:
        """``s.bindings(state)`` for a one-pattern schema; ``by_type``: the state's
        observations by type, each list in sorted order (as :func:`bind_all` groups them)."""
        return [dict(b) for _, b in self.binding_keys(s, by_type)]

    def binding_keys(
        self, s: Schema, by_type: Mapping[str, Sequence[Observation]]
    ) -> list[tuple[BindingKey, dict[str, Any]]]:
        """:meth:`bindings`, each with its sorted items (the key of its instance); the
        dictionaries are the memo's own (not to be changed)."""
        pat = self.single[s.id]
        assert pat is not None
        # by pattern: match_one(pat, o, {}) depends on the pattern's value only, and the
        # schemas lifted from one context often share it
        memo = self._match.get(pat)
        if memo is None:
            memo = self._match[pat] = {}
        out: list[tuple[BindingKey, dict[str, Any]]] = []
        seen: set[tuple[tuple[str, Any], ...]] = set()
        for o in by_type.get(pat.type, ()):
            hit = memo.get(o, False)
            if hit is False:
                b = match_one(pat, o, {})
                hit = memo[o] = None if b is None else (b, tuple(sorted(b.items())))
            if hit is not None and hit[1] not in seen:
                seen.add(hit[1])
                out.append((hit[1], hit[0]))
        return out


class _DirectSweepMemo(_SweepMemo):
    """:class:`_SweepMemo`'s interface with the plain calls (the reference in tests)."""

    def __init__(self, onto: Any, general: Sequence[Schema]) -> None:
        super().__init__(onto, general)
        self.single = {}

    def successor(self, state: State, post: Iterable[Observation]) -> State:
        onto = self.onto
        post = list(post)
        keys = {onto.identity_key(p) for p in post}
        return frozenset([o for o in state if onto.identity_key(o) not in keys] + post)

    def conditions(self, state: State) -> State:
        return WorldState(state).conditions(self.onto)

    def general_unifying(self, adds: Sequence[Observation]) -> list[Schema]:
        return [g for g in self.general if any(unify(p, q) for p in adds for q in g.pre)]


@dataclass
class _Sweep:
    """A chain-distance sweep and what it depended on, to tell whether it still holds."""

    key: tuple[Any, ...]
    structure: int  # the index's structural changes when it was made
    cond: State  # the condition state it started from
    looked_up: set[Observation]  # every observation a step added (schemas needing one count)
    out: dict[tuple[int, BindingKey], int]

    def still_valid(self, memory: SchemaMemory, idx: _Index) -> bool:
        """Did no structural change since the sweep touch anything it visited?

        A new specific schema that does not apply at the start and needs none of the added
        observations is never a candidate; a specific schema whose prediction changed matters
        only if it applies at the start or was reached (it is then expanded). Anything else
        (generalised schemas, counter-examples) redoes the sweep.
        """
        for sid, _new in idx.structural[self.structure :]:
            s = memory.schemas[sid]
            if s.generalised or s.kind == "counter_example":
                return False
            if s.pre_set <= self.cond or (sid, ()) in self.out:
                return False
            if any(o in self.looked_up for o in s.pre):
                return False
        self.structure = idx.structure
        return True
