"""The run's messages: re-exported from :mod:`pschema.messages`, where they are defined so
that both :mod:`pschema.run` and :mod:`pschema.log` use them without importing each other."""

from pschema.messages import (
    TOPICS,
    ActionModel,
    ActionMsg,
    CandidateModel,
    CaregiverMsg,
    ExcitationMsg,
    MapMsg,
    ObservationModel,
    PlanMsg,
    SchemaEventMsg,
    StageMsg,
    SummaryRow,
    WorldStateMsg,
)

__all__ = [
    "TOPICS",
    "ActionModel",
    "ActionMsg",
    "CandidateModel",
    "CaregiverMsg",
    "ExcitationMsg",
    "MapMsg",
    "ObservationModel",
    "PlanMsg",
    "SchemaEventMsg",
    "StageMsg",
    "SummaryRow",
    "WorldStateMsg",
]
