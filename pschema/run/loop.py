"""The LCAS stage engine (thesis §2.2): lift constraints, act, saturate — stage after stage.

For each stage the runner applies its constraints (senses, actions, objects, words), lets the
caregiver set the scene, then repeats time steps until the stage's end holds. A time step
begins just before an action and ends when self-motion has stopped (§4.3): perceive, decide
(play: excitation; goal: a plan; observe: interpret another agent), execute on the embodiment,
perceive, learn. The memory carries over from stage to stage.

The runner never prints: it emits the messages of :mod:`pschema.run.events` to a sink (the
MCAP recorder) and reports progress through a callback.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
from pydantic import BaseModel

from pschema.agent import Action, Observation, WorldState
from pschema.agent.controller import Agent, Decision, GoalRun
from pschema.agent.interpret import explain, predict_goal
from pschema.agent.memory import Excitation, MemoryConfig, SchemaEvent, SchemaMemory
from pschema.agent.naming import Answer, Question, word_observation
from pschema.agent.persist import memory_to_json
from pschema.agent.schema import Instance
from pschema.body.protocol import Embodiment
from pschema.curriculum.models import Curriculum, Stage
from pschema.run import events as ev
from pschema.run.babble import Babbler
from pschema.run.caregiver import Act, Caregiver, Person, RecordedSession, StepInfo, make_caregiver

#: senses -> the observation types (and properties) they let through (§2.2 constraints)
SENSE_TYPES = {
    "vision": {"visual", "gone", "stacked"},
    "touch": {"touch", "holding"},
    "audio": {"word"},
}


class Sink(Protocol):
    def write(self, topic: str, msg: BaseModel, sim_time: float) -> None: ...


class NullSink:
    def write(self, topic: str, msg: BaseModel, sim_time: float) -> None:
        return None


@dataclass
class StageResult:
    row: ev.SummaryRow
    steps: int


@dataclass
class RunState:
    """Counters carried through the run (Tables 5.3/5.4 columns are cumulative)."""

    actions: int = 0
    placements: int = 0
    step: int = 0
    rows: list[ev.SummaryRow] = field(default_factory=list)
    stage: str = ""


def memory_config(cur: Curriculum) -> MemoryConfig:
    a = cur.agent
    m = cur.mechanism  # the non-thesis decisions' switches (docs/ALGORITHMS.md)
    return MemoryConfig(
        association_weight=a.association_weight,
        generalisation=a.generalisation,
        drop_preconditions=a.drop_preconditions,
        removal_threshold=a.removal_threshold,
        conditional_parameters=a.conditional_parameters,
        working_memory=a.working_memory,
        self_excites=m.self_excites,
        lift_booleans=m.lift_booleans,
        held_is_body=m.held_is_body,
        activations_per_instance=m.activations.value == "novel_per_instance",
        keep_relations=m.keep_relations,
        acting_words_name_observations=m.words_while_acting.value == "schema_and_observations",
    )


def apply_body_switches(cur: Curriculum, body: Embodiment) -> None:
    """The mechanism switches that live in the body: set on bodies that have them."""
    m = cur.mechanism
    if hasattr(body, "raised_reach"):
        body.raised_reach = m.raised_reach.value
    if hasattr(body, "hand_when_holding"):
        body.hand_when_holding = m.hand_when_holding.value
    if hasattr(body, "spot_survey") and body.spot_survey != m.spot_survey.value:
        body.spot_survey = m.spot_survey.value
        body.resurvey()  # type: ignore[attr-defined]


def schema_kind(body: Embodiment, held_before: str | None, action: Action) -> str:
    """What kind of act a step was, for Fig. 5.30 and caregiver triggers (asked of the body
    directly, so one-off sensations are not used up by an extra perception)."""
    if body.held() is not None and held_before is None:
        return "grasping"
    if action.name == "release":
        return "releasing"
    touching = getattr(body, "touching", None)
    if callable(touching) and touching() is not None:
        return "touching"
    if body.pointed_at() is not None:
        return "pointing"
    return "other"


def _senses_vision(stage: Stage) -> bool:
    senses = stage.constraints.senses
    return senses is None or any(str(getattr(s, "value", s)) == "vision" for s in senses)


class Runner:
    """Runs a curriculum's stages on an embodiment with a schema agent and a caregiver."""

    def __init__(
        self,
        cur: Curriculum,
        body: Embodiment,
        *,
        seed: int,
        memory: SchemaMemory | None = None,
        sink: Sink | None = None,
        progress: Callable[[str, int, int], None] | None = None,
        excitation_log_limit: int = 200,
        record_images: bool = False,
        person: Person | RecordedSession | None = None,
    ) -> None:
        self.cur = cur
        #: who acts on ``interactive`` stages: a terminal, or a session read from a log
        self.person = person
        self.body = body
        self.seed = seed
        self.rng = np.random.default_rng(seed)
        if memory is None:
            memory = SchemaMemory(body.ontology, memory_config(cur))
        self.memory = memory
        planner = cur.agent.planner
        self.agent = Agent(memory, max_depth=planner.max_depth, max_expansions=planner.max_expansions,
                           ties=cur.mechanism.ties.value, tie_seed=seed)
        apply_body_switches(cur, body)
        self.sink = sink or NullSink()
        #: without a recorder no message is even built (so benchmarks measure the real cost)
        self.recording = not isinstance(self.sink, NullSink)
        self.record_images = record_images and hasattr(self.sink, "write_image")
        self.progress = progress
        self.state = RunState()
        self.used_locations: set[str] = set()
        self.working_memory = cur.agent.working_memory
        self.excitation_log_limit = excitation_log_limit
        self.thesis_rows = _thesis_rows(cur)
        self._babbler: Babbler | None = None
        #: a body developed before the run (maps saved with a ``--from-memory`` memory) does
        #: not babble again: its babble stages are skipped
        self._developed_at_start = bool(getattr(body, "developed", False))
        #: called at every stage-step boundary with (stage index, the loop's state): where a
        #: mid-run checkpoint is taken (pschema.run.checkpoint); None: no checkpoints
        self.checkpoint: Callable[[int, dict[str, Any]], None] | None = None

    #: what a checkpoint leaves out: the sinks and hooks of the process that runs it (the
    #: resumed process attaches its own); everything else on the runner is its state
    HOOKS = ("sink", "progress", "person", "checkpoint")

    def __getstate__(self) -> dict[str, Any]:
        return {k: v for k, v in self.__dict__.items() if k not in self.HOOKS}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self.sink, self.progress, self.person, self.checkpoint = NullSink(), None, None, None

    # -- perception ------------------------------------------------------------------------
    def _senses(self, world: WorldState, stage: Stage) -> WorldState:
        senses = stage.constraints.senses
        if senses is None:
            return world
        names = {str(getattr(s, "value", s)) for s in senses}
        allowed = set().union(*(SENSE_TYPES.get(n, set()) for n in names))
        out = []
        for o in world.observations:
            if o.type not in allowed:
                continue
            if "depth" not in names and "reachable" in o.properties:
                o = Observation(o.type, {k: v for k, v in o.props if k != "reachable"})
            out.append(o)
        return WorldState(out)

    def _attend(self, world: WorldState) -> WorldState:
        """§6.2.3 constrained working memory: only the K most novel stimuli are attended."""
        k = self.working_memory
        if k is None:
            return world
        onto = self.memory.ontology
        own = [o for o in world.observations if onto.is_self(o)]
        rest = sorted(
            (o for o in world.observations if not onto.is_self(o)),
            key=lambda o: (self.memory.attention_of(o), o.sort_key()),
        )
        return WorldState(own + rest[:k])

    def perceive(self, stage: Stage, words: Sequence[str] = ()) -> WorldState:
        if hasattr(self.body, "vision"):  # a body that forms visual fields only when seeing
            self.body.vision = _senses_vision(stage)
        world = self._senses(self.body.perceive(), stage)
        allowed_words = stage.constraints.words
        senses = stage.constraints.senses
        hears = senses is None or any(str(getattr(s, "value", s)) == "audio" for s in senses)
        if words and hears:
            ws = [w for w in words if allowed_words is None or w in allowed_words]
            world = world.union(word_observation(w) for w in ws)  # with its lang (§6.2.4)
        return self._attend(world)

    # -- messages --------------------------------------------------------------------------
    def _emit(self, topic: str, msg: BaseModel) -> None:
        self.sink.write(topic, msg, self.body.sim_time)

    def _emit_world(self, world: WorldState, phase: str) -> None:
        if not self.recording:
            return
        self._emit("/world/state", ev.WorldStateMsg(
            step=self.state.step, stage=self.state.stage, phase=phase,  # type: ignore[arg-type]
            sim_time=self.body.sim_time,
            observations=[ev.ObservationModel(**o.to_json()) for o in world.sorted()],
        ))

    def _emit_images(self) -> None:
        """``--record-images``: camera frames and a 3-D scene for Foxglove (docs/FOXGLOVE.md)."""
        from pschema.log.topics import SceneBody

        t = self.body.sim_time
        jpegs = getattr(self.body, "camera_jpegs", None)
        if callable(jpegs):
            for name, data in jpegs().items():
                self.sink.write_image(name, data, t)  # type: ignore[attr-defined]
        bodies = getattr(self.body, "scene_bodies", None)
        if callable(bodies):
            ents = [
                SceneBody(id=i, shape=shape, position=pos,  # type: ignore[arg-type]
                          size=(0.04, 0.04, 0.04) if shape == "cube" else (0.03, 0.03, 0.03))
                for i, shape, pos in bodies()
            ]
            self.sink.write_scene(ents, t)  # type: ignore[attr-defined]

    def _emit_schema_events(self, events: Sequence[SchemaEvent]) -> None:
        if not self.recording:
            return
        for e in events:
            self._emit("/agent/schemas", ev.SchemaEventMsg(
                step=self.state.step, stage=self.state.stage, kind=e.kind,  # type: ignore[arg-type]
                schema_id=e.schema_id, schema=e.detail.get("schema"),
                detail={k: v for k, v in e.detail.items() if k != "schema"},
            ))

    def _emit_acts(self, acts: Sequence[Act]) -> None:
        for a in acts:
            if a.placement:
                self.state.placements += 1
            self._emit("/caregiver/event", ev.CaregiverMsg(
                step=self.state.step, stage=self.state.stage, rule=a.rule, trigger=a.trigger,
                response=a.response, detail=a.detail,
            ))
            if a.answer is not None and a.question is not None:
                self._emit_answer(a.rule, a.question, a.answer)

    # -- questions (§6.2.4, pschema.agent.naming) ------------------------------------------
    def _answerer(self, stage: Stage) -> Callable[[Question], Answer]:
        """How the robot answers a caregiver's question in ``stage``: from its memory, about
        what it perceives now (the object pointed at, or all in view) and the schema it is
        executing (the last one executed). A partial, not a closure: it is checkpointed with
        the caregiver that holds it."""
        return functools.partial(self._answer, stage)

    def _answer(self, stage: Stage, q: Question) -> Answer:
        from pschema.agent import naming

        world = self.perceive(stage)
        present = sorted(world.conditions(self.memory.ontology), key=Observation.sort_key)
        attended = None
        if q.object is not None:
            oid = getattr(self.body, "ids", {}).get(q.object, q.object)
            attended = [o for o in present if o.get("id") == oid]
        inst = getattr(self, "_doing", None)
        return naming.answer(self.memory, q, present, attended,
                             None if inst is None else inst.schema)

    def _emit_answer(self, rule: int, q: Question, a: Answer) -> None:
        from pschema.messages import AnswerMsg, WordScore

        self._emit("/agent/answer", AnswerMsg(
            step=self.state.step, stage=self.state.stage, rule=rule,
            question=q.kind, text=q.text(), lang=q.lang, word=q.word,  # type: ignore[arg-type]
            object=q.object, answer=a.word, answer_lang=a.lang, score=a.score,
            threshold=q.threshold, candidates=[WordScore(word=w, score=v) for w, v in a.candidates],
            referents=list(a.referents),
        ))

    def _emit_excitation(self, ex: Excitation | None, world: WorldState) -> None:
        if ex is None or not self.recording:
            return
        cands = ex.candidates if len(ex) <= self.excitation_log_limit else ex.top(
            self.excitation_log_limit)
        words = sorted(str(o.get("word")) for o in world.observations if o.type == "word")
        sel = None
        models = []
        for c in cands:
            contrib = None
            if ex.selected is not None and c.schema_id == ex.selected.schema_id and \
                    c.binding == ex.selected.binding:
                contrib = {str(o): v for o, v in self.memory.breakdown(c, world).by_world.items()}
            m = ev.CandidateModel(schema_id=c.schema_id, binding=dict(c.binding),
                                  excitation=c.excitation, raw=c.raw, distance=c.distance,
                                  contributions=contrib)
            models.append(m)
            if contrib is not None:
                sel = m
        self._emit("/agent/excitation", ev.ExcitationMsg(
            step=self.state.step, stage=self.state.stage, candidates=models, selected=sel,
            words=words,
        ))

    # -- one step --------------------------------------------------------------------------
    def _execute(self, steps: Sequence[Action], care: Caregiver) -> None:
        for a in steps:
            self.body.execute(a, during=care.during)

    def _play_step(self, stage: Stage, care: Caregiver, words: list[str]) -> tuple[StepInfo, bool]:
        actions = set(stage.constraints.actions) if stage.constraints.actions is not None else None
        before = self.perceive(stage, words)
        self._emit_world(before, "before")
        decision = self.agent.decide(before, self.body.actions(), actions)
        self._emit_excitation(decision.excitation, before)
        inst, prims = self._resolve(decision, before, actions)
        if not prims:
            return StepInfo(self._stage_step, excitation=0.0), False
        return self._act_and_learn(stage, care, before, decision, inst, prims)

    def _resolve(
        self, decision: Decision, before: WorldState, actions: set[str] | None
    ) -> tuple[Instance | None, list[Action]]:
        if decision.instance is None:
            return None, [decision.primitive] if decision.primitive is not None else []
        tried: list[Instance] = [decision.instance]
        res = self.agent.resolve(decision.instance, before)
        if res.ok:
            # a schema at chain distance > 1 is not acted out of context: the first schema of
            # the chain to its pre-conditions is what runs (and is learnt about, §3.3)
            executed = res.executed or decision.instance
            if executed is not decision.instance:
                decision.reason = "chain"
                decision.instance = executed
            return executed, [s.action for s in res.steps]  # type: ignore[misc]
        # The most excited target cannot be resolved: fall back on the next candidates.
        ex = decision.excitation
        for c in (ex.top(20) if ex is not None else []):
            if c.distance != 1 or c.excitation <= 0:
                continue
            inst = self.memory.instance_of(c)
            if any(inst.key == t.key for t in tried):
                continue
            tried.append(inst)
            res = self.agent.resolve(inst, before)
            if res.ok:
                decision.instance = res.executed or inst
                return decision.instance, [s.action for s in res.steps]  # type: ignore[misc]
        for a in self.body.actions():
            if actions is None or a.name in actions:
                return None, [a]
        return None, []

    def _act_and_learn(
        self,
        stage: Stage,
        care: Caregiver,
        before: WorldState,
        decision: Decision,
        inst: Instance | None,
        prims: list[Action],
        reason: str | None = None,
    ) -> tuple[StepInfo, bool]:
        held_before = self.body.held()
        self._doing = inst  # what the robot is doing, if it is asked (§6.2.4)
        self._execute(prims, care)
        info = StepInfo(
            self._stage_step,
            action_kind=prims[-1].name,
            schema_kind=schema_kind(self.body, held_before, prims[-1]),
            excitation=decision.excitation.selected.excitation
            if decision.excitation is not None and decision.excitation.selected is not None
            else None,
        )
        acts = care.post_motion(info)
        after = self.perceive(stage, care.take_words_now())
        self.last_after = after
        self._emit_world(after, "after")
        if self.record_images:
            self._emit_images()
        events = self.memory.learn(before, after, inst, prims[-1])
        created = any(e.kind in ("created", "generalised") for e in events)
        info.new_schema = created
        info.schema_id = inst.schema.id if inst is not None else (
            events[0].schema_id if events else None)
        info.reason = reason or decision.reason
        self._emit("/agent/action", ev.ActionMsg(
            step=self.state.step, stage=self.state.stage,
            action=ev.ActionModel(**prims[-1].to_json()),
            schema_id=None if inst is None else inst.schema.id,
            binding={} if inst is None else dict(inst.binding),
            reason=reason or decision.reason, schema_kind=info.schema_kind,
        ))
        # counted when recorded: an interrupt mid-step leaves count and log agreeing
        self.state.actions += len(prims)
        self._emit_acts(acts)
        self._emit_schema_events(events)
        return info, created

    def _goal_step(
        self, stage: Stage, care: Caregiver, run: GoalRun, words: list[str]
    ) -> tuple[StepInfo, bool, bool]:
        """One goal-mode step; returns (info, created, finished)."""
        before = self.perceive(stage, words)
        self._emit_world(before, "before")
        inst = run.next_step(before)
        for entry in run.log[len(getattr(self, "_goal_logged", [])):]:
            self._emit("/agent/plan", ev.PlanMsg(
                step=self.state.step, stage=self.state.stage,
                event=entry["event"], goal=[ev.ObservationModel(**g.to_json()) for g in run.goal],
                plan=entry["plan"],
            ))
        self._goal_logged = list(run.log)
        if inst is None:
            self._finish_goal(run, before)
            return StepInfo(self._stage_step), False, True
        res = self.agent.resolve(inst, before)
        if not res.ok:
            run.plan = None
            run.replans += 1
            return StepInfo(self._stage_step), False, run.replans > run.max_replans
        decision = Decision(inst, None, None, "goal")
        info, created = self._act_and_learn(
            stage, care, before, decision, inst, [s.action for s in res.steps], "goal"  # type: ignore[misc]
        )
        run.advance(inst)
        if run.achieved(self.last_after):
            # achieved by this step's action: say so now rather than spend a step noticing it
            self._finish_goal(run, self.last_after)
            return info, created, True
        return info, created, False

    def _finish_goal(self, run: GoalRun, world: WorldState) -> None:
        ok = run.finish(world)
        self._emit("/agent/plan", ev.PlanMsg(
            step=self.state.step, stage=self.state.stage,
            event="achieved" if ok else "failed",
            goal=[ev.ObservationModel(**g.to_json()) for g in run.goal],
            plan=run.plan.to_json() if run.plan is not None else {},
        ))

    def _observe_step(self, stage: Stage, words: list[str]) -> StepInfo:
        """An observe-mode step: the robot does not act; it perceives the scene the caregiver
        set (and the words it said) and counts word/observation co-occurrences (Exp. 10-11,
        where the thesis feeds stimuli to the memory by hand)."""
        world = self.perceive(stage, words)
        self._emit_world(world, "before")
        self._emit_schema_events(self.memory.hear(world))
        return StepInfo(self._stage_step)

    # -- sensorimotor development (mode: babble, pschema.run.babble) ------------------------
    @property
    def babbler(self) -> Babbler:
        if self._babbler is None:
            self._babbler = Babbler(self)
        return self._babbler

    def _babble_step(self, stage: Stage) -> StepInfo:
        """One babble: ``new_schema`` here means the map gained a field."""
        info = StepInfo(self._stage_step)
        info.new_schema = self.babbler.step(stage)
        return info

    def developed_body(self) -> dict[str, Any] | None:
        """The body's learnt sensorimotor maps as JSON, to save with the memory: those learnt
        in this run's babble stages, or those it was developed with; None if neither."""
        if self._babbler is not None and self._babbler.stages:
            return self._babbler.smc().to_json()  # type: ignore[no-any-return]
        if self._developed_at_start:
            smc = getattr(self.body, "smc", None)
            return smc.to_json() if smc is not None else None
        return None

    def _babble_ended(self, stage: Stage) -> str:
        end = stage.end
        if end.all_actions_tried and self.babbler.vision_done(stage):
            return "all_actions_tried"
        growth = end.saturation.map_growth if end.saturation is not None else None
        if growth is not None and len(self._map_growth) >= growth.window \
                and sum(self._map_growth[-growth.window:]) < growth.fields_below:
            return "saturation"
        return ""

    def _observe(self, care: Caregiver) -> None:
        """§3.8: explain what the other agent did with one's own schemas; predict its goal."""
        while care.observed:
            item = care.observed.pop(0)
            if not isinstance(item, tuple):  # the visible arm's act (pschema.run.observing)
                from pschema.run.observing import interpret_seen

                interpret_seen(self, care, item)
                continue
            before, after, obj = item
            exps = explain(self.memory, before, after)
            detail: dict[str, Any] = {"object": obj, "explanations": [
                {"schema": e.schema_id, "binding": dict(e.instance.binding)} for e in exps[:5]
            ]}
            if exps:
                detail["predicted_chains"] = [list(c) for c in predict_goal(
                    self.memory, exps[0].schema_id)]
            self._emit("/caregiver/event", ev.CaregiverMsg(
                step=self.state.step, stage=self.state.stage, rule=-1, trigger="observe",
                response="interpretation", detail=detail,
            ))
            self.observations.append(detail)

    # -- stages ----------------------------------------------------------------------------
    def run(self, resumed: tuple[int, dict[str, Any]] | None = None) -> list[ev.SummaryRow]:
        """Run every stage; ``resumed``: (stage index, loop state) of a checkpoint to go on
        from, on a runner restored from it (pschema.run.checkpoint)."""
        if resumed is None:
            self.observations: list[dict[str, Any]] = []
        start = 0 if resumed is None else resumed[0]
        for i, stage in enumerate(self.cur.stages):
            if i < start:
                continue
            if resumed is not None and i == start:  # from a checkpoint: the stage is under way
                self._stage_loop(i, **resumed[1])
            else:
                self.run_stage(i, stage)
        return self.state.rows

    def run_stage(self, index: int, stage: Stage) -> ev.SummaryRow:
        stage = self._as_taught(stage)
        st = self.state
        st.stage = stage.name
        self._stage_step = 0
        self._goal_logged = []
        self._emit("/curriculum/stage", ev.StageMsg(step=st.step, stage=stage.name,
                                                    event="start", index=index))
        # Each stage starts from a clear table; its caregiver rules introduce the objects.
        for name in self.body.present_objects():
            self.body.remove(name)
        care = self._caregiver(stage)
        care.answerer = self._answerer(stage)
        self._emit_acts(care.stage_start())
        self._observe(care)
        end = stage.end
        quiet_steps = 0
        created_in_stage = 0
        gens_before = {s.id for s in self.memory.generalised()}
        max_exc: list[float] = []
        reason = "max_steps"
        goals = [list(g) for g in stage.goals]
        goal_run: GoalRun | None = None
        mode = str(getattr(stage.mode, "value", stage.mode))
        self._map_growth: list[bool] = []
        #: per stage step: a schema created or generalised; the selected excitation (§2.2)
        self._learnt: list[bool] = []
        self._step_excitation: list[float | None] = []
        if mode == "babble" and self._developed_at_start:
            return self._end_stage(index, stage, "developed")
        return self._stage_loop(
            index, stage=stage, care=care, end=end, quiet_steps=quiet_steps,
            created_in_stage=created_in_stage, gens_before=gens_before, max_exc=max_exc,
            reason=reason, goals=goals, goal_run=goal_run, mode=mode)

    def _stage_loop(
        self, index: int, *, stage: Stage, care: Caregiver, end: Any, quiet_steps: int,
        created_in_stage: int, gens_before: set[int], max_exc: list[float], reason: str,
        goals: list, goal_run: GoalRun | None, mode: str,
    ) -> ev.SummaryRow:
        """The stage's time steps. Its keyword arguments are the state the loop carries from
        step to step (with the runner's own): what a checkpoint saves at a step boundary."""
        st = self.state
        while self._stage_step < end.max_steps:
            if care.stop_stage():  # a person ended the stage ('next', docs/LIVE.md)
                reason = "caregiver"
                break
            words = care.take_words_next()
            if goal_run is None:
                spec = care.goal if care.goal is not None else None
                if spec is None and mode == "goal" and goals:
                    g = goals.pop(0)
                    spec = [Observation(o.type, dict(o.props)) for o in g]
                if spec is not None:
                    care.goal = None
                    goal_run = GoalRun(self.agent, tuple(spec))
            st.step += 1
            self._stage_step += 1
            if mode == "babble":
                info, created = self._babble_step(stage), False
            elif mode == "observe":
                info, created = self._observe_step(stage, words), False
            elif goal_run is not None:
                info, created, finished = self._goal_step(stage, care, goal_run, words)
                if finished:
                    goal_run = None
            else:
                info, created = self._play_step(stage, care, words)
            if mode == "babble":
                self._map_growth.append(info.new_schema)
            self._learnt.append(bool(created))
            self._step_excitation.append(info.excitation)
            n_created = 0
            if created:
                quiet_steps = 0
                n_created = 1
            else:
                quiet_steps += 1
            created_in_stage += n_created
            if info.excitation is not None:
                max_exc.append(info.excitation)
            self._emit_acts(care.between(info))
            self._observe(care)
            if self.progress is not None:
                self.progress(stage.name, self._stage_step, end.max_steps)
            reason = self._ended(stage, care, quiet_steps, created_in_stage, gens_before,
                                 max_exc, goal_run, goals, mode)
            if reason:
                break
            if self.checkpoint is not None:  # a stage-step boundary: resumable from here
                self.checkpoint(index, {k: v for k, v in locals().items() if k in LOOP_STATE})
        else:
            reason = "max_steps"
        if mode == "babble":
            self.babbler.finish(stage)
        return self._end_stage(index, stage, reason)

    def _as_taught(self, stage: Stage) -> Stage:
        """A stage's ``words`` are the script's; a robot caregiver says its own words, and
        each is audible where the scripted word it stands for would have been."""
        if self.cur.teacher_of(stage) is None or stage.constraints.words is None:
            return stage
        return stage.model_copy(update={
            "constraints": stage.constraints.model_copy(update={"words": None})})

    def _caregiver(self, stage: Stage) -> Caregiver:
        """The stage's caregiver: scripted (or a person), or a developed robot carrying out
        the same rules (``caregiver: {robot: memory.json}``, pschema.run.robot_caregiver)."""
        teacher = self.cur.teacher_of(stage)
        if teacher is None:
            return make_caregiver(self.body, stage, self.rng, self.used_locations, self.person,
                                  self.cur.robot.objects)
        from pschema.run.robot_caregiver import RobotCaregiver

        if not hasattr(self, "_teacher_rng"):  # its mis-namings: a stream of their own
            self._teacher_rng = np.random.default_rng([self.seed, 25])
        return RobotCaregiver(self.body, stage, self.rng, self.used_locations, teacher,
                              self._teacher_rng)

    def _end_stage(self, index: int, stage: Stage, reason: str) -> ev.SummaryRow:
        st = self.state
        if self.working_memory is not None:
            self.working_memory += self.cur.agent.working_memory_growth
        counts = self.memory.counts()
        row = ev.SummaryRow(
            stage=stage.name, schemas=counts["schemas"], generalised=counts["generalised"],
            actions=st.actions, placements=st.placements, steps=self._stage_step,
            end_reason=reason or "max_steps", thesis=self.thesis_rows.get(stage.name),
        )
        st.rows.append(row)
        if self.recording:
            self._emit("/agent/schemas", ev.SchemaEventMsg(
                step=st.step, stage=stage.name, kind="snapshot",
                memory=memory_to_json(self.memory)))
        self._emit("/curriculum/stage", ev.StageMsg(step=st.step, stage=stage.name, event="end",
                                                    index=index, summary=row))
        return row

    def _lcas_saturated(self, window: int, below_running: bool) -> bool:
        return lcas_saturated(self._learnt, self._step_excitation, window, below_running)

    def _ended(
        self, stage: Stage, care: Caregiver, quiet: int, created: int, gens_before: set[int],
        max_exc: list[float], goal_run: GoalRun | None, goals: list, mode: str,
    ) -> str:
        end = stage.end
        if end.caregiver_exhausted and care.exhausted:
            return "caregiver_exhausted"
        if mode == "babble":
            return self._babble_ended(stage)
        if end.all_actions_tried:
            allowed = stage.constraints.actions
            tried = self.memory.tried_actions
            if all(a in tried for a in self.body.actions() if allowed is None or a.name in allowed):
                return "all_actions_tried"
        sat = end.saturation
        if sat is not None:
            if sat.window is not None and self._lcas_saturated(sat.window,
                                                              sat.excitation_below_running):
                return "saturation"
            if sat.no_new_schema_for is not None and quiet >= sat.no_new_schema_for:
                return "saturation"
            pl = sat.excitation_plateau
            if pl is not None and len(max_exc) >= pl.window:
                w = max_exc[-pl.window:]
                if max(w) - min(w) <= pl.tolerance:
                    return "excitation_plateau"
        cond = end.condition
        if cond is not None:
            kind, spec = cond.kind, cond.spec
            if kind == "generalised_schema":
                new = [s for s in self.memory.generalised() if s.id not in gens_before
                       and s.action_name == spec.action]
                if len(new) >= spec.count:
                    return "condition"
            elif kind == "holding":
                if self.body.held() == spec:
                    return "condition"
            elif kind == "schemas_created" and created >= spec:
                return "condition"
            elif kind == "observed":
                last = getattr(self, "last_after", None)
                for o in (last.observations if last is not None else ()):
                    if o.type == spec.type and all(o.get(k) == v for k, v in spec.props.items()):
                        return "condition"
        if mode == "goal" and goal_run is None and not goals and care.goal is None:
            return "goals_done"
        return ""


def lcas_saturated(learnt: Sequence[bool], excitation: Sequence[float | None], window: int,
                   below_running: bool = False) -> bool:
    """§2.2 LCAS saturation: for the last ``window`` steps nothing was learnt (no schema created
    or generalised), and, with ``below_running``, each of those steps' selected excitation was
    below the running mean of the stage's excitations before it (the robot habituated)."""
    if len(learnt) < window or any(learnt[-window:]):
        return False
    if not below_running:
        return True
    start = len(excitation) - window
    for i in range(start, len(excitation)):
        past = [e for e in excitation[:i] if e is not None]
        e = excitation[i]
        if not past or e is None or e >= sum(past) / len(past):
            return False
    return True


def _thesis_rows(cur: Curriculum) -> dict[str, dict[str, int]]:
    out: dict[str, dict[str, int]] = {}
    table = None
    if cur.thesis is not None:
        table = str(getattr(cur.thesis.table, "value", cur.thesis.table))
    for s in cur.stages:
        if s.thesis_row is not None:
            out[s.name] = {k: v for k, v in s.thesis_row.model_dump().items() if v is not None}
        elif table is not None:
            from pschema.curriculum.thesis import thesis_row

            row = thesis_row(table, s.name)
            if row:
                out[s.name] = {k: v for k, v in row.items() if isinstance(v, int)
                               and k in ("schemas", "generalised", "actions", "placements")}
    return out


#: the loop state a checkpoint saves: every keyword argument of Runner._stage_loop
LOOP_STATE = Runner._stage_loop.__code__.co_varnames[
    Runner._stage_loop.__code__.co_argcount:
    Runner._stage_loop.__code__.co_argcount + Runner._stage_loop.__code__.co_kwonlyargcount]
