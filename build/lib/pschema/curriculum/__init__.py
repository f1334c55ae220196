"""Curricula: YAML files of LCAS stages (§2.2) and scripted caregiver rules.

``load_curriculum`` parses, composes (includes, ablations, ``--set``) and validates a file into
a frozen :class:`Curriculum`; every error is one ``file:line:col: dotted.path: message`` line.
"""

from pschema.curriculum.loader import (
    config_hash,
    discover_scenes,
    find_ablation,
    load_curriculum,
    resolved_yaml,
)
from pschema.curriculum.models import (
    KNOWN_OBSERVATION_TYPES,
    Agent,
    Condition,
    Curriculum,
    End,
    Mode,
    Response,
    Robot,
    Rule,
    Stage,
    StageConstraints,
    Trigger,
)
from pschema.curriculum.thesis import load_thesis_results

__all__ = [
    "KNOWN_OBSERVATION_TYPES",
    "Agent",
    "Condition",
    "Curriculum",
    "End",
    "Mode",
    "Response",
    "Robot",
    "Rule",
    "Stage",
    "StageConstraints",
    "Trigger",
    "config_hash",
    "discover_scenes",
    "find_ablation",
    "load_curriculum",
    "load_thesis_results",
    "resolved_yaml",
]
