"""Schema generalisation through parameterisation (§3.6, Alg. 3–7, eq. 3.1–3.2).

Reading of the algorithms (the decisions are listed in docs/ALGORITHMS.md):

* Alg. 4 *similar*: same number of pre- and post-conditions, same action kind, and the same
  multiset of pre-condition types ("the same number of the same type of observations").
  The new schema counts itself, so two placements give two similar schemas (Fig. 5.3).
* Alg. 3 target action (Fig. 3.10): the post-conditions of the schema with the same action and
  fewest pre-conditions whose pre-conditions hold in the new schema's and whose post-conditions
  are among the new schema's. Actions without parameters are kept (Fig. 5.14).
* Alg. 6 *findVariables*, with respect to one other similar schema: a pre-condition value
  becomes a variable when it reappears in a same-named property of the post-conditions or
  target and the property exists in an observation of the same type in the other schema's
  pre-conditions — whether or not the two examples share the value (two grasps at the same
  ``x`` still give Fig. 5.14's ``$x``). A value found only in the post-conditions stays
  concrete: the pointing schema keeps its arrival place (Fig. 5.10, "this can not be
  predicted from any of the other values"). Binary flags are qualifiers, not slots: the
  iCub's touching schema keeps ``reachable=True`` (Fig. 5.7).
* Alg. 5 *generaliseState*: a property is replaced by the variable when its name and value
  both match (matching by name keeps ``x=14`` and ``y=14`` apart).
* Alg. 7 *satisfies*: the trial, instantiated from the test schema's pre-conditions, has the
  test schema's pre-conditions and predicts its post-conditions.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from pschema.agent.associate import _var_name
from pschema.agent.matching import bind_all, first_binding
from pschema.agent.observation import (
    Action,
    AnyAction,
    Observation,
    Scalar,
    TargetAction,
    is_variable,
)

if TYPE_CHECKING:
    from pschema.agent.memory import SchemaMemory
    from pschema.agent.schema import Schema

VarKey = tuple[str, type, Scalar]


def _vkey(name: str, value: Scalar) -> VarKey:
    return (name, type(value), value)


def similar(s1: Schema, s2: Schema) -> bool:
    """Alg. 4 (see module docstring for the reading of 'contained')."""
    return s1.shape() == s2.shape()


def satisfies(general: Schema, test: Schema) -> bool:
    """Alg. 7: can ``general`` achieve what ``test`` did from the same starting conditions?"""
    test_pre = frozenset(test.pre)
    test_post = frozenset(test.predicted())
    for b in bind_all(general.pre, test_pre) if general.generalised else [{}]:
        inst = general.instantiate(b)
        if not test_pre <= inst.pre:
            continue
        if not test_post <= frozenset(inst.post):
            continue
        if isinstance(inst.action, TargetAction):
            if not isinstance(test.action, Action):
                continue
            if not frozenset(inst.action.target) <= test_post:
                continue
        elif inst.action != test.action:
            continue
        return True
    return False


def simplest_target(memory: SchemaMemory, new: Schema) -> tuple[Observation, ...] | None:
    """Fig. 3.10: the result of ``new``'s action in the simplest known context."""
    best: Schema | None = None
    new_pre = frozenset(new.pre)
    new_post = frozenset(new.predicted())
    candidates = memory.specific_with(new.action) if isinstance(new.action, Action) else ()
    for s in candidates:
        if s.generalised or s.action != new.action or not s.slots:
            continue
        if len(s.pre) >= len(new.pre):
            continue
        if not frozenset(s.pre) <= new_pre or not frozenset(s.predicted()) <= new_post:
            continue
        if best is None or len(s.pre) < len(best.pre):
            best = s
    return best.predicted() if best is not None else None


def find_variables(
    new: Schema, other: Schema, target: tuple[Observation, ...] | None,
    lift_booleans: bool = False,
) -> dict[VarKey, str]:
    """Alg. 6 relative to one other similar schema (see module docstring)."""
    post_values: set[VarKey] = set()
    for o in list(new.predicted()) + list(target or ()):
        for k, v in o.props:
            post_values.add(_vkey(k, v))
    other_by_type: dict[str, list[Observation]] = {}
    for o in other.pre:
        other_by_type.setdefault(o.type, []).append(o)
    variables: dict[VarKey, str] = {}
    used: set[str] = set()
    for o1 in new.pre:
        for k, v in o1.props:
            key = _vkey(k, v)
            if key in variables or key not in post_values:
                continue
            # Alg. 6: "if property1 doesn't exist in another schema's pre-conditions within
            # similarSchemas then continue" — the property, not its value: examples that share
            # a value by chance (two grasps at the same x) still lift it (Fig. 5.14)
            if not any(k in o2.properties for o2 in other_by_type.get(o1.type, ())):
                continue
            # a binary flag is a qualifier of what is seen ("Reachable obj.", Fig. 5.7, 5.9,
            # 5.10), not a slot: the touching schema "is only successful if an object is within
            # its reachable work area" (§5.3.2)
            if isinstance(v, bool) and not lift_booleans:  # switch: literal Alg. 6 lifts them
                continue
            variables[key] = _var_name(k, used)
    return variables


def generalise_state(
    obs: tuple[Observation, ...] | list[Observation], variables: dict[VarKey, str]
) -> list[Observation]:
    """Alg. 5: replace every property whose (name, value) is a variable's with the variable."""
    out = []
    for o in obs:
        vals = {k: variables.get(_vkey(k, v), v) for k, v in o.props}
        out.append(Observation(o.type, vals))
    return out


def keep_relations(
    post: list[Observation], concrete: tuple[Observation, ...], pre: list[Observation],
    other: Schema,
) -> list[Observation]:
    """§3.6: generalisation "attempts to find generalisable relationships between the
    preconditions, the action and the post-conditions". A post-condition property that Alg. 5
    replaced only because its value happens to equal a pre-condition's (the arrival place of a
    fetched object sharing a gaze coordinate with the place it was fetched from) is no such
    relationship when the other example does not show it: it is put back to its concrete value
    (Fig. 5.10: the arrival place "remains specific as this can not be predicted from any of
    the other values")."""
    binds = bind_all(pre, frozenset(other.pre))
    if not binds:
        return post
    b = binds[0]
    seen = frozenset(other.predicted())
    out: list[Observation] = []
    for og, oc in zip(post, concrete, strict=True):
        if not og.generalised or og.bind(b) in seen:
            out.append(og)
            continue
        fixed = og
        for k, v in og.props:
            if not is_variable(v):
                continue
            cand = og.replace(**{k: oc.properties[k]})
            if cand.bind(b) in seen:
                fixed = cand
                break
        out.append(fixed)
    return out


def _signature(pre, action: AnyAction, post) -> tuple:
    return (frozenset(pre), action, frozenset(post))


def similar_schemas(memory: SchemaMemory, new: Schema) -> list[Schema]:
    """Alg. 4's similar set of ``new`` (itself included), in creation order: the specific
    schemas of its shape, from the memory's index by what never changes of a shape."""
    shape = new.shape()
    return [
        s for s in memory.same_context_shape(new) if s.shape() == shape and not s.generalised
    ]


def generalise_direct(memory: SchemaMemory, new: Schema) -> list[Schema]:
    """Alg. 3 transcribed loop by loop: every similar schema is tried, every trial is tested
    against every similar schema (Alg. 7). :func:`generalise` gives the same schemas, in the
    same order, with its search memoised; this is its reference (tests/agent/)."""
    if not memory.config.generalisation or new.generalised:
        return []
    # Both checks below end Alg. 3 with nothing made and neither has side effects, so the
    # cheaper one (the schemas of one action) runs first: with the block always present
    # (Exp. 3 scenario 3) there is never a simplest context, and the similar set is the memory.
    target: tuple[Observation, ...] | None = None
    if isinstance(new.action, Action) and new.action.has_params:
        target = simplest_target(memory, new)
        if target is None:
            return []  # no simplest context to turn the action into a target (Fig. 3.10)
    similar_set = similar_schemas(memory, new)
    if len(similar_set) < memory.evidence_threshold():
        return []  # not enough evidence yet (eq. 3.1)
    existing = {
        _signature(g.pre, g.action, g.predicted()) for g in memory.generalised()
    }
    made: list[Schema] = []
    for other in similar_set:
        if other is new:
            continue
        variables = find_variables(new, other, target, memory.config.lift_booleans)
        if not variables:
            continue
        pre = generalise_state(new.pre, variables)
        if not any(o.generalised for o in pre):
            continue
        action: AnyAction
        if target is not None:
            action = TargetAction(tuple(generalise_state(target, variables)))
        else:
            action = new.action
        post = generalise_state(new.predicted(), variables)
        if memory.config.keep_relations:  # switch: not in Alg. 3-7 (literal: off)
            post = keep_relations(post, new.predicted(), pre, other)
        sig = _signature(pre, action, post)
        if sig in existing:
            continue
        from pschema.agent.schema import Schema as _Schema

        trial = _Schema(-1, pre, action, post, ontology=memory.ontology, kind="generalised")
        satisfied = sum(1 for t in similar_set if satisfies(trial, t))
        if satisfied / len(similar_set) < memory.satisfaction_threshold():
            continue  # eq. 3.2
        g = memory.new_schema(pre, action, post, kind="generalised", parent=new.id)
        existing.add(sig)
        made.append(g)
    return made


# -- Alg. 3 with its search memoised (issue 28) --------------------------------------------------
# What :func:`generalise_direct` computes, reorganised so that nothing is computed twice and
# nothing is computed whose result is already known; every shortcut below is exact:
#
# * Alg. 6 depends on the other similar schema only through which (type, property) names its
#   pre-conditions have: the variables, the generalised pre-conditions, target and
#   post-conditions are made once per such set of names (:meth:`_Search.lifted`).
# * ``keep_relations`` binds only when a generalised post-condition could be put back, with the
#   first binding only (what it uses of ``bind_all``'s list).
# * A trial's signature fixes the trial (pre-conditions, action and post-conditions are sets,
#   sorted when the schema is made), so a signature rejected by eq. 3.2 in this search is
#   rejected again: it is tested once.
# * Alg. 7 (:func:`satisfies_fast`) exits before binding when the result cannot depend on the
#   binding (another primitive action; a concrete target not among the test's outcomes), and
#   its answers are kept per trial signature and test schema, with the test schema's predicted
#   outcome they were computed from (pre-conditions and action never change): a later creation
#   that makes the same trial re-tests only the schemas that are new or predict otherwise.
#
# Restructured for this: generalise (the loop), similar_schemas (Alg. 4), _Search.lifted
# (Alg. 6 + 5), keep_relations_fast, satisfies_fast (Alg. 7), SatisfiesCache (eq. 3.2's count).
# A switch that changes one of Alg. 4-7 changes the function named for it, in both paths.


class SatisfiesCache:
    """Alg. 7 answers kept across creations: per trial signature, per test schema id, the test
    schema's predicted outcome and whether the trial satisfied it. Least recently used trial
    signatures are dropped beyond ``max_trials``."""

    def __init__(self, max_trials: int = 64) -> None:
        self.max_trials = max_trials
        self._by_sig: dict[tuple, dict[int, tuple[tuple[Observation, ...], bool]]] = {}
        #: per schema id, the (type, property name) pairs of its pre-conditions (never change)
        self.pre_names: dict[int, frozenset[tuple[str, str]]] = {}
        #: per generalised pre-condition tuple, the first binding (``first_binding``) of it in
        #: each other schema's context, by that context (pre-conditions never change, so an
        #: answer never goes stale); least recently used patterns dropped beyond ``max_trials``
        self._first: dict[tuple[Observation, ...], dict[frozenset[Observation], Any]] = {}

    def clear(self) -> None:
        self._by_sig.clear()
        self.pre_names.clear()
        self._first.clear()

    def first_bindings(self, pre: Sequence[Observation]) -> dict[frozenset[Observation], Any]:
        """The memo of ``first_binding(pre, context)`` by context, kept across creations
        (:func:`keep_relations_fast` fills it)."""
        return self._recent(self._first, tuple(pre))

    def _recent(self, memos: dict[Any, Any], key: Any) -> Any:
        """``memos[key]`` (a new ``{}`` if absent) moved to most recently used, the least
        recently used dropped beyond ``max_trials``."""
        memo = memos.pop(key, None)
        if memo is None:
            memo = {}
            while len(memos) >= self.max_trials:
                del memos[next(iter(memos))]
        memos[key] = memo  # most recently used last
        return memo

    def count(self, sig: tuple, trial: Schema, similar_set: list[Schema]) -> int:
        """How many of ``similar_set`` ``trial`` (whose signature is ``sig``) satisfies."""
        known = self._recent(self._by_sig, sig)
        # Alg. 7's checks that do not depend on the binding, for the whole set at once
        action = trial.action
        target: tuple[Observation, ...] | None = None
        if isinstance(action, TargetAction) and not any(o.generalised for o in action.target):
            target = action.target  # a concrete target: the same under every binding
        n = 0
        for t in similar_set:
            if isinstance(action, TargetAction):
                if not isinstance(t.action, Action):
                    continue
                if target is not None:
                    pred = t.predicted()
                    if not all(o in pred for o in target):
                        continue
            elif action != t.action:
                continue  # a primitive action is not bound by instantiation
            pred = t.predicted()
            k = known.get(t.id)
            if k is None or k[0] is not pred and k[0] != pred:
                k = known[t.id] = (pred, satisfies(trial, t))
            n += k[1]
        return n


def satisfies_fast(general: Schema, test: Schema,
                   predicted: tuple[Observation, ...] | None = None) -> bool:
    """:func:`satisfies` with the checks that do not depend on the binding made first."""
    action = general.action
    if isinstance(action, TargetAction):
        if not isinstance(test.action, Action):
            return False
        if not any(o.generalised for o in action.target):
            # a concrete target is the same under every binding
            test_post = frozenset(test.predicted() if predicted is None else predicted)
            if not frozenset(action.target) <= test_post:
                return False
    elif action != test.action:
        return False  # a primitive action is not bound by instantiation
    return satisfies(general, test)


def _post_plan(post: list[Observation], concrete: tuple[Observation, ...]) -> tuple:
    """What :func:`keep_relations_fast` needs of the generalised post-conditions, once per
    trial: whether any has a variable; per post-condition, the positions of its variables with
    their names and concrete values; and a memo of the bound post-conditions by context."""
    entries = []
    for og, oc in zip(post, concrete, strict=True):
        vars_at = tuple((i, k, v, oc.properties[k]) for i, (k, v) in enumerate(og.props)
                        if is_variable(v))
        entries.append((og, vars_at))
    return (any(vars_at for _, vars_at in entries), tuple(entries), {})


def _bound_entries(entries: tuple, b: dict) -> tuple:
    """Per post-condition: itself, bound by ``b`` (None without variables), and the bound
    forms with one variable put back to its concrete value, in the order tried."""
    out: list[tuple[Observation, Observation | None, tuple]] = []
    for og, vars_at in entries:
        if not vars_at:
            out.append((og, None, ()))
            continue
        props = list(og.props)
        for i, k, v, _ in vars_at:
            props[i] = (k, b.get(v, v))
        alts = []
        for i, k, _, c in vars_at:
            one = list(props)
            one[i] = (k, c)
            alts.append((k, c, Observation(og.type, dict(one))))
        out.append((og, Observation(og.type, dict(props)), tuple(alts)))
    return tuple(out)


def keep_relations_fast(
    post: list[Observation], concrete: tuple[Observation, ...], pre: list[Observation],
    other: Schema, plan: tuple | None = None, bindings: dict | None = None,
) -> list[Observation]:
    """:func:`keep_relations`, binding only when a post-condition is generalised (with the
    first binding only, all it uses); the bound post-conditions are made once per context
    (the binding depends on nothing else of the other schema) and looked up among the other
    schema's predictions. ``post`` itself is returned when nothing is put back."""
    if plan is None:
        plan = _post_plan(post, concrete)
    has_vars, entries, by_ctx = plan
    if not has_vars:
        return post  # nothing to put back, whatever the binding
    ctx = other.pre_set
    hit = by_ctx.get(ctx)
    if hit is None or hit[0] is not pre:
        if bindings is None:
            b = first_binding(pre, ctx)
        else:  # the first binding of these pre-conditions, by the other schema's context
            b = bindings.get(ctx, False)
            if b is False:
                b = bindings[ctx] = first_binding(pre, ctx)
        hit = by_ctx[ctx] = (pre, None if b is None else _bound_entries(entries, b))
    bound = hit[1]
    if bound is None:
        return post
    seen = set(other.predicted())
    out: list[Observation] | None = None
    for j, (og, bog, alts) in enumerate(bound):
        if bog is None or bog in seen:
            continue
        for k, c, alt in alts:  # put one variable back to its concrete value
            if alt in seen:
                if out is None:
                    out = list(post)
                out[j] = og.replace(**{k: c})
                break
    return post if out is None else out


class _Search:
    """One run of Alg. 3 for ``new``: Alg. 6 and 5 memoised by the other schema's
    pre-condition property names."""

    def __init__(self, new: Schema, target: tuple[Observation, ...] | None,
                 cache: SatisfiesCache, lift_booleans: bool = False) -> None:
        self.new = new
        self.lift_booleans = lift_booleans  # switch (Alg. 6 literal: lift them too)
        self.cache = cache
        self.pre_names = cache.pre_names
        self.target = target
        self.concrete = new.predicted()
        post_values: set[VarKey] = set()
        for o in list(self.concrete) + list(target or ()):
            for k, v in o.props:
                post_values.add(_vkey(k, v))
        self.post_values = post_values
        self._lifted: dict[frozenset[tuple[str, str]], tuple | None] = {}

    def names(self, other: Schema) -> frozenset[tuple[str, str]]:
        n = self.pre_names.get(other.id)
        if n is None:
            n = self.pre_names[other.id] = frozenset(
                (o.type, k) for o in other.pre for k, _ in o.props)
        return n

    def lifted(self, other: Schema) -> tuple | None:
        """(pre, action, post before keep_relations) of the trial made with ``other``, or None
        when Alg. 6 finds no variable or Alg. 5 lifts no pre-condition."""
        key = self.names(other)
        if key in self._lifted:
            return self._lifted[key]
        out: tuple | None = None
        variables = find_variables(self.new, other, self.target, self.lift_booleans)
        if variables:
            pre = generalise_state(self.new.pre, variables)
            if any(o.generalised for o in pre):
                action: AnyAction
                if self.target is not None:
                    action = TargetAction(tuple(generalise_state(self.target, variables)))
                else:
                    action = self.new.action
                post = generalise_state(self.concrete, variables)
                pre_set = frozenset(pre)
                # the trial's signature when keep_relations puts nothing back, made once;
                # [False]: not yet known to be in ``existing`` or ``rejected`` (both only grow
                # during one search, so once it is, it stays)
                sig = (pre_set, action, frozenset(post))
                out = (pre, pre_set, action, post, _post_plan(post, self.concrete),
                       self.cache.first_bindings(pre), sig, [False])
        self._lifted[key] = out
        return out


def generalise(memory: SchemaMemory, new: Schema) -> list[Schema]:
    """Alg. 3: try to generalise ``new`` over the similar schemas; return those added.

    The same schemas, in the same order, as :func:`generalise_direct` (Alg. 3 transcribed),
    with the search memoised (see the notes above ``SatisfiesCache``)."""
    if not memory.config.generalisation or new.generalised:
        return []
    # Both checks below end Alg. 3 with nothing made and neither has side effects, so the
    # cheaper one (the schemas of one action) runs first: with the block always present
    # (Exp. 3 scenario 3) there is never a simplest context, and the similar set is the memory.
    target: tuple[Observation, ...] | None = None
    if isinstance(new.action, Action) and new.action.has_params:
        target = simplest_target(memory, new)
        if target is None:
            return []  # no simplest context to turn the action into a target (Fig. 3.10)
    similar_set = similar_schemas(memory, new)
    if len(similar_set) < memory.evidence_threshold():
        return []  # not enough evidence yet (eq. 3.1)
    existing = {
        _signature(g.pre, g.action, g.predicted()) for g in memory.generalised()
    }
    rejected: set[tuple] = set()
    threshold = memory.satisfaction_threshold()
    cache = memory.satisfies_cache
    search = _Search(new, target, cache, memory.config.lift_booleans)
    made: list[Schema] = []
    for other in similar_set:
        if other is new:
            continue
        lifted = search.lifted(other)
        if lifted is None:
            continue
        pre, pre_set, action, post_g, plan, bindings, sig_g, dead_g = lifted
        post = post_g
        if memory.config.keep_relations:  # switch: not in Alg. 3-7 (literal: off)
            post = keep_relations_fast(post_g, search.concrete, pre, other, plan, bindings)
        if post is post_g:  # nothing put back: the signature made with the trial
            if dead_g[0]:
                continue
            sig = sig_g
        else:
            sig = (pre_set, action, frozenset(post))
        if sig in existing or sig in rejected:
            if sig is sig_g:
                dead_g[0] = True
            continue
        from pschema.agent.schema import Schema as _Schema

        trial = _Schema(-1, pre, action, post, ontology=memory.ontology, kind="generalised")
        satisfied = cache.count(sig, trial, similar_set)
        if satisfied / len(similar_set) < threshold:
            rejected.add(sig)
            continue  # eq. 3.2
        g = memory.new_schema(pre, action, post, kind="generalised", parent=new.id)
        existing.add(sig)
        made.append(g)
    return made


# -- §6.2.1 Alg. 9: discarding extraneous pre-conditions (an extension, off by default) -------
def drop_preconditions(memory: SchemaMemory, new: Schema) -> list[Schema]:
    """Alg. 9's addition: if more than ``removal_threshold`` similar schemas share ``new``'s
    post-conditions while one of its concrete pre-conditions takes other values in them, that
    pre-condition does not matter — add the simpler schemas without it."""
    if not memory.config.drop_preconditions or new.generalised or not new.pre:
        return []
    similar_set = [s for s in memory.schemas if not s.generalised and similar(new, s)]
    post = frozenset(new.predicted())
    made: list[Schema] = []
    for obs in new.pre:
        if obs.generalised:
            continue
        remove_list = [
            t for t in similar_set
            if t is not new and frozenset(t.predicted()) == post
            and any(o.type == obs.type and o != obs for o in t.pre)
        ]
        if len(remove_list) <= memory.config.removal_threshold:
            continue
        for base in [new, *remove_list]:
            pre = [o for o in base.pre if not (o.type == obs.type and
                                                (o == obs or base is not new))]
            if memory.find(pre, base.action) is None:
                made.append(memory.new_schema(pre, base.action, base.predicted(),
                                              parent=base.id))
    return made


# -- §6.2.2 conditional parameters (an extension, off by default) -----------------------------
def add_conditions(memory: SchemaMemory, general: Schema) -> list[Schema]:
    """Restrict a generalised schema that keeps failing to the part of the space where it works.

    For each numeric variable, if a threshold separates the values the schema's successful
    examples bound from those of its counter-examples, add a copy of the schema with the
    condition (Fig. 6.1, e.g. ``$y < -56``). The Adept's random field ids admit no such
    threshold — the thesis's point about its pointing (§5.3.1).
    """
    if not memory.config.conditional_parameters or not general.generalised:
        return []
    good: list[dict] = []
    bad: list[dict] = []
    for s in memory.schemas:
        if s.generalised or not s.pre:
            continue
        binds = bind_all(general.pre, frozenset(s.pre))
        if not binds:
            continue
        if s.kind == "counter_example" and s.parent == general.id:
            bad.append(binds[0])
        elif s.kind != "counter_example" and satisfies(general, s):
            good.append(binds[0])
    if not good or not bad:
        return []
    made: list[Schema] = []
    # identities are names, not magnitudes: never threshold them
    names = {
        v for o in general.pre for k, v in o.props
        if k in memory.ontology.identity_props(o) and isinstance(v, str)
    }
    for var in sorted(general.variables - names):
        raw_g = [b.get(var) for b in good]
        raw_b = [b.get(var) for b in bad]
        if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in raw_g + raw_b):
            continue
        gv = [float(v) for v in raw_g]  # type: ignore[arg-type]
        bv = [float(v) for v in raw_b]  # type: ignore[arg-type]
        cond: tuple[str, tuple[str, Scalar]]
        if max(gv) < min(bv):
            cond = (var, ("<", (max(gv) + min(bv)) / 2))
        elif min(gv) > max(bv):
            cond = (var, (">", (min(gv) + max(bv)) / 2))
        else:
            continue
        conditions = {**general.conditions, cond[0]: cond[1]}
        if any(g.generalised and g.conditions == conditions and g.pre == general.pre
               for g in memory.schemas):
            continue
        made.append(memory.new_schema(general.pre, general.action, general.predicted(),
                                      kind="generalised", parent=general.id,
                                      conditions=conditions))
    return made
