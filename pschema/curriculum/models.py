"""Pydantic models of a curriculum file: LCAS stages (§2.2) and the scripted caregiver.

Every model forbids unknown keys (with a did-you-mean suggestion), closed sets are str-Enums
and names/words are strings: a YAML boolean (``no``, ``yes``, ``on``, ``off``) where a word is
expected is rejected with a hint to quote it. The models only check shape; references between
parts (objects named in rules, scenes, observation types) are checked by the loader.
"""

from __future__ import annotations

import difflib
from enum import Enum, StrEnum
from typing import Annotated, Any, ClassVar, Literal

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    Tag,
    model_serializer,
    model_validator,
)
from pydantic import Discriminator as _Discriminator
from pydantic_core import PydanticCustomError

from pschema.errors import suggest

__all__ = [
    "KNOWN_OBSERVATION_TYPES",
    "ActionTrigger",
    "Agent",
    "Ask",
    "Babble",
    "Joint",
    "MapGrowth",
    "MapName",
    "Condition",
    "Curriculum",
    "End",
    "ExcitationPlateau",
    "Fetch",
    "GeneralisedSchemaCondition",
    "HoldsAbove",
    "Interference",
    "Mechanism",
    "Mode",
    "Noise",
    "ObservationSpec",
    "OtherAgent",
    "Perception",
    "Placement",
    "Question",
    "Planner",
    "Region",
    "Remove",
    "Response",
    "Robot",
    "Rule",
    "Saturation",
    "SchemaKind",
    "Say",
    "Sense",
    "Stage",
    "StageConstraints",
    "ThesisRef",
    "ThesisRow",
    "ThesisTable",
    "Timing",
    "Trigger",
    "Weighted",
]

#: Observation types a goal (target world state) may name (chapter 3 / DESIGN §5).
KNOWN_OBSERVATION_TYPES: frozenset[str] = frozenset(
    {"visual", "touch", "holding", "stacked", "word", "gone"}
)

#: Special location names understood by every scene.
RANDOM_UNUSED = "random_unused"
RANDOM_USED = "random_used"
RANDOM = "random"
#: a continuous place drawn uniformly over the region of the table (not a surveyed spot),
#: at least a block's width from the places drawn before (a caregiver puts a block on the
#: table, not on the robot's reach targets)
RANDOM_PLACE = "random_place"


# --------------------------------------------------------------------------- closed sets


class Perception(StrEnum):
    """How observations are produced: camera images, or simulator state (fast)."""

    rendered = "rendered"
    state = "state"


class Mode(StrEnum):
    """The controller mode of a stage: excitation-driven play, planning to goals, observing."""

    play = "play"
    goal = "goal"
    observe = "observe"
    babble = "babble"  # sensorimotor development: a map learnt by babbling (§2.3.1-2.3.2)


class MapName(StrEnum):
    """A sensorimotor map a babble stage develops (§4.2.2, appendix A): the iCub's eye and head
    saccade maps and arm reach map; the Adept's visual fields mapped to its motor schemas."""

    eye = "eye"
    head = "head"
    arm = "arm"
    vision = "vision"


class Joint(StrEnum):
    """A joint group a babble stage may move (the others are constrained)."""

    eyes = "eyes"
    head = "head"
    shoulder = "shoulder"
    elbow = "elbow"
    torso = "torso"


class Sense(StrEnum):
    """A sensory channel a stage can make available (constraints lifted, §2.2)."""

    vision = "vision"
    touch = "touch"
    audio = "audio"
    depth = "depth"
    proprioception = "proprioception"


class Region(StrEnum):
    """Where a placement may land relative to the robot's work envelope."""

    reachable = "reachable"
    unreachable = "unreachable"
    any = "any"


class Timing(StrEnum):
    """When a placement happens: between actions (default, §5.4.1) or during one (§5.8)."""

    between = "between"
    during = "during"


class Question(StrEnum):
    """What a caregiver's ``ask`` asks the robot (§6.2.4, docs/LANGUAGE.md)."""

    # member names avoid str's and Enum's own attributes (str.translate, Enum.name)
    called = "name"  # what is this called (in L)?
    word = "translate"  # what is X in L?
    doing = "doing"  # what are you doing?


class SchemaKind(StrEnum):
    """The kind of schema an action executed, as the caregiver sees it."""

    touching = "touching"
    pointing = "pointing"
    grasping = "grasping"
    any = "any"


class ThesisTable(StrEnum):
    """The thesis tables shipped in ``pschema/data/thesis_results.yaml``."""

    table_5_1 = "table_5_1"
    table_5_2 = "table_5_2"
    table_5_3 = "table_5_3"
    table_5_4 = "table_5_4"


# --------------------------------------------------------------------------- field types


def _error(kind: str, message: str, **ctx: Any) -> PydanticCustomError:
    # The message is passed through ctx so braces in user input are not format fields.
    return PydanticCustomError(kind, "{message}", {"message": message, **ctx})


def yaml_bool_message(raw: str) -> str:
    """The hint for a YAML boolean where a word was expected."""
    return f"YAML reads {raw} as a boolean where a word is expected; quote it: '{raw}'"


def _reject_yaml_bool(value: Any) -> Any:
    if isinstance(value, bool):
        # The loader rewrites this message with the source text (``no``, ``on``, ...).
        raw = "yes" if value else "no"
        raise _error("yaml_bool", yaml_bool_message(raw))
    return value


def _enum_check(enum: type[Enum], kind: str) -> BeforeValidator:
    names = [m.value for m in enum]

    def check(value: Any) -> Any:
        value = _reject_yaml_bool(value)
        if isinstance(value, enum):
            return value
        if isinstance(value, str) and value not in names:
            raise _error("unknown_name", f"unknown {kind} {value!r}{suggest(value, names)}")
        return value

    return BeforeValidator(check)


#: A word, an object name, a stage name, a location name: a non-empty string.
Name = Annotated[str, BeforeValidator(_reject_yaml_bool), Field(min_length=1)]
Probability = Annotated[float, Field(ge=0.0, le=1.0)]

PerceptionField = Annotated[Perception, _enum_check(Perception, "perception")]
ModeField = Annotated[Mode, _enum_check(Mode, "stage mode")]
MapField = Annotated[MapName, _enum_check(MapName, "sensorimotor map")]
JointField = Annotated[Joint, _enum_check(Joint, "joint group")]
SenseField = Annotated[Sense, _enum_check(Sense, "sense")]
RegionField = Annotated[Region, _enum_check(Region, "region")]
TimingField = Annotated[Timing, _enum_check(Timing, "timing")]
SchemaKindField = Annotated[SchemaKind, _enum_check(SchemaKind, "schema kind")]
QuestionField = Annotated[Question, _enum_check(Question, "question")]
ThesisTableField = Annotated[ThesisTable, _enum_check(ThesisTable, "thesis table")]


# --------------------------------------------------------------------------- bases


class StrictModel(BaseModel):
    """Frozen, unknown keys rejected with the closest allowed key suggested."""

    model_config = ConfigDict(extra="forbid", frozen=True, use_enum_values=False)

    #: What an unknown key is called in messages ("key", "trigger", "response", ...).
    _key_kind: ClassVar[str] = "key"

    @model_validator(mode="before")
    @classmethod
    def _known_keys(cls, data: Any) -> Any:
        if isinstance(data, dict):
            allowed = [f.alias or n for n, f in cls.model_fields.items()]
            for key in data:
                if key not in allowed:
                    raise _error(
                        "unknown_key",
                        f"unknown {cls._key_kind} {key!r}{_suggest_key(key, allowed)}",
                        key=key,
                    )
        return data


def _suggest_key(key: Any, allowed: list[str]) -> str:
    key = str(key)
    close = difflib.get_close_matches(key, allowed, n=1, cutoff=0.5)
    if close:
        return f"; did you mean {close[0]!r}?"
    return "; expected one of: " + ", ".join(allowed)


class OneOf(StrictModel):
    """A mapping with exactly one key (a trigger, a response, a condition)."""

    @model_validator(mode="before")
    @classmethod
    def _exactly_one(cls, data: Any) -> Any:
        if isinstance(data, dict) and len(data) != 1:
            raise _error(
                "one_key",
                f"a {cls._key_kind} needs exactly one key, got {len(data)}; "
                f"one of: {', '.join(cls.model_fields)}",
            )
        return data

    @model_serializer(mode="wrap")
    def _only_set(self, handler: Any) -> Any:
        return {k: v for k, v in handler(self).items() if v is not None}

    @property
    def kind(self) -> str:
        """The one key given (e.g. ``"after_action"``)."""
        for name in type(self).model_fields:
            if getattr(self, name) is not None:
                return name
        raise AssertionError("validated OneOf without a key")

    @property
    def spec(self) -> Any:
        """The value of the one key given."""
        return getattr(self, self.kind)


# --------------------------------------------------------------------------- robot, agent


class Robot(StrictModel):
    """The embodiment: a scene, its perception, its parameters and the objects it holds."""

    scene: Name
    perception: PerceptionField = Perception.rendered
    params: dict[str, Any] = Field(default_factory=dict)
    objects: list[Name] = Field(default_factory=list)


class Planner(StrictModel):
    """Limits of the goal-mode chain search (§3.8)."""

    max_depth: Annotated[int, Field(ge=1)] = 4
    max_expansions: Annotated[int, Field(ge=1)] = 2000


class Agent(StrictModel):
    """Schema-memory settings, including the chapter 6 extensions."""

    generalisation: bool = True
    association_weight: Probability = 0.8  # ω
    drop_preconditions: bool = False  # Alg. 9 extension
    removal_threshold: Annotated[int, Field(ge=0)] = 2
    conditional_parameters: bool = False  # §6.2.2
    working_memory: Annotated[int, Field(ge=1)] | None = None  # §6.2.3
    working_memory_growth: Annotated[int, Field(ge=0)] = 0
    planner: Planner = Field(default_factory=Planner)


class Activations(StrEnum):
    """What excitation is divided by (§3.4.1, Alg. 1)."""

    #: ours: executions that created no schema, per instantiation of a generalised schema
    novel_per_instance = "novel_per_instance"
    #: literal Alg. 1: "the number of times this schema has been executed"
    executions = "executions"


class Ties(StrEnum):
    """How a tie for the highest excitation is broken (the thesis says nothing)."""

    #: ours: which binding of one schema (which object) is drawn from the run seed; between
    #: schemas the older one (memory order) wins
    seeded_bindings = "seeded_bindings"
    seeded = "seeded"  # every tie drawn from the run seed (its own stream)
    first = "first"  # the first schema in memory order, the first binding (a scan's max)


class RaisedReach(StrEnum):
    """Where a reach carrying a block goes (iCub, §4.2.3)."""

    gaze_cell = "gaze_cell"  # raised, the hand still inside the gaze cell reached to (ours before)
    #: raised inside the gaze cell reached to, unless the held block would then not be over
    #: the block seen there: then the held block straight over it (the hand is then seen in
    #: the next cell at many places: docs/ALGORITHMS.md "Switches")
    over_block = "over_block"
    #: ours: the held block (with the hand, §5.6.1) to the gaze cell reached to, over the block seen
    #: there (its centre within half a block's half-width of the other's) where it is still
    #: seen in that cell; where no such point is, straight over the other
    over_seen = "over_seen"
    line_of_sight = "line_of_sight"  # literal: raised along the gaze line all the way


class HandWhenHolding(StrEnum):
    """Where the iCub perceives its hand while it holds a block (§5.6.1)."""

    #: ours: at the held block: "the hand and object in the same location" (§5.6.1; the virtual
    #: grasp attaches the object to the hand, §4.2.1; Fig. 5.44)
    with_object = "with_object"
    #: at the hand's own colour blob (§4.2.2), a block's height above the held one (ours before)
    own_blob = "own_blob"


class VisionOrder(StrEnum):
    """The order the Adept's babbled schemas are exercised when vision is lifted."""

    grid = "grid"  # ours: §5.1.1's joint-grid order
    babble = "babble"  # literal appendix A.1: babbling goes on, in a seeded random order


class SpotSurvey(StrEnum):
    """Which surveyed placement spots are kept (the caregiver's learnt places)."""

    seen_in_field = "seen_in_field"  # ours: a block there is seen in the reach's own field
    at_effector = "at_effector"  # literal §5.2: where the effector was seen, unchecked


class WordsWhileActing(StrEnum):
    """What a word heard while a schema executes is associated with (§3.2.4)."""

    #: ours: the schema (a verb, §5.9-5.10); observations only where a word is heard with no
    #: act (nouns and adjectives, §5.11)
    schema = "schema"
    #: literal §3.2.4's two mechanisms for every word: the schema and every observation
    #: perceived then
    schema_and_observations = "schema_and_observations"


ActivationsField = Annotated[Activations, _enum_check(Activations, "activation count")]
TiesField = Annotated[Ties, _enum_check(Ties, "tie-breaking")]
RaisedReachField = Annotated[RaisedReach, _enum_check(RaisedReach, "raised reach")]
HandWhenHoldingField = Annotated[HandWhenHolding, _enum_check(HandWhenHolding, "hand when holding")]
VisionOrderField = Annotated[VisionOrder, _enum_check(VisionOrder, "vision-mapping order")]
SpotSurveyField = Annotated[SpotSurvey, _enum_check(SpotSurvey, "spot survey")]
WordsWhileActingField = Annotated[
    WordsWhileActing, _enum_check(WordsWhileActing, "words while acting")
]


class Mechanism(StrictModel):
    """Every decision the thesis does not state, as a switch (docs/ALGORITHMS.md, "Switches").

    The defaults are ours; ``curricula/ablations/thesis_literal.yaml`` sets each to the
    thesis-literal reading. A curriculum at the defaults serialises (and hashes) as before the
    section existed.
    """

    #: Alg. 6 lifts binary flags (``reachable``) to variables too (literal: true)
    lift_booleans: bool = False
    #: the robot's own body excites schemas (literal Alg. 1 loops over every observation: true)
    self_excites: bool = False
    #: a held block is part of the body: not a pre-condition, its carried motion no news
    #: (literal: false)
    held_is_body: bool = True
    #: what excitation is divided by (literal: executions)
    activations: ActivationsField = Activations.novel_per_instance
    #: post-condition replacements undone where the other example lacks the relation
    #: (not in Alg. 3-7; literal: false)
    keep_relations: bool = True
    ties: TiesField = Ties.seeded_bindings
    raised_reach: RaisedReachField = RaisedReach.over_seen
    hand_when_holding: HandWhenHoldingField = HandWhenHolding.with_object
    vision_order: VisionOrderField = VisionOrder.grid
    spot_survey: SpotSurveyField = SpotSurvey.seen_in_field
    #: what a word heard while acting is associated with (literal: schema_and_observations)
    words_while_acting: WordsWhileActingField = WordsWhileActing.schema


class ThesisRef(StrictModel):
    """Which thesis table to print next to ours."""

    table: ThesisTableField


class ThesisRow(StrictModel):
    """The thesis's values for one stage (cumulative, as in Tables 5.3/5.4)."""

    schemas: Annotated[int, Field(ge=0)] | None = None
    generalised: Annotated[int, Field(ge=0)] | None = None
    actions: Annotated[int, Field(ge=0)] | None = None
    placements: Annotated[int, Field(ge=0)] | None = None


class ObservationSpec(StrictModel):
    """One observation of a target world state: ``{type: holding, props: {id: 3}}``."""

    type: Name
    props: dict[str, str | int | float | bool] = Field(default_factory=dict)


Goal = list[ObservationSpec]


# --------------------------------------------------------------------------- triggers


class ActionTrigger(StrictModel):
    """After the robot's action: of a kind, executing a kind of schema, creating a schema."""

    model_config = ConfigDict(populate_by_name=True)

    kind: Name | None = None
    schema_kind: SchemaKindField = Field(SchemaKind.any, alias="schema")
    new_schema: bool | None = None


class HoldsAbove(StrictModel):
    """The robot holds ``held`` above ``over`` (§5.13)."""

    held: Name
    over: Name


class Trigger(OneOf):
    """When a caregiver rule fires; exactly one key."""

    _key_kind: ClassVar[str] = "trigger"

    stage_start: Literal[True] | None = None
    every: Annotated[int, Field(ge=1)] | None = None
    after_action: ActionTrigger | None = None
    robot_points_at_unreachable: Literal[True] | None = None
    robot_touches: Name | None = None  # an object name or "any"
    holds_above: HoldsAbove | None = None
    excitation_below: float | None = None
    step: Annotated[int, Field(ge=0)] | None = None
    #: reactions (issue 22): the robot turned to another schema after repeating one (it is
    #: bored with it, §3.4.1); the robot has tried every action it had not tried here yet
    #: (its first decision that is not 'untried' after some that were, §5.4.3)
    turned_away: Literal[True] | None = None
    tried_everything: Literal[True] | None = None


# --------------------------------------------------------------------------- responses


class Weighted(StrictModel):
    """A weighted random choice of named locations."""

    weighted: dict[str, Annotated[float, Field(gt=0)]] = Field(min_length=1)


def _location_tag(value: Any) -> str:
    if isinstance(value, dict | Weighted):
        return "weighted-location"
    return "location-name"


#: ``random_unused`` | ``random_used`` | ``random`` | a scene location name | ``{weighted: {loc: w}}``.
Location = Annotated[
    Annotated[Name, Tag("location-name")] | Annotated[Weighted, Tag("weighted-location")],
    _Discriminator(_location_tag),
]


class Interference(StrictModel):
    """Move an object while the robot reaches for it (§5.8): always during an action."""

    object: Name
    at: Location = RANDOM_UNUSED
    region: RegionField = Region.any


class Placement(Interference):
    """Put an object somewhere (``place``, ``move``), between actions unless said (§5.4.1)."""

    timing: TimingField = Timing.between


class Remove(StrictModel):
    """Take an object off the table."""

    object: Name


class Fetch(StrictModel):
    """Bring the pointed-at object to a location (§5.3)."""

    to: Location = RANDOM_UNUSED
    region: RegionField = Region.reachable
    #: the first fetch of this rule chooses the place by ``to``; later ones bring the object
    #: back to it (§5.3.2, Fig. 5.9/5.10: the assistant moves it to the same place each time)
    same_place: bool = False


class Noise(StrictModel):
    """Noise words mixed into an utterance (§5.10)."""

    words: list[Name] = Field(min_length=1)
    probability: Probability = 0.5


class Say(StrictModel):
    """Say a word or a sentence (``"this is touch"``), optionally with noise words."""

    words: Name
    noise: Noise | None = None
    #: a reaction to the robot's act is heard with its outcome (``during``, how a word is
    #: taught) unless ``between``: then it is heard before the next decision (how it steers)
    timing: TimingField | None = None

    #: the language the words are in (§6.2.4); default: the stage's ``lang``, else none
    lang: Name | None = None

    @property
    def tokens(self) -> list[str]:
        """The words of the sentence."""
        return self.words.split()

    @model_serializer(mode="wrap")
    def _no_lang_as_before(self, handler: Any) -> Any:
        # words without a language serialise (and hash) exactly as before the field existed
        out = handler(self)
        if isinstance(out, dict) and self.lang is None:
            out.pop("lang", None)
        return out


class Ask(StrictModel):
    """Ask the robot a question; it answers from its memory (§6.2.4, docs/LANGUAGE.md).

    ``name``: the word of ``lang`` most associated with what is attended (``object``, the one
    the caregiver points at, or everything in view); ``translate``: what ``word`` is in
    ``lang``, through what ``word`` is associated with in the current context; ``doing``: the
    word of ``lang`` most associated with the schema being executed. Below ``threshold`` the
    answer is "don't know".
    """

    question: QuestionField = Question.called
    lang: Name | None = None  # the language of the answer (default: the stage's ``lang``)
    word: Name | None = None  # translate: the word asked about
    word_lang: Name | None = None  # translate: the language of ``word`` (default: any)
    object: Name | None = None  # name: what the caregiver points at
    threshold: Probability = 0.2

    @model_validator(mode="after")
    def _word_for_translate(self) -> Ask:
        if (self.question == Question.word) != (self.word is not None):
            raise _error("ask", "'word' is given exactly when 'question: translate' "
                         "(what is WORD in LANG?)")
        if self.object is not None and self.question != Question.called:
            raise _error("ask", "'object' (what is pointed at) is for 'question: name'")
        return self


class OtherAct(StrEnum):
    """What the caregiver's visible arm does to a block (issue 26, docs/OBSERVING.md)."""

    touch = "touch"
    grasp = "grasp"
    push = "push"
    move = "move"


class OtherAgent(StrictModel):
    """Act as another agent the robot observes (Exp. 13, §3.8).

    ``touch: OBJECT`` is Exp. 13's act (a cyan hand appears on the object). ``act`` asks for the
    caregiver's *visible arm* (docs/OBSERVING.md): its k-th firing does ``act[k % len(act)]`` to
    ``object[(k // len(act)) % len(object)]``, first put ``at`` a place of ``region`` when given.
    """

    touch: Name | None = None
    act: list[OtherAct] | None = None
    object: list[Name] | None = None
    at: Location | None = None  # put the object here first (e.g. random_unused)
    region: RegionField = Region.reachable
    #: does the robot sense what the hand does to the block (touch / holding by the other)?
    #: false: its end conditions are unknown (§6.2.5), only the cameras see the act
    felt: bool = True
    #: store the robot's camera frames of the act, tagged by the interpreting schema
    frames: bool = True
    #: also interpret the act through the classifier trained on the frames so far (§6.2.5)
    classify: bool = False
    #: the robot then sets itself the interpreted act's outcome as its goal (do what it saw)
    imitate: bool = False

    @model_validator(mode="before")
    @classmethod
    def _lists(cls, data: Any) -> Any:
        if isinstance(data, dict):
            data = dict(data)
            for k in ("act", "object"):
                if isinstance(data.get(k), str):
                    data[k] = [data[k]]
        return data

    @model_validator(mode="after")
    def _touch_or_act(self) -> OtherAgent:
        if (self.touch is None) == (self.act is None):
            raise _error("other_agent", "give either 'touch: OBJECT' (Exp. 13) or 'act' and "
                         "'object' (the visible arm)")
        if self.act is not None and not self.object:
            raise _error("other_agent", "'act' needs 'object' (the block(s) it is done to)")
        if self.act is not None and not self.act:
            raise _error("other_agent", "'act' lists at least one act")
        return self


class Response(OneOf):
    """What a caregiver rule does; exactly one key."""

    _key_kind: ClassVar[str] = "response"

    place: Placement | None = None
    move: Placement | None = None
    remove: Remove | None = None
    fetch: Fetch | None = None
    say: Say | None = None
    interfere: Interference | None = None
    request_goal: Annotated[Goal, Field(min_length=1)] | None = None
    other_agent: OtherAgent | None = None
    ask: Ask | None = None


class Rule(StrictModel):
    """A caregiver rule: trigger -> response, fired at most ``times`` with ``probability``."""

    when: Trigger
    do: Response
    times: Annotated[int, Field(ge=1)] | None = None
    probability: Probability = 1.0
    #: let the trigger hold this many times before the rule first fires ("one trigger later",
    #: pschema/report/perturb.py)
    skip: Annotated[int, Field(ge=1)] | None = None

    @model_serializer(mode="wrap")
    def _skip_when_set(self, handler: Any) -> Any:
        # without ``skip`` a rule serialises (and hashes) as before the field existed
        out = handler(self)
        if isinstance(out, dict) and self.skip is None:
            out.pop("skip", None)
        return out


# --------------------------------------------------------------------------- stages


class StageConstraints(StrictModel):
    """What is available in a stage (the constraints lifted so far); null means all."""

    senses: list[SenseField] | None = None
    actions: list[Name] | None = None
    objects: list[Name] | None = None
    words: list[Name] | None = None
    #: the joint groups free to move in a babble stage (the rest held still); null means all
    joints: list[JointField] | None = None


class MapGrowth(StrictModel):
    """A map has saturated: fewer than ``fields_below`` new fields in the last ``window``
    babbles (``fields_below: 1``: no new field for ``window`` babbles)."""

    window: Annotated[int, Field(ge=1)]
    fields_below: Annotated[int, Field(ge=1)] = 1


class Babble(StrictModel):
    """What a ``mode: babble`` stage develops."""

    map: MapField


class ExcitationPlateau(StrictModel):
    """Saturated when the top excitation varies less than ``tolerance`` over ``window`` steps."""

    window: Annotated[int, Field(ge=1)]
    tolerance: Annotated[float, Field(ge=0)]


class Saturation(StrictModel):
    """Little novel input (§2.2: the system "operates in this mode until there is little novel
    input being found"; the 2011 paper: "the point at which these constraints should be lifted
    is determined by the system's excitation level").

    ``window: K`` — LCAS saturation: no schema created and none generalised for K steps; with
    ``excitation_below_running: true`` also the selected excitation of each of those K steps
    below the stage's running mean before it (the robot is habituated). The older forms:
    ``no_new_schema_for`` (the same without generalisations counted apart), an excitation
    plateau, and the growth of a babbled map.
    """

    window: Annotated[int, Field(ge=1)] | None = None
    excitation_below_running: bool = False
    no_new_schema_for: Annotated[int, Field(ge=1)] | None = None
    excitation_plateau: ExcitationPlateau | None = None
    map_growth: MapGrowth | None = None  # babble stages: the map's growth has levelled off

    @model_validator(mode="after")
    def _one_given(self) -> Saturation:
        if self.window is None and self.no_new_schema_for is None \
                and self.excitation_plateau is None and self.map_growth is None:
            raise _error("saturation",
                         "give window, no_new_schema_for, excitation_plateau and/or map_growth")
        if self.excitation_below_running and self.window is None:
            raise _error("saturation", "excitation_below_running needs window: K")
        return self


class GeneralisedSchemaCondition(StrictModel):
    """At least ``count`` generalised schemas whose action matches ``action``."""

    action: Name
    count: Annotated[int, Field(ge=1)] = 1


class Condition(OneOf):
    """A world/memory condition that ends a stage; exactly one key."""

    _key_kind: ClassVar[str] = "condition"

    generalised_schema: GeneralisedSchemaCondition | None = None
    holding: Name | None = None
    schemas_created: Annotated[int, Field(ge=1)] | None = None
    observed: ObservationSpec | None = None  # e.g. {type: stacked}: perceived after a step


class End(StrictModel):
    """Any of these ends the stage; ``max_steps`` is always there as a safety budget."""

    saturation: Saturation | None = None
    condition: Condition | None = None
    all_actions_tried: bool = False
    caregiver_exhausted: bool = False
    max_steps: Annotated[int, Field(ge=1)] = 500


#: ``caregiver: interactive``: a person types the caregiver's acts (docs/LIVE.md)
INTERACTIVE = "interactive"


class RobotTeacher(StrictModel):
    """A developed robot as the caregiver (appendix A.1's further work, docs/POPULATIONS.md).

    ``robot``: the memory it developed (a run's ``memory.json``; a relative path is relative to
    the curriculum file). It carries out the stage's rules, but what it says is its own word
    for what it perceives: the learner's act, interpreted with its own schemas (§3.8), or what
    it shows. ``noise``: the chance it mis-names (says another word it knows) each time.
    """

    robot: Annotated[str, Field(min_length=1)]
    noise: Probability = 0.0
    #: below this strength it has no word for what it sees, and says nothing (naming, §6.2.4)
    threshold: Probability = 0.2


def _caregiver_word(value: Any) -> Any:
    if isinstance(value, str):
        raise _error("caregiver", f"a stage's caregiver is a list of rules or "
                     f"{INTERACTIVE!r}, not {value!r}{suggest(value, [INTERACTIVE])}")
    if isinstance(value, dict):
        raise _error("caregiver", "a stage's caregiver is a list of rules, "
                     f"{INTERACTIVE!r} or a robot: {{robot: memory.json, rules: [...]}}")
    return value


def _stage_name(value: Any) -> Any:
    if isinstance(value, str) and value and not value.strip():
        raise PydanticCustomError("blank", "a stage name cannot be blank (only spaces)")
    return value


class Stage(StrictModel):
    """One LCAS stage: constraints lifted, a controller mode, caregiver rules and an end."""

    name: Annotated[Name, BeforeValidator(_stage_name)]
    mode: ModeField = Mode.play
    constraints: StageConstraints = Field(default_factory=StageConstraints)
    caregiver: Annotated[list[Rule], BeforeValidator(_caregiver_word)] = Field(
        default_factory=list)
    #: a person at the terminal is the caregiver too (``caregiver: interactive``, docs/LIVE.md)
    interactive: bool = False
    goals: list[Annotated[Goal, Field(min_length=1)]] = Field(default_factory=list)
    babble: Babble | None = None  # mode: babble — the map it develops
    end: End = Field(default_factory=End)
    thesis_row: ThesisRow | None = None
    #: the language of the words said in this stage unless a ``say`` gives one (§6.2.4)
    lang: Name | None = None
    #: a developed robot carries out this stage's rules (``caregiver: {robot: memory.json,
    #: rules: [...]}``, docs/POPULATIONS.md)
    teacher: RobotTeacher | None = None

    @model_serializer(mode="wrap")
    def _scripted_as_before(self, handler: Any) -> Any:
        # a scripted stage serialises (and hashes) exactly as before the field existed
        out = handler(self)
        if isinstance(out, dict) and not self.interactive:
            out.pop("interactive", None)
        if isinstance(out, dict) and self.lang is None:
            out.pop("lang", None)
        if isinstance(out, dict) and self.teacher is None:
            out.pop("teacher", None)
        return out

    @model_validator(mode="before")
    @classmethod
    def _interactive_caregiver(cls, data: Any) -> Any:
        """``caregiver: interactive`` is short for ``caregiver: []`` + ``interactive: true``;
        ``caregiver: {robot: M, rules: [...]}`` for ``caregiver: [...]`` + ``teacher: {robot: M}``."""
        if isinstance(data, dict) and data.get("caregiver") == INTERACTIVE:
            data = {**data, "caregiver": [], "interactive": True}
        care = data.get("caregiver") if isinstance(data, dict) else None
        if isinstance(care, dict) and "robot" in care:
            spec = {k: v for k, v in care.items() if k != "rules"}
            data = {**data, "caregiver": care.get("rules", []), "teacher": spec}
        return data

    @model_validator(mode="after")
    def _babble_map(self) -> Stage:
        if (self.mode == Mode.babble) != (self.babble is not None):
            raise _error("babble", "a stage has 'babble: {map: ...}' exactly when 'mode: babble'")
        return self


class Curriculum(StrictModel):
    """A whole curriculum: a robot, agent settings and a list of stages run in order."""

    id: Annotated[str, Field(pattern=r"^[a-z0-9_]+$")]
    description: str = ""
    seed: Annotated[int, Field(ge=0)] = 0
    robot: Robot
    agent: Agent = Field(default_factory=Agent)
    #: the non-thesis decisions as switches (docs/ALGORITHMS.md)
    mechanism: Mechanism = Field(default_factory=Mechanism)
    thesis: ThesisRef | None = None
    #: a developed robot as every stage's caregiver, carrying out the stages' rules
    #: (``caregiver: {robot: memory.json, noise: p}``, docs/POPULATIONS.md)
    caregiver: RobotTeacher | None = None
    stages: list[Stage] = Field(min_length=1)

    @model_serializer(mode="wrap")
    def _defaults_as_before(self, handler: Any) -> Any:
        # at the defaults the mechanism section and a script caregiver are left out, so hashes
        # and logs stay as before those fields existed
        out = handler(self)
        if isinstance(out, dict):
            if self.mechanism == Mechanism():
                out.pop("mechanism", None)
            if self.caregiver is None:
                out.pop("caregiver", None)
        return out

    def teacher_of(self, stage: Stage) -> RobotTeacher | None:
        """The robot that is ``stage``'s caregiver, if one is (the stage's own first)."""
        return stage.teacher if stage.teacher is not None else self.caregiver

    def stage(self, name: str) -> Stage:
        """The stage called ``name``."""
        for s in self.stages:
            if s.name == name:
                return s
        raise KeyError(name)
