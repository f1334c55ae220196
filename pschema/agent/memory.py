"""The schema memory: storage, excitation of every candidate, and learning from outcomes.

Implements §3.4 (excitation with attention counts), §3.5 (creation on unexpected outcomes,
Fig. 3.9), §3.2.2 (per-observation outcome tracking), §3.2.4 (associations) and hands new
schemas to the generaliser (§3.6). Pure: no simulator, no I/O beyond what ``persist`` does.
"""

from __future__ import annotations

import dataclasses
import itertools
import operator
from collections.abc import Collection, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pschema.agent.associate import ObservationAssociations
from pschema.agent.excitation import (
    Breakdown,
    Candidate,
    DistanceFn,
    PassTerms,
    SpecificIndex,
    TermIds,
    WorldSims,
    excite_direct,
    excite_values,
    new_candidates,
    no_chains,
)
from pschema.agent.generalise import SatisfiesCache
from pschema.agent.observation import (
    Action,
    AnyAction,
    Interner,
    Observation,
    Ontology,
    Scalar,
    TargetAction,
    WorldState,
    is_variable,
)
from pschema.agent.schema import Instance, Schema


@dataclass(frozen=True)
class MemoryConfig:
    """Switches and constants of the mechanism (defaults mirror the thesis)."""

    association_weight: float = 0.8  # ω, 2011 paper eq. 1
    generalisation: bool = True
    drop_preconditions: bool = False  # Alg. 9 (§6.2.1), an extension, off in the thesis
    removal_threshold: int = 2  # Alg. 9's static threshold (§6.2.1)
    conditional_parameters: bool = False  # §6.2.2, an extension, off in the thesis
    working_memory: int | None = None  # §6.2.3: max attended stimuli (None = unlimited)
    self_excites: bool = False  # does the robot's own body excite schemas? (ALGORITHMS.md)
    # -- switches of the non-thesis decisions (docs/ALGORITHMS.md "Switches"); the defaults
    # are ours, the thesis-literal reading is the other value
    lift_booleans: bool = False  # Alg. 6 lifts binary flags (`reachable`) too
    held_is_body: bool = True  # a held object is part of the body while held (§5.13)
    #: excitation divided by executions that taught nothing, per instantiation (ours), or by
    #: every execution of the schema (literal Alg. 1 / §3.4.1)
    activations_per_instance: bool = True
    keep_relations: bool = True  # generalise.keep_relations (not in Alg. 3-7)
    #: a word heard while a schema executes is also associated with every observation perceived
    #: then (literal: §3.2.4's two mechanisms for every word), not only with the schema (ours)
    acting_words_name_observations: bool = False

    def to_json(self) -> dict[str, Any]:
        # the switches at their defaults are left out: a memory saved as before they existed
        out = dict(self.__dict__)
        for k, v in _SWITCH_DEFAULTS.items():
            if out.get(k) == v:
                out.pop(k)
        return out


_SWITCH_DEFAULTS = {"lift_booleans": False, "held_is_body": True,
                    "activations_per_instance": True, "keep_relations": True,
                    "acting_words_name_observations": False}


@dataclass
class SchemaEvent:
    """What a learning step changed, for the log (``/agent/schemas``)."""

    kind: str  # created | updated | generalised | association | counter_example
    schema_id: int | None
    detail: dict[str, Any] = field(default_factory=dict)


class Excitation:
    """The result of one excitation pass over every candidate instance.

    Specific schemas' scores stay in numpy arrays; :attr:`candidates` materialises the full,
    sorted list of :class:`Candidate` only when asked (the log, tests, plots).
    """

    def __init__(
        self,
        ids: np.ndarray,
        exc: np.ndarray,
        raw: np.ndarray,
        dist: np.ndarray,
        extra: list[Candidate],
    ) -> None:
        self._ids, self._exc, self._raw, self._dist = ids, exc, raw, dist
        self._extra = extra
        self._all: list[Candidate] | None = None
        best: Candidate | None = None
        if len(exc):
            top = float(exc.max())
            if top > 0:
                r = int(np.flatnonzero(exc == top)[0])  # lowest schema id among the ties
                best = Candidate(int(ids[r]), (), top, float(raw[r]), int(dist[r]))
        for c in extra:
            if c.excitation > 0 and (
                best is None
                or (c.excitation, -c.schema_id) > (best.excitation, -best.schema_id)
            ):
                best = c
        self.selected = best

    def __len__(self) -> int:
        return len(self._ids) + len(self._extra)

    def tied(self, rel: float = 1e-9) -> list[Candidate]:
        """The candidates whose excitation equals the selected one's (within ``rel`` of it,
        for rounding between the indexed and the direct pass), by schema id and binding."""
        best = self.selected
        if best is None:
            return []
        floor = best.excitation * (1.0 - rel)
        out = [
            Candidate(int(self._ids[r]), (), float(self._exc[r]), float(self._raw[r]),
                      int(self._dist[r]))
            for r in np.flatnonzero(self._exc >= floor)
        ] if len(self._exc) else []
        out += [c for c in self._extra if c.excitation >= floor]
        out.sort(key=lambda c: (c.schema_id, repr(c.binding)))
        return out

    @property
    def candidates(self) -> list[Candidate]:
        if self._all is None:
            # by (-excitation, schema id, binding): the specific rows (binding (), one row
            # per schema id) put in that order by numpy first, so the one sort of them all
            # (stable, as before) merges two runs
            order = np.lexsort((self._ids, -self._exc))
            # tolist(): the same Python ints and floats as int()/float() of each element
            ids, exc = self._ids[order].tolist(), self._exc[order].tolist()
            out = _make_candidates(ids, exc, self._raw[order].tolist(),
                                   self._dist[order].tolist())
            if self._extra:
                # the stable sort by _rank, its keys made at C speed for the specific rows
                # (binding ()): the same keys, so the same order
                keys: list[tuple[float, int, tuple[tuple[str, Scalar], ...]]] = list(
                    zip(map(operator.neg, exc), ids, itertools.repeat(())))
                keys += map(_rank, self._extra)
                out += self._extra
                out = list(map(out.__getitem__, sorted(range(len(out)), key=keys.__getitem__)))
            self._all = out
        return self._all

    def top(self, k: int = 10) -> list[Candidate]:
        if self._all is not None or len(self._ids) <= 4 * k:
            return self.candidates[:k]
        part = np.argpartition(-self._exc, k)[:k]
        out = [
            Candidate(int(self._ids[r]), (), float(self._exc[r]), float(self._raw[r]),
                      int(self._dist[r]))
            for r in part
        ] + self._extra
        out.sort(key=lambda c: (-c.excitation, c.schema_id, c.binding))
        return out[:k]

    def of(self, schema_id: int) -> list[Candidate]:
        return [c for c in self.candidates if c.schema_id == schema_id]


def _first(kv: tuple[Any, Any]) -> Any:
    return kv[0]


def _rank(c: Candidate) -> tuple[float, int, tuple[tuple[str, Scalar], ...]]:
    return (-c.excitation, c.schema_id, c.binding)


def _make_candidates(
    ids: list[int], exc: list[float], raw: list[float], dist: list[int]
) -> list[Candidate]:
    """``[Candidate(i, (), e, r, d) ...]`` for the specific rows, made at C speed (thousands
    per decision)."""
    return new_candidates(zip(ids, [()] * len(ids), exc, raw, dist, strict=True))


class SchemaMemory:
    """All schemas, attention counts, associations and the Υ/Ω counters of eq. 3.1–3.2."""

    def __init__(self, ontology: Ontology | None = None, config: MemoryConfig | None = None):
        self.ontology = ontology or Ontology()
        self.config = config or MemoryConfig()
        if not self.config.held_is_body and self.ontology.attached_by:
            # switch: a held object is an object like any other (no attachment relation)
            self.ontology = dataclasses.replace(self.ontology, attached_by={})
        self.schemas: list[Schema] = []
        #: one object per distinct observation the schemas hold (issue 28: lookups stop at
        #: the identity check, a full rebuild hashes each distinct observation once)
        self.observations = Interner()
        self.attention: dict[Observation, int] = {}
        self.obs_assoc = ObservationAssociations()
        self.schema_assoc_totals: dict[Observation, int] = {}
        self.upsilon = 0  # Υ: executions of generalised schemas
        self.omega = 0  # Ω: their correct predictions
        self.step = 0
        self.useful_chains: list[tuple[int, ...]] = []
        self._by_key: dict[tuple[frozenset[Observation], AnyAction], int] = {}
        #: primitive actions some schema already uses, and the specific schemas by action
        self.tried_actions: set[Action] = set()
        self._by_action: dict[Action, list[Schema]] = {}
        self._general: list[Schema] = []  # generalised schemas, in creation order
        # every schema by what never changes of its Alg. 4 shape (pre-condition count and
        # types, action kind), in creation order: the generaliser's candidates for "similar"
        self._by_context: dict[tuple[Any, ...], list[Schema]] = {}
        self._index = SpecificIndex()
        #: Alg. 7 answers kept across creations by the generaliser (exact: each is kept with the
        #: test schema's predicted outcome it was computed from)
        self.satisfies_cache = SatisfiesCache()
        #: ids of the observations instances predict (the excitation pass's lookups)
        self.term_ids = TermIds()
        #: bumped whenever any schema changes, so derived indexes know when to refresh
        self.version = 0
        # The change log derived indexes follow to update incrementally (:meth:`changes`):
        # ids of schemas added or changed, in order, since the epoch began; :meth:`touched`
        # starts a new epoch (anything may have changed: rebuild from scratch).
        self._epoch = 0
        self._changes: list[int] = []
        # specific schemas with a primitive action by pre-condition (and those with none), for
        # :meth:`tried_in`; its answer for the last condition state asked about
        self._tried_by_pre: dict[Observation, list[Schema]] = {}
        self._tried_no_pre: list[Schema] = []
        self._tried_cache: tuple[frozenset[Observation], int, set[AnyAction]] | None = None
        #: id(binding) -> (binding, repr(binding)) of the last excitation pass's chains
        self._binding_reprs: dict[int, tuple[object, str]] = {}
        #: the similarity terms of the last excitation pass's world (PassTerms)
        self.world_sims: WorldSims | None = None
        #: the last batch of generalised instances scored, laid out (excite_values)
        self.batch_layout: tuple[list[Instance], list[int], np.ndarray] | None = None

    # -- basic access ----------------------------------------------------------------------
    def __len__(self) -> int:
        return len(self.schemas)

    def get(self, schema_id: int) -> Schema:
        return self.schemas[schema_id]

    def specific(self) -> list[Schema]:
        return [s for s in self.schemas if not s.generalised]

    def generalised(self) -> list[Schema]:
        return list(self._general)

    def same_context_shape(self, schema: Schema) -> list[Schema]:
        """The schemas whose pre-conditions have the number and types of ``schema``'s and
        whose action is of the same kind (its own included), in creation order: a superset of
        those of the same Alg. 4 shape (which also counts post-condition slots, and those can
        grow)."""
        return self._by_context.get(_context_key(schema), [])

    def specific_with(self, action: Action) -> list[Schema]:
        """The specific schemas whose action is ``action``, in creation order."""
        return self._by_action.get(action, [])

    def attention_of(self, obs: Observation) -> int:
        """N(o): how often ``obs`` was given attention (§3.4.1); starts at 1."""
        return self.attention.get(obs, 1)

    def find(self, pre: Iterable[Observation], action: AnyAction) -> Schema | None:
        """The specific schema with exactly these pre-conditions and action, if any."""
        i = self._by_key.get((frozenset(pre), action))
        return None if i is None else self.schemas[i]

    def tried_in(self, action: Action, cond: frozenset[Observation]) -> bool:
        """Has ``action`` been tried in a context like ``cond`` (a schema with it applies)?

        The actions tried in ``cond`` are found once per condition state and number of schemas
        (a decision asks about every action of the repertoire), from the specific schemas
        whose pre-conditions are all in ``cond``.
        """
        c = self._tried_cache
        n = len(self.schemas)
        if c is not None and c[1] != n and c[0] == cond:
            # same context, schemas added since (never removed): look at the new ones only
            tried = c[2]
            for s in self.schemas[c[1]:]:
                if not s.generalised and isinstance(s.action, Action) and s.pre_set <= cond:
                    tried.add(s.action)
            c = self._tried_cache = (cond, n, tried)
        elif c is None or c[1] != n or c[0] != cond:
            tried = {s.action for s in self._tried_no_pre}
            for o in cond:
                for s in self._tried_by_pre.get(o, ()):
                    if s.pre_set <= cond:
                        tried.add(s.action)
            c = self._tried_cache = (cond, n, tried)
        return action in c[2]

    @property
    def change_epoch(self) -> int:
        """Bumped by :meth:`touched`: derived indexes must then rebuild from scratch."""
        return self._epoch

    @property
    def changes(self) -> list[int]:
        """Ids of the schemas added or changed since the epoch began, in order (a derived index
        keeps how far it has read; do not modify)."""
        return self._changes

    def changes_since(self, epoch: int, cursor: int) -> tuple[bool, Iterable[int]] | None:
        """What a derived index that has read ``changes[:cursor]`` of ``epoch`` must update:
        None if nothing, else (rebuild from scratch?, the ids of the schemas to (re)index)."""
        if epoch != self._epoch:
            return True, range(len(self.schemas))
        if cursor == len(self._changes):
            return None
        return False, dict.fromkeys(self._changes[cursor:])

    def changed(self, *schemas: Schema) -> None:
        """Tell derived indexes that these schemas' contents changed (outcomes, counts or
        associations; pre-conditions and actions never change)."""
        self._changes.extend(s.id for s in schemas)
        self.version += 1

    def add(self, schema: Schema) -> Schema:
        """Add a schema (its id must be the next free one)."""
        assert schema.id == len(self.schemas), "schema ids are dense and in creation order"
        schema.share_observations(self.observations)
        if not self.config.activations_per_instance:
            schema.shared_repeats = True
        self.schemas.append(schema)
        self._by_context.setdefault(_context_key(schema), []).append(schema)
        if schema.generalised:
            self._general.append(schema)
        if isinstance(schema.action, Action):
            self.tried_actions.add(schema.action)
            if not schema.generalised:
                self._by_action.setdefault(schema.action, []).append(schema)
        if not schema.generalised:
            self._by_key.setdefault((frozenset(schema.pre), schema.action), schema.id)
            if isinstance(schema.action, Action):
                if schema.pre:
                    for o in schema.pre_set:
                        self._tried_by_pre.setdefault(o, []).append(schema)
                else:
                    self._tried_no_pre.append(schema)
        self._changes.append(schema.id)
        self.version += 1
        return schema

    def new_schema(
        self,
        pre: Iterable[Observation],
        action: AnyAction,
        post: Iterable[Observation],
        *,
        kind: str = "specific",
        parent: int | None = None,
        conditions: Mapping[str, tuple[str, Scalar]] | None = None,
    ) -> Schema:
        return self.add(
            Schema(
                len(self.schemas),
                pre,
                action,
                post,
                ontology=self.ontology,
                kind=kind,
                parent=parent,
                created_step=self.step,
                conditions=conditions,
                intern=self.observations,
            )
        )

    def specific_index(self) -> SpecificIndex:
        """The excitation index over the specific schemas, brought up to date."""
        self._index.sync(self)
        return self._index

    def touched(self) -> None:
        """Tell derived indexes that anything may have changed: they rebuild from scratch
        (use :meth:`changed` when it is known which schemas changed)."""
        self._epoch += 1
        self._changes = []
        self.satisfies_cache.clear()
        self.version += 1

    # -- excitation (§3.4) -----------------------------------------------------------------
    def excite(
        self,
        world: WorldState | Iterable[Observation],
        *,
        actions: Collection[str] | None = None,
        distance: DistanceFn = no_chains,
        exclude: Collection[int] = (),
    ) -> Excitation:
        """Score every candidate instance against ``world`` (Alg. 1) and select the top one.

        Args:
            world: the current world state (all observations, words and self included).
            actions: primitive action names available in this stage (None = all); target
                actions count as available.
            distance: chain distances for schemas whose pre-conditions do not hold now;
                missing ones are unreachable (excitation 0). The planner fills this in.
            exclude: schema ids not to consider.
        """
        wlist = self._exciting(world)
        cond = (world if isinstance(world, WorldState) else WorldState(wlist)).conditions(
            self.ontology
        )
        raw, applicable, execs = self._index.evaluate(self, wlist)
        ids = self._index.schema_ids
        allowed = self._index.allowed(actions)
        if exclude:
            allowed = allowed & ~np.isin(ids, np.fromiter(exclude, dtype=np.int64))
        suppressed = self._suppressed_generalised(cond)
        # instances whose pre-conditions do not hold now: the planner says how far they are
        dist = distance(self, frozenset(o for o in wlist if self.ontology.is_condition(o)))
        d = applicable.astype(np.int64)
        if dist:
            row_of = self._index.row_of
            for (sid, binding), dd in dist.items():
                r = row_of.get(sid)
                if r is not None and not binding and not applicable[r]:
                    d[r] = dd
        keep = np.flatnonzero(allowed)
        d = d[keep]
        raw_k = raw[keep]
        with np.errstate(divide="ignore", invalid="ignore"):
            exc = np.where(d > 0, raw_k / (execs[keep] * np.maximum(d, 1)), 0.0)
        excluded = set(exclude)
        # the generalised instances, in the order their candidates are listed: those that
        # apply now (distance 1), then those the planner reaches, scored in one batch
        items: list[tuple[Instance, int]] = []
        keys: list[tuple[int, tuple[tuple[str, Scalar], ...]]] = []
        for s in self._general:
            if s.id in excluded:
                continue
            if actions is not None and isinstance(s.action, Action) and s.action.name not in actions:
                continue
            for inst in s.instances(cond):
                if inst.pre in suppressed.get(s.id, ()):
                    continue  # a specific counter-example covers this context
                items.append((inst, 1))
                keys.append((s.id, inst.binding))
        # the generalised schemas' chain instances (the specific ones are rows above), in
        # (schema id, repr(binding)) order; a binding's repr kept from the last pass by the
        # binding object itself (a sweep's bindings are the same objects pass after pass)
        general_ids = {g.id for g in self._general}
        last, reprs = self._binding_reprs, {}
        ranked = []
        for kv in dist.items():
            if kv[0][0] not in general_ids:
                continue
            b = kv[0][1]
            hit = last.get(id(b))
            if hit is None or hit[0] is not b:
                hit = (b, repr(b))
            reprs[id(b)] = hit
            ranked.append(((kv[0][0], hit[1]), kv))
        self._binding_reprs = reprs
        ranked.sort(key=_first)
        for _, ((sid, binding), dd) in ranked:
            s = self.schemas[sid]
            if not s.generalised or sid in excluded:
                continue
            if actions is not None and isinstance(s.action, Action) and s.action.name not in actions:
                continue
            items.append((s.instance_for(binding), dd))
            keys.append((sid, binding))
        values = excite_values(self, items, PassTerms(self, wlist))
        extra = new_candidates(zip(
            [k[0] for k in keys], [k[1] for k in keys], [v[0] for v in values],
            [v[1] for v in values], [dd for _, dd in items], strict=True))
        return Excitation(ids[keep], exc, raw_k, d, extra)

    def _exciting(self, world: WorldState | Iterable[Observation]) -> list[Observation]:
        """The world observations that excite: all but the robot's own body, by default —
        the body is always perceived and would pull towards repeating the last movement."""
        wlist = list(world.sorted() if isinstance(world, WorldState) else world)
        if self.config.self_excites:
            return wlist
        attached = self.ontology.attached(wlist)
        return [
            o for o in wlist
            if not self.ontology.is_self(o) and not self.ontology.is_attached(o, attached)
        ]

    def _suppressed_generalised(self, cond: frozenset[Observation]) -> dict[int, set[frozenset]]:
        # Specific schemas are preferred over generalised ones when both apply (§3.5): a
        # counter-example created from a generalised schema's failure shadows that schema's
        # instance in the same context.
        out: dict[int, set[frozenset]] = {}
        for parent, pre in self._index.counter_examples:
            if pre <= cond:
                out.setdefault(parent, set()).add(pre)
        return out

    def instance_of(self, cand: Candidate) -> Instance:
        return self.schemas[cand.schema_id].instantiate(dict(cand.binding))

    def breakdown(self, cand: Candidate, world: WorldState | Iterable[Observation]) -> Breakdown:
        """Per-world-observation contributions to a candidate's excitation (Fig. 5.31)."""
        wlist = self._exciting(world)
        return excite_direct(self, self.instance_of(cand), wlist, cand.distance)[1]

    # -- learning (§3.5) -------------------------------------------------------------------
    def learn(
        self,
        before: WorldState,
        after: WorldState,
        executed: Instance | None,
        primitive: Action,
    ) -> list[SchemaEvent]:
        """Learn from one time step: ``executed`` (None for a never-tried action) ran as
        ``primitive`` and the world went from ``before`` to ``after``.

        Returns the events (creations, updates, generalisations, associations) for the log.
        """

        self.step += 1
        events: list[SchemaEvent] = []
        onto = self.ontology
        b_cond = before.conditions(onto)
        b_all = frozenset(o for o in before.observations if onto.is_condition(o))
        a_all = frozenset(o for o in after.observations if onto.is_condition(o))

        if executed is None:
            # First execution of a primitive: its schema is learnt from a blank one (§5.1).
            s = self.find(b_cond, primitive)
            if s is None:
                # In an empty context the blank schema records what changed (Fig. 3.10's
                # 'Move -> Finger in field 4', Fig. 5.12's 'Grasp -> Touching hand'); in a
                # context it is a new schema holding the whole outcome (Fig. 3.9).
                post = (a_all - b_all) if not b_cond else (a_all if not a_all <= b_all else ())
                s = self.new_schema(b_cond, primitive, post)
                events += self._created(s)
            else:
                s.record(a_all - (b_all - frozenset(s.predicted())))
                events.append(SchemaEvent("updated", s.id, {"schema": s.to_json()}))
            s.executions += 1
            if not self.config.activations_per_instance:
                s.count_repeat()  # literal Alg. 1: every execution counts
            executed = s.instantiate({})
            self._attend(executed, before, after)
            events += self._associate(s, before, after)
            self.changed(s)
            return events

        s = executed.schema
        s.executions += 1
        predicted = frozenset(executed.post)
        unexpected = a_all - (b_all | predicted)
        # a held object carried along with the hand moved by self-motion (§5.13)
        carried = onto.attached(before.observations) & onto.attached(after.observations)
        unexpected = frozenset(o for o in unexpected if not onto.is_attached(o, carried))
        correct = not unexpected and predicted <= a_all
        if s.generalised:
            self.upsilon += 1
            if correct:
                self.omega += 1
        if correct:
            s.successes += 1
        same_context = executed.pre == b_cond
        # the outcome recorded into an existing schema: what it predicted and what was new,
        # not the unchanged context it never predicted (§3.2.2, Fig. 5.12)
        outcome = a_all - (b_all - predicted)
        if not unexpected:
            if same_context:
                s.record(self._lift(outcome, executed))
        elif same_context and not s.generalised:
            s.record(outcome)
            events.append(SchemaEvent("updated", s.id, {"schema": s.to_json()}))
        elif s.generalised and self._fits_concrete_slots(executed, unexpected):
            # e.g. the pointing schema's arrival place (§5.3.2, §5.7): an alternative
            # outcome of a slot the generalisation left concrete.
            s.record(self._lift(outcome, executed))
            events.append(SchemaEvent("updated", s.id, {"schema": s.to_json()}))
        else:
            existing = self.find(b_cond, primitive)
            if existing is not None:
                existing.record(a_all - (b_all - frozenset(existing.predicted())))
                self.changed(existing)
                events.append(SchemaEvent("updated", existing.id, {"schema": existing.to_json()}))
            else:
                kind = "counter_example" if s.generalised else "specific"
                new = self.new_schema(
                    b_cond, primitive, a_all, kind=kind, parent=s.id if s.generalised else None
                )
                events += self._created(new)
                if kind == "counter_example":
                    from pschema.agent.generalise import add_conditions

                    events += self._generalise_events(add_conditions(self, s))
        if not self.config.activations_per_instance:
            s.count_repeat()  # literal Alg. 1: "number of times this schema has been executed"
        elif not any(e.kind == "created" for e in events):
            s.count_repeat(executed.binding)  # nothing new came of it (§3.4.1)
        self._attend(executed, before, after)
        events += self._associate(s, before, after)
        self.changed(s)
        return events

    def _created(self, new: Schema) -> list[SchemaEvent]:
        """Events for a new schema and what it gives rise to (Alg. 3; Alg. 9 when enabled)."""
        from pschema.agent.generalise import drop_preconditions, generalise

        events = [SchemaEvent("created", new.id, {"schema": new.to_json()})]
        events += self._generalise_events(generalise(self, new))
        events += [SchemaEvent("created", d.id, {"schema": d.to_json()})
                   for d in drop_preconditions(self, new)]
        return events

    def _generalise_events(self, made: Sequence[Schema]) -> list[SchemaEvent]:
        return [SchemaEvent("generalised", g.id, {"schema": g.to_json()}) for g in made]

    def _lift(self, outcome: Iterable[Observation], inst: Instance) -> list[Observation]:
        """Re-express a concrete outcome in a generalised schema's variables."""
        if not inst.binding:
            return list(outcome)
        s = inst.schema
        templates = s.predicted()
        b = inst.binding_dict()
        out = []
        for o in outcome:
            key = self.ontology.identity_key(o)
            lifted = o
            for t in templates:
                if self.ontology.identity_key(t.bind(b)) == key:
                    vals = dict(o.props)
                    for k, v in t.props:
                        if is_variable(v) and k in vals and vals[k] == b.get(str(v)):
                            vals[k] = v
                    lifted = Observation(o.type, vals)
                    break
            out.append(lifted)
        return out

    def _fits_concrete_slots(self, inst: Instance, unexpected: frozenset[Observation]) -> bool:
        b = inst.binding_dict()
        bound_keys = {self.ontology.identity_key(t.bind(b)): t for t in inst.schema.predicted()}
        for o in unexpected:
            t = bound_keys.get(self.ontology.identity_key(o))
            if t is None or t.type != o.type:
                return False
            tb = t.bind(b)
            for k, v in o.props:
                tv = tb.properties.get(k)
                if tv != v and is_variable(t.properties.get(k)):
                    return False  # differs where the generalisation claimed a relation
        return True

    def _attend(self, inst: Instance, before: WorldState, after: WorldState) -> None:
        # §3.4.1: attention when perceived *and* referenced by the executing schema.
        referenced = set(inst.pre) | set(inst.post) | set(inst.schema.associations)
        if isinstance(inst.action, TargetAction):
            referenced |= set(inst.action.target)
        for o in before.observations | after.observations:
            if o in referenced:
                self.attention[o] = self.attention_of(o) + 1

    def _associate(self, s: Schema, before: WorldState, after: WorldState) -> list[SchemaEvent]:
        onto = self.ontology
        words = {o for o in before.observations | after.observations if onto.is_associative(o)}
        if not words:
            return []
        events = []
        for w in sorted(words, key=Observation.sort_key):
            w = self.observations(w)
            s.associations[w] = s.associations.get(w, 0) + 1
            self.schema_assoc_totals[w] = self.schema_assoc_totals.get(w, 0) + 1
            events.append(
                SchemaEvent("association", s.id, {"with": w.to_json(), "count": s.associations[w]})
            )
        if not self.config.acting_words_name_observations:
            # switch (docs/ALGORITHMS.md "Switches"): a word heard while a schema executes is
            # associated with that schema, the verb mechanism of §3.2.4 ("hearing a word like
            # 'grasp' may become associated with a schema that represents the action of
            # grasping"); words become associated with observations (nouns, adjectives:
            # §3.7, Alg. 8) where they are heard with no act, as Exp. 10 "simply feed[s]
            # stimuli to the memory" (§5.11; :meth:`hear`). Literal: both, whenever heard.
            return events
        others = after.conditions(onto) | before.conditions(onto)
        for pattern, word in self.obs_assoc.observe(words, others):
            events.append(
                SchemaEvent(
                    "association", None,
                    {"generalised": pattern.to_json(), "with": word.to_json()},
                )
            )
        return events

    def hear(self, world: WorldState) -> list[SchemaEvent]:
        """Count word/observation co-occurrences without an action (Exp. 10 is hand-fed)."""
        onto = self.ontology
        words = {o for o in world.observations if onto.is_associative(o)}
        made = self.obs_assoc.observe(words, world.conditions(onto))
        return [
            SchemaEvent("association", None, {"generalised": p.to_json(), "with": w.to_json()})
            for p, w in made
        ]

    # -- thresholds (§3.6 eq. 3.1, 3.2) ----------------------------------------------------
    def evidence_threshold(self) -> float:
        if self.omega == 0:
            return 1 + self.upsilon
        return 1 + self.upsilon / self.omega

    def satisfaction_threshold(self) -> float:
        if self.upsilon == 0:
            return 0.5
        return 1 - self.omega / (2 * self.upsilon)

    # -- summaries -------------------------------------------------------------------------
    def counts(self) -> dict[str, int]:
        gen = len(self._general)
        return {"schemas": len(self.schemas) - gen, "generalised": gen}


def _context_key(s: Schema) -> tuple[Any, ...]:
    # the parts of Schema.shape() fixed at creation (pre-conditions and action never change)
    return (len(s.pre), s.action_name, tuple(sorted(o.type for o in s.pre)))
