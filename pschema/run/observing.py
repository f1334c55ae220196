"""Seeing others act (issue 26; §3.8, §6.2.5; docs/OBSERVING.md).

The caregiver's visible arm (:mod:`pschema.body.other`) acts on a block; the robot perceives
the scene before and after, and its cameras' frames are kept. The schema memory interprets the
act with its own schemas (§3.8, :func:`pschema.agent.interpret.explain`); the frames are logged
on ``/observe/frame`` tagged with that egocentric schema (its id, action kind, bound objects),
the dataset ``pschema dataset`` writes.

A classifier trained on those tagged frames (:mod:`pschema.vision.classifier`) recognises the act
in contexts where the start and end conditions are not known (§6.2.5: ``felt: false`` — the robot
does not sense what the hand does to the block, only its cameras see it): its output is turned
into the observation the memory could not sense (the interpreted schema's outcome, e.g.
``holding(id, by=other)``), which the memory then interprets with its own schemas. With
``imitate``, the robot sets itself the interpreted act's outcome as its goal.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from pschema.agent import Observation, WorldState
from pschema.agent.interpret import Explanation, egocentric, explain, predict_goal
from pschema.agent.memory import SchemaMemory
from pschema.agent.observation import is_variable
from pschema.curriculum.models import RANDOM_UNUSED, OtherAgent
from pschema.messages import CaregiverMsg, FrameMsg
from pschema.run.caregiver import Act, Caregiver

if TYPE_CHECKING:
    from pschema.run.loop import Runner
    from pschema.vision.classifier import ActClassifier


@dataclass
class SeenAct:
    """One act of the visible arm, as the robot saw it."""

    rule: int
    act: str  # what the caregiver did
    obj: str
    place: str | None
    felt: bool
    before: WorldState  # as sensed (without what the hand did, if not ``felt``)
    after: WorldState
    full_before: WorldState  # everything perceived (the reference an unfelt act is scored by)
    full_after: WorldState
    spec: OtherAgent
    frames: list[tuple[str, str, bytes]] = field(default_factory=list)  # (phase, camera, png)


def unfelt(world: WorldState) -> WorldState:
    """The world without what the other's hand does to a block (``by`` observations)."""
    return WorldState(o for o in world.observations if "by" not in o.properties)


def other_act(care: Caregiver, rule: int, trigger: str, spec: OtherAgent) -> Act | None:
    """Carry out the ``rule``'s next visible-arm act; queue what the robot saw of it."""
    from pschema.body.other import frame_png

    body: Any = care.body
    assert spec.act is not None and spec.object
    k = care.fired[rule]
    act = str(getattr(spec.act[k % len(spec.act)], "value", spec.act[k % len(spec.act)]))
    obj = spec.object[(k // len(spec.act)) % len(spec.object)]
    region = str(getattr(spec.region, "value", spec.region))
    placed = None
    if spec.at is not None:
        placed = care._choose(spec.at, region, obj)
        if placed is not None:
            body.place(obj, placed)
            care.placements += 1
    if obj not in body.present_objects():
        return None
    loc = body.location_of(obj)
    place = placed.name if placed is not None else (loc.name if loc is not None else None)
    if act == "grasp":  # the hand comes to rest on the block first: the grasp's start
        body.other_agent_act("approach", obj)
    frames: list[tuple[str, str, bytes]] = []
    before = body.perceive()
    if spec.frames:
        frames.append(("before", *frame_png(body)))
    to = None
    if act == "move":
        dest = care._choose(RANDOM_UNUSED, region, obj) or care._choose("random", region, obj)
        if dest is None:
            return None
        to = dest.xyz
    body.other_agent_act(act, obj, to)
    after = body.perceive()
    if spec.frames:
        frames.append(("after", *frame_png(body)))
    body.other_agent_act("withdraw", obj)
    felt = spec.felt
    care.observed.append(SeenAct(  # type: ignore[arg-type]
        rule, act, obj, place, felt, before if felt else unfelt(before),
        after if felt else unfelt(after), before, after, spec, frames))
    return Act(rule, trigger, "other_agent", {"act": act, "object": obj, "location": place,
                                              "felt": felt}, placement=placed is not None)


# -- interpretation ----------------------------------------------------------------------------
def action_kind(memory: SchemaMemory, schema_id: int) -> str:
    """A schema's action: its primitive's name; a target action's, that of the schema it was
    generalised from (the generalised touching schema is a reach, Fig. 5.46)."""
    s = memory.get(schema_id)
    seen = set()
    while s.action_name == "target" and s.parent is not None and s.parent not in seen:
        seen.add(s.id)
        s = memory.get(s.parent)
    return s.action_name


def bound_objects(body: Any, exp: Explanation) -> list[str]:
    """Names of the blocks the explanation's variables are bound to."""
    names = {v: k for k, v in getattr(body, "ids", {}).items()}
    return sorted({names[v] for v in dict(exp.instance.binding).values()
                   if isinstance(v, int) and not isinstance(v, bool) and v in names})


def observations_for(memory: SchemaMemory, kind: str, before: WorldState,
                     after: WorldState) -> tuple[list[Observation], list[Observation]]:
    """What a recognised act of kind ``kind`` needed and did that the robot could not sense
    (§6.2.5: its start and end conditions): the non-visual pre- and post-conditions of its own
    schema of that kind bound to the block the other's hand is on (the block seen where the
    hand is seen), marked ``by=other``; ``([], [])`` if it has none that fits."""
    onto = memory.ontology
    hand = next((o for o in after.observations if o.type == "visual"
                 and o.get("id") == "other_hand"), None)
    if hand is None:
        return [], []
    where = {k: v for k, v in hand.props if k in ("x", "y", "field")}
    target = [o.get("id") for o in before.observations if o.type == "visual"
              and not onto.is_self(o) and o.get("id") != "other_hand"
              and where and all(o.get(k) == v for k, v in where.items())]
    if not target or target[0] is None:
        return [], []
    tid = target[0]
    cond = egocentric(before, memory).conditions(onto)
    for s in sorted(memory.schemas, key=lambda s: (not s.generalised, s.id)):
        if not s.slots or action_kind(memory, s.id) != kind:
            continue
        # the unsensed start conditions, their variables bound to the block acted on
        hyp = {Observation(o.type, {k: (tid if is_variable(v) else v)
                                    for k, v in o.props})
               for o in s.pre if o.type != "visual" and not onto.is_self(o)}
        for inst in s.instances(cond | hyp):
            if tid not in dict(inst.binding).values() and not any(
                    o.get("id") == tid for o in inst.post):
                continue
            post = [Observation(o.type, {**dict(o.props), "by": "other"}) for o in inst.post
                    if o.type != "visual" and not onto.is_self(o)]
            if post:
                pre = [Observation(o.type, {**dict(o.props), "by": "other"}) for o in inst.pre
                       if o.type != "visual" and not onto.is_self(o)]
                return pre, post
    return [], []


def _classifier(runner: Runner) -> ActClassifier | None:
    """The run's classifier, (re)trained on the frames tagged so far when there are new ones."""
    from pschema.vision.classifier import train

    clf: ActClassifier | None = getattr(runner, "classifier", None)
    tagged: list[tuple[bytes, str]] = getattr(runner, "tagged_frames", [])
    if tagged and (clf is None or clf.trained_on < len(tagged)) and \
            len({k for _, k in tagged}) >= 2:
        clf = train(tagged, seed=runner.seed)
        runner.classifier = clf  # type: ignore[attr-defined]
    return clf


def interpret_seen(runner: Runner, care: Caregiver, seen: SeenAct) -> None:
    """§3.8: explain the act with one's own schemas (and, §6.2.5, through the classifier);
    log the tagged frames and the interpretation; imitate it if asked."""
    mem = runner.memory
    exps = explain(mem, seen.before, seen.after)
    mem_kind = action_kind(mem, exps[0].schema_id) if exps else None
    ref = exps if seen.felt else explain(mem, seen.full_before, seen.full_after)
    ref_kind = action_kind(mem, ref[0].schema_id) if ref else None
    final, source = exps, ("memory" if exps else "none")
    cls_kind = None
    after_png = next((png for phase, _, png in seen.frames if phase == "after"), None)
    if seen.spec.classify and after_png is not None:
        clf = _classifier(runner)
        if clf is not None:
            cls_kind = clf.predict(after_png)
            pre, post = observations_for(mem, cls_kind, seen.before, seen.after)
            if post:
                got = explain(mem, seen.before.union(pre), seen.after.union(post))
                if got:
                    final, source = got, "classifier"
    top = final[0] if final else None
    kind = action_kind(mem, top.schema_id) if top is not None else None
    if seen.felt and source == "memory" and after_png is not None and kind is not None:
        if not hasattr(runner, "tagged_frames"):
            runner.tagged_frames = []  # type: ignore[attr-defined]
        runner.tagged_frames.append((after_png, kind))  # type: ignore[attr-defined]
    bound = bound_objects(runner.body, top) if top is not None else []
    if runner.recording:
        import base64

        for phase, camera, png in seen.frames:
            runner._emit("/observe/frame", FrameMsg(
                step=runner.state.step, stage=runner.state.stage, camera=camera,
                phase=phase,  # type: ignore[arg-type]
                png=base64.b64encode(png).decode("ascii"), act=seen.act, object=seen.obj,
                place=seen.place, felt=seen.felt,
                schema_id=None if top is None else top.schema_id, action_kind=kind,
                bound_objects=bound, source=source,  # type: ignore[arg-type]
            ))
    detail: dict[str, Any] = {
        "object": seen.obj, "act": seen.act, "place": seen.place, "felt": seen.felt,
        "explanations": [{"schema": e.schema_id, "binding": dict(e.instance.binding)}
                         for e in final[:5]],
        "interpreted_as": kind, "source": source, "bound_objects": bound,
        "memory_only": mem_kind, "classifier": cls_kind, "reference": ref_kind,
        "memory_only_objects": bound_objects(runner.body, exps[0]) if exps else [],
        "reference_objects": bound_objects(runner.body, ref[0]) if ref else [],
        "stage": runner.state.stage,
    }
    if top is not None:
        detail["predicted_chains"] = [list(c) for c in predict_goal(mem, top.schema_id)]
    runner._emit("/caregiver/event", CaregiverMsg(
        step=runner.state.step, stage=runner.state.stage, rule=-1, trigger="observe",
        response="interpretation", detail=detail,
    ))
    runner.observations.append(detail)
    if seen.spec.imitate and top is not None:
        goal = [Observation(o.type, {k: v for k, v in o.props if k != "by"})
                for o in top.instance.post if o.type != "visual" and not mem.ontology.is_self(o)]
        if goal:  # do what it saw done (its outcome), with its own schemas (§3.8)
            care.goal = goal
