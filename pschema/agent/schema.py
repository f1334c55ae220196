"""Schemas: pre-conditions, an action, post-conditions with per-observation outcomes (§3.2, §3.5).

Post-conditions are kept as :class:`OutcomeSlot` s — one per identity (which thing the
observation is about) — each holding the alternative outcomes seen with their counts
(§3.2.2). The most frequent alternative of each slot is predicted; the probability of an
alternative is ``count / trials`` where ``trials`` is the number of outcomes recorded for the
schema, so it is always within [0, 1].

Binding a generalised schema never mutates it: :meth:`Schema.instantiate` returns an
:class:`Instance` holding bound copies (a known defect of the public port, docs/ARCHITECTURE.md §10).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from pschema.agent.matching import bind_all
from pschema.agent.observation import (
    Action,
    AnyAction,
    Observation,
    Ontology,
    Scalar,
    TargetAction,
    action_from_json,
    is_variable,
)
from pschema.errors import SchemaError

Binding = Mapping[str, Scalar]


@dataclass
class OutcomeSlot:
    """The alternative outcomes of one post-condition identity with their counts (§3.2.2)."""

    counts: dict[Observation, int] = field(default_factory=dict)

    def predicted(self) -> Observation:
        """The most frequent alternative; ties go to the one seen first."""
        best, best_n = None, -1
        for o, n in self.counts.items():
            if n > best_n:
                best, best_n = o, n
        assert best is not None
        return best

    def add(self, obs: Observation, n: int = 1) -> None:
        self.counts[obs] = self.counts.get(obs, 0) + n


@dataclass(frozen=True)
class Instance:
    """A schema bound against a world state: the concrete values it will be executed with."""

    schema: Schema
    binding: tuple[tuple[str, Scalar], ...]
    pre: frozenset[Observation]
    action: AnyAction
    post: tuple[Observation, ...]
    #: what derived computations keep per instance (e.g. excitation's observation ids); an
    #: instance never changes (a schema that learns makes new ones)
    memo: dict[str, Any] = field(default_factory=dict, compare=False, repr=False)

    @property
    def key(self) -> tuple[int, tuple[tuple[str, Scalar], ...]]:
        return (self.schema.id, self.binding)

    def binding_dict(self) -> dict[str, Scalar]:
        return dict(self.binding)

    def probability(self, obs: Observation) -> float:
        """Probability that ``obs`` (bound) follows execution; 0 when never seen."""
        return self.schema.probability_of(obs, self.binding_dict())

    def __str__(self) -> str:
        return f"#{self.schema.id} " + self.schema.describe(self.binding_dict())


class Schema:
    """A schema: pre-conditions, an action (primitive or target) and tracked post-conditions."""

    __slots__ = (
        "id",
        "pre",
        "action",
        "slots",
        "trials",
        "executions",
        "successes",
        "associations",
        "kind",
        "parent",
        "created_step",
        "conditions",
        "repeats",
        "instance_repeats",
        "shared_repeats",
        "_plain",
        "_insts",
        "_shape",
        "_pred",
        "pre_set",
        "_variables",
        "_ontology",
        "_intern",
    )

    def __init__(
        self,
        id: int,
        pre: Iterable[Observation],
        action: AnyAction,
        post: Iterable[Observation] = (),
        *,
        ontology: Ontology,
        kind: str = "specific",
        parent: int | None = None,
        created_step: int = 0,
        conditions: Mapping[str, tuple[str, Scalar]] | None = None,
        intern: Callable[[Observation], Observation] | None = None,
    ) -> None:
        self.id = id
        #: the memory's :class:`~pschema.agent.observation.Interner` (None: observations
        #: kept as given): pre-conditions and every recorded outcome go through it
        self._intern = intern
        if intern is not None:
            pre = map(intern, pre)
        self.pre: tuple[Observation, ...] = tuple(sorted(set(pre), key=Observation.sort_key))
        self.pre_set: frozenset[Observation] = frozenset(self.pre)
        self.action = action
        self._ontology = ontology
        self.slots: dict[tuple[Any, ...], OutcomeSlot] = {}
        self.trials = 0
        self.executions = 0
        self.successes = 0
        self.associations: dict[Observation, int] = {}
        self.kind = kind  # specific | counter_example | generalised
        self.parent = parent  # generalised: the schema it was lifted from; counter: the failed one
        self.created_step = created_step
        self.conditions: dict[str, tuple[str, Scalar]] = dict(conditions or {})
        # §3.4.1: excitation is diminished by activations that produced no new information
        # ("schemas that are not producing new information (and so new schemas) become less
        # interesting"): an execution that created a schema does not count.
        self.repeats = 0
        # ...counted per instantiation for a generalised schema, which "is treated as a normal
        # schema" once its variables are bound (§3.6): a new object in a new place is novel
        self.instance_repeats: dict[tuple[tuple[str, Scalar], ...], int] = {}
        #: switch (MemoryConfig.activations_per_instance off): one count for the whole schema
        self.shared_repeats = False
        self._plain: Instance | None = None  # cached instance of a specific schema
        # cached instances of a generalised schema by binding: a decision scores the same
        # bindings step after step; only :meth:`record` changes what an instance predicts
        self._insts: dict[tuple[tuple[str, Scalar], ...], Instance] = {}
        self._shape: tuple[Any, ...] | None = None
        # the predicted post-conditions, cached; only :meth:`record` changes the slots
        self._pred: tuple[Observation, ...] | None = None
        post = list(post)
        if post:
            self.record(post)
        self._variables = self._collect_variables()
        self._check_variables()

    # -- structure -------------------------------------------------------------------------
    def _collect_variables(self) -> frozenset[str]:
        vs: set[str] = set()
        for o in self.pre:
            vs |= o.variables()
        if isinstance(self.action, TargetAction):
            for o in self.action.target:
                vs |= o.variables()
        for slot in self.slots.values():
            for o in slot.counts:
                vs |= o.variables()
        return frozenset(vs)

    def _check_variables(self) -> None:
        bound: set[str] = set()
        for o in self.pre:
            bound |= o.variables()
        if isinstance(self.action, Action):
            for k, v in self.action.params:
                if is_variable(v) and v not in bound:
                    raise SchemaError(
                        f"schema #{self.id}: action parameter {k}={v} is not bound by any "
                        "pre-condition"
                    )
        target_vars: set[str] = set()
        if isinstance(self.action, TargetAction):
            for o in self.action.target:
                target_vars |= o.variables()
        for slot in self.slots.values():
            for o in slot.counts:
                loose = o.variables() - bound - target_vars
                if loose:
                    raise SchemaError(
                        f"schema #{self.id}: post-condition {o} uses variable(s) "
                        f"{', '.join(sorted(loose))} that no pre-condition or target binds"
                    )

    @property
    def variables(self) -> frozenset[str]:
        return self._variables

    @property
    def generalised(self) -> bool:
        return bool(self._variables)

    def shape(self) -> tuple[Any, ...]:
        """What Alg. 4 compares: numbers of pre- and post-conditions, action kind and the
        multiset of pre-condition types (cached; changes only when a slot is added)."""
        if self._shape is None:
            self._shape = (
                len(self.pre), len(self.slots), self.action_name,
                tuple(sorted(o.type for o in self.pre)),
            )
        return self._shape

    @property
    def action_name(self) -> str:
        """The primitive action's name, or ``target`` for a target action."""
        return self.action.name if isinstance(self.action, Action) else "target"

    def predicted(self) -> tuple[Observation, ...]:
        """The predicted post-conditions: the most frequent alternative of each slot (cached
        until :meth:`record` changes the slots)."""
        p = self._pred
        if p is None:
            p = self._pred = tuple(s.predicted() for s in self.slots.values())
        return p

    def slot_key(self, obs: Observation) -> tuple[Any, ...]:
        return self._ontology.identity_key(obs)

    def record(self, outcome: Iterable[Observation]) -> bool:
        """Record one observed outcome (already lifted for generalised schemas).

        Returns True when the recorded outcome changed what the schema predicts.
        """
        before = self.predicted() if self.slots else ()
        self._plain = None
        self._insts = {}
        self._pred = None
        self.trials += 1
        intern = self._intern
        for o in sorted(outcome, key=Observation.sort_key):
            if intern is not None:
                o = intern(o)
            key = self.slot_key(o)
            slot = self.slots.get(key)
            if slot is None:
                slot = self.slots[key] = OutcomeSlot()
                self._shape = None
            slot.add(o)
        if hasattr(self, "_variables"):
            self._variables = self._collect_variables()
        return self.predicted() != before

    def probability_of(self, obs: Observation, binding: Binding | None = None) -> float:
        """Probability of ``obs`` following this schema, in [0, 1]."""
        if self.trials <= 0:
            return 0.0
        for slot in self.slots.values():
            for o, n in slot.counts.items():
                if (o.bind(binding) if binding else o) == obs:
                    return min(1.0, n / self.trials)
        return 0.0

    def share_observations(self, intern: Callable[[Observation], Observation]) -> None:
        """Use ``intern`` (a memory's :class:`~pschema.agent.observation.Interner`) for every
        observation held and recorded from now on: the same values, in the same order."""
        if self._intern is intern:
            return
        self._intern = intern
        self.pre = tuple(map(intern, self.pre))
        self.pre_set = frozenset(self.pre)
        for slot in self.slots.values():
            slot.counts = {intern(o): n for o, n in slot.counts.items()}
        self.associations = {intern(o): n for o, n in self.associations.items()}
        self._pred = None
        self._plain = None
        self._insts = {}

    # -- matching --------------------------------------------------------------------------
    def bindings(self, state: frozenset[Observation]) -> list[dict[str, Scalar]]:
        """Every consistent binding of the pre-conditions against ``state`` (§3.6)."""
        if not self._variables:
            return [{}] if self.pre_set <= state else []
        out = bind_all(self.pre, state)
        if self.conditions:
            out = [b for b in out if self._conditions_hold(b)]
        return out

    def executions_of(self, binding: tuple[tuple[str, Scalar], ...] = ()) -> int:
        """The activation count excitation divides by: executions that taught nothing new
        (of this instantiation, for a generalised schema)."""
        if self._variables and not self.shared_repeats:
            return self.instance_repeats.get(binding, 0)
        return self.repeats

    def count_repeat(self, binding: tuple[tuple[str, Scalar], ...] = ()) -> None:
        self.repeats += 1
        if self._variables:
            self.instance_repeats[binding] = self.instance_repeats.get(binding, 0) + 1

    def _conditions_hold(self, binding: Binding) -> bool:
        # §6.2.2 conditional parameters, e.g. {"$j": (">", 20)}
        for var, (op, value) in self.conditions.items():
            v = binding.get(var)
            if v is None or not _compare(v, op, value):
                return False
        return True

    def instantiate(self, binding: Binding | None = None) -> Instance:
        """Bind variables into copies; the stored schema is left untouched."""
        if not binding:
            if self._plain is None or self._variables:
                self._plain = self._make_instance({})
            return self._plain
        key = tuple(sorted(binding.items()))
        inst = self._insts.get(key)
        if inst is None:
            inst = self._insts[key] = self._make_instance(dict(binding))
        return inst

    def instance_for(self, binding: tuple[tuple[str, Scalar], ...]) -> Instance:
        """``instantiate(dict(binding))``; a binding already in sorted order (as instances
        and chain distances hold them) finds its cached instance without re-sorting."""
        inst = self._insts.get(binding) if binding else None
        return inst if inst is not None else self.instantiate(dict(binding))

    def _make_instance(self, b: dict[str, Scalar]) -> Instance:
        items = tuple(sorted(b.items()))
        pre = frozenset(o.bind(b) for o in self.pre)
        action = self.action.bind(b) if isinstance(self.action, TargetAction) else self.action
        post = tuple(o.bind(b) for o in self.predicted())
        return Instance(self, items, pre, action, post)

    def instances(self, state: frozenset[Observation]) -> list[Instance]:
        if not self._variables:
            return [self.instantiate()] if self.pre_set <= state else []
        return [self.instantiate(b) for b in self.bindings(state)]

    # -- presentation / persistence --------------------------------------------------------
    def describe(self, binding: Binding | None = None) -> str:
        b = binding or {}
        pre = ", ".join(str(o.bind(b)) for o in self.pre) or "-"
        act = self.action.bind(b) if isinstance(self.action, TargetAction) else self.action
        post = ", ".join(str(o.bind(b)) for o in self.predicted()) or "-"
        return f"[{pre}] {act} -> [{post}]"

    def __repr__(self) -> str:
        return f"Schema(#{self.id} {self.kind} {self.describe()})"

    def to_json(self) -> dict[str, Any]:
        return {
            "id": self.id,
            "kind": self.kind,
            "parent": self.parent,
            "created_step": self.created_step,
            "pre": [o.to_json() for o in self.pre],
            "action": self.action.to_json(),
            "post": [
                [{"obs": o.to_json(), "count": n} for o, n in slot.counts.items()]
                for slot in self.slots.values()
            ],
            "trials": self.trials,
            "executions": self.executions,
            "successes": self.successes,
            "associations": [
                {"obs": o.to_json(), "count": n} for o, n in self.associations.items()
            ],
            "conditions": {k: [op, v] for k, (op, v) in sorted(self.conditions.items())},
            "repeats": self.repeats,
            "instance_repeats": [
                {"binding": dict(b), "count": n} for b, n in self.instance_repeats.items()
            ],
        }

    @classmethod
    def from_json(
        cls, data: Mapping[str, Any], ontology: Ontology,
        intern: dict[Any, Observation] | None = None,
        shared: Callable[[Observation], Observation] | None = None,
    ) -> Schema:
        """``intern``: observations already read, shared by equal ones (a memory file repeats
        the same observations in thousands of schemas; one object each is faster to read and
        to index); ``shared``: the memory's :class:`~pschema.agent.observation.Interner`, which
        each observation read first goes through (the schema then holds the memory's objects
        already, and :meth:`share_observations` has nothing to do)."""
        obs = Observation.from_json if intern is None else (
            lambda d: _interned(d, intern, shared))  # type: ignore[misc]
        s = cls(
            int(data["id"]),
            (obs(o) for o in data["pre"]),
            action_from_json(data["action"]),
            ontology=ontology,
            kind=data.get("kind", "specific"),
            parent=data.get("parent"),
            created_step=int(data.get("created_step", 0)),
            conditions={k: (op, v) for k, (op, v) in (data.get("conditions") or {}).items()},
            intern=shared if intern is not None else None,
        )
        for slot in data.get("post", []):
            for entry in slot:
                o = obs(entry["obs"])
                s.slots.setdefault(s.slot_key(o), OutcomeSlot()).add(o, int(entry["count"]))
        s._pred = None
        s._shape = None
        s.trials = int(data.get("trials", 0))
        s.executions = int(data.get("executions", 0))
        s.successes = int(data.get("successes", 0))
        for entry in data.get("associations", []):
            s.associations[obs(entry["obs"])] = int(entry["count"])
        s.repeats = int(data.get("repeats", 0))
        for entry in data.get("instance_repeats", []):
            s.instance_repeats[tuple(sorted(entry["binding"].items()))] = int(entry["count"])
        s._variables = s._collect_variables()
        s._check_variables()
        return s


def _interned(
    data: Any, intern: dict[Any, Observation],
    shared: Callable[[Observation], Observation] | None = None,
) -> Observation:
    """``Observation.from_json(data)``, the same object for the same type and properties
    (values with their Python types: ``1``, ``1.0`` and ``True`` stay apart); a new one
    through ``shared`` (a memory's interner) when given."""
    try:
        props = data.get("props") or {}
        # a float's sign too: 0.0 == -0.0, yet each must load as it was saved
        key = (data["type"], tuple((k, type(v), v, math.copysign(1.0, v)) if type(v) is float
                                   else (k, type(v), v) for k, v in props.items()))
        hit = intern.get(key)
    except (KeyError, TypeError, AttributeError):  # malformed: from_json says how
        return Observation.from_json(data)
    if hit is None:
        hit = Observation.from_json(data)
        if shared is not None:
            hit = shared(hit)
        intern[key] = hit
    return hit


def _compare(a: Scalar, op: str, b: Scalar) -> bool:
    try:
        if op == ">":
            return a > b  # type: ignore[operator]
        if op == ">=":
            return a >= b  # type: ignore[operator]
        if op == "<":
            return a < b  # type: ignore[operator]
        if op == "<=":
            return a <= b  # type: ignore[operator]
        if op == "==":
            return a == b
        if op == "!=":
            return a != b
    except TypeError:
        return False
    raise SchemaError(f"unknown condition operator {op!r}")
