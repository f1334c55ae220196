"""The Adept arm embodiment (thesis §4.1, appendix A.1): joint-grid moves, overhead camera, fields."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from pschema.agent.observation import Action, Observation, Ontology, WorldState
from pschema.body.base import MujocoEmbodiment
from pschema.body.camera import Camera, find_blobs
from pschema.body.fields import VisualFields
from pschema.body.protocol import Location
from pschema.body.scene import BLOCK_HALF
from pschema.errors import EmbodimentError

FINGER_COLOUR = "magenta"  # rendered marker hue; reported as the thesis's "green" finger
OTHER_COLOUR = "cyan"


@dataclass(frozen=True)
class JointConfig:
    """One grid configuration: the action's two joint values and the three joint targets."""

    j1_deg: float
    j2_deg: float
    joints: tuple[float, float, float]  # j1, lift, j2 in radians
    pointing: bool

    @property
    def action(self) -> Action:
        return Action.of("move", j1=round(math.radians(self.j1_deg), 2), j2=round(math.radians(self.j2_deg), 2))


class Adept(MujocoEmbodiment):
    """A planar two-joint arm whose finger touches, and (raised) points at, table objects."""

    name = "adept"

    def __init__(self, params: dict[str, Any], perception: str, seed: int) -> None:
        super().__init__(params, perception, seed)
        self.ontology = Ontology(self_ids=frozenset({("visual", "id", "finger")}))
        w, h = params["image_size"]
        self.camera = Camera(self.model, "overhead", int(w), int(h))
        self.qadr = np.array([self.model.joint(j).qposadr[0] for j in ("j1", "lift", "j2")])
        self.finger_geom = self.model.geom("finger_tip").id
        self.shoulder = self.model.body("shoulder").pos.copy()
        self.reach = float(self.model.body("forearm").pos[0] + self.model.body("finger").pos[0])
        self.configs = self._grid()
        self.rest = JointConfig(-90.0, 0.0, (math.radians(-90.0), 0.0, 0.0), False)
        self._by_action = {c.action: c for c in self.configs}
        self._actions = list(self._by_action)  # built once: actions() is called every step
        if len(self._by_action) != len(self.configs):
            raise EmbodimentError("joint grid rounds two configurations to the same action")
        self._locs = self._survey()
        self.reset(seed)

    # -- joint grid (§5.1.1, Fig. 4.4) ---------------------------------------------------------
    def _grid(self) -> list[JointConfig]:
        p = self.params
        step = float(p["grid_step_deg"])
        lo1, hi1 = p["j1_limits_deg"]
        lo2, hi2 = p["j2_limits_deg"]
        j1s = np.arange(lo1, hi1 + 1e-9, step)
        j2s = np.arange(lo2, hi2 + 1e-9, step)
        near, far = [], []
        for a in j1s:
            for b in j2s:
                c = JointConfig(float(a), float(b), (math.radians(a), 0.0, math.radians(b)), False)
                if self._valid(c):
                    near.append(c)
            for k, lift in enumerate(p["lift_levels_deg"], start=1):
                # the manifold curves up past the straight-elbow limit: j2 = -k steps lifts the finger
                c = JointConfig(float(a), lo2 - k * step, (math.radians(a), math.radians(lift), math.radians(lo2)), True)
                if self._valid(c):
                    far.append(c)
        return near + far

    def _finger_at(self, joints: tuple[float, float, float]) -> np.ndarray:
        self.data.qpos[self.qadr] = joints
        mujoco.mj_kinematics(self.model, self.data)
        return self.data.geom_xpos[self.finger_geom].copy()

    def _valid(self, c: JointConfig) -> bool:
        pos = self._finger_at(c.joints)
        return bool(pos[1] >= self.params["workspace_min_y"])

    def actions(self) -> list[Action]:
        return list(self._actions)

    # -- the canonical field layout and placement spots ----------------------------------------
    def _survey(self) -> dict[str, list[Location]]:
        """Where the finger is seen for each configuration, in initial-learning order.

        §5.2: a placed object must remind the robot of "seeing its own hand in the location the
        object now occupies", so a reachable spot is one where the finger of the configuration
        that made a field touches the block *and* the block is seen in that field. Directly under
        the finger the block's centre can project nearer a neighbouring field (it sits lower
        than the fingertip, and the camera looks obliquely): the spot is then nudged, by the
        smallest offset on a 2 mm grid that keeps the touch, until the block is seen in the field.
        """
        mujoco.mj_resetData(self.model, self.data)
        fields = VisualFields(float(self.params["field_radius_px"]), self.seed, int(self.params["field_id_max"]))
        made: list[tuple[JointConfig, int, np.ndarray, tuple[float, float]]] = []
        self.finger_uv: dict[Action, tuple[float, float]] = {}
        for c in self.configs:
            pos = self._finger_at(c.joints)
            mujoco.mj_camlight(self.model, self.data)
            uv = self.camera.project(self.data, pos)[0]
            if not self.camera.in_view(uv):
                raise EmbodimentError(f"configuration {c.action} puts the finger outside the camera image")
            self.finger_uv[c.action] = (float(uv[0]), float(uv[1]))
            n = len(fields.ids)
            f = fields.finger((float(uv[0]), float(uv[1])))
            if len(fields.ids) > n:
                made.append((c, f, pos, (float(uv[0]), float(uv[1]))))
        near: list[Location] = []
        far: list[Location] = []
        self.field_config = {f: c.action for c, f, _, _ in made}  # the configuration that made each field
        for c, f, pos, uv in made:
            if c.pointing:
                o, d = self.camera.ray(self.data, np.asarray(uv))
                t = (BLOCK_HALF - o[2]) / d[2]
                xyz = o + t * d
                far.append(Location(f"far-{len(far) + 1}", _r3(xyz), f, False))
            else:
                spot = self._touch_spot(c, f, pos, fields)
                if spot is not None:
                    near.append(Location(f"near-{len(near) + 1}", spot, f, True))
        self.physics.reset()
        self.survey_fields = fields
        return {"reachable": near, "unreachable": far}

    def _touch_spot(
        self, c: JointConfig, field: int, pos: np.ndarray, fields: VisualFields
    ) -> tuple[float, float, float] | None:
        """The spot nearest the finger where configuration ``c`` touches a block seen in ``field``."""
        probe = self.physics.objects[0]
        self._finger_at(c.joints)
        step, k = 0.002, 8
        offsets = sorted(((i * step, j * step) for i in range(-k, k + 1) for j in range(-k, k + 1)),
                         key=lambda o: (o[0] ** 2 + o[1] ** 2, o))
        for dx, dy in offsets:
            xyz = _r3((pos[0] + dx, pos[1] + dy, BLOCK_HALF))
            self.physics.set_object(probe, xyz)
            mujoco.mj_kinematics(self.model, self.data)
            uv = self.camera.project(self.data, np.asarray(xyz))[0]
            if fields.lookup((float(uv[0]), float(uv[1]))) != field:
                continue
            if self.physics.touching(self.finger_geom, [probe]):
                return xyz
        return None

    # -- acting --------------------------------------------------------------------------------
    def reset(self, seed: int) -> None:
        self.seed = seed
        self.fields = VisualFields(float(self.params["field_radius_px"]), seed, int(self.params["field_id_max"]))
        self._reset_world()
        # the arm starts pointing back behind the back-plane, out of the camera's view, so the
        # first move of initial learning is seen to put the finger in a field like every other
        # (§4.1.2: a field is formed "whenever it sees its end effector outside of any existing
        # fields"); starting on the first grid configuration would leave that field unlearnt
        self.config = self.rest
        self.data.qpos[self.qadr] = self.config.joints
        mujoco.mj_forward(self.model, self.data)

    def execute(self, action: Action, during: Callable[[float], None] | None = None) -> None:
        c = self._by_action.get(action)
        if c is None:
            raise self._unknown_action(action)
        self._clear_other()
        start = self.data.qpos[self.qadr].copy()
        self._step_motion(self.qadr, start, np.array(c.joints), int(self.params["motion_steps"]), during)
        self.config = c

    def place_problem(self, name: str, location: Location) -> str | None:
        x, y, _ = location.xyz
        xyz = (float(x), float(y), BLOCK_HALF)
        if y < 0.03 or math.hypot(x - self.shoulder[0], y - self.shoulder[1]) < 0.06:
            return f"cannot place {name} at ({x:.3f}, {y:.3f}): inside the robot (its base or back-plane)"
        problem = self._table_problem(name, xyz)
        if problem is not None:
            return problem
        if self._finger_over(xyz):
            return f"cannot place {name} at ({x:.3f}, {y:.3f}): inside the robot (under its finger)"
        return None

    def _do_place(self, name: str, location: Location) -> None:
        x, y, _ = location.xyz
        xyz = (float(x), float(y), BLOCK_HALF)
        self._put(name, Location(location.name, xyz, location.label, self._reachable(xyz)))

    def _finger_over(self, xyz: tuple[float, float, float]) -> bool:
        f = self.data.geom_xpos[self.finger_geom]
        return abs(f[0] - xyz[0]) < BLOCK_HALF and abs(f[1] - xyz[1]) < BLOCK_HALF and f[2] < 2 * BLOCK_HALF + 0.012

    def _reachable(self, xyz: tuple[float, float, float]) -> bool:
        return math.hypot(xyz[0] - self.shoulder[0], xyz[1] - self.shoulder[1]) <= self.reach + BLOCK_HALF

    def _relabel(self, loc: Location) -> Location:
        return Location(loc.name, loc.xyz, loc.label, self._reachable(loc.xyz))

    # -- perceiving (§4.1.2) ---------------------------------------------------------------------
    def _pixels(self) -> dict[str, tuple[float, float]]:
        names = self.present_objects()
        if self.perception == "rendered":
            w, h = self.params["image_size"]
            img = self.renderer(int(w), int(h)).render(self.data, self.camera.id)
            blobs = find_blobs(img, [*names, FINGER_COLOUR, OTHER_COLOUR])
            out = {n: blobs[n] for n in names if n in blobs}
            if FINGER_COLOUR in blobs:
                out["finger"] = blobs[FINGER_COLOUR]
            if OTHER_COLOUR in blobs:
                out["other_hand"] = blobs[OTHER_COLOUR]
            return out
        pts = {n: self.physics.object_pos(n) for n in names}
        pts["finger"] = self.data.geom_xpos[self.finger_geom].copy()
        if self._other is not None:
            pts["other_hand"] = self.data.mocap_pos[self.other_mocap].copy()
        out = {}
        for n, p in pts.items():
            uv = self.camera.project(self.data, p)[0]
            if self.camera.in_view(uv):
                out[n] = (float(uv[0]), float(uv[1]))
        return out

    #: Is vision lifted? Set by the run from the stage's sense constraints. A robot whose
    #: vision is constrained forms no visual fields: they are formed in the vision-mapping
    #: stage, "whenever it sees its end effector outside of any existing fields" (§4.1.2;
    #: appendix A.1, PSchema 2011 §VI: "In the second stage the vision system is made
    #: available to the robot"), so motor babbling leaves the visual field layout unlearnt.
    vision: bool = True

    def perceive(self) -> WorldState:
        px = self._pixels()
        obs: list[Observation] = []
        seen = px if self.vision else {}  # nothing visual is sensed, so no field is formed
        if "finger" in seen:
            obs.append(Observation("visual", id="finger", colour="green", field=self.fields.finger(px["finger"])))
        for n in self.present_objects():
            if n in seen:
                f = self.fields.lookup(px[n])
                if f is None and self.params["object_fields"]:
                    f = self.fields.finger(px[n])  # a new field where the block is seen
                if f is not None:
                    obs.append(Observation("visual", id=self.ids[n], colour=n, field=f))
        if self.touching() is not None:
            obs.append(Observation("touch"))
        other = self._other_touching()
        if other is not None and "other_hand" in px:
            f = self.fields.lookup(px["other_hand"]) if self.vision else None
            if f is not None:
                obs.append(Observation("visual", id="other_hand", field=f))
            obs.append(Observation("touch", id=self.ids[other], by="other"))
        return WorldState(obs)

    def touching(self) -> str | None:
        """The block the finger's touch sensor is on (margin contact, no force)."""
        hits = self.physics.touching(self.finger_geom, self.present_objects())
        return hits[0] if hits else None

    def cameras(self) -> list[Any]:
        return [self.camera]

    def end_effector(self) -> np.ndarray:
        return np.asarray(self.data.geom_xpos[self.finger_geom]).copy()

    def pointed_at(self) -> str | None:
        if not self.config.pointing or self.touching() is not None:
            return None
        fuv = self.camera.project(self.data, self.data.geom_xpos[self.finger_geom])[0]
        ff = self.fields.lookup((float(fuv[0]), float(fuv[1])))
        for n in self.present_objects():
            p = self.physics.object_pos(n)
            if self._reachable(tuple(p)):
                continue
            uv = self.camera.project(self.data, p)[0]
            if ff is not None and self.fields.lookup((float(uv[0]), float(uv[1]))) == ff:
                return n
        return None

    def held(self) -> str | None:
        return None


def _r3(v: Any) -> tuple[float, float, float]:
    return (round(float(v[0]), 4), round(float(v[1]), 4), round(float(v[2]), 4))
