"""The robot spec: ``scenes/<name>/robot.yaml`` beside ``scene.xml`` (docs/ROBOTS.md).

A robot is data: the MJCF says what the robot *is* (links, joints, cameras, geoms), the spec
says how pschema *uses* it — the action repertoire (a grid over named joints, named poses,
gripper actions, an optional pointing plane), perception (a camera, Adept-style visual fields
of §4.1.2, colour blobs), the body (the effector geom, its blob colour, touch sensing, the rest
pose, keep-out regions), the table and its placement survey, and the parameters a curriculum
may override in ``robot.params`` (each with a documented default).

The spec is read with the curriculum loader's YAML-with-positions reader and validated with
pydantic the same way, so an error is one line, ``file:line:col: dotted.path: message``, with
the closest allowed key suggested (exit 2).

A value that a curriculum may change is written ``$name`` and declared under ``params``; e.g.
``radius_px: $field_radius_px`` with ``params: {field_radius_px: {default: 10, doc: ...}}``.

Perception is either by visual fields (:class:`pschema.body.generic.SpecEmbodiment`) or in gaze
coordinates learnt by babbling, with reaches (``perception.gaze`` + ``actions.reach``:
:class:`pschema.body.gaze.GazeEmbodiment`, the iCub); what only code can say — the gaze learner
and its arm IK — is named as a small ``module:function`` hook inside those sections. A robot
that needs a whole class of its own names a ``hook`` (``module:Class``) and uses the spec only
for its parameters.
"""

from __future__ import annotations

import hashlib
import math
import os
from collections.abc import Callable, Collection, Iterator
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field, ValidationError

from pschema import library
from pschema.curriculum.models import Name, StrictModel
from pschema.curriculum.source import Node, Src, display_path, fail, locate, read_yaml, to_plain
from pschema.errors import CurriculumError, PschemaError, UsageError

SPEC_FILE = "robot.yaml"
SCENE_FILE = "scene.xml"

#: A number, or ``$param`` naming a declared parameter (overridable from ``robot.params``).
Num = float | str
#: a pair of numbers, or ``$param`` naming a two-element parameter
Pair = tuple[Num, Num] | str

#: Parameters every spec robot has (the caregiver's world and the motion), with defaults; a
#: spec may change a default by declaring the same name under ``params``.
COMMON_PARAMS: dict[str, tuple[Any, str]] = {
    "objects": (["blue", "red", "green"], "blocks in the scene (of blue, red, green, orange, purple)"),
    "start_poses": ({}, "object -> [x, y] on the table at reset; others start off the table"),
    "motion_steps": (10, "physics steps per motion (one action, §4.3)"),
}


class Param(StrictModel):
    """A parameter: its default and what it means (shown by ``pschema scene check``)."""

    default: Any
    doc: Annotated[str, Field(min_length=1)]


class GridJoint(StrictModel):
    """One joint of the action grid: its values run from ``limits_deg[0]`` to ``[1]`` by ``step_deg``.

    Joint values in the spec (here, ``hold_deg``, ``poses``, ``rest_deg``) are degrees for a hinge
    joint and metres for a slide joint; action parameters are radians (2 dp) or metres (3 dp)."""

    joint: Name  # the MJCF joint
    param: Name | None = None  # the action's parameter name (default: the joint's name)
    limits_deg: Pair
    step_deg: Num


class Pointing(StrictModel):
    """A pointing plane (§4.1, Fig. 4.4b): ``joint`` raised to each of ``levels_deg`` while the
    ``at`` joint is held at its value; its action parameter is then written below its grid range
    (one grid step per level), as the Adept's thesis encoding does."""

    joint: Name
    levels_deg: list[Num] | str
    at: Name  # a grid joint held at ``at_deg`` while pointing
    at_deg: Num


class Grid(StrictModel):
    """Primitive movements: every combination of the joints' grid values (first joint outer)."""

    action: Name = "move"
    joints: list[GridJoint] = Field(min_length=1)
    hold_deg: dict[Name, Num] = Field(default_factory=dict)  # other joints, fixed during moves


class Workspace(StrictModel):
    """Which configurations are in the repertoire: the effector must lie inside these bounds."""

    min_y: Num | None = None
    max_y: Num | None = None
    min_z: Num | None = None
    max_z: Num | None = None  # e.g. low enough to touch a block (an arm that also lifts)


class Gripper(StrictModel):
    """Gripper actions (§5.1.2): ``press`` (no effect), ``grasp`` (virtual: a touched block is
    carried with collisions off, as in the iCub simulator, §4.2.1) and ``release``."""

    press: bool = False
    grasp: Literal["virtual"] | None = None
    release: bool = False
    #: an MJCF actuator closed on grasp / opened on release (cosmetic: the grasp is virtual)
    actuator: Name | None = None
    closed: Num = 0.0
    open: Num = 0.0
    #: what carries a held block clear of the blocks on the table (§5.13): ``grasp`` — the
    #: grasp hangs it one block height (+ 3 mm) above where it was taken, so any move carries
    #: it clear (a joint-grid robot); ``reach`` — the reach that carries it is raised
    #: (``actions.reach.lift_gap``, the lifted carry of §4.2.3; a gaze robot). Default: ``reach``
    #: with ``actions.reach``, else ``grasp``.
    lift: Literal["grasp", "reach"] | None = None


class GazeReach(StrictModel):
    """Reaches in gaze coordinates (§4.2.3): one action ``<action>(x=az, y=el)`` per reach field
    the gaze learner links (``perception.gaze``), driving ``joints`` to the field's arm
    configuration. The hand reaches ``2 block halves + hand_radius + hover_gap`` above the
    table (slightly above a block); carrying a block, a reach is raised by one block height plus
    ``lift_gap`` while staying in its gaze cell (the lifted carry, §4.2.3), the arm
    configuration found by the ``ik`` hook (``module:function``)."""

    action: Name = "reach"
    joints: list[Name] = Field(min_length=1)
    hand_radius: Num = 0.012
    hover_gap: Num = 0.003
    lift_gap: Num = 0.003
    ik: str  # "module:function" (body, q0, target) -> q: the arm configuration placing the hand at target


class Actions(StrictModel):
    #: exactly one of ``grid`` (a joint grid, the Adept) or ``reach`` (gaze reaches, the iCub)
    grid: Grid | None = None
    reach: GazeReach | None = None
    poses: dict[Name, dict[Name, Num]] = Field(default_factory=dict)  # name -> joint -> deg
    pointing: Pointing | None = None
    workspace: Workspace = Field(default_factory=Workspace)
    gripper: Gripper | None = None


class Fields(StrictModel):
    """Adept-style visual fields (§4.1.2): circles created lazily where the effector is seen
    outside every field, with seeded random ids drawn from 1..id_max (§5.3.1)."""

    radius_px: Num = 10.0
    id_max: Num = 999
    object_fields: bool | str = False  # also make a field where a block is seen outside all


class Gaze(StrictModel):
    """Gaze coordinates (§4.2.2, appendix A.3): an object is located by the gaze (pan, tilt in
    degrees) that would fixate it, quantised to a grid of ``step_deg`` cells within the limits.
    The maps behind it are learnt by sensorimotor babbling: ``learner`` (``module:function``,
    ``(model, params, seed, hover, block_half, table) -> maps``) babbles them at build time
    with ``seed``, ``maps`` (``module:Class`` with ``from_json``) reads those saved with a memory;
    babble stages replace them as they are learnt (pschema.run.babble). The maps give ``rest``
    (the rest gaze, set on the first of ``joints`` at reset, the others zero), ``eye.lookup``
    (retina px -> gaze offset) and ``reaches`` (the reach fields)."""

    learner: str
    maps: str
    seed: Num
    joints: list[Name] = Field(min_length=1)  # head pan, tilt, then the eyes' pan, tilt
    step_deg: Num
    az_limits_deg: Pair
    el_limits_deg: Pair
    eyes: list[Name] | None = None  # the eyes' pan, tilt joints (default: joints[2:4])
    rest_deg: tuple[float, float] = (0.0, -45.0)  # the head's rest gaze: pan, tilt (degrees)
    #: joint group -> the joints a babble stage's ``constraints.joints`` lifts (§4.2.2,
    #: appendix A.3); arm joints of a group not lifted are held mid-range, others (a torso)
    #: at rest; a lifted torso moves during arm babbling (pschema.body.smc.ArmStage.lift)
    joint_groups: dict[Name, list[Name]] = Field(default_factory=dict)
    #: eye and head babbling moves each joint ``span`` degrees about rest (``span``, the
    #: default: our iCub's, whose head tilt then goes 8 deg past its limit, applied
    #: kinematically) or only within the joint's limits (``limits``: the official iCub's neck)
    babble_range: Literal["span", "limits"] = "span"
    #: arm babbling draws each configuration over the free joints' ranges (``uniform``, the
    #: default: our iCub's) or, every other babble, near the last one whose hand was seen
    #: (``around_seen``: the official iCub, whose wide joint ranges leave the hand unseen in
    #: ~78 % of uniform babbles and some gaze cells seen once in 10 000, so its reach map
    #: never stops growing; pschema.body.smc.ArmStage)
    arm_babble: Literal["uniform", "around_seen"] = "uniform"
    #: a gaze cell within reach is linked to a reach only where the arm can also raise the hand
    #: a block's height above it (carrying a block over another, §5.13): the official iCub's
    #: elbow (at most 106 deg) does not bend far enough over the table nearest its body
    #: (pschema.body.smc.Learner.link_reaches); false (ours): every cell the hand reaches
    reach_raised: bool = False
    #: where perception locates the hand and the block it holds while holding one: where the
    #: left eye sees them (``eye``, the default: our iCub's; the hand at the held block's blob
    #: or its own, ``mechanism.hand_when_holding``) or in the gaze field of the reach the arm
    #: made (``reach_field``: the SMC's combined gaze/reach space, §4.2.2, the virtual grasp
    #: attaching the object to the hand, §4.2.1; Fig. 5.44 prints the held object and the hand
    #: at the lower object's gaze). The official iCub's eyes, 0.29 m over the table, see a
    #: block held over another up to 4.9 deg further along the line of sight, in another cell
    #: or out of view (docs/BODY.md "icub_official")
    held_seen_at: Literal["eye", "reach_field"] = "eye"


class Stereo(StrictModel):
    """A second camera: with ``reachable`` true, each seen object carries ``reachable`` — its
    stereo disparity gives its depth, hence whether the hand can get above it (§4.2.3, §5.3)."""

    camera: Name
    reachable: bool | str = False


class Memory(StrictModel):
    """Short-term memory (§3.2.3): an object no longer seen is still reported for
    ``forget_after`` s of simulated time, then reported gone."""

    forget_after: Num


class Perception(StrictModel):
    camera: Name  # an MJCF camera (with ``gaze``: the eye the gaze is computed from)
    image_size: Pair = (320.0, 240.0)
    #: exactly one way of locating things: Adept-style ``fields`` (the default) or ``gaze``
    fields: Fields = Field(default_factory=Fields)
    gaze: Gaze | None = None
    stereo: Stereo | None = None
    memory: Memory | None = None


class Effector(StrictModel):
    """The robot's own perceived part: a geom, the id and colour perception reports for it."""

    geom: Name
    id: Name = "hand"
    blob: Name  # the colour of its rendered marker (pschema/body/colours.py)
    colour: Name | None = None  # the colour reported (default: the blob colour)
    #: where the effector is: this MJCF body's origin (default: the geom's centre)
    body: Name | None = None


class Touch(StrictModel):
    """Touch sensing: a block within ``within`` m of the effector geom is felt (no force)."""

    within: Num = 0.006
    #: what is felt: ``touch`` (plain, as the Adept) or ``touch(id=<object>)`` (as the iCub)
    report: Literal["plain", "object"] = "plain"


class Clearance(StrictModel):
    """Nothing is placed under the effector: a block is refused where it would overlap the
    effector grown by ``xy`` m sideways while the effector is lower than ``z`` m above its top."""

    xy: Num = 0.01
    z: Num = 0.012


class KeepOut(StrictModel):
    """A disc of the table (x, y, radius in m) that is inside the robot: nothing is placed there."""

    x: Num
    y: Num
    r: Num


class KeepOutBox(StrictModel):
    """A strip of the table inside the robot: ``|x - x0| < half_x`` and ``y < max_y``."""

    x0: Num = 0.0
    half_x: Num
    max_y: Num


class Reach(StrictModel):
    """How far the arm reaches: the sum of the lengths of these bodies' offsets from their
    parents, times ``fraction`` (the spots within it from the ``base`` are reachable)."""

    along: list[Name] = Field(min_length=1)
    fraction: Num = 0.97


class Body(StrictModel):
    effector: Effector
    touch: Touch = Field(default_factory=Touch)
    base: Name  # the MJCF body whose position is the centre of reach
    rest_deg: dict[Name, Num] = Field(default_factory=dict)  # start pose, out of view (§4.1.2)
    keep_out: list[KeepOut] = Field(default_factory=list)
    keep_out_boxes: list[KeepOutBox] = Field(default_factory=list)
    reach: Reach | None = None  # the arm's reach (gaze robots; grid robots survey theirs)
    clearance: Clearance = Field(default_factory=Clearance)
    inside: str = "its base"  # what is there, in "cannot place ...: inside the robot (its base)"
    min_y: Num = 0.0  # the robot's side of the table: nothing is placed at y below this


class Survey(StrictModel):
    """How placement spots are found: one reachable spot per visual field made by a grid
    configuration (the block under the effector, nudged on a ``nudge_mm`` grid until it is
    touched and seen in that field, §5.2); unreachable spots from the pointing plane, or from a
    ``far_grid_mm`` grid of the table beyond reach whose blocks are seen in a field."""

    nudge_mm: Num = 2.0
    nudge_steps: Num = 8
    far_grid_mm: Num = 50.0


class Table(StrictModel):
    size: Pair = "$table_size"  # width (x, centred) and depth (y from 0), m
    survey: Survey = Field(default_factory=Survey)


class Mount(StrictModel):
    """Where the model goes: at ``site`` of ``scene.xml``, offset by ``pos`` (m) and turned by
    ``euler_deg`` (x, y, z, degrees) relative to it (the table's frame: x across, y away, z up)."""

    site: Name
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0)
    euler_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)


class ModelPart(StrictModel):
    """Another model of a package attached at a site of the robot's model (the Jaco's hand)."""

    resource: str
    site: Name
    package: str | None = None  # default: the model's package
    prefix: str = ""


class ModelAdd(StrictModel):
    """What the model lacks that the thesis's body has, added from an MJCF fragment beside
    ``robot.yaml`` (its first-level bodies) at body ``to``, ``pos`` m from its origin; the
    fragment is written in table coordinates (its frame aligned with the world at rest)."""

    to: Name
    file: str
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0)
    #: ``pos`` and the fragment in the body's own frame instead (a point on a moving hand)
    local: bool = False
    why: Annotated[str, Field(min_length=1)]  # shown by ``pschema scene check``


class Model(StrictModel):
    """A robot model an installed Python package ships (pschema/body/models.py): the
    distribution ``package``, the file ``resource`` among its files (a path suffix), URDF or
    MJCF, mounted at a site of ``scene.xml``. Never copied into a scene folder: licences differ."""

    package: Name
    resource: str
    format: Literal["urdf", "mjcf"] | None = None  # default: from the file's suffix
    mesh_dir: str | None = None  # URDF: the meshes' folder, relative to the URDF's
    attach: list[ModelPart] = Field(default_factory=list)
    mount: Mount
    prefix: str = ""
    add: list[ModelAdd] = Field(default_factory=list)
    #: joint -> degrees: the model's rest configuration (baked in: where a reset and the
    #: babbling's private data start, and where a held joint group stays), e.g. the iCub's
    #: torso leant towards the table as it sits at one; joints not named stay at the model's zero
    posture: dict[str, float] = Field(default_factory=dict)


class RobotSpec(StrictModel):
    """``robot.yaml``: how pschema uses the robot of ``scene.xml``."""

    name: Name
    description: str = ""
    thesis: str = ""  # the thesis section it follows, if any
    scene: Name = SCENE_FILE
    hook: str | None = None  # "module:Class": a robot implemented in code (uses only params)
    #: a robot model from an installed package, composed with scene.xml (pschema/body/models.py)
    model: Model | None = None
    license: str = ""  # the robot model's licence (shown by scene check and list scenes)
    source: str = ""  # where the robot model comes from (package, upstream URL)
    params: dict[Name, Param] = Field(default_factory=dict)
    actions: Actions | None = None
    perception: Perception | None = None
    body: Body | None = None
    table: Table = Field(default_factory=Table)

    def defaults(self) -> dict[str, Any]:
        """Every parameter's default (the common ones first, then the spec's)."""
        out: dict[str, Any] = {}
        if self.hook is None:
            out = {k: v for k, (v, _) in COMMON_PARAMS.items()}
        out.update({k: p.default for k, p in self.params.items()})
        return out

    def docs(self) -> dict[str, str]:
        out = {k: d for k, (_, d) in COMMON_PARAMS.items()} if self.hook is None else {}
        out.update({k: p.doc for k, p in self.params.items()})
        return out


# --------------------------------------------------------------------------- finding scenes


@dataclass(frozen=True)
class SceneDir:
    """A scene folder: ``scene.xml`` and (optionally) ``robot.yaml``."""

    name: str
    folder: Path

    @property
    def xml(self) -> Path:
        return self.folder / SCENE_FILE

    @property
    def spec_file(self) -> Path:
        return self.folder / SPEC_FILE

    def digest(self) -> str:
        """sha256 of ``scene.xml``, the files it includes and ``robot.yaml`` (the config hash
        covers the robot, not only its name)."""
        h = hashlib.sha256()
        for p in [self.xml, *_includes(self.xml), self.spec_file]:
            if p.is_file():
                h.update(p.name.encode())
                h.update(p.read_bytes())
        return h.hexdigest()


def _includes(xml: Path, seen: tuple[Path, ...] = ()) -> list[Path]:
    import re

    out: list[Path] = []
    try:
        text = xml.read_text(encoding="utf-8")
    except OSError:
        return out
    for m in re.finditer(r"<include\s+file=\"([^\"]+)\"", text):
        p = (xml.parent / m.group(1)).resolve()
        if p in seen or not p.is_file():
            continue
        out.append(p)
        out += _includes(p, (*seen, p))
    return out


def use_scene_dirs(dirs: list[Path] | None) -> None:
    """``--scenes DIR`` (repeatable): search these folders first, before ``$PSCHEMA_SCENES``
    and the shipped scenes (for this process and the runs it starts)."""
    if not dirs:
        return
    for d in dirs:
        if not Path(d).is_dir():
            raise CurriculumError(f"--scenes {d}: no such folder")
    old = [p for p in os.environ.get(library.SCENES_ENV, "").split(os.pathsep) if p]
    os.environ[library.SCENES_ENV] = os.pathsep.join([*(str(Path(d).resolve()) for d in dirs), *old])


def scene_digest(scene: str) -> str:
    """:meth:`SceneDir.digest` of ``scene``, or ``""`` when it cannot be found."""
    try:
        return find_scene(scene).digest()
    except PschemaError:
        return ""


class KnownScenes(Collection[str]):
    """The scene names found now, and any existing scene folder given as a path."""

    def __contains__(self, scene: object) -> bool:
        if not isinstance(scene, str):
            return False
        try:
            find_scene(scene)
        except PschemaError:
            return False
        return True

    def __iter__(self) -> Iterator[str]:
        return iter(library.scenes())

    def __len__(self) -> int:
        return len(library.scenes())


def is_scene_path(scene: str) -> bool:
    """Whether ``robot.scene`` names a folder (``./my_arm``, ``/x/y``) rather than a scene name."""
    return "/" in scene or os.sep in scene or scene.startswith(".")


def find_scene(scene: str) -> SceneDir:
    """The scene folder of ``scene``: a path to a folder holding ``scene.xml`` (or to the
    ``scene.xml`` itself), else a name looked up in ``$PSCHEMA_SCENES`` then the shipped scenes.

    Raises:
        UnknownNameError: no such scene (the known names are suggested).
    """
    if is_scene_path(scene):
        p = Path(scene).expanduser()
        if p.is_file() and p.name in (SCENE_FILE, SPEC_FILE):
            p = p.parent
        if (p / SCENE_FILE).is_file():
            return SceneDir(p.resolve().name, p.resolve())
        raise UsageError(f"{scene}: no {SCENE_FILE} there (a scene folder holds {SCENE_FILE} and "
                         f"{SPEC_FILE}; scenes by name: {', '.join(library.scenes())})")
    xml = library.scene_file(scene)
    return SceneDir(scene, xml.parent)


# --------------------------------------------------------------------------- loading


def load_robot_spec(path: Path) -> RobotSpec:
    """Read and validate a ``robot.yaml``.

    Raises:
        CurriculumError: ``file:line:col: dotted.path: message`` (exit 2).
    """
    return _load(path.resolve(), path.stat().st_mtime_ns if path.exists() else 0)


@lru_cache(maxsize=32)
def _load(path: Path, _mtime: int) -> RobotSpec:
    from pschema.curriculum.loader import _translate

    root = read_yaml(path)
    try:
        spec = RobotSpec.model_validate(to_plain(root))
    except ValidationError as exc:
        raise _translate(exc, root) from None
    _check_refs(spec, root)
    _check_values(spec, root)
    return spec


#: at most this many values along one grid joint (a tiny step makes a repertoire of millions)
MAX_GRID_VALUES = 1000
#: camera images: each side in pixels
IMAGE_SIDE = (16, 4096)


def _check_values(spec: RobotSpec, root: Node) -> None:
    """Values, not just types: ranges, ordered limits, positive steps, image sizes, and the
    defaults of the parameters standing for numbers — each at its ``file:line:col``."""
    defaults = spec.defaults()

    def where(path: tuple[Any, ...]) -> tuple[Src, tuple[Any, ...]]:
        _, src, found = locate(root, path)
        return src, found

    def number(path: tuple[Any, ...], value: Any) -> float:
        if isinstance(value, str) and value.startswith("$") and value[1:] in defaults:
            d = defaults[value[1:]]
            if isinstance(d, bool) or not isinstance(d, (int, float)):
                ppath = ("params", value[1:], "default")
                src, found = where(ppath)
                if found != ppath:
                    src, found = where(path)
                raise fail(src, found, f"{d!r} is not a number (the parameter is used as "
                           f"{'.'.join(map(str, path))})")
            return float(d)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            src, found = where(path)
            raise fail(src, found, f"{value!r} is not a number")
        return float(value)

    def check(path: tuple[Any, ...], value: Any, *, gt: float | None = None,
              ge: float | None = None, le: float | None = None, integer: bool = False) -> float:
        x = number(path, value)
        src, found = where(path)
        shown = f"{value} = {x:g}" if isinstance(value, str) else f"{x:g}"
        if not math.isfinite(x):
            raise fail(src, found, f"{shown} is not a finite number")
        if gt is not None and not x > gt:
            raise fail(src, found, f"{shown} must be more than {gt:g}")
        if ge is not None and not x >= ge:
            raise fail(src, found, f"{shown} must be {ge:g} or more")
        if le is not None and not x <= le:
            raise fail(src, found, f"{shown} must be at most {le:g}")
        if integer and x != int(x):
            raise fail(src, found, f"{shown} must be a whole number")
        return x

    def pair(path: tuple[Any, ...], value: Any) -> tuple[Any, Any]:
        v = value
        if isinstance(v, str) and v.startswith("$"):
            v = defaults.get(v[1:])
        if not isinstance(v, (list, tuple)) or len(v) != 2:
            ppath = ("params", str(value)[1:], "default") if isinstance(value, str) else path
            src, found = where(ppath)
            raise fail(src, found, f"{v!r} is not a pair of numbers [a, b]")
        return v[0], v[1]

    def ordered(path: tuple[Any, ...], value: Any, unit: str) -> tuple[float, float]:
        a, b = pair(path, value)
        lo, hi = check((*path, 0), a), check((*path, 1), b)
        if not lo < hi:
            src, found = where(path)
            raise fail(src, found, f"limits [{lo:g}, {hi:g}] are not in order: give [low, high] "
                       f"with low < high ({unit})")
        return lo, hi

    acts, perc, body = spec.actions, spec.perception, spec.body
    if acts is not None and acts.grid is not None:
        for i, j in enumerate(acts.grid.joints):
            base = ("actions", "grid", "joints", i)
            lo, hi = ordered((*base, "limits_deg"), j.limits_deg, "degrees, or metres for a "
                             "slide joint")
            step = check((*base, "step_deg"), j.step_deg, gt=0)
            n = int((hi - lo) / step) + 1
            if n > MAX_GRID_VALUES:
                src, found = where((*base, "step_deg"))
                raise fail(src, found, f"a step of {step:g} makes {n} values between {lo:g} and "
                           f"{hi:g} (at most {MAX_GRID_VALUES}); give a larger step")
    if acts is not None and acts.reach is not None:
        for k in ("hand_radius", "hover_gap", "lift_gap"):
            check(("actions", "reach", k), getattr(acts.reach, k), ge=0)
    if perc is not None:
        w, h = pair(("perception", "image_size"), perc.image_size)
        for i, v in enumerate((w, h)):
            check(("perception", "image_size", i), v, ge=IMAGE_SIDE[0], le=IMAGE_SIDE[1],
                  integer=True)
        check(("perception", "fields", "radius_px"), perc.fields.radius_px, gt=0)
        check(("perception", "fields", "id_max"), perc.fields.id_max, ge=1, integer=True)
        if perc.gaze is not None:
            g = perc.gaze
            check(("perception", "gaze", "step_deg"), g.step_deg, gt=0)
            for k in ("az_limits_deg", "el_limits_deg"):
                ordered(("perception", "gaze", k), getattr(g, k), "degrees")
        if perc.memory is not None:
            check(("perception", "memory", "forget_after"), perc.memory.forget_after, ge=0)
    if body is not None:
        check(("body", "touch", "within"), body.touch.within, gt=0)
        check(("body", "clearance", "xy"), body.clearance.xy, ge=0)
        check(("body", "clearance", "z"), body.clearance.z, ge=0)
        for i, ko in enumerate(body.keep_out):
            check(("body", "keep_out", i, "r"), ko.r, gt=0)
        for i, kb in enumerate(body.keep_out_boxes):
            check(("body", "keep_out_boxes", i, "half_x"), kb.half_x, gt=0)
        if body.reach is not None:
            check(("body", "reach", "fraction"), body.reach.fraction, gt=0, le=1)
    if spec.hook is None:
        ts = spec.table.size
        a, b = pair(("table", "size"), ts)
        for i, v in enumerate((a, b)):
            check(("table", "size", i) if not isinstance(ts, str) else ("table", "size"), v, gt=0)
        sv = spec.table.survey
        check(("table", "survey", "nudge_mm"), sv.nudge_mm, gt=0)
        check(("table", "survey", "nudge_steps"), sv.nudge_steps, ge=0, integer=True)
        check(("table", "survey", "far_grid_mm"), sv.far_grid_mm, gt=0)


def check_joint_ranges(spec: RobotSpec, spec_file: Path, model: Any, params: dict[str, Any],
                       slide: Callable[[str], bool]) -> None:
    """The grid limits, held values and poses inside the MJCF joints' ranges
    (``range`` of a ``limited`` joint), at the spec's ``file:line:col``."""
    acts, body = spec.actions, spec.body
    if acts is None or acts.grid is None or body is None:
        return
    values: list[tuple[str, tuple[Any, ...], Any]] = []
    for i, j in enumerate(acts.grid.joints):
        lims = resolve_value(j.limits_deg, params)
        for k in (0, 1):
            values.append((j.joint, ("actions", "grid", "joints", i, "limits_deg", k), lims[k]))
    values += [(n, ("actions", "grid", "hold_deg", n), v) for n, v in acts.grid.hold_deg.items()]
    for pose, degs in acts.poses.items():
        values += [(n, ("actions", "poses", pose, n), v) for n, v in degs.items()]
    # not rest_deg: the rest pose is set kinematically, out of view, and may lie beyond the
    # range the motors reach (tests/body/test_spec.py's gantry parks its finger off the table)
    for joint, path, raw in values:
        jid = model.joint(joint).id
        if not int(model.jnt_limited[jid]):
            continue
        lo, hi = (float(x) for x in model.jnt_range[jid])
        v = float(resolve_value(raw, params))
        q = v if slide(joint) else math.radians(v)
        if not (lo - 1e-9 <= q <= hi + 1e-9):
            shown = (f"[{lo:g}, {hi:g}] m" if slide(joint)
                     else f"[{math.degrees(lo):g}, {math.degrees(hi):g}] degrees")
            raise spec_error(spec_file, path, f"{v:g} is outside the range of joint {joint!r}, "
                             f"{shown} in {spec.scene}")


def spec_of(scene: str) -> RobotSpec:
    """The spec of a scene; a scene folder without ``robot.yaml`` is an error naming the file."""
    d = find_scene(scene)
    if not d.spec_file.is_file():
        raise CurriculumError(
            f"{display_path(d.spec_file)}: cannot read: no robot spec beside {SCENE_FILE} "
            "(see docs/ROBOTS.md)")
    return load_robot_spec(d.spec_file)


def _check_refs(spec: RobotSpec, root: Node) -> None:
    """Every ``$param`` names a declared parameter; a robot without a hook has its sections."""
    declared = set(spec.defaults())

    def walk(node: Node, path: tuple[Any, ...]) -> None:
        if node.is_map:
            for k, v in node.value.items():
                if path == () and k == "params":
                    continue
                walk(v, (*path, k))
        elif node.is_list:
            for i, v in enumerate(node.value):
                walk(v, (*path, i))
        elif isinstance(node.value, str) and node.value.startswith("$"):
            name = node.value[1:]
            if name not in declared:
                from pschema.errors import suggest

                raise fail(node.src, path, f"unknown parameter {node.value!r}{suggest(name, sorted(declared))}"
                           " (declare it under params: with a default and a doc)")

    walk(root, ())
    if spec.hook is None:
        for section in ("actions", "perception", "body"):
            if getattr(spec, section) is None:
                _, src, path = locate(root, (section,), missing=True)
                raise fail(src, path, f"missing required key {section!r} (a robot without a "
                           "hook declares its actions, perception and body)")
        acts, perc = spec.actions, spec.perception
        assert acts is not None and perc is not None
        if (acts.grid is None) == (acts.reach is None):
            _, src, path = locate(root, ("actions",))
            raise fail(src, path, "declare exactly one of actions.grid (a joint grid) or "
                       "actions.reach (reaches in gaze coordinates, with perception.gaze)")
        if acts.gripper is not None and acts.gripper.lift == "reach" and acts.reach is None:
            _, src, path = locate(root, ("actions", "gripper", "lift"))
            raise fail(src, path, "gripper.lift: reach needs actions.reach (a raised reach "
                       "carries the block); a joint-grid robot lifts at the grasp (lift: grasp)")
        if (acts.reach is None) != (perc.gaze is None):
            _, src, path = locate(root, ("actions", "reach") if acts.reach is not None else ("perception", "gaze"))
            raise fail(src, path, "actions.reach and perception.gaze go together: reaches are "
                       "learnt in gaze coordinates")
        table_size = spec.table.size
        if isinstance(table_size, str) and table_size[1:] not in declared:
            raise fail(root.src, ("table", "size"), f"unknown parameter {table_size!r}; "
                       "declare table_size under params")


def spec_error(spec_file: Path, path: tuple[Any, ...], message: str) -> CurriculumError:
    """A problem found after validation (a name the MJCF lacks), at its ``file:line:col``."""
    root = read_yaml(spec_file)
    node, src, found = locate(root, path)
    if node is not None and found != path and path and node.is_map and path[-1] in node.key_src:
        src = node.key_src[path[-1]]  # a key of a mapping (rest_deg: {joint: ...})
        found = path
    return fail(src, found, message)


def resolve_value(value: Any, params: dict[str, Any]) -> Any:
    """``$name`` -> ``params[name]`` (recursively through lists and tuples)."""
    if isinstance(value, str) and value.startswith("$"):
        return params[value[1:]]
    if isinstance(value, (list, tuple)):
        return type(value)(resolve_value(v, params) for v in value)
    return value
