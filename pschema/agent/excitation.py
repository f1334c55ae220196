"""Schema excitation (§3.4, Alg. 1; 2011 paper eq. 1) — the direct form and an indexed pass.

For a candidate instance *I* of schema *S* in world state *W* (docs/ALGORITHMS.md)::

    E(I) = ( Σ_{w∈W} Σ_{p∈post(I)} sim(w, p) / N(w)
           + ω Σ_{w∈W} Σ_{p∈post(I)} Σ_{a~p} sim(w, a) · r(p, a) / N(w)
           + ω Σ_{w∈W} Σ_{a~S} sim(w, a) · r(S, a) / N(w) )  /  (max(1, executions(S)) · d)

``sim`` is :func:`similarity`; ``N(w)`` the attention count of *w* (§3.4.1, starts at 1);
``r`` the co-occurrence ratio of an association; ``d`` the chain distance (1 when the
pre-conditions hold now, the chain length when reachable, and E = 0 when unreachable).

:func:`excite_direct` is a plain transcription of Alg. 1 (the benchmark's baseline and the
source of per-observation breakdowns); :class:`SpecificIndex` computes the same numbers for all
specific schemas at once with numpy, since the memory grows to ~20,000 schemas (Table 5.1).
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from pschema.agent.matching import match_one
from pschema.agent.observation import Observation, Scalar

if TYPE_CHECKING:
    from pschema.agent.memory import SchemaMemory
    from pschema.agent.schema import Instance


def similarity(
    o1: Observation, o2: Observation, symbolic: frozenset[str] = frozenset({"word"})
) -> float:
    """How much the perceived ``o1`` resembles the remembered ``o2``, in [0, 1].

    The share of ``o2``'s elements — its type and each of its properties — that ``o1`` has
    too (same type, equal value): "determined by how many of these properties are the same"
    (§3.4.1), as a proportion of what is remembered so that observations with many
    properties do not drown those with few. Different types share nothing. Counting the type
    lets a property-less observation (the Adept's ``touch``) or a touch of another thing
    (touching the hand vs an object, Fig. 5.12) still excite. For *symbolic* types (words)
    two observations are the same word or nothing.
    """
    if o1.type != o2.type:
        return 0.0
    if o1.type in symbolic:
        return 1.0 if o1 == o2 else 0.0
    p1 = o1.properties
    n = 1
    for k, v in o2.props:
        if k in p1 and p1[k] == v and type(p1[k]) is type(v):
            n += 1
    return n / (1 + len(o2.props))


@dataclass
class Breakdown:
    """Contributions to one candidate's excitation, before division (Fig. 5.31)."""

    by_world: dict[Observation, float] = field(default_factory=dict)
    post: float = 0.0
    obs_assoc: float = 0.0
    schema_assoc: float = 0.0

    @property
    def raw(self) -> float:
        return self.post + self.obs_assoc + self.schema_assoc


@dataclass(frozen=True)
class Candidate:
    """One scored candidate: a schema instance, its excitation, raw sum and distance."""

    schema_id: int
    binding: tuple[tuple[str, Scalar], ...]
    excitation: float
    raw: float
    distance: int


def excite_direct(
    memory: SchemaMemory, inst: Instance, world: Iterable[Observation], distance: int = 1
) -> tuple[float, Breakdown]:
    """Alg. 1 for one instance, transcribed loop by loop (with the per-observation breakdown)."""
    s = inst.schema
    omega = memory.config.association_weight
    bd = Breakdown()
    word_totals = memory.schema_assoc_totals
    sym = memory.ontology.associative_types
    schema_assoc = [
        (a, n / word_totals[a]) for a, n in s.associations.items() if word_totals.get(a)
    ]
    post_assoc = [list(memory.obs_assoc.associated_with(p)) for p in inst.post]
    for w in world:
        nw = memory.attention_of(w)
        c_post = c_oa = c_sa = 0.0
        for p, assoc in zip(inst.post, post_assoc, strict=True):
            c_post += similarity(w, p, sym) / nw
            for a, ratio in assoc:
                c_oa += omega * similarity(w, a, sym) * ratio / nw
        for a, ratio in schema_assoc:
            c_sa += omega * similarity(w, a, sym) * ratio / nw
        total = c_post + c_oa + c_sa
        if total:
            bd.by_world[w] = total
        bd.post += c_post
        bd.obs_assoc += c_oa
        bd.schema_assoc += c_sa
    if distance <= 0:
        return 0.0, bd
    return bd.raw / (max(1, s.executions_of(inst.binding)) * distance), bd


class _WorldWeights:
    """Per-pass weights of the world state for the indexed computation of Σ_w sim(w, o)/N(w)."""

    def __init__(self, memory: SchemaMemory, world: Sequence[Observation]) -> None:
        self.type_w: dict[str, float] = {}
        self.prop_w: dict[tuple[str, str, object], float] = {}
        self.sym_w: dict[Observation, float] = {}
        self.symbolic = memory.ontology.associative_types
        for w in world:
            inv = 1.0 / memory.attention_of(w)
            if w.type in self.symbolic:
                self.sym_w[w] = self.sym_w.get(w, 0.0) + inv
                continue
            self.type_w[w.type] = self.type_w.get(w.type, 0.0) + inv
            for k, v in w.props:
                key = (w.type, k, (type(v), v))
                self.prop_w[key] = self.prop_w.get(key, 0.0) + inv

    def sim_sum(self, o: Observation) -> float:
        """Σ_w sim(w, o) / N(w) over the world state."""
        if o.type in self.symbolic:
            return self.sym_w.get(o, 0.0)
        tw = self.type_w.get(o.type)
        if tw is None:
            return 0.0
        pw = self.prop_w
        total = tw
        t = o.type
        for k, v in o.props:
            total += pw.get((t, k, (type(v), v)), 0.0)
        return total / (1 + len(o.props))


class SpecificIndex:
    """Sparse schema × observation incidence for an all-at-once excitation of specific schemas.

    Rows are specific schemas; columns are distinct observations. ``post`` holds each
    schema's predicted post-conditions, ``pre`` its pre-conditions and ``assoc`` its schema
    associations with their co-occurrence ratios. The memory marks the index dirty whenever a
    schema changes; rebuilding is linear in the number of entries.
    """

    def __init__(self) -> None:
        self.dirty = True
        self.obs_ids: dict[Observation, int] = {}
        self.obs: list[Observation] = []
        self.schema_ids = np.zeros(0, dtype=np.int64)
        self.executions = np.zeros(0)
        self.pre_len = np.zeros(0)
        self.post_rows = self.post_cols = np.zeros(0, dtype=np.int64)
        self.pre_rows = self.pre_cols = np.zeros(0, dtype=np.int64)
        self.assoc_rows = self.assoc_cols = np.zeros(0, dtype=np.int64)
        self.assoc_w = np.zeros(0)
        self.action_names: list[str] = []
        self.row_of: dict[int, int] = {}
        self.counter_examples: list[tuple[int, frozenset[Observation]]] = []
        self._allowed_cache: dict[frozenset[str] | None, np.ndarray] = {}
        # observation -> elements (type / property triples / symbols) as a sparse matrix
        self._elem_ids: dict[tuple, int] = {}
        self._obs_rows: list[int] = []
        self._obs_cols: list[int] = []
        self._n_obs_done = 0
        self.obs_rows = self.obs_cols = np.zeros(0, dtype=np.int64)

    def allowed(self, actions: Collection[str] | None) -> np.ndarray:
        key = None if actions is None else frozenset(actions)
        a = self._allowed_cache.get(key)
        if a is None:
            if key is None:
                a = np.ones(len(self.schema_ids), dtype=bool)
            else:
                a = np.array([n == "target" or n in key for n in self.action_names], dtype=bool)
            self._allowed_cache[key] = a
        return a

    def _elements(self, o: Observation, symbolic: frozenset[str]) -> list[tuple]:
        if o.type in symbolic:
            return [("sym", o)]
        return [("type", o.type)] + [(o.type, k, (type(v), v)) for k, v in o.props]

    def _index_new_obs(self, symbolic: frozenset[str]) -> None:
        for i in range(self._n_obs_done, len(self.obs)):
            for e in self._elements(self.obs[i], symbolic):
                j = self._elem_ids.get(e)
                if j is None:
                    j = self._elem_ids[e] = len(self._elem_ids)
                self._obs_rows.append(i)
                self._obs_cols.append(j)
        self._n_obs_done = len(self.obs)
        self.obs_size = np.asarray(
            [1 if o.type in symbolic else 1 + len(o.props) for o in self.obs], dtype=np.float64
        )
        self.obs_rows = np.asarray(self._obs_rows, dtype=np.int64)
        self.obs_cols = np.asarray(self._obs_cols, dtype=np.int64)

    def _oid(self, o: Observation) -> int:
        i = self.obs_ids.get(o)
        if i is None:
            i = self.obs_ids[o] = len(self.obs)
            self.obs.append(o)
        return i

    def rebuild(self, memory: SchemaMemory) -> None:
        ids, ex, pl, names = [], [], [], []
        pr, pc, qr, qc, ar, ac, aw = [], [], [], [], [], [], []
        totals = memory.schema_assoc_totals
        row = 0
        for s in memory.schemas:
            if s.generalised:
                continue
            ids.append(s.id)
            ex.append(max(1, s.repeats))
            pl.append(len(s.pre))
            names.append(s.action_name)
            for o in s.predicted():
                pr.append(row)
                pc.append(self._oid(o))
            for o in s.pre:
                qr.append(row)
                qc.append(self._oid(o))
            for a, n in s.associations.items():
                t = totals.get(a)
                if t:
                    ar.append(row)
                    ac.append(self._oid(a))
                    aw.append(n / t)
            row += 1
        self.schema_ids = np.asarray(ids, dtype=np.int64)
        self.executions = np.asarray(ex, dtype=np.float64)
        self.pre_len = np.asarray(pl, dtype=np.float64)
        self.action_names = names
        self.post_rows, self.post_cols = np.asarray(pr, np.int64), np.asarray(pc, np.int64)
        self.pre_rows, self.pre_cols = np.asarray(qr, np.int64), np.asarray(qc, np.int64)
        self.assoc_rows, self.assoc_cols = np.asarray(ar, np.int64), np.asarray(ac, np.int64)
        self.assoc_w = np.asarray(aw, dtype=np.float64)
        self.row_of = {int(sid): r for r, sid in enumerate(ids)}
        self.counter_examples = [
            (s.parent, frozenset(s.pre))
            for s in memory.schemas
            if s.kind == "counter_example" and s.parent is not None
        ]
        self._allowed_cache = {}
        self._index_new_obs(memory.ontology.associative_types)
        self.dirty = False

    def evaluate(
        self, memory: SchemaMemory, world: Sequence[Observation]
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return (raw excitation, applicable mask, executions) per row."""
        if self.dirty:
            self.rebuild(memory)
        n_rows = len(self.schema_ids)
        if n_rows == 0:
            z = np.zeros(0)
            return z, z.astype(bool), z
        ww = _WorldWeights(memory, world)
        omega = memory.config.association_weight
        # Σ_w sim(w, o)/N(w) for every distinct observation o at once: sim counts shared
        # elements (type, equal properties, or the same symbol), so sum element weights.
        elem_w = np.zeros(len(self._elem_ids))
        sym = ww.symbolic
        for w in world:
            inv = 1.0 / memory.attention_of(w)
            for e in self._elements(w, sym):
                j = self._elem_ids.get(e)
                if j is not None:
                    elem_w[j] += inv
        v = np.bincount(
            self.obs_rows, weights=elem_w[self.obs_cols], minlength=len(self.obs)
        ).astype(np.float64) / self.obs_size
        oa = memory.obs_assoc
        if oa.seen and any(w in oa.seen for w in world):
            patterns = [p for p, _ in oa.generalised]
            for o, i in self.obs_ids.items():
                if o not in oa.by_first and not any(
                    p.type == o.type and match_one(p, o, {}) is not None for p in patterns
                ):
                    continue
                extra = 0.0
                for a, ratio in oa.associated_with(o):
                    extra += ww.sim_sum(a) * ratio
                v[i] += omega * extra
        va = np.zeros(len(self.obs))
        if len(self.assoc_cols):
            for i in np.unique(self.assoc_cols):
                va[i] = ww.sim_sum(self.obs[i])
        raw = np.bincount(
            self.post_rows, weights=v[self.post_cols], minlength=n_rows
        ).astype(np.float64)
        if len(self.assoc_rows):
            raw += omega * np.bincount(
                self.assoc_rows, weights=self.assoc_w * va[self.assoc_cols], minlength=n_rows
            )
        present = np.zeros(len(self.obs))
        world_set = set(world)
        for o in world_set:
            k = self.obs_ids.get(o)
            if k is not None:
                present[k] = 1.0
        have = np.bincount(self.pre_rows, weights=present[self.pre_cols], minlength=n_rows)
        applicable = have >= self.pre_len
        return raw, applicable, self.executions


#: (memory, current condition state) -> {(schema id, binding): chain distance >= 2}
DistanceFn = Callable[
    ["SchemaMemory", frozenset[Observation]], Mapping[tuple[int, tuple[tuple[str, Scalar], ...]], int]
]


def no_chains(
    memory: SchemaMemory, state: frozenset[Observation]
) -> Mapping[tuple[int, tuple[tuple[str, Scalar], ...]], int]:
    """The distance interface without a planner: nothing is reachable by chain (d = 0)."""
    return {}

