"""Load a curriculum: includes, ablations, ``--set`` overrides, validation, reference checks.

Order: parse the file (keeping every value's ``file:line:col``), expand stage ``include``s,
apply ablation deltas in the order given, apply ``--set`` overrides, validate with the
pydantic models, check references (objects, scene, observation types), then apply the
ablations' directives (``caregiver_noise``, ``collapse_stages``). Every error is a one-line
:class:`~pschema.errors.CurriculumError`: ``file:line:col: dotted.path: message``.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable, Collection, Iterable, Sequence
from pathlib import Path
from typing import Any

import yaml
from pydantic import Field, ValidationError

from pschema import library
from pschema.curriculum.models import (
    KNOWN_OBSERVATION_TYPES,
    Curriculum,
    End,
    Mode,
    Name,
    Noise,
    ObservationSpec,
    Probability,
    Rule,
    Sense,
    Stage,
    StageConstraints,
    StrictModel,
    yaml_bool_message,
)
from pschema.curriculum.source import (
    Node,
    Path_,
    Src,
    copy_tree,
    display_path,
    fail,
    locate,
    overlay,
    parse_yaml,
    read_yaml,
    to_plain,
)
from pschema.errors import CurriculumError, suggest

__all__ = [
    "AblationDirectives",
    "CaregiverNoise",
    "REPO_ROOT",
    "config_hash",
    "discover_scenes",
    "find_ablation",
    "load_curriculum",
    "resolved_yaml",
]

#: The checkout holding ``curricula/`` and ``scenes/`` (an installed package has no checkout:
#: use :mod:`pschema.library` for the shipped files).
REPO_ROOT = Path(__file__).resolve().parents[2]

#: Keys of an ablation file that are directives, not deltas on the curriculum.
_DIRECTIVES = ("collapse_stages", "caregiver_noise", "no_words")


class CaregiverNoise(StrictModel):
    """Noise for every ``say`` rule: its probability, and the words used where none are given."""

    probability: Probability
    words: list[Name] = Field(default_factory=lambda: ["this", "is"], min_length=1)


class AblationDirectives(StrictModel):
    """What an ablation file may ask besides a delta (applied after validation)."""

    collapse_stages: bool = False  # Exp. 3 scenario 3: no stages, everything at once
    caregiver_noise: CaregiverNoise | None = None  # Exp. 9: noisy language
    no_words: bool = False  # Exp. 8-11 control: the caregiver speaks, the robot hears nothing


# --------------------------------------------------------------------------- public API


def load_curriculum(
    path: Path,
    *,
    ablations: Sequence[str | Path] = (),
    overrides: Sequence[str] = (),
    known_scenes: Collection[str] | None = None,
    ablation_dir: Path | None = None,
    checks: Callable[[Curriculum], Iterable[tuple[Path_, str]]] | None = None,
) -> Curriculum:
    """Load, compose and validate a curriculum file.

    Args:
        path: the curriculum YAML, or a shipped curriculum's name (``icub_stacking``,
            ``pschema:experiments/exp01_touch``; see :func:`pschema.library.find_curriculum`).
        ablations: ablation names (``no_generalisation``) or paths, applied in order.
        overrides: ``dotted.key=value`` strings (value parsed as YAML), applied last.
        known_scenes: scene names to accept for ``robot.scene``; ``None`` skips the check.
        ablation_dir: where ablation names are looked up (default: ``<curriculum dir>/ablations``,
            its parent's ``ablations``, then the shipped ``curricula/ablations``).
        checks: more checks of the validated curriculum (e.g. against its scene), yielding
            ``(dotted path, message)``; the first becomes the error, located in the file.

    Raises:
        CurriculumError: with a ``file:line:col: dotted.path: message`` line.
    """
    path = library.find_curriculum(path)
    root = read_yaml(path)
    root = _expand_includes(root, path, (path.resolve(),))
    directives = AblationDirectives()
    twice = [str(a) for i, a in enumerate(ablations) if str(a) in map(str, ablations[:i])]
    if twice:  # as compare refuses it: an ablation applied twice is a typo, not a variant
        raise CurriculumError(f"ablation {twice[0]!r} given twice")
    for ablation in ablations:
        file = find_ablation(ablation, path, ablation_dir)
        root, directives = _apply_ablation(root, file, directives)
    for text in overrides:
        _apply_override(root, text)
    cur = _validate(root)
    _check_references(cur, root, known_scenes)
    cur = _resolve_teachers(cur, root, path)
    if checks is not None:
        for where, message in checks(cur):
            _, src, found = locate(root, where)
            raise fail(src, found if len(found) >= len(where) else where, message)
    return _apply_directives(cur, directives)


def resolved_yaml(cur: Curriculum) -> str:
    """The fully resolved curriculum as YAML; loading it gives an equal :class:`Curriculum`."""
    return yaml.safe_dump(
        _canonical(cur), sort_keys=False, allow_unicode=True, width=100, default_flow_style=None
    )


def config_hash(cur: Curriculum) -> str:
    """The sha256 (hex) of the curriculum's canonical JSON and its robot's files (scene.xml,
    the files it includes, robot.yaml): equal configs on equal robots, equal hashes."""
    text = json.dumps(_canonical(cur), sort_keys=True, separators=(",", ":"), ensure_ascii=False)
    from pschema.body.spec import scene_digest  # the robot: scene.xml (+ includes) and robot.yaml

    return hashlib.sha256((text + scene_digest(cur.robot.scene)).encode("utf-8")).hexdigest()


def discover_scenes(root: Path | None = None) -> list[str] | None:
    """Scene names with a ``<name>/scene.xml`` (in ``root/scenes``, default: every scene
    directory of :func:`pschema.library.scene_dirs`); ``None`` when there are none."""
    if root is None:
        return library.scenes() or None
    scenes = root / "scenes"
    if not scenes.is_dir():
        return None
    names = sorted(p.parent.name for p in scenes.glob("*/scene.xml"))
    return names or None


def find_ablation(name: str | Path, curriculum: Path, ablation_dir: Path | None = None) -> Path:
    """The file of an ablation given by name (``no_stages``) or by path."""
    text = str(name)
    if library.is_shipped_ref(text):  # pschema:no_stages or pschema:ablations/no_stages.yaml
        rel = library.strip_prefix(text)
        hit = library.shipped_file(rel if "/" in rel else f"ablations/{rel}")
        if hit is None:
            raise CurriculumError(f"--ablate {text}: no shipped ablation of that name"
                                  f"{suggest(Path(rel).stem, library.ablations())}")
        return hit
    if Path(text).is_dir() and (text.endswith((".yaml", ".yml")) or "/" in text
                                or not _named_ablation(text, curriculum, ablation_dir)):
        raise CurriculumError(f"--ablate {text}: is a folder, not an ablation file (a YAML "
                              "file of overrides)")
    if text.endswith((".yaml", ".yml")) or "/" in text:
        p = Path(text)
        if not p.is_file():
            raise CurriculumError(f"--ablate {text}: no such file")
        return p
    if ablation_dir is not None:
        dirs = [ablation_dir]
    else:
        here = curriculum.parent
        dirs = [
            here / "ablations",
            here.parent / "ablations",
            library.root("curricula") / "ablations",
        ]
    seen: list[str] = []
    for d in dirs:
        for ext in (".yaml", ".yml"):
            if (d / f"{text}{ext}").is_file():
                return d / f"{text}{ext}"
        if d.is_dir():
            seen += [p.stem for p in sorted(d.glob("*.y*ml")) if p.stem not in seen]
    where = ", ".join(display_path(d) for d in dirs if d.is_dir()) or "nowhere: no ablations dir"
    raise CurriculumError(
        f"--ablate {text}: unknown ablation {text!r}{suggest(text, seen)} (looked in {where})"
    )


def _named_ablation(text: str, curriculum: Path, ablation_dir: Path | None) -> bool:
    """An ablation of that name exists (then a folder of the same name does not matter)."""
    dirs = [ablation_dir] if ablation_dir is not None else [
        curriculum.parent / "ablations", curriculum.parent.parent / "ablations",
        library.root("curricula") / "ablations"]
    return any((d / f"{text}{e}").is_file() for d in dirs for e in (".yaml", ".yml"))


def _canonical(cur: Curriculum) -> Any:
    return cur.model_dump(mode="json", by_alias=True)


# --------------------------------------------------------------------------- includes


def _expand_includes(root: Node, path: Path, stack: tuple[Path, ...]) -> Node:
    stages = root.value.get("stages")
    if stages is None or not stages.is_list:
        return root
    for i, item in enumerate(stages.value):
        if item.is_map and "include" in item.value:
            stages.value[i] = _include(item, path, ("stages", i), stack)
    return root


def _include(item: Node, path: Path, where: Path_, stack: tuple[Path, ...]) -> Node:
    """A stage ``{include: file, ...}``: the fragment with the item's other keys overlaid."""
    ref = item.value["include"]
    ipath = (*where, "include")
    if not isinstance(ref.value, str):
        raise fail(ref.src, ipath, "expected the path of a stage fragment (a string)")
    file = _include_file(ref.value, path, ref.src, ipath)
    if file in stack:
        raise fail(ref.src, ipath, f"include cycle: {ref.value} includes itself")
    fragment = read_yaml(file, cited_at=ref.src, cited_path=ipath)
    if "include" in fragment.value:  # a fragment may build on another one
        fragment = _include(fragment, file, where, (*stack, file))
    rest = copy_tree(item)
    del rest.value["include"], rest.key_src["include"]
    return overlay(fragment, rest)


def _include_file(ref: str, path: Path, src: Src, ipath: Path_) -> Path:
    """An include's file: next to ``path`` first, then the shipped library.

    ``pschema:stages/icub_touch.yaml`` names the shipped fragment only; a plain relative name
    (``stages/icub_touch.yaml``) is the user's file when it exists next to theirs, else the
    shipped one, so a curriculum kept outside the checkout can build on the library.
    """
    if library.is_shipped_ref(ref):
        hit = library.shipped_file(ref)
        if hit is None:
            close = suggest(ref, [f"{library.PREFIX}{s}.yaml" for s in library.stages()])
            raise fail(src, ipath, f"no shipped fragment {ref!r}{close} "
                                   "(see: pschema list stages)")
        return hit.resolve()
    local = (path.parent / ref).resolve()
    if local.is_file():
        return local
    if local.is_dir():
        raise fail(src, ipath, f"{ref!r} is a folder, not a YAML file of a stage")
    hit = library.shipped_file(ref)
    if hit is not None and not Path(ref).is_absolute():
        return hit.resolve()
    near = [str(p.relative_to(path.parent)) for p in path.parent.glob("**/*.yaml")]
    near += [f"{s}.yaml" for s in library.stages()]
    hint = suggest(ref, near) or " next to the curriculum nor in the shipped library (see: " \
        "pschema list stages)"
    raise fail(src, ipath, f"no such file {ref!r}{hint}")


# --------------------------------------------------------------------------- ablations


def _apply_ablation(
    root: Node, file: Path, directives: AblationDirectives
) -> tuple[Node, AblationDirectives]:
    delta = read_yaml(file)
    given = {k: delta.value.pop(k) for k in _DIRECTIVES if k in delta.value}
    if given:
        plain = {k: to_plain(v) for k, v in given.items()}
        probe = Node(dict(given), delta.src, {k: delta.key_src[k] for k in given})
        try:
            new = AblationDirectives.model_validate(plain)
        except ValidationError as exc:
            raise _translate(exc, probe) from None
        directives = directives.model_copy(
            update={k: getattr(new, k) for k in new.model_fields_set}
        )
    _merge_delta(root, delta, ())
    return root, directives


def _merge_delta(base: Node, delta: Node, path: Path_) -> None:
    """Deep-merge an ablation delta into ``base`` in place; stages can be targeted by name."""
    for key, value in delta.value.items():
        here = (*path, key)
        ksrc = delta.key_src[key]
        old = base.value.get(key)
        if old is not None and old.is_list and value.is_map and key == "stages":
            for name, sdelta in value.value.items():
                index = _stage_index(old, name, value.key_src[name], (*here, name))
                target = old.value[index]
                if sdelta.is_map and target.is_map:
                    _merge_delta(target, sdelta, (*here, index))
                else:
                    old.value[index] = copy_tree(sdelta)
        elif old is not None and old.is_map and value.is_map:
            base.key_src[key] = ksrc
            _merge_delta(old, value, here)
        else:
            # Keys the models do not know are reported by validation, at this file's line.
            base.key_src[key] = ksrc
            base.value[key] = copy_tree(value)


def _stage_index(stages: Node, name: Any, src: Src, path: Path_) -> int:
    """The index of a stage given by name (or by its index)."""
    names = [_stage_name(s) for s in stages.value]
    if isinstance(name, int) or (isinstance(name, str) and name.isdigit()):
        i = int(name)
        if 0 <= i < len(stages.value):
            return i
        raise fail(src, path, f"stage index {i} out of range ({len(names)} stages)")
    if name in names:
        return names.index(name)
    known = [n for n in names if n is not None]
    raise fail(src, path, f"unknown stage {name!r}{suggest(str(name), known)}")


def _stage_name(stage: Node) -> str | None:
    if stage.is_map and "name" in stage.value and isinstance(stage.value["name"].value, str):
        return str(stage.value["name"].value)
    return None


# --------------------------------------------------------------------------- --set


def _apply_override(root: Node, text: str) -> None:
    """``dotted.key=value``: lists indexed by position or (``stages``) by stage name."""
    key, sep, raw = text.partition("=")
    src = Src(f"--set {text}")
    if not sep or not key.strip():
        raise CurriculumError(f"{src}: expected dotted.key=value")
    parts: list[str] = [p.strip() for p in key.strip().split(".")]
    if any(not p for p in parts):
        raise CurriculumError(f"{src}: empty key segment in {key!r}")
    try:
        value = parse_yaml(raw, src.file)
    except CurriculumError as exc:
        # the value is one line: its column, not a file:line:col that repeats the option
        msg, where = str(exc), f"{src.file}:"
        if msg.startswith(where):
            _, col, msg = msg[len(where):].split(":", 2)
            msg = f"(column {col}):{msg}"
        raise CurriculumError(f"{src}: cannot parse the value {raw!r} {msg}") from None
    value = _retag(value, src) if value is not None else Node(None, src, raw="")
    node: Node = root
    path: Path_ = ()
    for i, part in enumerate(parts):
        last = i == len(parts) - 1
        if node.is_list:
            index = _list_index(node, part, src, path)
            path = (*path, index)
            if last:
                node.value[index] = value
            else:
                node = node.value[index]
        elif node.is_map:
            k: str | int = part
            if part not in node.value and part.isdigit() and int(part) in node.value:
                k = int(part)
            path = (*path, k)
            node.key_src[k] = src
            if last:
                node.value[k] = value
            else:
                if k not in node.value or node.value[k].value is None:
                    node.value[k] = Node({}, src)  # validation reports an unknown key here
                node = node.value[k]
        else:
            raise fail(src, path, f"is a {type(node.value).__name__}, cannot set {part!r} in it")


def _list_index(node: Node, part: str, src: Src, path: Path_) -> int:
    if part.lstrip("-").isdigit():
        i = int(part)
        if -len(node.value) <= i < len(node.value):
            return i % len(node.value)
        raise fail(src, (*path, i), f"index {i} out of range ({len(node.value)} items)")
    names = [_stage_name(s) for s in node.value]
    if part in names:
        return names.index(part)
    known = [n for n in names if n is not None]
    raise fail(src, (*path, part), f"unknown stage {part!r}{suggest(part, known)}")


def _retag(node: Node, src: Src) -> Node:
    node.src = src
    if node.is_map:
        node.key_src = {k: src for k in node.key_src}
        for v in node.value.values():
            _retag(v, src)
    elif node.is_list:
        for v in node.value:
            _retag(v, src)
    return node


# --------------------------------------------------------------------------- validation


def _validate(root: Node) -> Curriculum:
    try:
        return Curriculum.model_validate(to_plain(root))
    except ValidationError as exc:
        raise _translate(exc, root) from None


def _translate(exc: ValidationError, root: Node) -> CurriculumError:
    """The first error (in file order) as ``file:line:col: path: message``."""
    found = []
    for n, err in enumerate(exc.errors()):
        loc = tuple(err["loc"])
        ctx = err.get("ctx") or {}
        if err["type"] == "unknown_key":
            node, src, path = locate(root, loc)
            key = ctx["key"]
            if node is not None and node.is_map and key in node.key_src:
                src = node.key_src[key]
            path = (*path, key)
        else:
            node, src, path = locate(root, loc, missing=err["type"] == "missing")
        message = _message(err, node)
        order = (0 if src.file == root.src.file else 1, src.file, src.line, src.col, n)
        found.append((order, src, path, message))
    found.sort(key=lambda f: f[0])
    _, src, path, message = found[0]
    more = len(found) - 1
    if more:
        message += f" (and {more} more error{'s' if more > 1 else ''})"
    return fail(src, path, message)


def _message(err: Any, node: Node | None) -> str:
    kind = err["type"]
    if kind == "missing":
        return f"missing required key {err['loc'][-1]!r}"
    if kind == "yaml_bool" and node is not None and node.raw:
        return yaml_bool_message(node.raw)
    if kind == "literal_error" and err.get("input") is not True:
        return "expected true (leave the key out instead)"
    if kind in ("model_type", "dict_type"):
        return "expected a mapping"
    msg = str(err["msg"])
    if kind.startswith("value_error"):
        msg = msg.removeprefix("Value error, ")
    return msg


# --------------------------------------------------------------------------- references


def _check_references(cur: Curriculum, root: Node, known_scenes: Collection[str] | None) -> None:
    def at(path: Path_, message: str) -> CurriculumError:
        _, src, found = locate(root, path)
        return fail(src, found if len(found) >= len(path) else path, message)

    robot = cur.robot
    if known_scenes is not None and robot.scene not in known_scenes:
        raise at(
            ("robot", "scene"),
            f"unknown scene {robot.scene!r}{suggest(robot.scene, sorted(known_scenes))}",
        )
    objects = robot.objects
    for i, obj in enumerate(objects):
        if obj in objects[:i]:
            raise at(("robot", "objects", i), f"object {obj!r} listed twice")
    names: list[str] = []
    for si, stage in enumerate(cur.stages):
        sp: Path_ = ("stages", si)
        if stage.name in names:
            raise at((*sp, "name"), f"duplicate stage name {stage.name!r}")
        names.append(stage.name)
        _check_stage(stage, sp, objects, at)


def _resolve_teachers(cur: Curriculum, root: Node, path: Path) -> Curriculum:
    """A robot caregiver's memory (docs/POPULATIONS.md): relative to the curriculum file,
    made absolute (the resolved curriculum runs anywhere), and there."""

    def resolved(teacher: Any, where: Path_) -> Any:
        if teacher is None:
            return None
        p = Path(teacher.robot).expanduser()
        if not p.is_absolute():
            p = (path.parent / p).resolve()
        if not p.is_file():
            _, src, found = locate(root, where)
            raise fail(src, found if len(found) >= len(where) else where,
                       f"no robot memory at {p} (a run's memory.json)")
        return teacher.model_copy(update={"robot": str(p)})

    if cur.caregiver is None and all(s.teacher is None for s in cur.stages):
        return cur
    stages = [s if s.teacher is None else s.model_copy(update={"teacher": resolved(
        s.teacher, ("stages", i, "caregiver", "robot"))}) for i, s in enumerate(cur.stages)]
    return cur.model_copy(update={"stages": stages, "caregiver": resolved(
        cur.caregiver, ("caregiver", "robot"))})


def _check_stage(stage: Stage, sp: Path_, objects: list[str], at: Any) -> None:
    c = stage.constraints
    for i, obj in enumerate(c.objects or ()):
        if obj not in objects:
            raise at((*sp, "constraints", "objects", i), _not_an_object(obj, objects))
    present = c.objects if c.objects is not None else objects
    where = "this stage's constraints.objects" if c.objects is not None else "robot.objects"

    def obj_ok(path: Path_, obj: str, allow_any: bool = False) -> None:
        if allow_any and obj == "any":
            return
        if obj not in objects:
            raise at(path, _not_an_object(obj, objects))
        if obj not in present:
            raise at(path, f"object {obj!r} is not among {where}{suggest(obj, present)}")

    for ri, rule in enumerate(stage.caregiver):
        rp = (*sp, "caregiver", ri)
        w, d = rule.when, rule.do
        if w.robot_touches is not None:
            obj_ok((*rp, "when", "robot_touches"), w.robot_touches, allow_any=True)
        if w.holds_above is not None:
            obj_ok((*rp, "when", "holds_above", "held"), w.holds_above.held, allow_any=True)
            obj_ok((*rp, "when", "holds_above", "over"), w.holds_above.over, allow_any=True)
        if w.after_action is not None and w.after_action.kind and c.actions is not None:
            kind = w.after_action.kind
            if kind not in c.actions:
                raise at(
                    (*rp, "when", "after_action", "kind"),
                    f"action {kind!r} is not among this stage's constraints.actions"
                    f"{suggest(kind, c.actions)}",
                )
        for key in ("place", "move", "remove", "interfere"):
            spec = getattr(d, key)
            if spec is not None:
                obj_ok((*rp, "do", key, "object"), spec.object)
        if d.other_agent is not None:
            if d.other_agent.touch is not None:
                obj_ok((*rp, "do", "other_agent", "touch"), d.other_agent.touch)
            for k, name in enumerate(d.other_agent.object or []):
                obj_ok((*rp, "do", "other_agent", "object", k), name)
        if d.ask is not None and d.ask.object is not None:  # §6.2.4: what is pointed at
            obj_ok((*rp, "do", "ask", "object"), d.ask.object)
        if d.say is not None and c.words is not None:
            for word in d.say.tokens:
                if word not in c.words:
                    raise at(
                        (*rp, "do", "say", "words"),
                        f"word {word!r} is not among this stage's constraints.words"
                        f"{suggest(word, c.words)}",
                    )
        if d.request_goal is not None:
            _check_goal(d.request_goal, (*rp, "do", "request_goal"), at)
    for gi, goal in enumerate(stage.goals):
        _check_goal(goal, (*sp, "goals", gi), at)
    requested = any(r.do.request_goal or (r.do.other_agent is not None
                                          and r.do.other_agent.imitate) for r in stage.caregiver)
    if stage.mode is Mode.goal and not stage.goals and not requested:
        raise at((*sp, "mode"), "a goal stage needs goals, a request_goal caregiver rule or an "
                 "other_agent act to imitate")
    cond = stage.end.condition
    if cond is not None and cond.holding is not None:
        obj_ok((*sp, "end", "condition", "holding"), cond.holding)


def _check_goal(goal: list[ObservationSpec], path: Path_, at: Any) -> None:
    known = sorted(KNOWN_OBSERVATION_TYPES)
    for oi, obs in enumerate(goal):
        if obs.type not in KNOWN_OBSERVATION_TYPES:
            raise at(
                (*path, oi, "type"),
                f"unknown observation type {obs.type!r}{suggest(obs.type, known)}",
            )


def _not_an_object(obj: str, objects: list[str]) -> str:
    return f"unknown object {obj!r} (not in robot.objects){suggest(obj, objects)}"


# --------------------------------------------------------------------------- directives


def _apply_directives(cur: Curriculum, directives: AblationDirectives) -> Curriculum:
    if directives.caregiver_noise is not None:
        cur = _with_noise(cur, directives.caregiver_noise)
    if directives.no_words:
        # no stage has hearing: the caregiver's rules (and so its random draws) are kept, so
        # the control differs from the base run only in what the robot hears
        every = [x for x in Sense if x != Sense.audio]
        cur = cur.model_copy(update={"stages": [
            s.model_copy(update={"constraints": s.constraints.model_copy(update={"senses": [
                x for x in (s.constraints.senses or every) if x != Sense.audio]})})
            for s in cur.stages
        ]})
    if directives.collapse_stages:
        # the sensorimotor (babble) stages stay: they develop the body, not the schemas
        dev = [s for s in cur.stages if s.mode is Mode.babble]
        rest = [s for s in cur.stages if s.mode is not Mode.babble]
        cur = cur.model_copy(update={"stages": [*dev, collapse(rest)]})
    return Curriculum.model_validate(_canonical(cur))  # re-validated: frozen and consistent


def _with_noise(cur: Curriculum, noise: CaregiverNoise) -> Curriculum:
    stages = []
    for stage in cur.stages:
        rules = []
        for rule in stage.caregiver:
            say = rule.do.say
            if say is not None:
                words = say.noise.words if say.noise else noise.words
                say = say.model_copy(
                    update={"noise": Noise(words=words, probability=noise.probability)}
                )
                rule = rule.model_copy(update={"do": rule.do.model_copy(update={"say": say})})
            rules.append(rule)
        stages.append(stage.model_copy(update={"caregiver": rules}))
    return cur.model_copy(update={"stages": stages})


def collapse(stages: Sequence[Stage]) -> Stage:
    """All stages at once (Exp. 3 scenario 3): the union of constraints and every rule.

    The mode is the first stage's, the end is the last stage's with ``max_steps`` summed;
    no thesis row (the staged values do not apply).
    """

    def union(lists: list[list[Any] | None]) -> list[Any] | None:
        if any(x is None for x in lists):
            return None
        out: list[Any] = []
        for x in lists:
            out += [v for v in x or () if v not in out]
        return out

    cons = [s.constraints for s in stages]
    constraints = StageConstraints(
        senses=union([c.senses for c in cons]),
        actions=union([c.actions for c in cons]),
        objects=union([c.objects for c in cons]),
        words=union([c.words for c in cons]),
    )
    rules: list[Rule] = [r for s in stages for r in s.caregiver]
    last = stages[-1].end
    end = End.model_validate(
        {**last.model_dump(by_alias=True), "max_steps": sum(s.end.max_steps for s in stages)}
    )
    return Stage(
        name=" + ".join(s.name for s in stages),
        mode=stages[0].mode,
        constraints=constraints,
        caregiver=rules,
        goals=[g for s in stages for g in s.goals],
        end=end,
    )
