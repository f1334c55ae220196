"""Robots from installed model packages (``robot.yaml`` ``model:``; docs/BODY.md "Robots from
model packages").

A scene's ``scene.xml`` holds the table, the blocks and a mount site; the robot itself is a
model an installed Python package ships — a URDF (the official iCub of ``icub-models``) or an
MJCF (the Kinova Jaco of ``dm-control``) — found by resource path among the package's files,
never copied into this repository (their licences differ from ours). It is composed with the
scene through MuJoCo's ``MjSpec``: parsed, further models attached at its named sites (the Jaco's
hand at the arm's ``wristsite``), then attached at the scene's mount site with a mount pose
relative to the table. What the model lacks that the thesis's body has (§4.2.1: the iCub's eye
joints and cameras, a yellow hand marker for the virtual grasp, §5.1.2) is added from MJCF
fragments beside ``robot.yaml`` (``model.add``, each saying why). The model's own geoms are put
in the link group the perception cameras do not render, without contacts, and its bodies
compensate gravity: the arm is driven kinematically as our own robots' are (§4.3).
"""

from __future__ import annotations

import contextlib
import importlib.metadata as md
import re
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from pschema.errors import UsageError

#: the optional extra of pyproject.toml that installs the model packages
EXTRA = "models"
#: MJCF geom group of robot links (not rendered by the perception cameras; pschema.body.camera)
LINK_GROUP = 2
#: damping (N m s/rad) of the model's joints: the joints no motion drives (the torso, the other
#: arm) hold still under the small forces of the arm's kinematic motion
JOINT_DAMPING = 50.0


class MissingModelPackage(UsageError):
    """A scene needs a Python package that is not installed (one line naming the extra)."""


def package_file(package: str, resource: str, scene: str) -> Path:
    """The installed file of distribution ``package`` whose path ends with ``resource``.

    Raises:
        MissingModelPackage: the package is not installed (names ``pip install 'pschema[models]'``).
        UsageError: it is installed but ships no such file.
    """
    try:
        dist = md.distribution(package)
    except md.PackageNotFoundError:
        raise MissingModelPackage(
            f"scene {scene!r} needs the Python package {package!r}, which is not installed: "
            f"pip install 'pschema[{EXTRA}]' (or make install)") from None
    want = resource.strip("/")
    for f in dist.files or []:
        if str(f).replace("\\", "/").endswith(want):
            return Path(str(dist.locate_file(f))).resolve()
    raise UsageError(f"scene {scene!r}: the package {package} {dist.version} ships no file "
                     f"ending {resource!r}")


def _load_model(path: Path, fmt: str, mesh_dir: str | None) -> mujoco.MjSpec:
    if fmt == "urdf":
        # MuJoCo reads a URDF given a <mujoco><compiler/> block: meshes by base name from the
        # package's mesh folder, visual geoms kept, fixed links kept as bodies (named frames)
        text = path.read_text(encoding="utf-8")
        meshes = (path.parent / mesh_dir).resolve() if mesh_dir else path.parent
        block = (f'<mujoco><compiler meshdir="{meshes}" strippath="true" discardvisual="false" '
                 'balanceinertia="true" fusestatic="false"/></mujoco>')
        text = re.sub(r"(<robot\b[^>]*>)", lambda m: m.group(1) + block, text, count=1)
        return mujoco.MjSpec.from_string(text)
    spec = mujoco.MjSpec.from_file(str(path))
    if spec.meshdir and not Path(spec.meshdir).is_absolute():
        spec.meshdir = str((path.parent / spec.meshdir).resolve())
    return spec


@contextlib.contextmanager
def quiet_attach() -> Iterator[None]:
    """Compile without MuJoCo's "attaching a spec with an empty prefix" warning: the model's
    names are kept as its package writes them (robot.yaml names its joints so)."""
    old = mujoco.get_mju_user_warning()

    def warn(msg: str) -> None:
        if "empty prefix" not in msg:
            (old or (lambda m: print(f"WARNING: {m}")))(msg)

    mujoco.set_mju_user_warning(warn)
    try:
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message=".*empty prefix.*")
            yield
    finally:
        mujoco.set_mju_user_warning(old)


def _quat_deg(euler_deg: Any) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_euler2Quat(q, np.radians(np.asarray(euler_deg, float)), "xyz")
    return q


def compose(scene: mujoco.MjSpec, model: Any, spec_dir: Path, scene_name: str) -> None:
    """Attach ``model`` (a :class:`pschema.body.spec.Model`) into ``scene`` at its mount site."""
    with quiet_attach():
        _compose(scene, model, spec_dir, scene_name)


def _compose(scene: mujoco.MjSpec, model: Any, spec_dir: Path, scene_name: str) -> None:
    path = package_file(model.package, model.resource, scene_name)
    fmt = model.format or ("urdf" if path.suffix.lower() == ".urdf" else "mjcf")
    robot = _load_model(path, fmt, model.mesh_dir)
    for part in model.attach:
        ppath = package_file(part.package or model.package, part.resource, scene_name)
        child = _load_model(ppath, "mjcf", None)
        site = robot.site(part.site)
        if site is None:
            raise UsageError(f"scene {scene_name!r}: the model has no site {part.site!r} to attach "
                             f"{part.resource} at")
        robot.attach(child, site=site, prefix=part.prefix)
    # the model's own parts: links perception does not see, no contacts, weightless (kinematic)
    for g in robot.geoms:
        g.group, g.contype, g.conaffinity = LINK_GROUP, 0, 0
    if model.add:
        _add_parts(robot, model, spec_dir, scene_name)
    # weightless, the parts added too: an added body's weight (the eyes on the head) would
    # otherwise pull the joints no motion drives (the torso, the neck's roll) over time
    for b in robot.bodies:
        b.gravcomp = 1.0
    # and held where they are: a joint no motion drives stays put (a driven one is set each step)
    for j in robot.joints:
        j.damping = np.full(np.shape(j.damping), JOINT_DAMPING) if np.ndim(j.damping) else JOINT_DAMPING
    if model.posture:  # after the parts: they are fixed to their bodies, and lean with them
        _set_posture(robot, model, scene_name)
    site = scene.site(model.mount.site)
    if site is None:
        raise UsageError(f"scene {scene_name!r}: scene.xml has no site {model.mount.site!r} to "
                         "mount the robot at")
    frame = scene.worldbody.add_frame(pos=site.pos, quat=site.quat)
    inner = frame.add_frame(pos=list(model.mount.pos), quat=_quat_deg(model.mount.euler_deg))
    scene.attach(robot, frame=inner, prefix=model.prefix)


def _add_parts(robot: mujoco.MjSpec, model: Any, spec_dir: Path, scene_name: str) -> None:
    """Attach each ``model.add`` fragment to its body, its frame aligned with the world at the
    model's rest pose after mounting (so the fragment is written in table coordinates)."""
    compiled = robot.compile()
    data = mujoco.MjData(compiled)
    mujoco.mj_kinematics(compiled, data)
    mount = np.zeros(9)
    mujoco.mju_quat2Mat(mount, _quat_deg(model.mount.euler_deg))
    mount_m = mount.reshape(3, 3)
    for add in model.add:
        body = robot.body(add.to)
        if body is None:
            raise UsageError(f"scene {scene_name!r}: model.add: the model has no body {add.to!r}")
        # world rotation of the body at rest = mount @ R_body; the fragment is world-aligned
        r_body = mount_m @ data.xmat[compiled.body(add.to).id].reshape(3, 3)
        local = r_body.T  # world-aligned axes expressed in the body's frame
        q = np.zeros(4)
        mujoco.mju_mat2Quat(q, local.flatten())
        pos = local @ np.asarray(add.pos, float)
        frag = mujoco.MjSpec.from_file(str(spec_dir / add.file))
        if add.local:
            pos, q = np.asarray(add.pos, float), np.array([1.0, 0.0, 0.0, 0.0])
        frame = body.add_frame(pos=pos, quat=q)
        frame.attach_body(frag.worldbody.first_body(), "", "")
        for b in list(frag.worldbody.bodies)[1:]:
            frame.attach_body(b, "", "")




def _set_posture(robot: mujoco.MjSpec, model: Any, scene_name: str) -> None:
    """Bake ``model.posture`` (joint -> degrees) into the model as its rest configuration: each
    joint's body turned about the joint's axis by that angle and the joint's reference set to it
    (MuJoCo measures a hinge from ``ref``), so a reset, and the babbling's private data, start
    in that posture with the joint reading its real angle; the joint's range is unchanged."""
    for name, deg in model.posture.items():
        j = robot.joint(name)
        if j is None:
            raise UsageError(f"scene {scene_name!r}: model.posture: the model has no joint {name!r}")
        rad = float(np.radians(float(deg)))
        value = float(deg) if robot.compiler.degree else rad
        lo, hi = (float(v) for v in j.range)
        if j.type != mujoco.mjtJoint.mjJNT_HINGE or np.any(np.asarray(j.pos, float)) or (
                hi > lo and not lo - 1e-9 <= value <= hi + 1e-9):
            raise UsageError(f"scene {scene_name!r}: model.posture.{name}: {deg} deg must be "
                             "within the range of a hinge anchored at its body's origin")
        axis = np.asarray(j.axis, float) / np.linalg.norm(j.axis)
        turn, q = np.zeros(4), np.zeros(4)
        mujoco.mju_axisAngle2Quat(turn, axis, rad)
        mujoco.mju_mulQuat(q, np.asarray(j.parent.quat, float), turn)
        j.parent.quat = q
        j.ref = value

