"""The messages a run emits — one pydantic model per log topic (docs/LOG_FORMAT.md).

The runner (:mod:`pschema.run`) builds these; the MCAP recorder (:mod:`pschema.log`)
serialises them as JSON with JSON Schemas generated from these same models; replay reads them
back. One definition for both, in a module that imports neither (docs/ARCHITECTURE.md).
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field


class _Msg(BaseModel):
    model_config = ConfigDict(extra="forbid")


class ObservationModel(_Msg):
    type: str
    props: dict[str, bool | int | float | str] = Field(default_factory=dict)


class ActionModel(_Msg):
    name: str
    params: dict[str, bool | int | float | str] = Field(default_factory=dict)


class WorldStateMsg(_Msg):
    """``/world/state``: the world as perceived, before and after each action."""

    step: int
    stage: str
    phase: Literal["before", "after"]
    sim_time: float
    observations: list[ObservationModel]


class ActionMsg(_Msg):
    """``/agent/action``: the primitive executed and where it came from."""

    step: int
    stage: str
    action: ActionModel
    schema_id: int | None = None  # the selected schema (None: a never-tried primitive)
    binding: dict[str, bool | int | float | str] = Field(default_factory=dict)
    executed_schema_id: int | None = None  # the schema whose primitive ran (target resolution)
    reason: str  # untried | excitation | bored | goal
    schema_kind: str = "other"  # touching | pointing | grasping | releasing | other (Fig. 5.30)


class CandidateModel(_Msg):
    schema_id: int
    binding: dict[str, bool | int | float | str] = Field(default_factory=dict)
    excitation: float
    raw: float
    distance: int
    contributions: dict[str, float] | None = None  # world observation (as text) -> share


class ExcitationMsg(_Msg):
    """``/agent/excitation``: every candidate instance and the selected one."""

    step: int
    stage: str
    candidates: list[CandidateModel]
    selected: CandidateModel | None = None
    words: list[str] = Field(default_factory=list)


class SchemaEventMsg(_Msg):
    """``/agent/schemas``: a creation, outcome update, generalisation, association change, or a
    full memory snapshot (``kind == "snapshot"``, at each stage end)."""

    step: int
    stage: str
    kind: Literal[
        "created", "updated", "generalised", "counter_example", "association", "snapshot"
    ]
    schema_id: int | None = None
    schema_: dict[str, Any] | None = Field(default=None, alias="schema")
    detail: dict[str, Any] = Field(default_factory=dict)
    memory: dict[str, Any] | None = None

    model_config = ConfigDict(extra="forbid", populate_by_name=True)


class PlanMsg(_Msg):
    """``/agent/plan``: goal-mode plans and re-plans."""

    step: int
    stage: str
    event: Literal["plan", "replan", "achieved", "failed"]
    goal: list[ObservationModel]
    plan: dict[str, Any] = Field(default_factory=dict)


class CaregiverMsg(_Msg):
    """``/caregiver/event``: what the scripted caregiver did and why."""

    step: int
    stage: str
    rule: int
    trigger: str
    response: str
    detail: dict[str, Any] = Field(default_factory=dict)


class SummaryRow(_Msg):
    """One stage's row of Tables 5.3/5.4 (cumulative totals)."""

    stage: str
    schemas: int
    generalised: int
    actions: int
    placements: int
    steps: int = 0
    end_reason: str = ""
    thesis: dict[str, int] | None = None


class StageMsg(_Msg):
    """``/curriculum/stage``: a stage starts or ends (with its summary row)."""

    step: int
    stage: str
    event: Literal["start", "end"]
    index: int
    summary: SummaryRow | None = None


class MapMsg(_Msg):
    """``/smc/map``: a sensorimotor map grew or changed in a babble stage (docs/LOG_FORMAT.md):
    a field created in sensor space linked to a motor value, corrected on error, or a link
    (an arm reach; an Adept motor schema given its visual field)."""

    step: int
    stage: str
    map: Literal["eye", "head", "arm", "vision"]
    kind: Literal["field", "corrected", "link"]
    sensor: list[float]  # eye/head: retina px (u, v); arm: gaze (deg); vision: field id
    motor: list[float]  # eye/head: saccade (deg); arm: joints (rad); vision: action params
    fields: int  # the map's size after the change


class WordScore(_Msg):
    word: str
    score: float


class AnswerMsg(_Msg):
    """``/agent/answer``: the robot's answer to a question (§6.2.4, docs/LANGUAGE.md): the word
    of the asked language most associated with what is attended, the schema being executed, or
    (``translate``) what the asked word is associated with in the current context."""

    step: int
    stage: str
    rule: int  # the caregiver rule that asked (-2: a person)
    question: Literal["name", "translate", "doing"]
    text: str  # the question as a person would put it
    lang: str | None = None  # the language asked for (None: any)
    word: str | None = None  # translate: the word asked about
    object: str | None = None  # name: what was pointed at
    answer: str | None = None  # None: "don't know" (nothing above the threshold)
    answer_lang: str | None = None
    score: float = 0.0
    threshold: float = 0.0
    candidates: list[WordScore] = Field(default_factory=list)
    referents: list[str] = Field(default_factory=list)  # what a translation went through


class FrameMsg(_Msg):
    """``/observe/frame``: a camera frame of another agent's act, tagged with the egocentric
    schema that interpreted it (§3.8, §6.2.5; docs/OBSERVING.md). ``pschema dataset`` writes
    these as PNG files and a labels table."""

    step: int
    stage: str
    camera: str
    phase: Literal["before", "after"]  # just before the act, or its outcome
    png: str  # base64 PNG (RGB)
    act: str  # what the caregiver's arm did (touch, grasp, push, move)
    object: str  # the block it was done to
    place: str | None = None  # the placement it was done at
    felt: bool = True  # did the robot sense its end conditions (touch/holding by the other)?
    schema_id: int | None = None  # the interpreting schema (None: the memory found none)
    action_kind: str | None = None  # its action: a primitive's name, a target's parent's
    bound_objects: list[str] = Field(default_factory=list)  # block names its variables bound
    source: Literal["memory", "classifier", "none"] = "none"  # who interpreted the act


TOPICS: dict[str, type[_Msg]] = {
    "/world/state": WorldStateMsg,
    "/agent/action": ActionMsg,
    "/agent/excitation": ExcitationMsg,
    "/agent/schemas": SchemaEventMsg,
    "/agent/plan": PlanMsg,
    "/caregiver/event": CaregiverMsg,
    "/curriculum/stage": StageMsg,
    "/smc/map": MapMsg,
}

#: Topics whose channel is registered when first written, not at the log's start, so logs of
#: runs that never use them are byte-identical to logs made before they existed.
ON_DEMAND_TOPICS: dict[str, type[_Msg]] = {
    "/agent/answer": AnswerMsg,
    "/observe/frame": FrameMsg,
}
