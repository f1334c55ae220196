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

from typing import TYPE_CHECKING

from pschema.agent.associate import _var_name
from pschema.agent.matching import bind_all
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


def generalise(memory: SchemaMemory, new: Schema) -> list[Schema]:
    """Alg. 3: try to generalise ``new`` over the similar schemas; return those added."""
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
    shape = new.shape()
    similar_set = [
        s for s in memory.same_context_shape(new) if s.shape() == shape and not s.generalised
    ]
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
