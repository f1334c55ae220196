"""The schema agent (thesis chapter 3). Pure: never imports MuJoCo, OpenCV or the CLI."""

from pschema.agent.observation import (
    GONE,
    Action,
    Observation,
    Ontology,
    TargetAction,
    WorldState,
    is_variable,
)

__all__ = ["GONE", "Action", "Observation", "Ontology", "TargetAction", "WorldState", "is_variable"]
