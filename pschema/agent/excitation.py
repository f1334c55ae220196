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

import functools
import itertools
import operator
from collections.abc import Callable, Collection, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from pschema.agent.matching import match_one
from pschema.agent.observation import Observation, Scalar

if TYPE_CHECKING:
    from pschema.agent.memory import SchemaMemory
    from pschema.agent.schema import Instance, Schema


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


class Candidate(NamedTuple):
    """One scored candidate: a schema instance, its excitation, raw sum and distance.

    A named tuple (immutable, compared and printed field by field as the frozen dataclass it
    was): a decision makes one per candidate, ~1,400 in the peer scenario, and a tuple is
    made at C speed (:func:`new_candidates`)."""

    schema_id: int
    binding: tuple[tuple[str, Scalar], ...]
    excitation: float
    raw: float
    distance: int


#: ``Candidate(*fields)`` without the named tuple's Python-level ``__new__``
_new_candidate = functools.partial(tuple.__new__, Candidate)


def new_candidates(rows: Iterable[tuple[int, tuple, float, float, int]]) -> list[Candidate]:
    """``[Candidate(*row) for row in rows]``, made at C speed."""
    return list(map(_new_candidate, rows))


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


class PassTerms:
    """One excitation pass's per-observation terms, computed once and shared by every
    candidate instance scored against the same world state.

    Generalised schemas are scored instance by instance (their bindings come from the state
    and from chains), and many instances share post-conditions and associated observations:
    ``sim(w, p) / N(w)`` and ``sim(w, a)`` are memoised per observation, so
    :func:`excite_value` adds exactly the terms :func:`excite_direct` adds, in the same order —
    the same floating-point result, without re-deriving each similarity.
    """

    def __init__(self, memory: SchemaMemory, world: Sequence[Observation]) -> None:
        self.world = list(world)
        # sim(w, o) for every w depends on the world's values only (their types and exact
        # spelling: sort_key), not on attention or associations: kept by the memory from one
        # pass to the next while the world is the same
        key = tuple(w.sort_key() for w in self.world)
        kept = memory.world_sims
        if kept is None or kept.key != key:
            kept = memory.world_sims = WorldSims(key)
        self._kept = kept
        self.nw = [memory.attention_of(w) for w in self.world]
        if kept.nw != self.nw:  # sim(w, p) / N(w) is kept while every N(w) is the same too
            kept.nw = list(self.nw)
            kept.post = {}
        self.sym = memory.ontology.associative_types
        self.omega = memory.config.association_weight
        self._assoc_of = memory.obs_assoc.associated_with
        self._post: dict[Observation, list[float]] = {}
        self._sim: dict[Observation, list[float]] = {}
        self._assoc: dict[Observation, list[tuple[list[float], float]]] = {}
        #: the term lists as rows of one table (row 0 zeros) for :func:`excite_values`
        self.rows: list[list[float]] = [[0.0] * len(self.world)]
        self._post_row: dict[Observation, int] = {}
        self._sim_row: dict[Observation, int] = {}
        self._assoc_rows: dict[Observation, list[tuple[int, float]]] = {}

    def row(self, terms: list[float]) -> int:
        self.rows.append(terms)
        return len(self.rows) - 1

    def post_row(self, p: Observation) -> int:
        """The row of :meth:`post_terms` ``(p)``."""
        r = self._post_row.get(p)
        if r is None:
            r = self._post_row[p] = self.row(self.post_terms(p))
        return r

    def sims_row(self, a: Observation) -> int:
        """The row of :meth:`sims` ``(a)``."""
        r = self._sim_row.get(a)
        if r is None:
            r = self._sim_row[a] = self.row(self.sims(a))
        return r

    def assoc_rows(self, p: Observation) -> list[tuple[int, float]]:
        """:meth:`assoc` ``(p)`` with rows for the similarity lists."""
        t = self._assoc_rows.get(p)
        if t is None:
            t = self._assoc_rows[p] = [
                (self.sims_row(a), ratio) for a, ratio in self._assoc_of(p)
            ]
        return t

    def _shared(self, o: Observation) -> list[float]:
        """``[sim(w, o) for w in world]`` from the world's elements: per world observation,
        the count :func:`similarity` makes (its type, then each property of ``o`` it has with
        the same value and type), divided as it divides (kept across passes in the same
        world by ``o``'s exact value: :class:`WorldSims`)."""
        kept = self._kept
        k = o.sort_key()
        hit = kept.shared.get(k)
        if hit is None:
            hit = kept.shared[k] = self._shared_now(o)
        return hit

    def _shared_now(self, o: Observation) -> list[float]:
        kept = self._kept
        idx = kept.by_elem
        if idx is None:
            idx = kept.by_elem = {}
            for i, w in enumerate(self.world):
                idx.setdefault(w.type, []).append(i)
                if w.type not in self.sym:
                    for k, v in w.props:
                        idx.setdefault((w.type, k, type(v), v), []).append(i)
        same = idx.get(o.type)
        out = [0.0] * len(self.world)
        if same is None:
            return out
        t = o.type
        if t in self.sym:
            for i in same:
                if self.world[i] == o:
                    out[i] = 1.0
            return out
        counts = dict.fromkeys(same, 1)
        for k, v in o.props:
            for i in idx.get((t, k, type(v), v), ()):
                counts[i] += 1
        size = 1 + len(o.props)
        for i, c in counts.items():
            out[i] = c / size
        return out

    def post_terms(self, p: Observation) -> list[float]:
        """``[sim(w, p) / N(w) for w in world]``."""
        t = self._post.get(p)
        if t is None:
            kept = self._kept.post
            k = p.sort_key()
            t = kept.get(k)
            if t is None:
                # sim is 0.0 where the types differ, and 0.0 / N(w) is 0.0
                t = kept[k] = [
                    s / n if s else 0.0 for s, n in zip(self._shared(p), self.nw, strict=True)
                ]
            self._post[p] = t
        return t

    def assoc(self, p: Observation) -> list[tuple[list[float], float]]:
        """``(sims(a), r(p, a))`` for each observation ``a`` associated with ``p``."""
        t = self._assoc.get(p)
        if t is None:
            t = self._assoc[p] = [(self.sims(a), ratio) for a, ratio in self._assoc_of(p)]
        return t

    def sims(self, a: Observation) -> list[float]:
        """``[sim(w, a) for w in world]``."""
        t = self._sim.get(a)
        if t is None:
            t = self._sim[a] = self._shared(a)
        return t


class WorldSims:
    """``sim(w, o)`` for every world observation ``w`` (:meth:`PassTerms._shared`), by the
    exact value of ``o``, for one world (``key``: its observations' sort keys, in order), and
    ``sim(w, p) / N(w)`` (:meth:`PassTerms.post_terms`) for its attention counts. The lists
    are never changed once made."""

    __slots__ = ("key", "shared", "by_elem", "nw", "post")

    def __init__(self, key: tuple[tuple[str, str], ...]) -> None:
        self.key = key
        self.shared: dict[tuple[str, str], list[float]] = {}
        self.by_elem: dict[object, list[int]] | None = None
        #: ``sim(w, p) / N(w)`` by ``p``'s exact value, for the attention counts ``nw``
        self.nw: list[int] | None = None
        self.post: dict[tuple[str, str], list[float]] = {}


def excite_value(
    memory: SchemaMemory, inst: Instance, terms: PassTerms, distance: int = 1
) -> tuple[float, float]:
    """:func:`excite_direct`'s (excitation, raw sum) from memoised terms, bit for bit."""
    s = inst.schema
    omega = terms.omega
    word_totals = memory.schema_assoc_totals
    schema_assoc = [
        (terms.sims(a), n / word_totals[a]) for a, n in s.associations.items() if word_totals.get(a)
    ]
    cols = [terms.post_terms(p) for p in inst.post]
    post_assoc = [terms.assoc(p) for p in inst.post]
    post = oa = sa = 0.0
    if not schema_assoc and not any(post_assoc):
        for i in range(len(terms.nw)):
            c_post = 0.0
            for col in cols:
                c_post += col[i]
            post += c_post
    else:
        for i, nw in enumerate(terms.nw):
            c_post = c_oa = c_sa = 0.0
            for col, assoc in zip(cols, post_assoc, strict=True):
                c_post += col[i]
                for sim_a, ratio in assoc:
                    c_oa += omega * sim_a[i] * ratio / nw
            for sim_a, ratio in schema_assoc:
                c_sa += omega * sim_a[i] * ratio / nw
            post += c_post
            oa += c_oa
            sa += c_sa
    raw = post + oa + sa
    if distance <= 0:
        return 0.0, raw
    return raw / (max(1, s.executions_of(inst.binding)) * distance), raw


class TermIds:
    """Ids of the distinct observations instances predict, kept by the memory across
    excitation passes, so an instance's post-conditions are looked up once (in
    ``Instance.memo``), not once per pass."""

    def __init__(self) -> None:
        self._id: dict[Observation, int] = {}
        self.obs: list[Observation] = []

    def __len__(self) -> int:
        return len(self.obs)

    def ids(self, obs: Iterable[Observation]) -> tuple[int, ...]:
        out = []
        for o in obs:
            i = self._id.get(o)
            if i is None:
                i = self._id[o] = len(self.obs)
                self.obs.append(o)
            out.append(i)
        return tuple(out)


#: below this many instances :func:`excite_values` scores them one by one (numpy's overhead)
BATCH_MIN = 8


def excite_values(
    memory: SchemaMemory, items: Sequence[tuple[Instance, int]], terms: PassTerms
) -> list[tuple[float, float]]:
    """:func:`excite_value` of each ``(instance, distance)``, with numpy across instances.

    Each instance's sums are the additions :func:`excite_value` makes, in the same order: one
    array lane per instance, the post-conditions (and association terms) added column by
    column and the world observations one by one. Instances with fewer terms are padded with
    zeros, and adding ``+0.0`` leaves a sum of non-negative terms unchanged, so every number is
    :func:`excite_value`'s bit for bit (tests/agent/test_incremental.py)."""
    n = len(items)
    n_world = len(terms.nw)
    if n < BATCH_MIN or n_world == 0:
        return [excite_value(memory, inst, terms, d) for inst, d in items]
    word_totals = memory.schema_assoc_totals
    oa_links = memory.obs_assoc
    with_oa = bool(oa_links.by_first or oa_links.generalised)  # else no p has associations
    term_ids = memory.term_ids
    insts = [inst for inst, _ in items]
    # the instances' post-conditions as term ids, laid out one lane per instance: kept by the
    # memory for the next pass with the same instances, in the same order (an instance never
    # changes): the same objects, compared by identity
    kept = memory.batch_layout
    if kept is not None and len(kept[0]) == n and all(map(operator.is_, kept[0], insts)):
        distinct, gpix = kept[1], kept[2]
    else:
        flat: list[int] = []  # the post-conditions, as ids of distinct observations
        lens: list[int] = []
        for inst in insts:
            g = inst.memo.get("post_ids")
            if g is None:  # an instance's post-conditions never change (a new one is made)
                g = inst.memo["post_ids"] = term_ids.ids(inst.post)
            flat += g
            lens.append(len(g))
        n_post = np.asarray(lens, dtype=np.int64)
        gpix = np.full((n, int(n_post.max()) if n else 0), -1, dtype=np.int64)
        if flat:
            starts = np.repeat(np.cumsum(n_post) - n_post, n_post)
            gpix[np.repeat(np.arange(n), n_post), np.arange(len(flat)) - starts] = flat
        distinct = list(dict.fromkeys(flat))
        memory.batch_layout = (insts, distinct, gpix)
    oa_ix: list[list[tuple[int, float]]] = [[]] * n
    sa_ix: list[list[tuple[int, float]]] = [[]] * n
    if word_totals:  # else no schema association weighs anything
        schema_sa: dict[int, list[tuple[int, float]]] = {}
        sa_ix = []
        for inst in insts:
            sc = inst.schema
            sa = schema_sa.get(sc.id)
            if sa is None:
                sa = schema_sa[sc.id] = [
                    (terms.sims_row(a), nn / word_totals[a])
                    for a, nn in sc.associations.items() if word_totals.get(a)
                ]
            sa_ix.append(sa)
    if with_oa:
        oa_ix = []
        for inst in insts:
            oa: list[tuple[int, float]] = []
            for p in inst.post:
                oa += terms.assoc_rows(p)
            oa_ix.append(oa)
    obs_of = term_ids.obs
    # term id -> row of this pass's table; -1 (the padding) -> row 0, the zeros
    lut = np.zeros(len(term_ids) + 1, dtype=np.int64)
    lut[distinct] = [terms.post_row(obs_of[g]) for g in distinct]
    table = np.asarray(terms.rows, dtype=np.float64)  # row 0: zeros (the padding)
    pix = lut[gpix]

    def padded_pairs(lists: list[list[tuple[int, float]]]) -> tuple[np.ndarray, np.ndarray]:
        k = max(map(len, lists), default=0)
        ix = np.zeros((n, k), dtype=np.int64)
        ratio = np.zeros((n, k), dtype=np.float64)
        if k:
            for j, li in enumerate(lists):
                if li:
                    ix[j, : len(li)] = [r for r, _ in li]
                    ratio[j, : len(li)] = [q for _, q in li]
        return ix, ratio

    omega = terms.omega
    nw = np.asarray(terms.nw, dtype=np.float64)  # an int count: exact as a float
    c_post = np.zeros((n, n_world))
    for k in range(pix.shape[1]):
        c_post = c_post + table[pix[:, k]]
    sums = []
    for ix, ratio in (padded_pairs(oa_ix), padded_pairs(sa_ix)):
        c = np.zeros((n, n_world))
        for k in range(ix.shape[1]):
            c = c + omega * table[ix[:, k]] * ratio[:, k : k + 1] / nw
        sums.append(c)
    post = np.zeros(n)
    oa_sum = np.zeros(n)
    sa_sum = np.zeros(n)
    for i in range(n_world):
        post = post + c_post[:, i]
        oa_sum = oa_sum + sums[0][:, i]
        sa_sum = sa_sum + sums[1][:, i]
    raws = (post + oa_sum + sa_sum).tolist()
    # raw / (max(1, executions) * d) where d > 0, else 0.0: the same int product, and the
    # same IEEE division of a float by it as Python's
    execs = np.asarray([inst.schema.executions_of(inst.binding) for inst in insts],
                       dtype=np.int64)
    dist = np.asarray([d for _, d in items], dtype=np.int64)
    raw_a = np.asarray(raws, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        exc = np.where(dist > 0, raw_a / (np.maximum(execs, 1) * dist), 0.0)
    return list(zip(exc.tolist(), raws, strict=True))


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


class _Grow:
    """A growable numpy array (amortised appends; :attr:`view` is the filled part)."""

    __slots__ = ("a", "n")

    def __init__(self, dtype: type) -> None:
        self.a: np.ndarray = np.zeros(64, dtype=dtype)
        self.n = 0

    def extend(self, values: Sequence[float] | Sequence[int] | np.ndarray) -> int:
        """Append ``values``; return the index of the first one."""
        k = len(values)
        first = self.n
        if self.n + k > len(self.a):
            bigger = np.zeros(max(2 * len(self.a), self.n + k), dtype=self.a.dtype)
            bigger[: self.n] = self.a[: self.n]
            self.a = bigger
        self.a[self.n : self.n + k] = values
        self.n += k
        return first

    @property
    def view(self) -> np.ndarray:
        return self.a[: self.n]


class SpecificIndex:
    """Sparse schema × observation incidence for an all-at-once excitation of specific schemas.

    Rows are specific schemas in id order; columns are distinct observations. ``post`` holds
    each schema's predicted post-conditions, ``pre`` its pre-conditions and ``assoc`` its schema
    associations with their counts (the co-occurrence ratio count / total is taken when
    evaluating, since a word's total changes with every schema it is heard with).

    The index follows the memory's change log (:meth:`SchemaMemory.changes`): a new schema
    appends a row, a changed one has its activation count updated and, when what it predicts or
    its associations changed, its entries rewritten — old entries are moved to the dead row 0
    (entry rows are ``row + 1``), so each row's entries keep their order and every sum is the
    same, bit for bit, as after a full rebuild (tests/agent/test_incremental.py). A new epoch
    (:meth:`SchemaMemory.touched`: anything may have changed) rebuilds from scratch.
    """

    def __init__(self) -> None:
        self._reset()
        self.epoch = -1

    def _reset(self) -> None:
        self.cursor = 0
        self.n_ids = 0  # schema ids seen so far (ids are dense)
        self.obs_ids: dict[Observation, int] = {}
        self.obs: list[Observation] = []
        self._ids = _Grow(np.int64)
        self._exec = _Grow(np.float64)
        self._pre_len = _Grow(np.float64)
        self._post_rows, self._post_cols = _Grow(np.int64), _Grow(np.int64)
        self._pre_rows, self._pre_cols = _Grow(np.int64), _Grow(np.int64)
        self._assoc_rows, self._assoc_cols = _Grow(np.int64), _Grow(np.int64)
        self._assoc_n = _Grow(np.float64)
        self.action_names: list[str] = []
        self.row_of: dict[int, int] = {}
        #: per row: the predicted post-conditions and associations its entries hold, and where
        #: they start (parallel lists: no container per row for the garbage collector to scan)
        self._row_pred: list[tuple[Observation, ...]] = []
        self._row_post_first: list[int] = []
        self._row_assoc: list[tuple[tuple[Observation, int], ...]] = []
        self._row_assoc_first: list[int] = []
        self.counter_examples: list[tuple[int, frozenset[Observation]]] = []
        self._allowed_cache: dict[frozenset[str] | None, np.ndarray] = {}
        # observation -> elements (type / property triples / symbols) as a sparse matrix
        self._elem_ids: dict[tuple, int] = {}
        self._obs_rows: list[int] = []
        self._obs_cols: list[int] = []
        self._n_obs_done = 0
        self.obs_rows = self.obs_cols = np.zeros(0, dtype=np.int64)
        self.obs_size = np.zeros(0)
        self._self_cache: tuple[int, np.ndarray] | None = None

    # -- the rows ------------------------------------------------------------------------------
    @property
    def schema_ids(self) -> np.ndarray:
        return self._ids.view

    @property
    def executions(self) -> np.ndarray:
        return self._exec.view

    @property
    def pre_len(self) -> np.ndarray:
        return self._pre_len.view

    def allowed(self, actions: Collection[str] | None) -> np.ndarray:
        key = None if actions is None else frozenset(actions)
        n = len(self.action_names)
        a = self._allowed_cache.get(key)
        if a is None or len(a) != n:
            done = 0 if a is None else len(a)
            names = self.action_names[done:]
            if key is None:
                more = np.ones(len(names), dtype=bool)
            else:
                more = np.array([m == "target" or m in key for m in names], dtype=bool)
            a = more if a is None else np.concatenate([a, more])
            self._allowed_cache[key] = a
        return a

    def _elements(self, o: Observation, symbolic: frozenset[str]) -> list[tuple]:
        if o.type in symbolic:
            return [("sym", o)]
        return [("type", o.type)] + [(o.type, k, (type(v), v)) for k, v in o.props]

    def _index_new_obs(self, symbolic: frozenset[str]) -> None:
        if self._n_obs_done == len(self.obs):
            return
        for i in range(self._n_obs_done, len(self.obs)):
            for e in self._elements(self.obs[i], symbolic):
                j = self._elem_ids.get(e)
                if j is None:
                    j = self._elem_ids[e] = len(self._elem_ids)
                self._obs_rows.append(i)
                self._obs_cols.append(j)
        self.obs_size = np.concatenate([self.obs_size, np.asarray(
            [1 if o.type in symbolic else 1 + len(o.props) for o in self.obs[self._n_obs_done:]],
            dtype=np.float64,
        )])
        self._n_obs_done = len(self.obs)
        self.obs_rows = np.asarray(self._obs_rows, dtype=np.int64)
        self.obs_cols = np.asarray(self._obs_cols, dtype=np.int64)

    def _oid(self, o: Observation) -> int:
        i = self.obs_ids.get(o)
        if i is None:
            i = self.obs_ids[o] = len(self.obs)
            self.obs.append(o)
        return i

    def _write_post(self, row: int, predicted: tuple[Observation, ...]) -> None:
        first = self._post_rows.extend([row + 1] * len(predicted))
        self._post_cols.extend([self._oid(o) for o in predicted])
        if row == len(self._row_pred):
            self._row_pred.append(predicted)
            self._row_post_first.append(first)
        self._row_pred[row] = predicted
        self._row_post_first[row] = first

    def _write_assoc(self, row: int, items: tuple[tuple[Observation, int], ...]) -> None:
        first = self._assoc_rows.n
        if items:
            self._assoc_rows.extend([row + 1] * len(items))
            self._assoc_cols.extend([self._oid(a) for a, _ in items])
            self._assoc_n.extend([float(n) for _, n in items])
        if row == len(self._row_assoc):
            self._row_assoc.append(items)
            self._row_assoc_first.append(first)
        self._row_assoc[row] = items
        self._row_assoc_first[row] = first

    def _add_row(self, s: Schema) -> None:
        row = len(self.action_names)
        self.row_of[s.id] = row
        self._ids.extend([s.id])
        self._exec.extend([max(1, s.repeats)])
        self._pre_len.extend([len(s.pre)])
        self.action_names.append(s.action_name)
        self._write_post(row, s.predicted())
        self._pre_rows.extend([row + 1] * len(s.pre))
        self._pre_cols.extend([self._oid(o) for o in s.pre])
        self._write_assoc(row, tuple(s.associations.items()))

    def _add_rows(self, new: Sequence[Schema]) -> None:
        """:meth:`_add_row` for each of ``new`` in order, with one array append per column:
        the same entries in the same order (a full rebuild). Observation ids are given in
        order of first appearance (each schema's predictions, pre-conditions, associations),
        as :meth:`_oid` gives them one by one; the columns are mapped at C speed."""
        if not new:
            return
        row0 = len(self.action_names)
        n = len(new)
        chain = itertools.chain.from_iterable
        preds = [s.predicted() for s in new]
        pres = [s.pre for s in new]
        assocs = [tuple(s.associations.items()) for s in new]
        a_obs = [tuple(a for a, _ in items) for items in assocs]
        ids = self.obs_ids
        # the distinct objects first (by identity: C-speed hashing; a memory shares one object
        # among equal observations where it can), in order of first appearance, then their
        # values: the first object of each new value gives its id
        flat = list(chain(itertools.chain(p, q, a)
                          for p, q, a in zip(preds, pres, a_obs, strict=True)))
        objs = dict(zip(map(id, flat), flat, strict=True))
        col_of: dict[int, int] = {}
        obs = self.obs
        for i, o in objs.items():
            c = ids.get(o)
            if c is None:
                c = ids[o] = len(obs)
                obs.append(o)
            col_of[i] = c
        by_id = col_of.__getitem__

        def get_cols(seq: Iterable[Observation]) -> list[int]:
            return list(map(by_id, map(id, seq)))
        rows = np.arange(row0 + 1, row0 + n + 1, dtype=np.int64)
        post_lens = np.fromiter(map(len, preds), dtype=np.int64, count=n)
        pre_lens = np.fromiter(map(len, pres), dtype=np.int64, count=n)
        a_lens = np.fromiter(map(len, assocs), dtype=np.int64, count=n)
        sids = [s.id for s in new]
        self.row_of.update(zip(sids, range(row0, row0 + n), strict=True))
        self.action_names.extend([s.action_name for s in new])
        self._ids.extend(sids)
        self._exec.extend([max(1, s.repeats) for s in new])
        self._pre_len.extend(pre_lens)
        p_first = self._post_rows.n + np.cumsum(post_lens) - post_lens
        a_first = self._assoc_rows.n + np.cumsum(a_lens) - a_lens
        self._post_rows.extend(np.repeat(rows, post_lens))
        self._post_cols.extend(get_cols(chain(preds)))
        self._pre_rows.extend(np.repeat(rows, pre_lens))
        self._pre_cols.extend(get_cols(chain(pres)))
        if a_lens.any():
            self._assoc_rows.extend(np.repeat(rows, a_lens))
            self._assoc_cols.extend(get_cols(chain(a_obs)))
            self._assoc_n.extend([float(k) for _, k in chain(assocs)])
        assert len(self._row_pred) == row0 and len(self._row_assoc) == row0
        self._row_pred.extend(preds)
        self._row_post_first.extend(p_first.tolist())
        self._row_assoc.extend(assocs)
        self._row_assoc_first.extend(a_first.tolist())

    def _update_row(self, s: Schema) -> None:
        row = self.row_of[s.id]
        self._exec.a[row] = max(1, s.repeats)
        predicted = s.predicted()
        old, first = self._row_pred[row], self._row_post_first[row]
        if predicted != old:
            self._post_rows.a[first : first + len(old)] = 0  # to the dead row
            self._write_post(row, predicted)
        items = tuple(s.associations.items())
        old_a, first_a = self._row_assoc[row], self._row_assoc_first[row]
        if items != old_a:
            self._assoc_rows.a[first_a : first_a + len(old_a)] = 0
            self._write_assoc(row, items)

    def sync(self, memory: SchemaMemory) -> None:
        """Bring the index up to date with the memory's change log."""
        pending = memory.changes_since(self.epoch, self.cursor)
        if pending is None:
            return
        rebuild, changed = pending
        if rebuild:
            self._reset()
            self.epoch = memory.change_epoch
        self.cursor = len(memory.changes)
        schemas = memory.schemas
        if rebuild:  # every schema is new, in id order: their rows in one append per column
            self.n_ids = len(schemas)
            self.counter_examples = [(s.parent, s.pre_set) for s in schemas
                                     if s.kind == "counter_example" and s.parent is not None]
            self._add_rows([s for s in schemas if not s.generalised])
            self._index_new_obs(memory.ontology.associative_types)
            return
        for sid in changed:
            s = schemas[sid]
            if sid >= self.n_ids:
                self.n_ids = sid + 1
                if s.kind == "counter_example" and s.parent is not None:
                    self.counter_examples.append((s.parent, s.pre_set))
                if not s.generalised:
                    self._add_row(s)
            elif sid in self.row_of:
                self._update_row(s)
        self._index_new_obs(memory.ontology.associative_types)

    def rebuild(self, memory: SchemaMemory) -> None:
        """Index every schema from scratch (what :meth:`sync` does in a new epoch)."""
        self.epoch = -1
        self.sync(memory)

    def self_mask(self, memory: SchemaMemory) -> np.ndarray:
        """Per observation column: is it the robot's own body?"""
        done = 0 if self._self_cache is None else self._self_cache[0]
        if self._self_cache is None or done != len(self.obs):
            onto = memory.ontology
            more = np.array([onto.is_self(o) for o in self.obs[done:]], dtype=bool)
            prev = np.zeros(0, dtype=bool) if self._self_cache is None else self._self_cache[1]
            self._self_cache = (len(self.obs), np.concatenate([prev, more]))
        return self._self_cache[1]

    def present(self, obs: Iterable[Observation]) -> np.ndarray:
        """Per observation column: 1.0 when it is among ``obs``."""
        present = np.zeros(len(self.obs))
        for o in set(obs):
            k = self.obs_ids.get(o)
            if k is not None:
                present[k] = 1.0
        return present

    def applicable(self, present: np.ndarray) -> np.ndarray:
        """Per row: do all its pre-conditions hold (``present`` from :meth:`present`)?"""
        n_rows = len(self.action_names)
        have = np.bincount(
            self._pre_rows.view, weights=present[self._pre_cols.view], minlength=n_rows + 1
        )[1:]
        return have >= self.pre_len

    def adds(self, memory: SchemaMemory, present: np.ndarray) -> np.ndarray:
        """Per row: how many predicted observations, not the body's, are absent from the state
        ``present`` describes (what executing the schema there would add)."""
        n_rows = len(self.action_names)
        new = (present == 0) & ~self.self_mask(memory)
        rows, cols = self._post_rows.view, self._post_cols.view
        return np.bincount(rows, weights=new[cols].astype(np.float64), minlength=n_rows + 1)[1:]

    def evaluate(
        self, memory: SchemaMemory, world: Sequence[Observation]
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return (raw excitation, applicable mask, executions) per row."""
        self.sync(memory)
        n_rows = len(self.action_names)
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
        raw = np.bincount(
            self._post_rows.view, weights=v[self._post_cols.view], minlength=n_rows + 1
        ).astype(np.float64)[1:]
        a_rows, a_cols = self._assoc_rows.view, self._assoc_cols.view
        if len(a_rows):
            # the co-occurrence ratio count / total of each association (2011 paper eq. 1);
            # a word with no total yet (or a dead entry's) weighs nothing
            totals = memory.schema_assoc_totals
            cols = np.unique(a_cols[a_rows > 0])
            va = np.zeros(len(self.obs))
            tot = np.zeros(len(self.obs))
            for i in cols:
                va[i] = ww.sim_sum(self.obs[i])
                tot[i] = totals.get(self.obs[i], 0)
            t = tot[a_cols]
            w = np.divide(self._assoc_n.view, t, out=np.zeros(len(t)), where=t > 0)
            if (w[a_rows > 0] > 0).any():
                raw += omega * np.bincount(
                    a_rows, weights=w * va[a_cols], minlength=n_rows + 1
                )[1:]
        applicable = self.applicable(self.present(world))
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

