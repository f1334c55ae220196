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

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pschema.agent import Observation, WorldState
from pschema.body.protocol import Embodiment, Location
from pschema.curriculum.models import RANDOM_UNUSED, RANDOM_USED, Rule, Stage, Weighted
from pschema.errors import UsageError

#: triggers about what the robot just did: its responses happen during the step
ROBOT_TRIGGERS = {"after_action", "robot_touches", "robot_points_at_unreachable"}
#: triggers about time or the state the step left: their responses happen between steps
TIME_TRIGGERS = {"every", "step", "excitation_below", "holds_above"}


@dataclass
class StepInfo:
    """What the robot did in the step being reacted to."""

    step: int  # step number within the stage (1-based)
    action_kind: str | None = None
    schema_kind: str = "other"
    new_schema: bool = False
    excitation: float | None = None


@dataclass
class Act:
    """One caregiver response carried out (for the log and the counts)."""

    rule: int
    trigger: str
    response: str
    detail: dict[str, Any] = field(default_factory=dict)
    placement: bool = False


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
            lambda r, i: r.when.kind in ROBOT_TRIGGERS
            and not self._is_between_response(r)
            and self._robot_trigger_holds(r, i),
            info,
            "post_motion",
        )

    @staticmethod
    def _is_between_response(rule: Rule) -> bool:
        kind, spec = rule.do.kind, rule.do.spec
        if kind == "remove":
            return True
        if kind in ("place", "move"):
            return str(getattr(spec.timing, "value", spec.timing)) != "during"
        if kind == "say":
            return str(getattr(spec.timing, "value", spec.timing)) == "between"
        return kind in ("request_goal", "other_agent")

    def between(self, info: StepInfo) -> list[Act]:
        """After the step was perceived and learnt from (``info.new_schema`` is known)."""
        return self._fire(
            lambda r, i: (
                r.when.kind in ROBOT_TRIGGERS
                and self._is_between_response(r)
                and self._robot_trigger_holds(r, i)
            )
            or (r.when.kind in TIME_TRIGGERS and self._time_trigger_holds(r, i)),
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
            if not cond(rule, info) or not self._may_fire(i, rule):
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
            # One utterance is heard once: said during the robot's act it belongs to that step's
            # outcome ('touch' while touching, §5.9); said between steps it is heard before the
            # next decision ('drop' over the other block, §5.13). Hearing a during-act word again
            # before the next step would associate it with whatever schema runs next.
            if phase == "post_motion":
                self.words_now += words
            else:
                self.words_next += words
            return Act(i, trig, kind, {"words": words})
        if kind == "interfere":
            self._interfere = (i, spec)
            return Act(i, trig, kind, {"object": spec.object, "armed": True})
        if kind == "request_goal":
            self.goal = [Observation(o.type, dict(o.props)) for o in spec]
            return Act(i, trig, kind, {"goal": [o.to_json() for o in self.goal]})
        if kind == "other_agent":
            before = self.body.perceive()
            self.body.other_agent_touch(spec.touch)
            after = self.body.perceive()
            self.observed.append((before, after, spec.touch))
            return Act(i, trig, kind, {"touch": spec.touch})
        raise UsageError(f"caregiver response {kind!r} is not implemented")

    def _choose(self, at: Any, region: str, obj: str) -> Location | None:
        """Resolve a placement target: random_unused, random, a location name or weighted."""
        locs = self.body.locations(region)
        occupied = {
            self.body.location_of(o).name  # type: ignore[union-attr]
            for o in self.body.present_objects()
            if o != obj and self.body.location_of(o) is not None
        }
        free = [loc for loc in locs if loc.name not in occupied]
        if at in (RANDOM_UNUSED, RANDOM_USED, "random"):
            # a person puts the object down where there is room: not on another block, not
            # under the hand or inside the robot (Exp. 12: the held block may hover there)
            free = [loc for loc in free if self.body.place_problem(obj, loc) is None]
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


def _label(loc: Location) -> Any:
    return list(loc.label) if isinstance(loc.label, tuple) else loc.label
