"""Checks of a curriculum against the scene it names, before anything runs.

The curriculum loader checks a file's shape and its internal references; what only the scene
knows (its parameters, the colours of its blocks, its placement locations, the actions that
can be generalised) is checked here by building the scene once with ``state`` perception (no
rendering) and asking it. :func:`scene_problems` yields ``(path, message)`` pairs that the
loader turns into ``file:line:col: path: message`` errors (docs/CURRICULUM.md).
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

from pschema.curriculum.models import (
    RANDOM,
    RANDOM_PLACE,
    RANDOM_UNUSED,
    RANDOM_USED,
    Curriculum,
    Weighted,
)
from pschema.errors import CurriculumError, PschemaError, suggest

Problem = tuple[tuple[str | int, ...], str]


@dataclass(frozen=True)
class SceneFacts:
    """What a built scene offers: object colours, locations, actions."""

    objects: tuple[str, ...]
    locations: tuple[str, ...]  # every placement location, reachable then unreachable
    actions: tuple[str, ...]  # primitive action names
    generalisable: tuple[str, ...]  # action names a generalised schema can have
    ontology: str  # the scene's ontology as JSON (what a memory learnt there carries)


@lru_cache(maxsize=16)
def _facts(scene: str, params_json: str) -> SceneFacts | str:
    """Build the scene (state perception) once per parameter set; a string is the reason
    it cannot be built."""
    from pschema.body.registry import make_embodiment

    try:
        body = make_embodiment(scene, json.loads(params_json), "state", 0)
    except CurriculumError:
        raise  # the robot's own spec is broken: its robot.yaml file:line:col, not the curriculum's
    except PschemaError as exc:
        return str(exc)
    except (RuntimeError, ValueError) as exc:
        return f"{type(exc).__name__}: {exc}"
    try:
        actions = body.actions()
        names = tuple(dict.fromkeys(a.name for a in actions))
        # §3.6 Alg. 3: an action with parameters generalises into a target action
        gen = tuple(dict.fromkeys(
            "target" if a.has_params else a.name for a in actions))
        locs = tuple(loc.name for loc in body.locations("any"))
        objects = tuple(body.object_names())
        ontology = json.dumps(body.ontology.to_json(), sort_keys=True)
    finally:
        close = getattr(body, "close", None)
        if callable(close):
            close()
    return SceneFacts(objects, locs, names, gen, ontology)


def facts(scene: str, params: dict[str, Any]) -> SceneFacts | str:
    return _facts(scene, json.dumps(params, sort_keys=True, default=str))


def scene_ontology(scene: str, params: dict[str, Any]) -> dict[str, Any] | None:
    """The ontology a memory learnt in ``scene`` has (None if the scene cannot be built)."""
    f = facts(scene, params)
    return None if isinstance(f, str) else dict(json.loads(f.ontology))


def scene_of_ontology(ontology: dict[str, Any]) -> str | None:
    """Which scene (with default parameters) has this ontology."""
    from pschema.body.registry import SCENES

    for name in sorted(SCENES):
        if scene_ontology(name, {}) == ontology:
            return name
    return None


def _param_problems(scene: str, params: dict[str, Any]) -> Iterator[Problem]:
    from pschema.body.params import resolve
    from pschema.body.registry import SCENES

    if scene not in SCENES:
        return
    defaults = SCENES[scene][1]
    for key, value in params.items():
        try:
            resolve(scene, defaults, {key: value})
        except PschemaError as exc:
            yield ("robot", "params", key), str(exc)
    colours = params.get("objects")
    if isinstance(colours, list):
        from pschema.body.scene import BLOCK_COLOURS

        for i, c in enumerate(colours):
            if c not in BLOCK_COLOURS:
                yield (("robot", "params", "objects", i),
                       f"no {c!r} block in the scenes{suggest(str(c), BLOCK_COLOURS)} "
                       "(see docs/BODY.md, Colours)")


def scene_problems(cur: Curriculum) -> Iterator[Problem]:
    """Everything in ``cur`` the scene refuses, in file order as far as possible."""
    robot = cur.robot
    params = dict(robot.params)
    bad = list(_param_problems(robot.scene, params))
    if bad:
        yield from bad
        return
    got = facts(robot.scene, params)
    if isinstance(got, str):
        # point at the parameter that makes the scene impossible when one alone does
        culprits = [k for k in params if isinstance(facts(robot.scene, {k: params[k]}), str)]
        where = ("robot", "params", culprits[0]) if len(culprits) == 1 else ("robot", "params")
        yield where, (
            f"the {robot.scene} scene cannot be built with these parameters: {got}; "
            "change robot.params (the defaults are in docs/BODY.md)")
        return
    yield from _stage_problems(cur, got)


def _is_gaze_robot(scene: str) -> bool:
    from pschema.body.spec import spec_of

    try:
        spec = spec_of(scene)
    except PschemaError:
        return False
    return spec.perception is not None and spec.perception.gaze is not None


def _stage_problems(cur: Curriculum, facts: SceneFacts) -> Iterator[Problem]:
    robot = cur.robot
    for i, obj in enumerate(robot.objects):
        if obj not in facts.objects:
            yield ("robot", "objects", i), (
                f"object {obj!r} is not in the {robot.scene} scene (its blocks: "
                f"{', '.join(facts.objects)}); add it to robot.params.objects "
                "(see docs/BODY.md, Colours)")
    #: the sensorimotor maps each robot develops in babble stages (pschema.run.babble)
    maps = {"icub": ("eye", "head", "arm"), "adept": ("vision",)}.get(robot.scene, ())
    if not maps and _is_gaze_robot(robot.scene):  # any robot with perception.gaze (its spec)
        maps = ("eye", "head", "arm")
    babbled: set[str] = set()
    for si, stage in enumerate(cur.stages):
        sp: tuple[str | int, ...] = ("stages", si)
        if stage.babble is not None:
            name = str(getattr(stage.babble.map, "value", stage.babble.map))
            if name not in maps:
                yield (*sp, "babble", "map"), (
                    f"the {robot.scene} has no {name!r} map to babble; its maps: "
                    f"{', '.join(maps) or 'none'} (docs/CURRICULUM.md, Sensorimotor stages)")
            elif name == "arm" and "eye" not in babbled:
                yield (*sp, "babble", "map"), (
                    "the arm map is learnt through the eye map: babble 'eye' in an earlier stage")
            babbled.add(name)
        allowed = stage.constraints.actions
        known = tuple(dict.fromkeys((*facts.actions, *facts.generalisable)))
        for ai, name in enumerate(allowed or ()):
            if name not in known:  # a primitive, or 'target' (generalised target actions)
                yield (*sp, "constraints", "actions", ai), (
                    f"unknown action {name!r} for the {robot.scene} scene"
                    f"{suggest(name, known)}")
        for ri, rule in enumerate(stage.caregiver):
            rp = (*sp, "caregiver", ri)
            kind = rule.when.after_action.kind if rule.when.after_action else None
            if kind is not None and kind not in facts.actions:
                yield (*rp, "when", "after_action", "kind"), (
                    f"unknown action {kind!r} for the {robot.scene} scene"
                    f"{suggest(kind, facts.actions)}")
            for key in ("place", "move", "interfere", "fetch"):
                spec = getattr(rule.do, key)
                if spec is None:
                    continue
                field = "to" if key == "fetch" else "at"
                yield from _location_problems(
                    getattr(spec, field), (*rp, "do", key, field), facts, robot.scene)
        yield from _goal_problems(stage.goals, (*sp, "goals"), robot.objects)
        cond = stage.end.condition
        if cond is not None and cond.generalised_schema is not None:
            name = cond.generalised_schema.action
            path = (*sp, "end", "condition", "generalised_schema", "action")
            if name not in facts.generalisable:
                hint = (f" ({name!r} has parameters, so its generalised schemas have "
                        "action 'target')"
                        if "target" in facts.generalisable and name in facts.actions else "")
                yield path, (
                    f"no generalised schema of the {robot.scene} scene has action {name!r}"
                    f"{hint}; one of: {', '.join(facts.generalisable)}")
            elif allowed is not None:
                usable = [a for a in allowed if a == name or (
                    name == "target" and a in facts.actions and a not in facts.generalisable)]
                # 'grasp' generalises only from grasping, 'target' from an action with
                # parameters (or from target actions themselves)
                if not usable:
                    yield path, (
                        f"action {name!r} cannot be generalised in this stage: none of its "
                        f"constraints.actions ({', '.join(allowed)}) produces it")


def _goal_problems(goals: Any, path: tuple[str | int, ...], objects: Any) -> Iterator[Problem]:
    """A goal about a block the run does not have can never be achieved (§3.6 target states):
    block ids (``id``, ``top``, ``bottom``: 1 blue, 2 red, ... docs/BODY.md) and colours."""
    from pschema.body.scene import BLOCK_COLOURS

    present = ", ".join(objects)
    for gi, goal in enumerate(goals):
        for oi, obs in enumerate(goal):
            for key, value in dict(obs.props).items():
                colour = None
                if key in ("id", "top", "bottom") and isinstance(value, int) and \
                        not isinstance(value, bool) and 1 <= value <= len(BLOCK_COLOURS):
                    colour = BLOCK_COLOURS[value - 1]
                    what = f"id {value} is the {colour} block"
                elif key == "colour" and value in BLOCK_COLOURS:
                    colour, what = str(value), f"colour {value!r} is a block"
                if colour is not None and colour not in objects:
                    yield (*path, gi, oi, "props", key), (
                        f"{what}, which is not in this run (robot.objects: {present}): the "
                        "goal can never be achieved")


def _location_problems(
    at: Any, path: tuple[str | int, ...], facts: SceneFacts, scene: str
) -> Iterator[Problem]:
    if isinstance(at, Weighted):
        for name in at.weighted:
            if name not in facts.locations:
                yield (*path, "weighted", name), _unknown_location(name, facts, scene)
    elif isinstance(at, str) and at not in (RANDOM, RANDOM_UNUSED, RANDOM_USED, RANDOM_PLACE) and \
            at not in facts.locations:
        yield path, _unknown_location(at, facts, scene)


def _unknown_location(name: str, facts: SceneFacts, scene: str) -> str:
    near = [n for n in facts.locations if n.startswith("near-")]
    far = [n for n in facts.locations if n.startswith("far-")]
    span = []
    if near:
        span.append(f"near-1..near-{len(near)}")
    if far:
        span.append(f"far-1..far-{len(far)}")
    known = " and ".join(span) or ", ".join(facts.locations)
    return (f"unknown location {name!r} in the {scene} scene (it has {known}, "
            f"'{RANDOM}', '{RANDOM_UNUSED}' and '{RANDOM_USED}')")


# --------------------------------------------------------------------------- pschema scene check


@dataclass
class RobotReport:
    """What ``pschema scene check`` found out about a robot (docs/ROBOTS.md)."""

    scene: str
    folder: str
    spec: str
    implementation: str  # "spec" or the hook's "module:Class"
    actions: list[str]
    perception: str  # "N visual fields" / "N gaze cells"
    reachable: list[str]
    unreachable: list[str]
    images: list[str]
    warnings: list[str]
    notes: list[str]  # worth knowing, not wrong
    #: a robot from a model package: its licence, source and what the spec adds to it
    license: str = ""
    source: str = ""
    model: str = ""
    added: list[str] = field(default_factory=list)


def check_robot(scene: str, out: Any, render: bool = True) -> RobotReport:
    """Validate ``scene``'s spec, compile its MJCF, survey it and render each camera to PNG.

    Raises:
        CurriculumError: the spec is invalid (``file:line:col``); MJCFError: the MJCF is.
    """
    from pathlib import Path

    from pschema.body.registry import factory_of, make_embodiment
    from pschema.body.spec import find_scene, spec_of

    where = find_scene(scene)
    spec = spec_of(scene)
    body: Any = make_embodiment(scene, {}, "state", 0, lenient=True)
    warnings: list[str] = list(getattr(body, "problems", []))
    try:
        actions = [str(a) for a in body.actions()]
        near = body.locations("reachable")
        far = body.locations("unreachable")
        fields = getattr(body, "survey_fields", None)
        smc = getattr(body, "smc", None)
        if fields is not None:
            perception = f"{len(fields.ids)} visual fields (radius {fields.radius:g} px)"
        elif smc is not None:
            perception = f"{len(smc.reaches)} gaze cells (reach fields learnt by babbling)"
        else:
            perception = "-"
        if not near:
            warnings.append("no reachable placement spot: the hand touches no block seen in a field")
        notes = [] if far else [
            "no unreachable placement spot (a pointing plane, actions.pointing, gives some): "
            "stages with region: unreachable cannot run"]
        warnings += _unreachable_spots(body, near)
        in_view = getattr(body, "rest_in_view", None)
        if fields is not None and callable(in_view) and in_view():
            warnings.append(f"the rest pose (body.rest_deg) puts the {body.effector_id} in the "
                            "camera's view: it is seen between actions; fold it out of view "
                            "(§4.1.2)")
        images: list[str] = []
        if render:
            images, more = _render(body, near, far, Path(out), where.name)
            warnings += more
    finally:
        body.close()
    return RobotReport(
        scene=where.name, folder=str(where.folder), spec=str(where.spec_file),
        implementation=spec.hook or f"spec ({factory_of(spec).split(':')[0]})", actions=actions,
        perception=perception, reachable=[_loc(x) for x in near],
        unreachable=[_loc(x) for x in far], images=images, warnings=warnings, notes=notes,
        license=spec.license, source=spec.source,
        model=(f"{spec.model.package}: {spec.model.resource}" if spec.model is not None else ""),
        added=[f"{a.file} on {a.to}: {a.why}" for a in (spec.model.add if spec.model else [])])


def _loc(loc: Any) -> str:
    x, y, _ = loc.xyz
    return f"{loc.name} ({x:.3f}, {y:.3f}) seen as {loc.label}"


def _unreachable_spots(body: Any, near: list[Any]) -> list[str]:
    """A reachable spot where no action makes the hand touch a block placed there."""
    out: list[str] = []
    probe = body.object_names()[0]
    touching = getattr(body, "touching", None)
    if not callable(touching):
        return out
    for loc in near:
        body.reset(0)
        if body.place_problem(probe, loc) is not None:
            out.append(f"spot {loc.name}: {body.place_problem(probe, loc)}")
            continue
        body.place(probe, loc)
        for a in body.actions():
            body.execute(a)
            if touching() == probe:
                break
        else:
            x, y, _ = loc.xyz
            out.append(f"spot {loc.name} ({x:.3f}, {y:.3f}) is marked reachable but no action "
                       "makes the hand touch a block there")
    body.reset(0)
    return out


def _render(body: Any, near: list[Any], far: list[Any], out: Any, name: str) -> tuple[list[str], list[str]]:
    """Every camera rendered, with blocks on the first spots and the arm on its first action."""
    import cv2

    from pschema.body.camera import find_blobs

    warnings: list[str] = []
    out.mkdir(parents=True, exist_ok=True)
    body.reset(0)
    spots = [*near[:1], *near[len(near) // 2: len(near) // 2 + 1], *far[:1]]
    for obj, loc in zip(body.object_names(), spots, strict=False):
        if body.place_problem(obj, loc) is None:
            body.place(obj, loc)
    acts = body.actions()
    if acts:
        body.execute(acts[0])
    images = []
    cams = {c.name: c for c in body.cameras()}
    for cam, img in body.camera_images().items():
        path = out / f"{name}_{cam}.png"
        drawn = annotate(img, cams[cam], body, near, far) if cam in cams else img
        cv2.imwrite(str(path), drawn[:, :, ::-1])
        images.append(str(path))
        blob = getattr(body, "blob", None)
        if blob is not None and cam == body.camera.name:
            seen = find_blobs(img, [blob, *body.present_objects()])
            if blob not in seen:
                warnings.append(f"camera {cam}: the effector's {blob} marker is not seen after "
                                f"{acts[0]} (is its geom in group 1 and its rgba {blob}?)")
            for o in body.present_objects():
                if o not in seen:
                    warnings.append(f"camera {cam}: the {o} block placed at a survey spot is not seen")
    body.reset(0)
    return images, warnings


#: RGB colours of what :func:`annotate` draws.
FIELD_RGB = (0, 255, 255)
REACHABLE_RGB = (0, 200, 0)
UNREACHABLE_RGB = (230, 0, 0)
LABEL_RGB = (255, 255, 255)


def spots_in_view(cam: Any, body: Any, locs: list[Any]) -> list[tuple[Any, tuple[float, float]]]:
    """The spots ``cam`` sees, with their pixel in its frame."""
    import numpy as np

    out = []
    for loc in locs:
        uv = cam.project(body.data, np.asarray(loc.xyz, dtype=float))[0]
        if cam.in_view(uv):
            out.append((loc, (float(uv[0]), float(uv[1]))))
    return out


#: ``scene check`` images are drawn at least this wide (a camera's frame is scaled up, whole
#: pixels, so the labels can be read).
MIN_WIDTH = 640


def annotate(img: Any, cam: Any, body: Any, near: list[Any], far: list[Any]) -> Any:
    """A ``scene check`` camera frame, scaled up to :data:`MIN_WIDTH` or more, with what
    perception works with drawn on it: the visual fields (cyan circles with their ids, on the
    perception camera of a robot with fields), the placement spots (green: reachable, red:
    unreachable) with their names, the placed blocks named, and a legend. Markers go on last,
    so each spot's centre pixel has its colour."""
    import cv2
    import numpy as np

    k = max(1, -(-MIN_WIDTH // img.shape[1]))
    out = np.ascontiguousarray(cv2.resize(img, (img.shape[1] * k, img.shape[0] * k),
                                          interpolation=cv2.INTER_NEAREST))

    def px(uv: tuple[float, float]) -> tuple[int, int]:  # a frame pixel's centre, scaled
        return int(round((uv[0] + 0.5) * k - 0.5)), int(round((uv[1] + 0.5) * k - 0.5))

    font, small = cv2.FONT_HERSHEY_SIMPLEX, 0.38
    fields: Any = getattr(body, "survey_fields", None)
    main = getattr(body, "camera", None)
    with_fields = fields is not None and main is not None and cam.name == main.name
    if with_fields:
        for fid, uv in zip(fields.ids, fields.centres, strict=True):
            c = px(uv)
            cv2.circle(out, c, int(round(fields.radius * k)), FIELD_RGB, 1, cv2.LINE_8)
            cv2.putText(out, str(fid), (c[0] - 8, c[1] - 6), font, small, FIELD_RGB, 1,
                        cv2.LINE_AA)
    spots = [(loc, px(uv), REACHABLE_RGB) for loc, uv in spots_in_view(cam, body, near)]
    spots += [(loc, px(uv), UNREACHABLE_RGB) for loc, uv in spots_in_view(cam, body, far)]
    for loc, (u, v), rgb in spots:
        cv2.putText(out, loc.name, (u + 6, v + 4), font, small, rgb, 1, cv2.LINE_AA)
    for obj in body.present_objects():
        where = body.location_of(obj)
        if where is None:
            continue
        for _loc, uv in spots_in_view(cam, body, [where]):
            u, v = px(uv)
            cv2.putText(out, obj, (u + 6, v + 18), font, 0.5, LABEL_RGB, 1, cv2.LINE_AA)
    for _loc, c, rgb in spots:
        cv2.circle(out, c, 4, rgb, -1, cv2.LINE_8)
    legend = [(f"reachable spot ({sum(r == REACHABLE_RGB for *_, r in spots)} in view)",
               REACHABLE_RGB),
              (f"unreachable spot ({sum(r == UNREACHABLE_RGB for *_, r in spots)} in view)",
               UNREACHABLE_RGB)]
    if with_fields:
        legend.insert(0, (f"visual field ({len(fields.ids)})", FIELD_RGB))
    cv2.rectangle(out, (0, 0), (230, 8 + 16 * len(legend)), (0, 0, 0), -1)
    for i, (text, rgb) in enumerate(legend):
        cv2.putText(out, text, (6, 18 + 16 * i), font, 0.45, rgb, 1, cv2.LINE_AA)
    return out
