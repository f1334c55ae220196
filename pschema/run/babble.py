"""Sensorimotor stages (``mode: babble``, thesis §2.3.1-2.3.2, §4.2.2, appendix A).

A babble stage develops one map; its ``constraints.joints`` say which joint groups may move.

* iCub ``eye`` / ``head``: saccade maps — a stimulus on the retina linked to the eye (or head)
  movement that fixates it, fields learnt by babbling and corrected on error at the stage end.
* iCub ``arm``: the reach map — the arm babbles (the elbow held while ``elbow`` is not among
  the joints), hand regard notes the gaze cell the hand is seen in; at the stage end every
  seen cell is linked to the arm configuration reaching it. The next arm stage lifts the
  elbow constraint and the map grows on.
* Adept ``vision``: the motor schemas babbled with vision constrained are exercised with vision
  lifted; the finger's field becomes their post-condition (:mod:`pschema.agent.develop`).

The babbling draws from the run seed unless ``robot.params.smc_seed`` pins it (:meth:`Babbler.
seed`): each run seed develops its own body. Each babble is one time step; the stage ends when its map saturates (``end.saturation.
map_growth``) or its budget runs out. After an iCub stage the body is given the maps learnt so
far (``GazeEmbodiment.develop``): its perception and reaches use them from then on. The maps of the
stepwise learners are those of :func:`pschema.body.smc.learn` when run on the same budgets.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from pschema.agent.develop import map_outcome
from pschema.curriculum.models import Stage
from pschema.run import events as ev

if TYPE_CHECKING:
    from pschema.body.smc import ArmStage, Learner, MapEvent, SaccadeStage
    from pschema.run.loop import Runner

MAP_TOPIC = "/smc/map"


def _value(x: Any) -> str:
    return str(getattr(x, "value", x))


class Babbler:
    """The sensorimotor development of one run: stepwise learners driven by babble stages."""

    def __init__(self, runner: Runner) -> None:
        self.r = runner
        self.body = runner.body
        self._ln: Learner | None = None
        self.stages: dict[str, SaccadeStage | ArmStage] = {}
        self._order: list[int] = []
        self._mapped: set[Any] = set()

    # -- iCub ----------------------------------------------------------------------------
    def _learner(self) -> Learner:
        if self._ln is None:
            from pschema.body.scene import BLOCK_HALF
            from pschema.body.smc import Learner

            body: Any = self.body
            from pschema.body.camera import Renderer
            from pschema.body.smc import BABBLE_SUPERSAMPLE

            renderer, stimulus = None, None
            if body.perception == "rendered":
                # the eye's images rendered supersampled while babbling (issue 30, Learner)
                w, h = (int(x) * BABBLE_SUPERSAMPLE for x in body.params["image_size"])
                renderer = Renderer(body.model, w, h)
                stimulus = body.object_names()[0]
            self._ln = Learner(body.model, body.params, self.seed(), body.hover,
                               BLOCK_HALF, renderer=renderer, stimulus=stimulus,
                               names=getattr(body, "gaze_names", None), agree=True,
                               supersample=BABBLE_SUPERSAMPLE)
            self._ln.table = body.table
        return self._ln

    def seed(self) -> int:
        """The babbling's random draws: the run seed, so each run develops its own body,
        unless the curriculum pins ``robot.params.smc_seed`` (then every run babbles the same)."""
        pinned = self.r.cur.robot.params.get("smc_seed")
        return int(pinned) if pinned is not None else int(self.r.seed)

    def _smc_stage(self, stage: Stage) -> SaccadeStage | ArmStage:
        from pschema.body.smc import ArmStage, SaccadeStage

        name = _value(stage.babble.map)  # type: ignore[union-attr]
        st = self.stages.get(name)
        if st is None:
            ln = self._learner()
            if name in ("eye", "head"):
                st = SaccadeStage(ln, name)
            else:
                eye = self.stages.get("eye")
                if eye is None:
                    raise ValueError("the arm map needs the eye map: babble 'eye' first")
                st = ArmStage(ln, eye.map, np.array(ln.head_rest))  # type: ignore[union-attr]
            self.stages[name] = st
        if name == "arm":
            joints = stage.constraints.joints
            # the spec's joint groups: those not named stay held (ours: the elbow, bent)
            st.lift(None if joints is None else [_value(j) for j in joints])  # type: ignore[union-attr]
        return st

    # -- one step / the end of a stage -----------------------------------------------------
    def step(self, stage: Stage) -> bool:
        """One babble; True if the map gained a field."""
        if _value(stage.babble.map) == "vision":  # type: ignore[union-attr]
            return self._vision_step(stage)
        events = self._smc_stage(stage).step()
        self._emit(events)
        return any(e.kind == "field" for e in events)

    def finish(self, stage: Stage) -> None:
        """Correct the map on error / link the reaches, and give the body what it learnt."""
        if _value(stage.babble.map) == "vision":  # type: ignore[union-attr]
            return
        self._emit(self._smc_stage(stage).finish())
        develop: Callable[[Any], None] | None = getattr(self.body, "develop", None)
        if develop is not None:
            develop(self.smc())

    def smc(self) -> Any:
        """The maps learnt so far, as an :class:`pschema.body.smc.SMC` (missing ones: the
        body's current ones)."""
        from pschema.body.smc import SMC

        cur: Any = getattr(self.body, "smc", None)
        eye = self.stages.get("eye")
        head = self.stages.get("head")
        arm = self.stages.get("arm")
        return SMC(
            eye.map if eye is not None else cur.eye,  # type: ignore[union-attr]
            head.map if head is not None else cur.head,  # type: ignore[union-attr]
            np.array(self._learner().head_rest),
            list(arm.reaches) if arm is not None and arm.reaches else list(cur.reaches),  # type: ignore[union-attr]
            {"eye_fields": len(eye.map) if eye is not None else len(cur.eye),  # type: ignore[union-attr]
             "head_fields": len(head.map) if head is not None else len(cur.head),  # type: ignore[union-attr]
             "hand_cells": len(arm.seen) if arm is not None else cur.stats.get("hand_cells", 0)},  # type: ignore[union-attr]
        )

    def _emit(self, events: list[MapEvent]) -> None:
        r = self.r
        if not r.recording:
            return
        for e in events:
            r._emit(MAP_TOPIC, ev.MapMsg(step=r.state.step, stage=r.state.stage,
                                         map=e.map, kind=e.kind,  # type: ignore[arg-type]
                                         sensor=list(e.sensor), motor=list(e.motor),
                                         fields=e.fields))

    # -- Adept: vision mapped onto the babbled motor schemas ---------------------------------
    def _vision_step(self, stage: Stage) -> bool:
        r = self.r
        actions = self.body.actions()
        allowed = stage.constraints.actions
        if not self._order or len(self._order) != len(actions):
            # §5.1.1: initial learning "moves through its range of potential joint
            # configurations, moving each joint in 10 degree increments until it has fully
            # explored its reach-space" -- the repertoire's grid order. The order matters:
            # a field is centred where the finger is first seen outside every field (§4.1.2),
            # so the order the configurations are seen in lays the fields out.
            self._order = list(range(len(actions)))
            if r.cur.mechanism.vision_order.value == "babble":
                # switch: appendix A.1 lifts vision while babbling goes on: a random order
                # (its own stream of the run seed, so the caregiver's draws are unchanged)
                perm = np.random.default_rng([r.seed, 0x7669]).permutation(len(actions))
                self._order = [int(i) for i in perm]
            self._mapped = set()
        todo = [i for i in self._order if actions[i] not in self._mapped
                and (allowed is None or actions[i].name in allowed)]
        if not todo:
            return False
        a = actions[todo[0]]
        before = r.perceive(stage)
        r._emit_world(before, "before")
        self.body.execute(a)
        after = r.perceive(stage)
        r.last_after = after
        r._emit_world(after, "after")
        events = map_outcome(r.memory, before, after, a)
        self._mapped.add(a)
        r.state.actions += 1
        r._emit("/agent/action", ev.ActionMsg(
            step=r.state.step, stage=r.state.stage, action=ev.ActionModel(**a.to_json()),
            schema_id=events[0].schema_id if events else None, binding={}, reason="babble",
            schema_kind="other"))
        r._emit_schema_events(events)
        new = any(e.detail.get("mapped") for e in events)
        if new and r.recording and events[0].schema_id is not None:
            s = r.memory.schemas[events[0].schema_id]
            fields = [o for o in s.predicted() if o.type == "visual"]
            r._emit(MAP_TOPIC, ev.MapMsg(
                step=r.state.step, stage=r.state.stage, map="vision", kind="link",
                sensor=[float(v) for o in fields for v in (o.get("field"),) if isinstance(v, int | float)],
                motor=[float(v) for _, v in sorted(a.params)] if hasattr(a, "params") else [],
                fields=sum(1 for x in r.memory.schemas if x.slots and not x.pre and not x.generalised)))
        return new

    def vision_done(self, stage: Stage) -> bool:
        """Every allowed motor schema has been exercised with vision (the map is complete)."""
        allowed = stage.constraints.actions
        return all(a in self._mapped for a in self.body.actions()
                   if allowed is None or a.name in allowed)
