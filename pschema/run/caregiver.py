"""The scripted caregiver: declarative trigger -> response rules with seeded randomness.

Thesis ch. 5 describes what the human partner did in each experiment: introduce and move
objects between the robot's actions (§5.4.1), fetch an object the robot points at (§5.3),
say words and sentences (§5.9–5.13), move an object while the robot reaches (§5.8), request a
target state (§5.6) and act as another agent (§5.14). This module does those things to an
:class:`~pschema.body.protocol.Embodiment` when a stage's rules say so.

Phases of a time step (docs/ARCHITECTURE.md §6: "the caregiver acts between steps except where a rule says
otherwise"):

* ``stage_start`` / ``between`` — after the robot's step was perceived and learnt from;
  placements here are never seen as effects of the robot's action;
* ``during`` — mid-motion (interference, §5.8);
* ``post_motion`` — after the motion, before the outcome is perceived: reactions to what the
  robot just did (fetch a pointed-at object, say 'touch' while it touches).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from pschema.agent import Observation, WorldState
from pschema.agent.naming import Answer, Question, Word
from pschema.body.protocol import Embodiment, Location
from pschema.curriculum.models import (
    RANDOM_PLACE,
    RANDOM_UNUSED,
    RANDOM_USED,
    Rule,
    Stage,
    Weighted,
)
from pschema.errors import UsageError

#: triggers about what the robot just did: its responses happen during the step
ROBOT_TRIGGERS = {"after_action", "robot_touches", "robot_points_at_unreachable"}
#: triggers about time or the state the step left: their responses happen between steps
TIME_TRIGGERS = {"every", "step", "excitation_below", "holds_above", "turned_away",
                 "tried_everything"}


@dataclass
class StepInfo:
    """What the robot did in the step being reacted to."""

    step: int  # step number within the stage (1-based)
    action_kind: str | None = None
    schema_kind: str = "other"
    new_schema: bool = False
    excitation: float | None = None
    #: the schema the step executed (learnt about) and why it was chosen (untried, excitation,
    #: bored, chain, goal): what the reaction triggers look at
    schema_id: int | None = None
    reason: str | None = None


@dataclass
class Act:
    """One caregiver response carried out (for the log and the counts)."""

    rule: int
    trigger: str
    response: str
    detail: dict[str, Any] = field(default_factory=dict)
    placement: bool = False
    answer: Answer | None = None  # an ``ask``: the robot's answer (logged on /agent/answer)
    question: Question | None = None


class Caregiver:
    """Carries out one stage's rules on an embodiment."""

    def __init__(
        self,
        body: Embodiment,
        stage: Stage,
        rng: np.random.Generator,
        used: set[str],
    ) -> None:
        self.body = body
        self.stage = stage
        self.rules: Sequence[Rule] = stage.caregiver
        self.rng = rng
        self.fired = [0] * len(self.rules)
        self.fetched: dict[int, Location] = {}  # rule -> where its first fetch put the object
        self.used = used  # location names used for placements so far (across stages)
        self.exhausted = False
        self.words_now: list[str] = []  # heard during this step (after-state)
        self.words_next: list[str] = []  # heard before the next step
        self.goal: list[Observation] | None = None
        self.observed: list[tuple[WorldState, WorldState, str]] = []
        self._interfere: tuple[int, Any] | None = None
        self._during_acts: list[Act] = []  # interference carried out mid-motion, to report
        self.placements = 0
        # what the reaction triggers remember of the steps before (turned_away, tried_everything)
        self._last_schema: int | None = None
        self._run = 0  # how many steps in a row the last schema ran
        self._turned = False
        self._last_reason: str | None = None
        self._explored = False
        self._held_times: dict[int, int] = {}  # rule -> occurrences let pass (``skip``)
        #: answers a question from the robot's memory (set by the runner, §6.2.4)
        self.answerer: Callable[[Question], Answer] | None = None

    def _observe(self, info: StepInfo) -> None:
        """Once per step, before the time triggers: did the robot turn away from a schema it
        had repeated (boredom, §3.4.1: "the robot becomes 'bored' with them"), or finish
        trying the actions it had never tried here (§5.4.3)?"""
        sid = info.schema_id
        self._turned = (sid is not None and self._last_schema is not None
                        and sid != self._last_schema and self._run >= 2)
        if sid is not None and sid == self._last_schema:
            self._run += 1
        else:
            self._run = 1 if sid is not None else 0
        self._last_schema = sid
        self._explored = (info.reason is not None and info.reason != "untried"
                          and self._last_reason == "untried")
        if info.reason is not None:
            self._last_reason = info.reason

    def stop_stage(self) -> bool:
        """Asked before each step: has the caregiver ended the stage (a person's ``next``)?"""
        return False

    # -- triggers --------------------------------------------------------------------------
    def _may_fire(self, i: int, rule: Rule) -> bool:
        if rule.times is not None and self.fired[i] >= rule.times:
            return False
        return rule.probability >= 1.0 or float(self.rng.random()) < rule.probability

    def _robot_trigger_holds(self, rule: Rule, info: StepInfo) -> bool:
        kind, spec = rule.when.kind, rule.when.spec
        if kind == "after_action":
            if spec.kind is not None and spec.kind != info.action_kind:
                return False
            sk = str(getattr(spec.schema_kind, "value", spec.schema_kind))
            if sk != "any" and sk != info.schema_kind:
                return False
            return spec.new_schema is None or spec.new_schema == info.new_schema
        if kind == "robot_touches":
            touched = self._touched()
            return bool(touched) and (spec == "any" or spec in touched)
        if kind == "robot_points_at_unreachable":
            return self.body.pointed_at() is not None
        if kind == "holds_above":
            held = self.body.held()
            if held != spec.held:
                return False
            return self._above(spec.held, spec.over)
        return False

    def _time_trigger_holds(self, rule: Rule, info: StepInfo) -> bool:
        kind, spec = rule.when.kind, rule.when.spec
        if kind == "every":
            return info.step > 0 and info.step % spec == 0
        if kind == "step":
            return info.step == spec
        if kind == "excitation_below":
            return info.excitation is not None and info.excitation < spec
        if kind == "holds_above":
            return self.body.held() == spec.held and self._above(spec.held, spec.over)
        if kind == "turned_away":
            return self._turned
        if kind == "tried_everything":
            return self._explored
        return False

    def _touched(self) -> set[str]:
        """Names of the objects the robot is touching now."""
        touching = getattr(self.body, "touching", None)
        if callable(touching):  # the touch sensor knows which block it is on
            name = touching()
            return {name} if name else set()
        inv = {v: k for k, v in getattr(self.body, "ids", {}).items()}
        return {
            inv[o.get("id")]
            for o in self.body.perceive().observations
            if o.type in ("touch", "holding") and o.get("id") in inv
        }

    def _above(self, held: str, over: str) -> bool:
        """Is the held object right above the other one (within half a block)?"""
        if over not in self.body.present_objects():
            return False
        pos = getattr(getattr(self.body, "physics", None), "object_pos", None)
        if callable(pos):
            a, b = pos(held), pos(over)
        else:
            la, lb = self.body.location_of(held), self.body.location_of(over)
            if la is None or lb is None:
                return False
            a, b = la.xyz, lb.xyz
        dx, dy = float(a[0]) - float(b[0]), float(a[1]) - float(b[1])
        return (dx * dx + dy * dy) ** 0.5 < 0.03 and float(a[2]) > float(b[2])

    # -- phases ----------------------------------------------------------------------------
    def stage_start(self) -> list[Act]:
        return self._fire(lambda r, info: r.when.kind == "stage_start", StepInfo(0), "between")

    def post_motion(self, info: StepInfo) -> list[Act]:
        """React to the robot's action before its outcome is perceived.

        Fetching, speaking, interference and ``timing: during`` placements happen now; other
        placements and removals triggered by the action wait for :meth:`between`, after the
        step has been perceived (§5.4.1: objects are moved while the robot is not acting).
        """
        done, self._during_acts = self._during_acts, []
        return done + self._fire(
            lambda r, i: (
                r.when.kind in ROBOT_TRIGGERS
                and not self._is_between_response(r)
                and self._robot_trigger_holds(r, i)
            )
            or (self._during_step(r) and i.step == r.when.spec),
            info,
            "post_motion",
        )

    @staticmethod
    def _during_step(rule: Rule) -> bool:
        """``when: {step: N}`` with a ``timing: during`` response: during step N's act (how
        an exported session says a word while the robot acts, docs/LIVE.md)."""
        if rule.when.kind != "step" or rule.do.kind not in ("say", "place", "move"):
            return False
        return str(getattr(rule.do.spec.timing, "value", rule.do.spec.timing)) == "during"

    @staticmethod
    def _is_between_response(rule: Rule) -> bool:
        kind, spec = rule.do.kind, rule.do.spec
        if kind == "remove":
            return True
        if kind in ("place", "move"):
            return str(getattr(spec.timing, "value", spec.timing)) != "during"
        if kind == "say":
            return str(getattr(spec.timing, "value", spec.timing)) == "between"
        return kind in ("request_goal", "other_agent", "ask")

    def between(self, info: StepInfo) -> list[Act]:
        """After the step was perceived and learnt from (``info.new_schema`` is known)."""
        self._observe(info)
        return self._fire(
            lambda r, i: (
                r.when.kind in ROBOT_TRIGGERS
                and self._is_between_response(r)
                and self._robot_trigger_holds(r, i)
            )
            or (r.when.kind in TIME_TRIGGERS and not self._during_step(r)
                and self._time_trigger_holds(r, i)),
            info,
            "between",
        )

    def during(self, fraction: float) -> None:
        """Mid-motion hook handed to ``Embodiment.execute`` (interference, §5.8)."""
        if self._interfere is None:
            return
        i, spec = self._interfere
        self._interfere = None
        loc = self._choose(spec.at, str(getattr(spec.region, "value", spec.region)), spec.object)
        if loc is not None:
            self.body.place(spec.object, loc)
            self.placements += 1
            self._during_acts.append(Act(i, "during", "interfere", {
                "object": spec.object, "location": loc.name, "label": _label(loc)},
                placement=True))

    def take_words_now(self) -> list[str]:
        w, self.words_now = self.words_now, []
        return w

    def take_words_next(self) -> list[str]:
        w, self.words_next = self.words_next, []
        return w

    # -- responses -------------------------------------------------------------------------
    def _fire(self, cond: Any, info: StepInfo, phase: str) -> list[Act]:
        acts = []
        for i, rule in enumerate(self.rules):
            if not cond(rule, info):
                continue
            if rule.skip is not None and self._held_times.get(i, 0) < rule.skip:
                self._held_times[i] = self._held_times.get(i, 0) + 1
                continue  # ``skip``: this occurrence of the trigger is let pass
            if not self._may_fire(i, rule):
                continue
            act = self._respond(i, rule, phase)
            if act is not None:
                self.fired[i] += 1
                acts.append(act)
        return acts

    def _respond(self, i: int, rule: Rule, phase: str) -> Act | None:
        kind, spec = rule.do.kind, rule.do.spec
        trig = rule.when.kind
        if kind in ("place", "move"):
            loc = self._choose(spec.at, str(getattr(spec.region, "value", spec.region)), spec.object)
            if loc is None:
                return None
            self.body.place(spec.object, loc)
            self.placements += 1
            return Act(i, trig, kind, {"object": spec.object, "location": loc.name,
                                       "label": _label(loc)}, placement=True)
        if kind == "remove":
            self.body.remove(spec.object)
            return Act(i, trig, kind, {"object": spec.object})
        if kind == "fetch":
            name = self.body.pointed_at()
            if name is None:
                return None
            loc = self.fetched.get(i) if spec.same_place else None
            if loc is None or self.body.place_problem(name, loc) is not None:
                loc = self._choose(spec.to, str(getattr(spec.region, "value", spec.region)), name)
            if loc is None:
                return None
            self.fetched[i] = loc
            self.body.place(name, loc)
            self.placements += 1
            return Act(i, trig, kind, {"object": name, "location": loc.name,
                                       "label": _label(loc)}, placement=True)
        if kind == "say":
            words = list(spec.tokens)
            if spec.noise is not None and float(self.rng.random()) < spec.noise.probability:
                words = list(spec.noise.words) + words  # 'this is touch' (§5.10)
            lang = spec.lang if spec.lang is not None else getattr(self.stage, "lang", None)
            if lang is not None:  # §6.2.4: the words heard carry their language
                heard = [Word(w, lang) for w in words]
                if phase == "post_motion":
                    self.words_now += heard
                else:
                    self.words_next += heard
                return Act(i, trig, kind, {"words": words, "lang": lang})
            # One utterance is heard once: said during the robot's act it belongs to that step's
            # outcome ('touch' while touching, §5.9); said between steps it is heard before the
            # next decision ('drop' over the other block, §5.13). Hearing a during-act word again
            # before the next step would associate it with whatever schema runs next.
            if phase == "post_motion":
                self.words_now += words
            else:
                self.words_next += words
            return Act(i, trig, kind, {"words": words})
        if kind == "ask":
            return self._ask(i, trig, spec)
        if kind == "interfere":
            self._interfere = (i, spec)
            return Act(i, trig, kind, {"object": spec.object, "armed": True})
        if kind == "request_goal":
            self.goal = [Observation(o.type, dict(o.props)) for o in spec]
            return Act(i, trig, kind, {"goal": [o.to_json() for o in self.goal]})
        if kind == "other_agent" and spec.act is not None:  # the visible arm (issue 26)
            from pschema.run.observing import other_act

            return other_act(self, i, trig, spec)
        if kind == "other_agent":
            before = self.body.perceive()
            self.body.other_agent_touch(spec.touch)
            after = self.body.perceive()
            self.observed.append((before, after, spec.touch))
            return Act(i, trig, kind, {"touch": spec.touch})
        raise UsageError(f"caregiver response {kind!r} is not implemented")

    def _ask(self, i: int, trig: str, spec: Any) -> Act:
        """Ask the robot (§6.2.4); it answers from its memory, by the runner's answerer."""
        lang = spec.lang if spec.lang is not None else getattr(self.stage, "lang", None)
        q = Question(str(getattr(spec.question, "value", spec.question)), lang, spec.word,
                     spec.word_lang, spec.object, spec.threshold)
        if self.answerer is None:
            raise UsageError("the robot cannot be asked here (no memory to answer from)")
        ans = self.answerer(q)
        detail: dict[str, Any] = {"question": q.kind, "text": q.text()}
        detail.update({k: v for k, v in (("lang", q.lang), ("word", q.word),
                                         ("object", q.object)) if v is not None})
        detail.update({"answer": ans.word, "score": ans.score})
        return Act(i, trig, "ask", detail, answer=ans, question=q)

    def _has_room(self, obj: str, loc: Location) -> bool:
        """A person choosing a place at random puts the object down where there is room: not on
        another block, not under the hand or inside the robot (Exp. 12: the held block may hover
        there), nor against the robot's hand (it would feel a touch it did not make, §5.4.1)."""
        return self.body.place_problem(obj, loc) is None and not self.body.felt_at(obj, loc)

    def _choose(self, at: Any, region: str, obj: str) -> Location | None:
        """Resolve a placement target: random_place, random_unused, random, a location name
        or weighted."""
        if at == RANDOM_PLACE:
            return _random_place(self, region, obj)
        locs = self.body.locations(region)
        occupied = {
            self.body.location_of(o).name  # type: ignore[union-attr]
            for o in self.body.present_objects()
            if o != obj and self.body.location_of(o) is not None
        }
        free = [loc for loc in locs if loc.name not in occupied]
        if at in (RANDOM_UNUSED, RANDOM_USED, "random"):
            free = [loc for loc in free if self._has_room(obj, loc)]
        if isinstance(at, Weighted):
            names = sorted(at.weighted)
            by_name = {loc.name: loc for loc in self.body.locations("any")}
            missing = [n for n in names if n not in by_name]
            if missing:
                raise UsageError(f"unknown location {missing[0]!r} in a weighted placement")
            w = np.array([at.weighted[n] for n in names], dtype=float)
            pick = names[int(self.rng.choice(len(names), p=w / w.sum()))]
            return by_name[pick]
        if at == RANDOM_UNUSED:
            unused = [loc for loc in free if loc.name not in self.used]
            if not unused:
                self.exhausted = True
                return None
            loc = unused[int(self.rng.integers(len(unused)))]
            self.used.add(loc.name)
            return loc
        if at == RANDOM_USED:  # §5.6.2: "one of these previously learned positions"
            used = [loc for loc in free if loc.name in self.used]
            return used[int(self.rng.integers(len(used)))] if used else None
        if at == "random":
            return free[int(self.rng.integers(len(free)))] if free else None
        for loc in self.body.locations("any"):
            if loc.name == at:
                return loc
        raise UsageError(
            f"unknown location {at!r}; locations look like {locs[0].name!r}" if locs else
            f"unknown location {at!r}"
        )


#: tries of a continuous draw before the caregiver gives up (no room left in the region)
PLACE_TRIES = 400


def _random_place(self: Caregiver, region: str, obj: str) -> Location | None:
    """``at: random_place``: a continuous place drawn uniformly over the table, kept if it is in
    ``region`` (within the arm's reach or beyond it, in the robot's view), free (no block or
    hand there) and at a location not used before as the robot perceives it (its label: the
    gaze cell or field, §5.2 "a previously unused location"). Not a surveyed reach spot: the
    robot has to reach to where the block is. None (and ``exhausted``) when nothing is left."""
    place_at = getattr(self.body, "location_at", None)
    if not callable(place_at):
        raise UsageError(f"the {self.body.name} scene has no continuous places: use "
                         f"'at: {RANDOM_UNUSED}' (its surveyed spots)")
    x0, x1, y0, y1 = self.body.table  # type: ignore[attr-defined]
    for _ in range(PLACE_TRIES):
        x = float(self.rng.uniform(x0, x1))
        y = float(self.rng.uniform(y0, y1))
        loc = place_at(x, y)
        if loc is None or (region != "any" and (region == "reachable") != loc.reachable):
            continue
        key = f"label:{_label(loc)}"
        if key in self.used or not self._has_room(obj, loc):
            continue
        self.used.add(key)
        return loc  # type: ignore[no-any-return]
    self.exhausted = True
    return None


def _label(loc: Location) -> Any:
    return list(loc.label) if isinstance(loc.label, tuple) else loc.label


# -- a person as the caregiver (docs/LIVE.md) ---------------------------------------------------

#: the ``rule`` of a person's act on ``/caregiver/event`` (scripted rules count from 0; -1 is
#: the interpretation of another agent's act)
PERSON_RULE = -2
#: the ``trigger`` of a person's act
PERSON_TRIGGER = "person"

#: what a person can type, with a one-line description (shown by ``help``)
PERSON_COMMANDS: dict[str, str] = {
    "say WORDS [--during]": "say words: heard before the robot's next decision, or with "
    "--during while it does its next act (heard with its outcome: how a word is taught)",
    "place OBJECT [LOCATION|random|random_unused|random_used] [REGION] [--during]":
    "put an object on the table (REGION: reachable, unreachable, any)",
    "move OBJECT [LOCATION|random...] [REGION] [--during]": "move an object",
    "remove OBJECT": "take an object away",
    "fetch [LOCATION|random...] [REGION]": "bring the object the robot points at closer",
    "interfere OBJECT [LOCATION|random...] [REGION]": "move it while the robot next reaches",
    "goal TYPE [OBJECT|key=value ...] [and TYPE ...]": "ask for a target state, e.g. "
    "'goal holding blue' or 'goal touch id=3'",
    "other OBJECT": "another agent touches the object (the robot watches)",
    "ask [OBJECT|WORD|doing] [in LANG]": "ask the robot: what is this (OBJECT) called, what "
    "is WORD, what are you doing — answered from its memory, e.g. 'ask red in cy', "
    "'ask what is fruit in cy'",
    "step [N]": "let the robot play N steps (default 1; an empty line is 'step')",
    "next": "end this stage",
}

_PLACE_TARGETS = (RANDOM_UNUSED, RANDOM_USED, "random", RANDOM_PLACE)
_REGIONS = ("reachable", "unreachable", "any")


class PersonError(ValueError):
    """A command a person typed cannot be carried out (the message says why, in one line)."""


class Person(Protocol):
    """Where a person's commands come from: a terminal (:mod:`pschema.live.console`)."""

    quit: bool

    def ask(self, care: PersonCaregiver, stage_step: int) -> str | None:
        """The next command line, or None at the end of input (Ctrl-D)."""

    def tell(self, text: str) -> None:
        """Show a one-line message (a refused command, a note)."""


@dataclass
class RecordedSession:
    """A person's session read back from a log's ``/caregiver/event`` (``replay --verify``):
    the commands at each (stage, stage step, phase), carried out again in the same order."""

    events: list[dict[str, Any]]
    quit: bool = False

    def tell(self, text: str) -> None:
        from pschema.errors import PschemaError

        raise PschemaError(f"the recorded session cannot be carried out again: {text}")

    def commands(self, stage: str, stage_step: int, phase: str) -> list[str]:
        return [
            str(e["detail"]["command"]) for e in self.events
            if e.get("trigger") == PERSON_TRIGGER and e.get("stage") == stage
            and e["detail"].get("stage_step") == stage_step
            and e["detail"].get("phase") == phase
        ]


@dataclass
class Command:
    """A parsed command line: a caregiver rule to carry out now, or a control word."""

    line: str  # normalised text (what is logged and replayed)
    rule: Rule | None = None
    during: bool = False
    control: str | None = None  # "step", "next"
    count: int = 1


class PersonCaregiver(Caregiver):
    """The stage's scripted rules plus a person typing between steps (docs/LIVE.md).

    Each command becomes the caregiver rule that would do the same (``place blue near-12`` is
    ``{place: {object: blue, at: near-12}}``) and is carried out by the scripted caregiver's
    own code, with the same seeded random draws, after the stage's rules of the same moment.
    It is logged on ``/caregiver/event`` with ``trigger: person`` and ``detail.command``,
    ``detail.stage_step`` and ``detail.phase``, from which :class:`RecordedSession` carries
    the session out again.
    """

    def __init__(
        self,
        body: Embodiment,
        stage: Stage,
        rng: np.random.Generator,
        used: set[str],
        person: Person | RecordedSession,
        objects: Sequence[str] = (),
    ) -> None:
        super().__init__(body, stage, rng, used)
        self.person = person
        self.objects = list(stage.constraints.objects if stage.constraints.objects is not None
                            else objects)
        self.words = stage.constraints.words
        self.end_requested = False
        self._skip = 0
        self._pending: list[tuple[Command, int]] = []  # --during commands for the next act

    # -- the loop's question ---------------------------------------------------------------
    def stop_stage(self) -> bool:
        if self.person.quit:
            raise KeyboardInterrupt
        return self.end_requested

    # -- phases ----------------------------------------------------------------------------
    def stage_start(self) -> list[Act]:
        return super().stage_start() + self._session(0)

    def between(self, info: StepInfo) -> list[Act]:
        return super().between(info) + self._session(info.step)

    def post_motion(self, info: StepInfo) -> list[Act]:
        acts = super().post_motion(info)
        if isinstance(self.person, RecordedSession):
            todo = [(self.parse(c), info.step)
                    for c in self.person.commands(self.stage.name, info.step, "during")]
        else:
            todo, self._pending = [(c, info.step) for c, _ in self._pending], []
        for cmd, k in todo:
            try:
                act = self._carry_out(cmd, k, "during", "post_motion")
            except PersonError as exc:  # the scene changed since it was typed
                self.person.tell(f"{cmd.line}: not done: {exc}")
                continue
            if act is not None:
                acts.append(act)
        return acts

    def _session(self, k: int) -> list[Act]:
        """The person's acts at stage step ``k`` (0: the stage start), between steps."""
        if isinstance(self.person, RecordedSession):
            acts = []
            for line in self.person.commands(self.stage.name, k, "between"):
                cmd = self.parse(line)
                if cmd.control == "next":
                    self.end_requested = True
                    acts.append(self._act(cmd, k, "between", "end_stage", {}))
                    continue
                if cmd.during:  # logged when carried out, at the next act
                    continue
                act = self._carry_out(cmd, k, "between", "between")
                if act is not None:
                    acts.append(act)
            return acts
        if self.person.quit:
            return []
        if self._skip > 0:
            self._skip -= 1
            return []
        acts = []
        while True:
            try:
                typed = self.person.ask(self, k)
            except KeyboardInterrupt:
                typed = None
            if typed is None:  # Ctrl-D / Ctrl-C: the run ends after this moment, cleanly
                self.person.quit = True
                return acts
            try:
                cmd = self.parse(typed)
                if cmd.control == "step":
                    self._skip = cmd.count - 1
                    return acts
                if cmd.control == "next":
                    self.end_requested = True
                    acts.append(self._act(cmd, k, "between", "end_stage", {}))
                    return acts
                if cmd.during:
                    self._check(cmd)
                    self._pending.append((cmd, k))
                    self.person.tell(f"will {cmd.line.replace(' --during', '')} during the "
                                     "robot's next act")
                    continue
                act = self._carry_out(cmd, k, "between", "between")
            except PersonError as exc:
                self.person.tell(str(exc))
                continue
            if act is not None:
                acts.append(act)
                self.person.tell("done: " + _act_text(act))

    # -- commands --------------------------------------------------------------------------
    def parse(self, line: str) -> Command:
        """Parse a command line into a :class:`Command` (raises :class:`PersonError`)."""
        from pydantic import ValidationError

        from pschema.curriculum.models import Response

        words = line.split()
        if not words:
            return Command("step", control="step")
        verb, args = words[0].lower(), words[1:]
        during = "--during" in args
        args = [a for a in args if a != "--during"]
        if verb == "step":
            if len(args) > 1 or (args and not (args[0].isdigit() and int(args[0]) > 0)):
                raise PersonError("step N: N is a number of steps, 1 or more (e.g. 'step 5')")
            n = int(args[0]) if args else 1
            return Command(f"step {n}", control="step", count=n)
        if verb == "next":
            return Command("next", control="next")
        if during and verb not in ("say", "place", "move"):
            raise PersonError(f"--during is for say, place and move, not {verb}")
        spec: Any
        if verb == "say":
            if not args:
                raise PersonError("say what? e.g. 'say touch'")
            bad = [w for w in args if self.words is not None and w not in self.words]
            if bad:
                raise PersonError(f"this stage hears only {', '.join(self.words or [])}; "
                                  f"{bad[0]!r} would not be heard")
            spec = {"words": " ".join(args)}
            if during:
                spec["timing"] = "during"
        elif verb in ("place", "move", "interfere"):
            if not args:
                raise PersonError(f"{verb} what? e.g. '{verb} blue random reachable'")
            obj = self._object(args[0])
            spec = {"object": obj, **self._where(args[1:], verb, default_region="any")}
            if during:
                spec["timing"] = "during"
        elif verb == "remove":
            if len(args) != 1:
                raise PersonError("remove OBJECT, e.g. 'remove blue'")
            spec = {"object": self._object(args[0])}
        elif verb == "fetch":
            where = self._where(args, verb, default_region="reachable")
            spec = {"to": where["at"], "region": where["region"]}
        elif verb == "goal":
            spec = self._goal(args)
            verb = "request_goal"
        elif verb == "ask":
            spec = self._question(args)
        elif verb == "other":
            if len(args) != 1:
                raise PersonError("other OBJECT: another agent touches it, e.g. 'other red'")
            spec = {"touch": self._object(args[0])}
            verb = "other_agent"
        else:
            names = [c.split()[0] for c in PERSON_COMMANDS] + ["help"]
            from pschema.errors import suggest

            raise PersonError(f"unknown command {verb!r}{suggest(verb, names)} "
                              "(type 'help' for the list)")
        try:
            response = Response.model_validate({verb: spec})
        except ValidationError as exc:
            raise PersonError(exc.errors()[0]["msg"].replace("Value error, ", "")) from None
        trig = {"stage_start": True}  # replaced by the moment when exported
        rule = Rule.model_validate({"when": trig, "do": response.model_dump(by_alias=True)})
        return Command(" ".join([words[0].lower(), *args] + (["--during"] if during else [])),
                       rule=rule, during=during)

    #: words a person may put around a question ('ask what is this called in cy')
    _FILLER = frozenset({"what", "is", "this", "called", "the", "are", "you", "?", "it"})

    def _question(self, args: list[str]) -> dict[str, Any]:
        """``ask [OBJECT|WORD|doing] [in LANG]`` as an ``ask`` rule's spec (§6.2.4)."""
        spec: dict[str, Any] = {}
        rest = [a.rstrip("?") for a in args if a.rstrip("?")]
        if "in" in rest:
            k = rest.index("in")
            if k + 1 >= len(rest):
                raise PersonError("ask ... in LANG: which language? e.g. 'ask red in cy'")
            spec["lang"] = rest[k + 1]
            rest = rest[:k] + rest[k + 2:]
        rest = [a for a in rest if a.lower() not in self._FILLER]
        if len(rest) > 1:
            raise PersonError(f"ask one thing: an object, a word or 'doing'; got {' '.join(rest)!r}")
        if not rest:
            spec["question"] = "name"
        elif rest[0].lower() == "doing":
            spec["question"] = "doing"
        elif rest[0] in self.objects:
            spec.update(question="name", object=rest[0])
        else:
            spec.update(question="translate", word=rest[0])
        return spec

    def _object(self, name: str) -> str:
        if name not in self.objects:
            from pschema.errors import suggest

            known = ", ".join(self.objects) or "none"
            raise PersonError(f"unknown object {name!r}{suggest(name, self.objects)} "
                              f"(this stage has: {known})")
        return name

    def _where(self, args: list[str], verb: str, default_region: str) -> dict[str, Any]:
        at: str = RANDOM_UNUSED
        region = default_region
        rest = list(args)
        if rest and rest[-1] in _REGIONS:
            region = rest.pop()
        if len(rest) > 1:
            raise PersonError(f"{verb}: give one place (a location, random, random_unused or "
                              f"random_used) and a region; got {' '.join(args)!r}")
        if rest:
            at = rest[0]
            if at not in _PLACE_TARGETS:
                names = [loc.name for loc in self.body.locations("any")]
                if at not in names:
                    from pschema.errors import suggest

                    raise PersonError(f"unknown location {at!r}{suggest(at, names)}; "
                                      f"places look like {names[0]!r} or 'random'")
        return {"at": at, "region": region}

    def _goal(self, args: list[str]) -> list[dict[str, Any]]:
        from pschema.curriculum.models import KNOWN_OBSERVATION_TYPES

        if not args:
            raise PersonError("goal what? e.g. 'goal holding blue' or 'goal touch id=3'")
        goal: list[dict[str, Any]] = []
        cur: dict[str, Any] | None = None
        ids = getattr(self.body, "ids", {})
        for a in args + ["and"]:
            if a == "and":
                if cur is None:
                    raise PersonError("goal: 'and' joins two observations, e.g. "
                                      "'goal touch blue and holding red'")
                goal.append(cur)
                cur = None
            elif cur is None:
                if a not in KNOWN_OBSERVATION_TYPES:
                    raise PersonError(f"goal: unknown observation type {a!r}; one of "
                                      + ", ".join(sorted(KNOWN_OBSERVATION_TYPES)))
                cur = {"type": a, "props": {}}
            elif "=" in a:
                k, v = a.split("=", 1)
                cur["props"][k] = int(v) if v.lstrip("-").isdigit() else v
            elif a in ids:
                cur["props"]["id"] = ids[a]
            else:
                raise PersonError(f"goal: {a!r} is neither an object nor key=value")
        return goal

    def _check(self, cmd: Command) -> None:
        """Refuse now what cannot be done (before any random draw, so nothing half-happens)."""
        assert cmd.rule is not None
        kind, spec = cmd.rule.do.kind, cmd.rule.do.spec
        if kind in ("place", "move", "interfere") and isinstance(spec.at, str) \
                and spec.at not in _PLACE_TARGETS:
            loc = next(loc for loc in self.body.locations("any") if loc.name == spec.at)
            if not cmd.during and (problem := self.body.place_problem(spec.object, loc)):
                raise PersonError(f"cannot put {spec.object} at {spec.at}: {problem}")
        if kind in ("move", "remove") and spec.object not in self.body.present_objects():
            raise PersonError(f"{spec.object} is not on the table (place it first)")
        if kind == "fetch" and self.body.pointed_at() is None:
            raise PersonError("the robot is not pointing at anything to fetch")
        if kind == "ask" and spec.object is not None \
                and spec.object not in self.body.present_objects():
            raise PersonError(f"{spec.object} is not on the table: the robot cannot see it")

    def _carry_out(self, cmd: Command, k: int, phase: str, when: str) -> Act | None:
        """Do ``cmd`` with the scripted caregiver's code; the logged act, or None if there
        was nothing to do (no free place: a message says so)."""
        assert cmd.rule is not None
        if not isinstance(self.person, RecordedSession):
            self._check(cmd)
        act = self._respond(PERSON_RULE, cmd.rule, when)
        if act is None:
            if not isinstance(self.person, RecordedSession):
                self.person.tell(f"{cmd.line}: nowhere to do it (no free place of that kind)")
            return None
        out = self._act(cmd, k, phase, act.response, act.detail, act.placement)
        out.answer, out.question = act.answer, act.question
        return out

    def _act(self, cmd: Command, k: int, phase: str, response: str, detail: dict[str, Any],
             placement: bool = False) -> Act:
        detail = {**detail, "command": cmd.line, "stage_step": k, "phase": phase}
        if cmd.rule is not None:  # the caregiver rule it was (``pschema caregiver export``)
            detail["do"] = cmd.rule.do.model_dump(mode="json", by_alias=True, exclude_none=True)
        return Act(PERSON_RULE, PERSON_TRIGGER, response, detail, placement=placement)


def make_caregiver(
    body: Embodiment,
    stage: Stage,
    rng: np.random.Generator,
    used: set[str],
    person: Person | RecordedSession | None = None,
    objects: Sequence[str] = (),
) -> Caregiver:
    """The caregiver of a stage: its scripted rules, plus a person when it is interactive."""
    if not getattr(stage, "interactive", False):
        return Caregiver(body, stage, rng, used)
    if person is None:
        raise UsageError(
            f"stage {stage.name!r} has an interactive caregiver: run it from a terminal "
            "(pschema run) or replay a recorded session (pschema replay --verify)"
        )
    return PersonCaregiver(body, stage, rng, used, person, objects)


def _act_text(act: Act) -> str:
    d = act.detail
    what = [str(d[k]) for k in ("object", "touch") if d.get(k)]
    if d.get("location"):
        what.append(f"at {d['location']}")
    if d.get("words"):
        what.append(" ".join(d["words"]))
    if d.get("goal"):
        what.append(", ".join(f"{g['type']}{g.get('props') or ''}" for g in d["goal"]))
    if act.answer is not None and act.question is not None:  # §6.2.4
        return f"ask {act.question.text()} robot: {act.answer.text()}"
    return " ".join([act.response, *what])
