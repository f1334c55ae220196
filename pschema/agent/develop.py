"""Mapping a newly lifted sense onto the motor schemas learnt without it (§2.3.1, appendix A.1).

Motor babbling with vision constrained leaves schemas with an action and no post-conditions:
"Initially very basic schemas are created with no context, representing only actions." Once
babbling saturates "the constraint on the vision system is lifted and the robot begins to map
visual input to its existing schemas" (appendix A.1, PSchema 2011, §IV.F and Fig. 3): the
number of schemas stays level while the end effector's field is added to each motor schema,
and only rises again when objects make the environment more complicated.

Here a babbled schema (no pre-conditions, nothing predicted) that is exercised after the lift
takes what changed, and where its own effector ends up, as its post-conditions, as a first trial: the earlier trials saw nothing of
that sense, which says nothing about it. Any other outcome is learnt as usual
(:meth:`SchemaMemory.learn`).
"""

from __future__ import annotations

from pschema.agent.memory import SchemaEvent, SchemaMemory
from pschema.agent.observation import Action, WorldState
from pschema.agent.schema import Schema


def babbled_schema(memory: SchemaMemory, action: Action) -> Schema | None:
    """The motor schema babbled for ``action``: no context and nothing predicted yet."""
    s = memory.find((), action)
    if s is None or s.generalised or s.slots:
        return None
    return s


def map_outcome(
    memory: SchemaMemory, before: WorldState, after: WorldState, action: Action
) -> list[SchemaEvent]:
    """Learn from exercising ``action`` after a sense was lifted: a babbled schema gets the
    newly sensed change as its post-conditions (no new schema); otherwise the usual learning."""
    onto = memory.ontology
    s = babbled_schema(memory, action)
    if s is None:
        found = memory.find(before.conditions(onto), action)
        return memory.learn(before, after, None if found is None else found.instantiate({}), action)
    b_all = frozenset(o for o in before.observations if onto.is_condition(o))
    a_all = frozenset(o for o in after.observations if onto.is_condition(o))
    memory.step += 1
    s.trials = 0  # the babbled trials could not sense this; the mapping is its first trial
    # what changed, and where the action leaves the body's own effector even if it was there
    # already (the move that ends where the last one did still puts the finger in that field)
    s.record((a_all - b_all) | {o for o in a_all if onto.is_self(o)})
    s.executions += 1
    s.successes += 1
    memory.changed(s)
    return [SchemaEvent("updated", s.id, {"schema": s.to_json(), "mapped": True})]
