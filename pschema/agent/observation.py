"""Observations, world states and primitive actions (thesis §3.2.1, §3.2.3).

An :class:`Observation` is an immutable value: a ``type`` and named scalar properties. A
property value may be a *variable* — a string starting with ``$`` — in generalised schemas.
A :class:`WorldState` is a set of observations. The :class:`Ontology` says, per observation
type, which properties identify the thing observed (``visual.id``), which observations are the
robot's own body (never pre-conditions, chapter 5 intro) and which types are only ever
*associated* (words, §3.2.4) rather than pre- or post-conditions.

This module is pure: no MuJoCo, OpenCV or CLI imports (docs/ARCHITECTURE.md §1).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Union

from pschema.errors import ObservationError

Scalar = Union[bool, int, float, str]
_SCALARS = (bool, int, float, str)

#: Observation type used to report a disappearance explicitly (§3.2.3).
GONE = "gone"


def is_variable(value: object) -> bool:
    """True for a variable value such as ``"$x"``."""
    return isinstance(value, str) and len(value) > 1 and value[0] == "$"


def _check_scalar(owner: str, name: str, value: object) -> Scalar:
    if not isinstance(value, _SCALARS):
        raise ObservationError(
            f"{owner}: property {name!r} must be a bool, int, float or str, "
            f"not {type(value).__name__} ({value!r})"
        )
    if isinstance(value, float) and value != value:
        raise ObservationError(f"{owner}: property {name!r} is NaN")
    return value


class Observation:
    """An immutable typed observation with named scalar properties (§3.2.1).

    Build one with ``Observation("visual", id=3, field=7)`` or
    ``Observation("visual", {"id": 3, "field": 7})``. Observations hash and compare by value;
    their properties are kept sorted by name so equal observations have one representation.
    """

    __slots__ = ("type", "props", "_hash", "_dict", "_sk", "_gen")

    type: str
    props: tuple[tuple[str, Scalar], ...]
    _hash: int
    _dict: Mapping[str, Scalar] | None
    _sk: tuple[str, str] | None
    _gen: bool | None

    def __init__(
        self, type: str, properties: Mapping[str, Scalar] | None = None, /, **kw: Scalar
    ) -> None:
        if not isinstance(type, str) or not type:
            raise ObservationError(f"observation type must be a non-empty string, not {type!r}")
        merged: dict[str, Any] = dict(properties or {})
        merged.update(kw)
        items = []
        for name in sorted(merged):
            if not isinstance(name, str) or not name:
                raise ObservationError(f"{type}: property names must be non-empty strings")
            items.append((name, _check_scalar(type, name, merged[name])))
        object.__setattr__(self, "type", type)
        object.__setattr__(self, "props", tuple(items))
        object.__setattr__(self, "_hash", hash((type, self.props)))
        object.__setattr__(self, "_dict", None)
        object.__setattr__(self, "_sk", None)
        object.__setattr__(self, "_gen", None)

    # -- value semantics -------------------------------------------------------------------
    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError("Observation is immutable")

    def __hash__(self) -> int:
        return self._hash

    def __eq__(self, other: object) -> bool:
        if self is other:
            return True
        if not isinstance(other, Observation):
            return NotImplemented
        return self._hash == other._hash and self.type == other.type and self.props == other.props

    def __lt__(self, other: Observation) -> bool:
        return self.sort_key() < other.sort_key()

    def sort_key(self) -> tuple[str, str]:
        """A total order that does not depend on Python's hash seed (cached: immutable)."""
        k = self._sk
        if k is None:
            k = (self.type, repr(self.props))
            object.__setattr__(self, "_sk", k)
        return k

    def __repr__(self) -> str:
        inner = ", ".join(f"{k}={v!r}" for k, v in self.props)
        return f"{self.type}({inner})"

    def __str__(self) -> str:
        inner = ", ".join(f"{k}={v}" for k, v in self.props)
        return f"{self.type}({inner})"

    def __reduce__(self) -> tuple[Any, ...]:
        return (Observation, (self.type, dict(self.props)))

    # -- accessors -------------------------------------------------------------------------
    @property
    def properties(self) -> Mapping[str, Scalar]:
        """The properties as a read-only mapping."""
        d = self._dict
        if d is None:
            d = MappingProxyType(dict(self.props))
            object.__setattr__(self, "_dict", d)
        return d

    def get(self, name: str, default: Scalar | None = None) -> Scalar | None:
        return self.properties.get(name, default)

    def variables(self) -> set[str]:
        """The variable names used in this observation's properties."""
        if not self.generalised:  # cached: most observations are concrete
            return set()
        return {v for _, v in self.props if is_variable(v)}  # type: ignore[misc]

    @property
    def generalised(self) -> bool:
        g = self._gen  # cached: observations are immutable
        if g is None:
            g = any(is_variable(v) for _, v in self.props)
            object.__setattr__(self, "_gen", g)
        return g

    def replace(self, **kw: Scalar) -> Observation:
        """A copy with some properties replaced or added."""
        d = dict(self.props)
        d.update(kw)
        return Observation(self.type, d)

    def bind(self, binding: Mapping[str, Scalar]) -> Observation:
        """Substitute bound variables; unbound ones stay variables. Never mutates ``self``."""
        if not binding:
            return self
        changed = False
        items = []
        for k, v in self.props:
            if is_variable(v) and v in binding:
                v = binding[v]  # type: ignore[index]
                changed = True
            items.append((k, v))
        if not changed:
            return self
        return Observation(self.type, dict(items))

    def to_json(self) -> dict[str, Any]:
        return {"type": self.type, "props": dict(self.props)}

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Observation:
        try:
            return cls(data["type"], data.get("props") or {})
        except (KeyError, TypeError, AttributeError) as exc:
            raise ObservationError(f"malformed observation {data!r}: {exc}") from None


class Interner:
    """One object per distinct observation (of a memory): ``intern(o)`` is the first object
    seen with ``o``'s type and properties, values with their Python types and exact spelling
    (the key is :meth:`Observation.sort_key`, whose ``repr`` tells ``1``, ``1.0``, ``True``
    and ``-0.0`` apart), so it is interchangeable with ``o`` everywhere but in ``is``.

    A memory's schemas share their observations this way (issue 28): a dictionary or set
    lookup of a shared object stops at the identity check (no ``__eq__`` call), and a full
    rebuild of the indexes hashes one object per distinct observation."""

    __slots__ = ("_of",)

    def __init__(self) -> None:
        self._of: dict[tuple[str, str], Observation] = {}

    def __len__(self) -> int:
        return len(self._of)

    def __call__(self, o: Observation) -> Observation:
        k = o.sort_key()
        hit = self._of.get(k)
        if hit is None:
            hit = self._of[k] = o
        return hit

    def __getstate__(self) -> dict[tuple[str, str], Observation]:
        return self._of

    def __setstate__(self, state: dict[tuple[str, str], Observation]) -> None:
        self._of = state


@dataclass(frozen=True)
class Ontology:
    """What the agent is told about observation types by its embodiment.

    Attributes:
        identity: per type, the properties that identify *which* thing is observed; used when a
            predicted observation replaces the current one (planning, outcome slots). Types not
            listed are identified by ``id`` when they have one, otherwise by all properties.
        self_ids: ``(type, property, value)`` triples marking the robot's own body, e.g.
            ``("visual", "id", "hand")``; such observations are never pre-conditions.
        associative_types: types that are only ever associated with schemas and observations
            (words, §3.2.4), never pre- or post-conditions.
    """

    identity: Mapping[str, tuple[str, ...]] = field(
        default_factory=lambda: {GONE: ("of", "id")}
    )
    self_ids: frozenset[tuple[str, str, Scalar]] = frozenset(
        {("visual", "id", "hand"), ("visual", "id", "finger")}
    )
    associative_types: frozenset[str] = frozenset({"word"})
    #: relations that make a thing part of the body while they hold: ``{"holding": "id"}``
    #: means an observation ``holding(id=k)`` attaches whatever has ``id == k`` to the hand,
    #: so a held block moving with the hand is self-motion, not news (§5.13)
    attached_by: Mapping[str, str] = field(default_factory=lambda: {"holding": "id"})
    # answers of is_self / identity_key per observation (both depend only on the observation
    # and the fields above): the planner and the indexes ask them of the same observations
    # step after step
    _self_memo: dict[Observation, bool] = field(
        default_factory=dict, init=False, repr=False, compare=False, hash=False
    )
    _key_memo: dict[Observation, tuple[Any, ...]] = field(
        default_factory=dict, init=False, repr=False, compare=False, hash=False
    )

    def attached(self, observations: Iterable[Observation]) -> set[Scalar]:
        """Identities attached to the body in a state (e.g. the ids of held objects)."""
        out: set[Scalar] = set()
        for o in observations:
            prop = self.attached_by.get(o.type)
            if prop is not None and prop in o.properties:
                out.add(o.properties[prop])
        return out

    def is_attached(self, obs: Observation, attached: set[Scalar]) -> bool:
        return bool(attached) and obs.type == "visual" and obs.get("id") in attached

    def identity_props(self, obs: Observation) -> tuple[str, ...]:
        names = self.identity.get(obs.type)
        if names is not None:
            return names
        if "id" in obs.properties:
            return ("id",)
        return tuple(k for k, _ in obs.props)

    def identity_key(self, obs: Observation) -> tuple[Any, ...]:
        """``(type, values of the identity properties)``: which thing ``obs`` is about."""
        k = self._key_memo.get(obs)
        if k is None:
            p = obs.properties
            k = self._key_memo[obs] = (obs.type, *(p.get(n) for n in self.identity_props(obs)))
        return k

    def is_self(self, obs: Observation) -> bool:
        m = self._self_memo.get(obs)
        if m is None:
            p = obs.properties
            m = self._self_memo[obs] = any(
                obs.type == t and p.get(k) == v for t, k, v in self.self_ids
            )
        return m

    def is_associative(self, obs: Observation) -> bool:
        return obs.type in self.associative_types

    def is_condition(self, obs: Observation) -> bool:
        """May ``obs`` appear among post-conditions (i.e. it is not a word)?"""
        return obs.type not in self.associative_types

    def disappearance(self, obs: Observation) -> Observation:
        """The explicit observation that ``obs`` is gone (§3.2.3)."""
        p = obs.properties
        props: dict[str, Scalar] = {"of": obs.type}
        for n in self.identity_props(obs):
            if n in p and n != "of":
                props[n] = p[n]  # type: ignore[assignment]
        return Observation(GONE, props)

    def to_json(self) -> dict[str, Any]:
        return {
            "identity": {k: list(v) for k, v in sorted(self.identity.items())},
            "self_ids": sorted([list(t) for t in self.self_ids], key=repr),
            "associative_types": sorted(self.associative_types),
            "attached_by": dict(sorted(self.attached_by.items())),
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Ontology:
        return cls(
            identity={k: tuple(v) for k, v in data.get("identity", {}).items()},
            self_ids=frozenset(tuple(t) for t in data.get("self_ids", [])),  # type: ignore[misc]
            associative_types=frozenset(data.get("associative_types", [])),
            attached_by=dict(data.get("attached_by", {"holding": "id"})),
        )


class WorldState:
    """An immutable set of observations: the world as the robot experiences it (§3.2.1)."""

    __slots__ = ("observations", "_by_type", "_hash")

    observations: frozenset[Observation]
    _hash: int
    _by_type: dict[str, tuple[Observation, ...]] | None

    def __init__(self, observations: Iterable[Observation] = ()) -> None:
        obs = frozenset(observations)
        for o in obs:
            if not isinstance(o, Observation):
                raise ObservationError(f"world states hold observations, not {o!r}")
        object.__setattr__(self, "observations", obs)
        object.__setattr__(self, "_by_type", None)
        object.__setattr__(self, "_hash", hash(obs))

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError("WorldState is immutable")

    def __iter__(self) -> Iterator[Observation]:
        return iter(self.sorted())

    def __len__(self) -> int:
        return len(self.observations)

    def __contains__(self, obs: object) -> bool:
        return obs in self.observations

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, WorldState):
            return NotImplemented
        return self.observations == other.observations

    def __hash__(self) -> int:
        return self._hash

    def __repr__(self) -> str:
        return "WorldState(" + ", ".join(map(str, self.sorted())) + ")"

    def __reduce__(self) -> tuple[Any, ...]:
        return (WorldState, (tuple(self.sorted()),))

    def sorted(self) -> list[Observation]:
        """The observations in a deterministic order."""
        return sorted(self.observations, key=Observation.sort_key)

    def of_type(self, type: str) -> tuple[Observation, ...]:
        bt = self._by_type
        if bt is None:
            tmp: dict[str, list[Observation]] = {}
            for o in self.sorted():
                tmp.setdefault(o.type, []).append(o)
            bt = {k: tuple(v) for k, v in tmp.items()}
            object.__setattr__(self, "_by_type", bt)
        return bt.get(type, ())

    def types(self) -> set[str]:
        return {o.type for o in self.observations}

    def union(self, other: Iterable[Observation]) -> WorldState:
        return WorldState(self.observations | frozenset(other))

    def minus(self, other: Iterable[Observation]) -> WorldState:
        return WorldState(self.observations - frozenset(other))

    def conditions(self, ontology: Ontology) -> frozenset[Observation]:
        """Observations usable as pre-conditions: not the robot's own body, not words, and
        not disappearance reports — those are outcomes of what happened, not context for an
        action (§3.2.3)."""
        attached = ontology.attached(self.observations)
        return frozenset(
            o
            for o in self.observations
            if not ontology.is_self(o)
            and ontology.is_condition(o)
            and o.type != GONE
            and not ontology.is_attached(o, attached)
        )

    def to_json(self) -> list[dict[str, Any]]:
        return [o.to_json() for o in self.sorted()]

    @classmethod
    def from_json(cls, data: Iterable[Mapping[str, Any]]) -> WorldState:
        return cls(Observation.from_json(d) for d in data)


@dataclass(frozen=True, order=True)
class Action:
    """A primitive action with named parameters, e.g. ``Action("reach", (("x", 35), ("y", -66)))``."""

    name: str
    params: tuple[tuple[str, Scalar], ...] = ()

    @classmethod
    def of(cls, name: str, **params: Scalar) -> Action:
        return cls(name, tuple(sorted(params.items())))

    def __post_init__(self) -> None:
        for k, v in self.params:
            _check_scalar(f"action {self.name}", k, v)

    @property
    def has_params(self) -> bool:
        return bool(self.params)

    @property
    def kind(self) -> str:
        return self.name

    def __str__(self) -> str:
        if not self.params:
            return self.name
        return f"{self.name}(" + ", ".join(f"{k}={v}" for k, v in self.params) + ")"

    def to_json(self) -> dict[str, Any]:
        return {"name": self.name, "params": dict(self.params)}

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Action:
        return cls(data["name"], tuple(sorted((data.get("params") or {}).items())))


@dataclass(frozen=True)
class TargetAction:
    """An action described by the observations it should achieve (§3.6, Fig. 3.10)."""

    target: tuple[Observation, ...]

    @property
    def kind(self) -> str:
        return "target"

    @property
    def has_params(self) -> bool:
        return True

    def bind(self, binding: Mapping[str, Scalar]) -> TargetAction:
        return TargetAction(tuple(o.bind(binding) for o in self.target))

    def __str__(self) -> str:
        return "Target: " + ", ".join(map(str, self.target))

    def to_json(self) -> dict[str, Any]:
        return {"target": [o.to_json() for o in self.target]}

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> TargetAction:
        return cls(tuple(Observation.from_json(o) for o in data["target"]))


AnyAction = Union[Action, TargetAction]


def action_from_json(data: Mapping[str, Any]) -> AnyAction:
    if "target" in data:
        return TargetAction.from_json(data)
    return Action.from_json(data)
