"""Observing others (§3.8, Exp. 13): explain another agent's act with one's own schemas and
predict its goal from chains that were useful to oneself."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from pschema.agent.memory import SchemaMemory
from pschema.agent.observation import Observation, Scalar, WorldState
from pschema.agent.schema import Instance


@dataclass(frozen=True)
class Explanation:
    instance: Instance
    matched: int  # predicted post-conditions seen in the after state

    @property
    def schema_id(self) -> int:
        return self.instance.schema.id


def egocentric(
    state: WorldState, memory: SchemaMemory, other_ids: Mapping[str, str] | None = None
) -> WorldState:
    """Map the other agent's body onto one's own (its hand seen as 'hand', 'by' dropped).

    The robot's own hand appearance is taken from the memory (the self observations its
    schemas predict), so the mapping needs no knowledge of the robot.
    """
    other_ids = dict(other_ids or {"other_hand": "hand", "other_finger": "finger"})
    own: dict[str, Observation] = {}
    for s in memory.schemas:
        for o in s.predicted():
            if memory.ontology.is_self(o):
                own.setdefault(str(o.get("id")), o)
    out = []
    for o in state.observations:
        oid = o.get("id")
        if isinstance(oid, str) and oid in other_ids:
            mine = other_ids[oid]
            props: dict[str, Scalar] = dict(o.props)
            props["id"] = mine
            template = own.get(mine)
            if template is not None:
                for k, v in template.props:
                    if k not in ("x", "y", "field"):
                        props[k] = v
            o = Observation(o.type, props)
        if "by" in o.properties:
            o = Observation(o.type, {k: v for k, v in o.props if k != "by"})
        out.append(o)
    return WorldState(out)


def explain(memory: SchemaMemory, before: WorldState, after: WorldState) -> list[Explanation]:
    """Own schemas that would have turned ``before`` into ``after``, generalised first."""
    b = egocentric(before, memory)
    a = egocentric(after, memory)
    cond = b.conditions(memory.ontology)
    a_obs = frozenset(o for o in a.observations if memory.ontology.is_condition(o))
    b_obs = frozenset(o for o in b.observations if memory.ontology.is_condition(o))
    changed = a_obs - b_obs
    out: list[Explanation] = []
    for s in memory.schemas:
        if not s.slots:
            continue
        for inst in s.instances(cond):
            post = frozenset(inst.post)
            if not changed or not changed <= post or not post <= a_obs:
                continue
            out.append(Explanation(inst, len(post)))
    out.sort(key=lambda e: (not e.instance.schema.generalised, -e.matched, e.schema_id))
    return out


def predict_goal(memory: SchemaMemory, schema_id: int) -> list[tuple[int, ...]]:
    """The rest of each useful chain the explained schema took part in (Fig. 5.47)."""
    out = []
    for chain in memory.useful_chains:
        if schema_id in chain:
            i = chain.index(schema_id)
            rest = chain[i:]
            if rest not in out:
                out.append(rest)
    return out
