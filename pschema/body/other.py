"""The caregiver's visible arm (issue 26; §3.8, §6.2.5; docs/OBSERVING.md).

Exp. 13's other agent is a cyan palm that appears on a block. A curriculum that asks for a
*visible* other agent (``other_agent: {act: ..., hand: visible}``) gets a whole arm: a forearm
reaching in from the caregiver's side of the table and two fingers, mocap bodies of
``scenes/common/blocks.xml`` driven kinematically here, which really touch, grasp, push and move
blocks, and which the robot's cameras see. Perception still reports only what it did before —
the cyan palm as ``visual(id=other_hand)`` and what the other's hand does to a block as
``touch(id, by=other)`` and, while its fingers hold one, ``holding(id, by=other)`` — identically
in ``rendered`` and ``state`` mode (the arm and fingers are skin-coloured, too unsaturated to be
a colour blob).

Every act starts from the arm out of view and ends with it withdrawn, so a curriculum that does
not ask for it never sees it (and no shipped curriculum's log changes).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import mujoco
import numpy as np

from pschema.body.scene import BLOCK_HALF
from pschema.errors import EmbodimentError, UsageError

if TYPE_CHECKING:
    from pschema.body.base import MujocoEmbodiment

#: what the visible hand can do to a block
ACTS = ("touch", "grasp", "push", "move")
#: the palm's centre above a block's centre while it rests on it (as Exp. 13's hand)
PALM_ABOVE = BLOCK_HALF + 0.017
FINGER_HALF = 0.004
PUSH_DISTANCE = 0.06  # m, towards the robot
PUSH_STEPS = 60
PARK = {"other_arm": (3.0, 3.8, -0.6), "other_finger_l": (3.1, 3.8, -0.6),
        "other_finger_r": (3.2, 3.8, -0.6)}


class OtherArm:
    """The visible arm of one embodiment: poses of its mocap bodies, and the acts."""

    def __init__(self, body: MujocoEmbodiment) -> None:
        self.body = body
        m = body.model
        try:
            self.mocap = {n: int(m.body(n).mocapid[0]) for n in PARK}
        except KeyError as exc:
            raise UsageError("the scene has no visible other arm (other_arm, other_finger_l, "
                             "other_finger_r in scenes/common/blocks.xml)") from exc
        self.fingers = [m.geom("other_finger_l_geom").id, m.geom("other_finger_r_geom").id]
        self.palm = body.other_geom
        self.holding: str | None = None  # the block its fingers hold

    # -- poses -------------------------------------------------------------------------------
    def _pose(self, palm: np.ndarray, fingers: str, block: np.ndarray | None = None) -> None:
        """Palm at ``palm``; forearm behind it on the caregiver's side (+y); fingers
        ``together`` in front of the palm, or ``around`` the block's sides (a grasp)."""
        d = self.body.data
        d.mocap_pos[self.body.other_mocap] = palm
        d.mocap_pos[self.mocap["other_arm"]] = palm + np.array([0.0, 0.014, 0.006])
        if fingers == "behind":  # side by side, low, pushing in -y
            left, right = palm + [-0.008, 0.0, -PALM_ABOVE], palm + [0.008, 0.0, -PALM_ABOVE]
        elif fingers == "around" and block is not None:
            off = BLOCK_HALF + FINGER_HALF + 0.001
            left, right = block + [-off, 0.0, 0.0], block + [off, 0.0, 0.0]
        else:  # resting on the block's top, ahead of the palm
            left = palm + [-0.006, -0.014, 0.004]
            right = palm + [0.006, -0.014, 0.004]
        d.mocap_pos[self.mocap["other_finger_l"]] = left
        d.mocap_pos[self.mocap["other_finger_r"]] = right

    def park(self) -> None:
        for n, p in PARK.items():
            self.body.data.mocap_pos[self.mocap[n]] = p
        self.holding = None
        self.body._clear_other()
        mujoco.mj_forward(self.body.model, self.body.data)

    def _check(self, name: str) -> np.ndarray:
        self.body._check_object(name)
        if name not in self.body.present_objects():
            raise EmbodimentError(f"{name} is not on the table, so no one can {name!r} it")
        return self.body.physics.object_pos(name)

    # -- acts ----------------------------------------------------------------------------------
    def approach(self, name: str) -> None:
        """The hand comes to rest on ``name`` (the touch; also the start of a grasp)."""
        p = self._check(name)
        self._pose(p + [0.0, 0.0, PALM_ABOVE], "together")
        self.body._other = name
        mujoco.mj_forward(self.body.model, self.body.data)

    def close(self, name: str) -> None:
        """The fingers close round the block's sides: it is held (a grasp, no lift, as the
        robot's own grasp holds a block where it is, §5.5)."""
        p = self._check(name)
        self._pose(p + [0.0, 0.0, PALM_ABOVE], "around", p)
        self.body._other = name
        self.holding = name
        mujoco.mj_forward(self.body.model, self.body.data)

    def push(self, name: str) -> None:
        """The fingers come down behind the block (caregiver's side) and slide it towards the
        robot: the fingers collide, so the block moves by contact, then comes to rest."""
        p = self._check(name)
        m, d = self.body.model, self.body.data
        start = p + [0.0, BLOCK_HALF + 0.004 + FINGER_HALF + 0.002, 0.0]
        start[2] = p[2] + 0.004
        self._fingers_collide(True)
        try:
            for k in range(PUSH_STEPS + 1):
                c = start + [0.0, -PUSH_DISTANCE * k / PUSH_STEPS, 0.0]
                self._pose(c + [0.0, 0.0, PALM_ABOVE], "behind")
                mujoco.mj_step(m, d)
            self.body.physics.settle()
        finally:
            self._fingers_collide(False)
        self.body._other = None
        self._where_now(name)

    def _fingers_collide(self, on: bool) -> None:
        """Switch the fingers' contacts (geom and body filters: MuJoCo's broad phase reads
        the body's, compiled from its geoms)."""
        m = self.body.model
        for g in self.fingers:
            m.geom_contype[g] = m.geom_conaffinity[g] = int(on)
            b = m.geom_bodyid[g]
            m.body_contype[b] = m.body_conaffinity[b] = int(on)

    def move(self, name: str, to: tuple[float, float, float]) -> None:
        """Grasp the block, carry it (kinematically, as the robot's virtual grasp) and put it
        down at ``to``; the hand withdraws."""
        self.close(name)
        p = self._check(name)
        target = np.array(to, float)
        self.body._collide(name, False)
        try:
            for k in range(1, 31):
                s = k / 30
                lift = 0.05 * np.sin(np.pi * s)
                c = p + (target - p) * s + [0.0, 0.0, lift]
                self.body.physics.set_object(name, c)
                self._pose(c + [0.0, 0.0, PALM_ABOVE], "around", c)
                mujoco.mj_step(self.body.model, self.body.data)
            self.body.physics.set_object(name, target)
        finally:
            self.body._collide(name, True)
        self.body.physics.settle()
        self.park()
        self._where_now(name)

    def _where_now(self, name: str) -> None:
        """The caregiver's bookkeeping of where a block is, after the other moved it."""
        from pschema.body.protocol import Location

        p = self.body.physics.object_pos(name)
        loc = Location(f"moved-{name}", (float(p[0]), float(p[1]), float(p[2])), 0, True)
        self.body._where[name] = self.body._relabel(loc)
        mujoco.mj_forward(self.body.model, self.body.data)


def arm_of(body: MujocoEmbodiment) -> OtherArm:
    """The body's visible arm (made on first use)."""
    arm = getattr(body, "_other_arm", None)
    if arm is None:
        arm = OtherArm(body)
        body._other_arm = arm  # type: ignore[attr-defined]
    return arm


def frame_png(body: MujocoEmbodiment) -> tuple[str, bytes]:
    """(camera name, PNG bytes) of what the robot's first perception camera sees now: the
    table, the blocks, the hands and the caregiver's arm (geom groups 0-1)."""
    import cv2

    name, img = next(iter(body.camera_images().items()))
    ok, buf = cv2.imencode(".png", img[:, :, ::-1])
    if not ok:  # pragma: no cover - OpenCV encodes any RGB frame
        raise EmbodimentError("could not encode a camera frame as PNG")
    return name, buf.tobytes()
