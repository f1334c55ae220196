"""A robot from its spec alone (``scene.xml`` + ``robot.yaml``, docs/ROBOTS.md).

The Adept's machinery (§4.1) generalised to any arm, the grid strategy of
:class:`pschema.body.hand.HandEmbodiment`: a joint grid over named joints (plus named poses and an
optional pointing plane), one camera whose image is covered lazily by visual fields (§4.1.2), the
effector seen as a colour blob, touch sensing by distance, and, when the spec has a gripper, the
hand's press / virtual grasp / release with ``holding`` and ``stacked`` (§5.1.2, §5.13; the
grasp lifts the held block, ``gripper.lift: grasp``). Placement spots are surveyed from the repertoire (one reachable spot per field a grid
configuration makes, §5.2; unreachable ones from the pointing plane or a table grid).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from pschema.agent.observation import Action, Observation, WorldState
from pschema.body.camera import Camera, layered_blobs, robust_lookup
from pschema.body.fields import VisualFields
from pschema.body.hand import OTHER_COLOUR, HandEmbodiment
from pschema.body.protocol import Location
from pschema.body.scene import BLOCK_HALF
from pschema.body.spec import Grid, RobotSpec, SceneDir, check_joint_ranges
from pschema.errors import EmbodimentError, UnknownNameError


@dataclass(frozen=True)
class Config:
    """One configuration of the repertoire: its action and the driven joints' targets (rad)."""

    action: Action
    joints: tuple[float, ...]
    pointing: bool = False
    grid: bool = True  # a grid configuration (poses are not surveyed for placement spots)


class SpecEmbodiment(HandEmbodiment):
    """Any arm over a table, driven by its :class:`~pschema.body.spec.RobotSpec`: a joint grid
    and visual fields (the grid strategy of :class:`~pschema.body.hand.HandEmbodiment`)."""

    def __init__(self, spec: RobotSpec, scene: SceneDir, params: dict[str, Any], perception: str, seed: int) -> None:
        super().__init__(spec, scene, params, perception, seed)
        assert self.acts.grid is not None  # a gaze robot is pschema.body.gaze.GazeEmbodiment
        self.grid: Grid = self.acts.grid
        self.camera = self._named(Camera, self.perc.camera, "camera", *self.image_size)
        self._id(mujoco.mjtObj.mjOBJ_BODY, self.bodyspec.base, "body", ("body", "base"))
        self._object_fields = bool(self.v(self.perc.fields.object_fields))
        self._touch_by_object = self.bodyspec.touch.report == "object"
        self.joint_names = self._driven()
        check_joint_ranges(spec, scene.spec_file, self.model, self.params, self._slide)
        self.qadr = np.array([self.model.joint(j).qposadr[0] for j in self.joint_names])
        self.vadr = np.array([self.model.joint(j).dofadr[0] for j in self.joint_names])
        mujoco.mj_kinematics(self.model, self.data)
        self.base = self.data.xpos[self.model.body(self.bodyspec.base).id].copy()
        self.configs = self._repertoire()
        self._by_action = {c.action: c for c in self.configs}
        if len(self._by_action) != len(self.configs):
            raise EmbodimentError(f"{self.name}: two configurations round to the same action (2 dp radians)")
        self._actions = [c.action for c in self.configs] + self._gripper_acts
        self.rest = Config(Action.of("rest"), self._pose(self.bodyspec.rest_deg), False, False)
        self.problems: list[str] = []
        self.reach = self._reach()
        self._locs = self._survey()
        self.reset(seed)

    def _named(self, cls: Any, name: str, what: str, *args: Any) -> Any:
        self._id(mujoco.mjtObj.mjOBJ_CAMERA, name, what, ("perception", "camera"))
        return cls(self.model, name, *args)

    def _driven(self) -> list[str]:
        """The joints the robot drives (grid, held, poses, rest, pointing), each checked in the MJCF."""
        a = self.acts
        named: list[tuple[str, tuple[Any, ...]]] = [
            (j.joint, ("actions", "grid", "joints", i, "joint")) for i, j in enumerate(self.grid.joints)]
        named += [(n, ("actions", "grid", "hold_deg", n)) for n in self.grid.hold_deg]
        for pose, degs in a.poses.items():
            named += [(n, ("actions", "poses", pose, n)) for n in degs]
        named += [(n, ("body", "rest_deg", n)) for n in self.bodyspec.rest_deg]
        if a.pointing is not None:
            named.append((a.pointing.joint, ("actions", "pointing", "joint")))
        for n, path in named:
            self._id(mujoco.mjtObj.mjOBJ_JOINT, n, "joint", path)
        return list(dict.fromkeys(n for n, _ in named))

    # -- the repertoire (§5.1.1) ---------------------------------------------------------------
    def _pose(self, degs: dict[str, Any], base: dict[str, float] | None = None) -> tuple[float, ...]:
        """Joint targets (rad) of the driven joints: ``degs`` over ``base`` over the hold values."""
        q = {n: self._q(n, self.v(d)) for n, d in self.grid.hold_deg.items()}
        q.update(base or {})
        q.update({n: self._q(n, self.v(d)) for n, d in degs.items()})
        return tuple(q.get(n, 0.0) for n in self.joint_names)

    def _slide(self, joint: str) -> bool:
        return int(self.model.jnt_type[self.model.joint(joint).id]) == int(mujoco.mjtJoint.mjJNT_SLIDE)

    def _q(self, joint: str, value: Any) -> float:
        """A spec value as a joint position: degrees for a hinge, metres for a slide joint."""
        return float(value) if self._slide(joint) else math.radians(float(value))

    def _param(self, joint: str, value: float) -> float:
        """An action parameter: radians to 2 dp (hinge), metres to 3 dp (slide)."""
        return round(float(value), 3) if self._slide(joint) else round(math.radians(value), 2)

    def _values(self, j: Any) -> np.ndarray:
        lo, hi = (float(self.v(x)) for x in self.v(j.limits_deg))
        step = float(self.v(j.step_deg))
        if step <= 0:
            raise EmbodimentError(f"{self.name}: grid joint {j.joint}: step_deg must be > 0")
        return np.arange(lo, hi + 1e-9, step)

    def _repertoire(self) -> list[Config]:
        g = self.grid
        params = [j.param or j.joint for j in g.joints]
        grids = [self._values(j) for j in g.joints]
        near: list[Config] = []
        for combo in itertools.product(*grids):
            degs = {j.joint: float(d) for j, d in zip(g.joints, combo, strict=True)}
            act = Action.of(g.action, **{p: self._param(j.joint, d) for p, j, d in zip(params, g.joints, combo, strict=True)})
            c = Config(act, self._pose(degs))
            if self._valid(c):
                near.append(c)
        far: list[Config] = []
        pt = self.acts.pointing
        if pt is not None:
            at = next((j for j in g.joints if j.joint == pt.at), None)
            if at is None:
                raise UnknownNameError("pointing.at grid joint", pt.at, [j.joint for j in g.joints])
            lo = float(self.v(self.v(at.limits_deg)[0]))
            step = float(self.v(at.step_deg))
            others = [(j, gr) for j, gr in zip(g.joints, grids, strict=True) if j.joint != pt.at]
            for combo in itertools.product(*(gr for _, gr in others)):
                for k, level in enumerate(self.v(pt.levels_deg), start=1):
                    degs = {j.joint: float(d) for (j, _), d in zip(others, combo, strict=True)}
                    degs[pt.at] = float(self.v(pt.at_deg))
                    degs[pt.joint] = float(self.v(level))
                    vals = {(j.param or j.joint): self._param(j.joint, d) for (j, _), d in zip(others, combo, strict=True)}
                    vals[at.param or at.joint] = self._param(at.joint, lo - k * step)
                    act = Action.of(g.action, **{p: vals[p] for p in params})
                    c = Config(act, self._pose(degs), pointing=True)
                    if self._valid(c):
                        far.append(c)
        poses = [Config(Action.of(n), self._pose(p), False, False) for n, p in self.acts.poses.items()]
        return near + far + poses

    def _effector_at(self, joints: tuple[float, ...]) -> np.ndarray:
        self.data.qpos[self.qadr] = joints
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_camlight(self.model, self.data)
        return self.data.geom_xpos[self.effector_geom].copy()

    def rest_in_view(self) -> bool:
        """The rest pose puts the effector in the camera image: the arm would be perceived
        between actions although it starts out of view (§4.1.2). The body's state is kept."""
        qpos = self.data.qpos.copy()
        try:
            uv = self.camera.project(self.data, self._effector_at(self.rest.joints))[0]
            return bool(self.camera.in_view(uv))
        finally:
            self.data.qpos[:] = qpos
            mujoco.mj_kinematics(self.model, self.data)
            mujoco.mj_camlight(self.model, self.data)

    def _valid(self, c: Config) -> bool:
        p = self._effector_at(c.joints)
        ws = self.acts.workspace
        for bound, i, sign in ((ws.min_y, 1, 1), (ws.max_y, 1, -1), (ws.min_z, 2, 1), (ws.max_z, 2, -1)):
            if bound is not None and sign * (p[i] - float(self.v(bound))) < 0:
                return False
        return True

    # -- survey (§5.2) -------------------------------------------------------------------------
    #: mechanism switch (pschema.run.loop.apply_body_switches): "seen_in_field" keeps a spot
    #: only where a block is seen in the field of the configuration that touches it (ours);
    #: "at_effector" takes the nearest spot the configuration touches (§5.2, literal)
    spot_survey = "seen_in_field"

    def resurvey(self) -> None:
        """Survey the placement spots again (after ``spot_survey`` changed)."""
        self._locs = self._survey()
        self.reset(self.seed)

    def _reach(self) -> float:
        """How far (xy) from the base the effector gets over the table configurations."""
        d = [float(np.hypot(*(self._effector_at(c.joints) - self.base)[:2])) for c in self.configs if not c.pointing]
        return max(d) if d else 0.0

    def _survey(self) -> dict[str, list[Location]]:
        """One reachable spot per field made by a grid configuration, in repertoire order;
        unreachable spots from the pointing plane (where the camera ray through the raised
        effector meets the table) or, without one, from a table grid beyond reach."""
        mujoco.mj_resetData(self.model, self.data)
        fields = self._fields()
        made: list[tuple[Config, int, np.ndarray]] = []
        self.effector_uv: dict[Action, tuple[float, float]] = {}
        for c in self.configs:
            pos = self._effector_at(c.joints)
            uv = self.camera.project(self.data, pos)[0]
            if not self.camera.in_view(uv):
                problem = f"configuration {c.action} puts the {self.effector_id} outside the camera image"
                if not self.lenient:  # its field could never be learnt (§4.1.2)
                    raise EmbodimentError(problem)
                self.problems.append(problem)
                continue
            self.effector_uv[c.action] = (float(uv[0]), float(uv[1]))
            n = len(fields.ids)
            f = fields.finger((float(uv[0]), float(uv[1])))
            if len(fields.ids) > n and c.grid:
                made.append((c, f, pos))
        near: list[Location] = []
        far: list[Location] = []
        self.field_config = {f: c.action for c, f, _ in made}  # the configuration that made each field
        for c, f, pos in made:
            if c.pointing:
                o, d = self.camera.ray(self.data, np.asarray(self.effector_uv[c.action]))
                if d[2] >= 0:
                    continue
                xyz = o + (BLOCK_HALF - o[2]) / d[2] * d
                loc = Location(f"far-{len(far) + 1}", _r3(xyz), f, False)
                if self._spot_problem(loc.xyz) is None:
                    far.append(loc)
                else:
                    self.problems.append(f"the pointing configuration {c.action} points off the table")
            else:
                spot = self._touch_spot(c, f, pos, fields)
                if spot is None:
                    self.problems.append(f"configuration {c.action} made field {f} but cannot touch a block seen there")
                else:
                    near.append(Location(f"near-{len(near) + 1}", spot, f, True))
        if self.acts.pointing is None:
            far = self._far_grid(fields, {loc.label for loc in near})
        self.physics.reset()
        self.survey_fields = fields
        return {"reachable": near, "unreachable": far}

    def _fields(self) -> VisualFields:
        f = self.perc.fields
        return VisualFields(float(self.v(f.radius_px)), self.seed, int(self.v(f.id_max)))

    def _spot_problem(self, xyz: tuple[float, float, float]) -> str | None:
        x0, x1, y0, y1 = self.table
        x, y = xyz[0], xyz[1]
        if y < float(self.v(self.bodyspec.min_y)):
            return "inside the robot"
        for k in self.bodyspec.keep_out:
            if math.hypot(x - float(self.v(k.x)), y - float(self.v(k.y))) < float(self.v(k.r)):
                return "inside the robot"
        for b in self.bodyspec.keep_out_boxes:
            if abs(x - float(self.v(b.x0))) < float(self.v(b.half_x)) and y < float(self.v(b.max_y)):
                return "inside the robot"
        if not (x0 + BLOCK_HALF <= x <= x1 - BLOCK_HALF and y0 + BLOCK_HALF <= y <= y1 - BLOCK_HALF):
            return "off the table"
        return None

    def _touch_spot(self, c: Config, field: int, pos: np.ndarray, fields: VisualFields) -> tuple[float, float, float] | None:
        """The spot nearest the effector where ``c`` touches a block seen in ``field``."""
        probe = self.physics.objects[0]
        self._effector_at(c.joints)
        sv = self.spec.table.survey
        step, k = float(self.v(sv.nudge_mm)) / 1000.0, int(self.v(sv.nudge_steps))
        offsets = sorted(((i * step, j * step) for i in range(-k, k + 1) for j in range(-k, k + 1)),
                         key=lambda o: (o[0] ** 2 + o[1] ** 2, o))
        for dx, dy in offsets:
            xyz = _r3((pos[0] + dx, pos[1] + dy, BLOCK_HALF))
            if self._spot_problem(xyz) is not None:
                continue
            self.physics.set_object(probe, xyz)
            mujoco.mj_kinematics(self.model, self.data)
            uv = self.camera.project(self.data, np.asarray(xyz))[0]
            # seen in the field in both perception modes: its blob may be up to
            # BLOB_TOLERANCE_PX from the projected centre (issue 30)
            if self.spot_survey == "seen_in_field" and robust_lookup(fields.lookup, uv) != field:
                continue
            if self.physics.touching(self.effector_geom, [probe], self.within):
                return xyz
        return None

    def _far_grid(self, fields: VisualFields, near: set[Any]) -> list[Location]:
        """Beyond reach: per field that has no reachable spot (a block seen there is not one
        the robot could touch), the table-grid point seen nearest its centre."""
        step = float(self.v(self.spec.table.survey.far_grid_mm)) / 1000.0
        x0, x1, y0, y1 = self.table
        best: dict[int, tuple[float, tuple[float, float, float]]] = {}
        for x in np.arange(x0 + BLOCK_HALF, x1 - BLOCK_HALF + 1e-9, step):
            for y in np.arange(y0 + BLOCK_HALF, y1 - BLOCK_HALF + 1e-9, step):
                xyz = _r3((x, y, BLOCK_HALF))
                if self._reachable(xyz) or self._spot_problem(xyz) is not None:
                    continue
                uv = self.camera.project(self.data, np.asarray(xyz))[0]
                if not self.camera.in_view(uv):
                    continue
                f = fields.lookup((float(uv[0]), float(uv[1])))
                if f is None or f in near:
                    continue
                d = float(np.hypot(*(np.asarray(fields.centre(f)) - uv)))
                if f not in best or d < best[f][0]:
                    best[f] = (d, xyz)
        order = sorted(best, key=lambda f: fields.ids.index(f))
        return [Location(f"far-{i + 1}", best[f][1], f, False) for i, f in enumerate(order)]

    # -- acting --------------------------------------------------------------------------------
    def reset(self, seed: int) -> None:
        self.seed = seed
        for n in self.physics.objects:
            self._collide(n, True)
        self.fields = self._fields()
        self._reset_world()
        self.config = self.rest
        self._reset_hand()
        self.data.qpos[self.qadr] = self.rest.joints
        self._gripper(False)
        mujoco.mj_forward(self.model, self.data)

    def _move(self, action: Action, start: np.ndarray, steps: int, during: Callable[[float], None] | None) -> bool:
        c = self._by_action.get(action)
        if c is None:
            return False
        carry = self._carry if self._held is not None else None
        self._step_motion(self.qadr, start, np.array(c.joints), steps, during, carry, self.vadr)
        self.config = c
        return True

    # -- world API -----------------------------------------------------------------------------
    def _in_robot(self, xyz: tuple[float, float, float]) -> bool:
        return self._spot_problem(xyz) == "inside the robot"

    def _effector_in_the_way(self, xyz: tuple[float, float, float]) -> str | None:
        f = self.end_effector()
        cl = self.bodyspec.clearance
        xy, z_ = float(self.v(cl.xy)), float(self.v(cl.z))
        if abs(f[0] - xyz[0]) < BLOCK_HALF + xy and abs(f[1] - xyz[1]) < BLOCK_HALF + xy and f[2] < xyz[2] + BLOCK_HALF + z_:
            return f"under its {self.effector_id}"
        return None

    def _spot_reachable(self, xyz: tuple[float, float, float]) -> bool:
        # a block is placed at rest on the table: the next action's settling (§4.3) does the physics
        return self._reachable(xyz)

    def _reachable(self, xyz: tuple[float, float, float]) -> bool:
        return math.hypot(xyz[0] - self.base[0], xyz[1] - self.base[1]) <= self.reach + BLOCK_HALF

    def _relabel(self, loc: Location) -> Location:
        return Location(loc.name, loc.xyz, loc.label, self._reachable(loc.xyz))

    def cameras(self) -> list[Any]:
        return [self.camera]

    def end_effector(self) -> np.ndarray:
        return np.asarray(self.data.geom_xpos[self.effector_geom]).copy()

    def _felt(self) -> list[str]:
        """The blocks the effector touches. While it holds a block it feels no other: the held
        block is carried clear of the blocks on the table (lifted one block height) and the
        closed gripper is at it, so holding it over another block is not touching that one
        (Fig. 5.44: "Holding obj. 3" over obj. 1; touching both only after the release, §5.13)."""
        if self._held is not None:
            return []
        return self.physics.touching(self.effector_geom, self.present_objects(), self.within)

    def pointed_at(self) -> str | None:
        if not self.config.pointing or self.touching() is not None:
            return None
        fuv = self.camera.project(self.data, self.end_effector())[0]
        ff = self.fields.lookup((float(fuv[0]), float(fuv[1])))
        for n in self.present_objects():
            p = self.physics.object_pos(n)
            if self._reachable(tuple(p)):
                continue
            uv = self.camera.project(self.data, p)[0]
            if ff is not None and self.fields.lookup((float(uv[0]), float(uv[1]))) == ff:
                return n
        return None

    # -- perceiving (§4.1.2) -------------------------------------------------------------------
    def _pixels(self) -> dict[str, tuple[float, float]]:
        names = self.present_objects()
        eff = self.effector_id
        if self.perception == "rendered":
            blobs = layered_blobs(self.renderer(*self.image_size), self.camera, self.data,
                                  {n: self.physics.geom[n] for n in names}, [self.blob, OTHER_COLOUR])
            out = {n: blobs[n] for n in names if n in blobs}
            if self.blob in blobs:
                out[eff] = blobs[self.blob]
            if OTHER_COLOUR in blobs:
                out["other_hand"] = blobs[OTHER_COLOUR]
            return out
        pts = {n: self.physics.object_pos(n) for n in names}
        pts[eff] = self.end_effector()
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
        seen = px if self.vision else {}  # nothing visual is sensed, so no field is formed
        eff = self.effector_id
        obs: list[Observation] = []
        if eff in seen:
            obs.append(Observation("visual", id=eff, colour=self.reported_colour, field=self.fields.finger(px[eff])))
        object_fields = self._object_fields
        for n in self.present_objects():
            if n in seen:
                f = self.fields.lookup(px[n])
                if f is None and object_fields:
                    f = self.fields.finger(px[n])
                if f is not None:
                    obs.append(Observation("visual", id=self.ids[n], colour=n, field=f))
        by_object = self._touch_by_object
        for n in self._felt():
            obs.append(Observation("touch", id=self.ids[n]) if by_object else Observation("touch"))
            if not by_object:
                break
        if self._held is not None:
            obs.append(Observation("holding", id=self.ids[self._held]))
        if self._grasp_empty:
            obs.append(Observation("touch", id=eff))  # felt once as the empty grasp closes
            self._grasp_empty = False
        obs.extend(self._stacks())
        other = self._other_touching()
        if other is not None and "other_hand" in px:
            f = self.fields.lookup(px["other_hand"]) if self.vision else None
            if f is not None:
                obs.append(Observation("visual", id="other_hand", field=f))
            obs.extend(self._other_felt(other))  # touch (+ holding), by="other"
        return WorldState(obs)


def _r3(v: Any) -> tuple[float, float, float]:
    return (round(float(v[0]), 4), round(float(v[1]), 4), round(float(v[2]), 4))
