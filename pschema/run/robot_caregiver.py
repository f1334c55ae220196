"""A developed robot as the caregiver: one robot teaches another (appendix A.1, further work).

"One robot having learnt this process with a human teacher and then going on to teach a second
robot in a similar manner" (appendix A.1). The robot caregiver is a
:class:`~pschema.run.caregiver.Caregiver` (docs/ARCHITECTURE.md: the runner does not know who
the caregiver is) that carries out the stage's own rules — it places, moves, removes and
fetches objects exactly as the scripted caregiver would — but what it *says* comes from its
developed memory, never from the rule's text:

* a ``say`` reacting to the learner's act (``after_action``, ``robot_touches``): the teacher
  watches the act — the world before and after it, the learner's hand seen as another agent's
  (§3.8, Exp. 13: "we then look for a schema with similar pre-conditions and post-conditions")
  — explains it with its own schemas (:func:`pschema.agent.interpret.explain`) and says its
  word for the schema it would have executed (:func:`pschema.agent.naming.doing`: its
  strongest association). The rule's own act filter (``schema: touching``) is the script's
  knowledge of what the learner did; the teacher has only its perception, so such a rule fires
  when the teacher recognises an act it has a word for (``times`` and ``probability`` hold);
* a ``say`` at other moments (``stage_start``, ``every``, ``step``): the teacher names what it
  shows — its word for the objects in view (:func:`pschema.agent.naming.name`), as the
  scripted caregiver says 'red' while presenting the red block (Exp. 10).

It says one word, or nothing when it has no word for what it sees (below ``threshold``).
With probability ``noise`` it mis-names: it says another word it knows, drawn uniformly (the
"slight changes in the teaching process from one robot to another", appendix A.1). Its acts
go on ``/caregiver/event`` like the script's or a person's, with what it perceived and meant.

The teacher looks at the scene without using up what the learner perceives (a one-off
sensation such as an empty grasp, an object's short-term memory, ``pschema.body.gaze``).
"""

from __future__ import annotations

import copy
import functools
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pschema.agent import Observation, WorldState
from pschema.agent.interpret import explain
from pschema.agent.memory import SchemaMemory
from pschema.agent.naming import WORD, Answer, Word, doing, name
from pschema.body.protocol import Embodiment
from pschema.curriculum.models import RobotTeacher, Rule, Stage
from pschema.run.caregiver import ROBOT_TRIGGERS, Act, Caregiver, StepInfo

#: the body's state a perception changes (one-off sensations, short-term memory), restored
#: after the teacher's look
_PERCEPTION_STATE = ("_grasp_empty", "_memory")


@dataclass(frozen=True)
class Teacher:
    """A developed memory that teaches: the memory and the words it knows."""

    memory: SchemaMemory
    vocabulary: tuple[str, ...]


@functools.lru_cache(maxsize=16)
def load_teacher(path: str) -> Teacher:
    """The teacher saved at ``path`` (a run's ``memory.json``), loaded once per process."""
    from pschema.agent.persist import load_memory

    memory = load_memory(Path(path))
    known = set(memory.obs_assoc.seen) | set(memory.schema_assoc_totals)
    words = sorted({str(w.get("word")) for w in known if w.type == WORD})
    return Teacher(memory, tuple(words))


def seen_from_outside(world: WorldState, memory: SchemaMemory) -> WorldState:
    """The learner's world as the teacher sees it: the learner's body is another agent's
    (``other_hand``), its touches are another's (``by: other``), as the body reports the other
    agent of Exp. 13; :func:`pschema.agent.interpret.egocentric` maps them back."""
    out = []
    for o in world.observations:
        if memory.ontology.is_self(o):
            o = Observation(o.type, {**dict(o.props), "id": f"other_{o.get('id')}"})
        elif o.type in ("touch", "holding"):
            o = Observation(o.type, {**dict(o.props), "by": "other"})
        out.append(o)
    return WorldState(out)


class RobotCaregiver(Caregiver):
    """A stage's rules carried out by a developed robot (module docstring)."""

    def __init__(
        self,
        body: Embodiment,
        stage: Stage,
        rng: np.random.Generator,
        used: set[str],
        spec: RobotTeacher,
        noise_rng: np.random.Generator,
    ) -> None:
        super().__init__(body, stage, rng, used)
        self.spec = spec
        self.teacher = load_teacher(spec.robot)
        self.noise_rng = noise_rng
        self._before: WorldState | None = None
        #: the learner's act as the teacher saw it: (explaining schema id, its word)
        self._act: tuple[int, Answer] | None = None

    # -- looking -------------------------------------------------------------------------
    def _look(self) -> WorldState:
        saved = {k: copy.copy(getattr(self.body, k)) for k in _PERCEPTION_STATE
                 if hasattr(self.body, k)}
        try:
            return self.body.perceive()
        finally:
            for k, v in saved.items():
                setattr(self.body, k, v)

    def _lang(self, rule: Rule) -> str | None:
        spec = rule.do.spec
        return spec.lang if spec.lang is not None else getattr(self.stage, "lang", None)

    def _watch(self) -> None:
        """§3.8: explain the learner's act (before -> after) with the teacher's own schemas."""
        self._act = None
        if self._before is None:
            return
        mem = self.teacher.memory
        exps = explain(mem, seen_from_outside(self._before, mem),
                       seen_from_outside(self._look(), mem))
        if exps:
            lang = getattr(self.stage, "lang", None)
            self._act = (exps[0].schema_id, doing(mem, exps[0].instance.schema, lang,
                                                 self.spec.threshold))

    # -- phases --------------------------------------------------------------------------
    def stage_start(self) -> list[Act]:
        acts = super().stage_start()
        self._before = self._look()
        return acts

    def post_motion(self, info: StepInfo) -> list[Act]:
        self._watch()
        return super().post_motion(info)

    def between(self, info: StepInfo) -> list[Act]:
        acts = super().between(info)
        self._before = self._look()  # the world the learner's next act starts from
        return acts

    # -- the rules, carried out by the robot ----------------------------------------------
    def _robot_trigger_holds(self, rule: Rule, info: StepInfo) -> bool:
        if rule.do.kind == "say" and rule.when.kind in ROBOT_TRIGGERS:
            # the teacher speaks about an act it recognised and has a word for
            return self._act is not None and self._act[1].known
        return super()._robot_trigger_holds(rule, info)

    def _respond(self, i: int, rule: Rule, phase: str) -> Act | None:
        if rule.do.kind != "say":
            return super()._respond(i, rule, phase)
        detail: dict[str, Any] = {"teacher": "robot", "scripted": list(rule.do.spec.tokens)}
        if rule.when.kind in ROBOT_TRIGGERS:
            if self._act is None or not self._act[1].known:
                return None
            schema_id, ans = self._act
            detail.update(perceived="act", schema=schema_id)
        else:  # name what it shows: the objects in view
            mem = self.teacher.memory
            world = self._look()
            present = sorted((o for o in world.conditions(mem.ontology) if o.type == "visual"),
                             key=Observation.sort_key)
            ans = name(mem, present, self._lang(rule), self.spec.threshold)
            if not ans.known:
                return None
            detail.update(perceived="view")
        meant = str(ans.word)
        said = meant
        draw = float(self.noise_rng.random())  # drawn at every utterance: streams stay aligned
        others = [w for w in self.teacher.vocabulary if w != meant]
        if draw < self.spec.noise and others:
            said = others[int(self.noise_rng.integers(len(others)))]
        detail.update(words=[said], meant=meant, score=ans.score, misnamed=said != meant)
        heard: list[str] = [Word(said, ans.lang) if ans.lang is not None else said]
        if ans.lang is not None:
            detail["lang"] = ans.lang
        if phase == "post_motion":  # heard with the act's outcome, as the script's (§5.9)
            self.words_now += heard
        else:
            self.words_next += heard
        return Act(i, rule.when.kind, "say", detail)
