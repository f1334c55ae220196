"""Binding generalised pre-conditions against a world state (§3.6, Alg. 7's instantiation).

:func:`bind_all` returns *every* consistent binding: two objects on the table give two
instantiations of one generalised schema (Exp. 11, Fig. 5.37). A pre-condition matches a
world observation when both have the same type and property names, every concrete value is
equal and every variable is bound consistently across all pre-conditions. Nothing is mutated.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

from pschema.agent.observation import Observation, Scalar, is_variable


def match_one(
    pattern: Observation, obs: Observation, binding: Mapping[str, Scalar]
) -> dict[str, Scalar] | None:
    """Extend ``binding`` so that ``pattern`` bound equals ``obs``; None when impossible."""
    if pattern.type != obs.type or len(pattern.props) != len(obs.props):
        return None
    out: dict[str, Scalar] | None = None
    for (pk, pv), (ok, ov) in zip(pattern.props, obs.props, strict=True):
        if pk != ok:
            return None
        if is_variable(pv):
            bound = (out if out is not None else binding).get(pv)  # type: ignore[arg-type]
            if bound is None:
                if out is None:
                    out = dict(binding)
                out[pv] = ov  # type: ignore[index]
            elif bound != ov or type(bound) is not type(ov):
                return None
        elif pv != ov:
            return None
    return out if out is not None else dict(binding)


def bind_all(
    patterns: Sequence[Observation], state: Iterable[Observation]
) -> list[dict[str, Scalar]]:
    """Every binding under which all ``patterns`` are in ``state`` (deterministic order)."""
    by_type: dict[str, list[Observation]] = {}
    for o in sorted(state, key=Observation.sort_key):
        by_type.setdefault(o.type, []).append(o)
    # Most constrained pattern first keeps the search small.
    order = sorted(patterns, key=lambda p: (len(by_type.get(p.type, ())), p.sort_key()))
    results: list[dict[str, Scalar]] = []

    def extend(i: int, binding: dict[str, Scalar], used: frozenset[Observation]) -> None:
        if i == len(order):
            results.append(binding)
            return
        pat = order[i]
        for obs in by_type.get(pat.type, ()):
            if obs in used:
                continue
            b = match_one(pat, obs, binding)
            if b is not None:
                extend(i + 1, b, used | {obs})

    extend(0, {}, frozenset())
    # Distinct bindings only (two patterns may match the same way in different orders).
    seen: set[tuple[tuple[str, Scalar], ...]] = set()
    unique = []
    for b in results:
        key = tuple(sorted(b.items()))
        if key not in seen:
            seen.add(key)
            unique.append(b)
    return unique


def first_binding(
    patterns: Sequence[Observation], state: Iterable[Observation]
) -> dict[str, Scalar] | None:
    """``bind_all(patterns, state)[0]`` (None when there is none), without finding the rest:
    the same depth-first search in the same order, stopped at the first complete binding."""
    by_type: dict[str, list[Observation]] = {}
    items = list(state)
    if len(items) > 1:
        items.sort(key=Observation.sort_key)
    for o in items:
        by_type.setdefault(o.type, []).append(o)
    order = (list(patterns) if len(patterns) < 2 else
             sorted(patterns, key=lambda p: (len(by_type.get(p.type, ())), p.sort_key())))
    n = len(order)

    def extend(i: int, binding: dict[str, Scalar], used: frozenset[Observation]
               ) -> dict[str, Scalar] | None:
        if i == n:
            return binding
        pat = order[i]
        for obs in by_type.get(pat.type, ()):
            if obs in used:
                continue
            b = match_one(pat, obs, binding)
            if b is not None:
                r = extend(i + 1, b, used | {obs})
                if r is not None:
                    return r
        return None

    return extend(0, {}, frozenset())
