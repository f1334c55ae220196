"""What both MuJoCo embodiments share: physics, cameras, objects and the caregiver's world API."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from pschema.agent.observation import Action, Observation, Ontology
from pschema.body.camera import Renderer
from pschema.body.protocol import Location
from pschema.body.scene import (
    BLOCK_COLOURS,
    BLOCK_HALF,
    Physics,
    compile_spec,
    keep_objects,
    load_spec,
    scene_path,
    set_table,
)
from pschema.errors import EmbodimentError, UnknownNameError, UsageError

PERCEPTION_MODES = ("rendered", "state")


class MujocoEmbodiment:
    """Base class: builds the scene from its MJCF and parameters and manages the blocks."""

    name = "base"

    def __init__(self, params: dict[str, Any], perception: str, seed: int) -> None:
        if perception not in PERCEPTION_MODES:
            raise UnknownNameError("perception mode", perception, PERCEPTION_MODES)
        self.params, self.perception, self.seed = params, perception, seed
        for o in params["objects"]:
            if o not in BLOCK_COLOURS:
                raise UnknownNameError("object colour", o, BLOCK_COLOURS)
        # a spec robot names its own scene.xml (a user's folder); a hook robot is found by name
        path: Path = getattr(self, "scene_xml", None) or scene_path(self.name)
        spec = load_spec(path)
        robot = getattr(self, "spec", None)
        if getattr(robot, "model", None) is not None:  # a robot from an installed model package
            from pschema.body.models import compose

            compose(spec, robot.model, path.parent, robot.name)  # type: ignore[union-attr]
        for kind, name, what in (("geom", "table", "a box geom named 'table'"),
                                 ("body", "other_hand", "the blocks and the other agent's hand "
                                  "(<include file=\"../common/blocks.xml\"/>)")):
            if getattr(spec, kind)(name) is None:
                raise UsageError(f"{path}: the scene has no {kind} {name!r}: it needs {what} "
                                      "(docs/ROBOTS.md)")
        keep_objects(spec, params["objects"])
        width, depth = params["table_size"]
        self.table = (-width / 2, width / 2, 0.0, depth)
        set_table(spec, width, depth, 0.0)
        if getattr(robot, "model", None) is not None:
            from pschema.body.models import quiet_attach

            with quiet_attach():
                self.model = compile_spec(spec, path)
        else:
            self.model = compile_spec(spec, path)
        self.physics = Physics(self.model)
        self.data = self.physics.data
        self.ids = {c: BLOCK_COLOURS.index(c) + 1 for c in self.physics.objects}
        self._renderer: Renderer | None = None
        self._present: set[str] = set()
        self._where: dict[str, Location] = {}
        self._other: str | None = None
        self.ontology = Ontology()
        self.other_mocap = self.model.body("other_hand").mocapid[0]
        self.other_geom = self.model.geom("other_hand_geom").id

    # -- rendering ---------------------------------------------------------------------------
    def renderer(self, width: int, height: int) -> Renderer:
        if self._renderer is None:
            self._renderer = Renderer(self.model, width, height)
        return self._renderer

    # -- for looking (Foxglove): camera frames and a 3-D summary ---------------------------
    def cameras(self) -> list[Any]:
        """The perception cameras (overridden by each robot)."""
        return []

    def end_effector(self) -> np.ndarray:
        """World position of the finger / hand (overridden by each robot)."""
        return np.zeros(3)

    # -- holding (§5.13): a held block follows the end effector at its grasp offset ----------
    _held: str | None = None
    _offset: np.ndarray = np.zeros(3)

    def _carry(self) -> None:
        if self._held is not None:
            mujoco.mj_kinematics(self.model, self.data)
            self.physics.set_object(self._held, self.end_effector() + self._offset)

    def _collide(self, name: str, on: bool) -> None:
        """Let a block collide (on) or pass through the robot and the other blocks (off)."""
        g = self.physics.geom[name]
        self.model.geom_contype[g] = 1 if on else 0
        self.model.geom_conaffinity[g] = 3 if on else 0

    def camera_images(self) -> dict[str, np.ndarray]:
        """RGB frames of every perception camera, rendered now (needs headless GL)."""
        out: dict[str, np.ndarray] = {}
        for cam in self.cameras():
            r = self.renderer(cam.width, cam.height)
            out[cam.name] = r.render(self.data, cam.id)
        return out

    def camera_jpegs(self, quality: int = 80) -> dict[str, bytes]:
        """The camera frames as JPEG bytes (for ``foxglove.CompressedImage``)."""
        import cv2

        out = {}
        for name, img in self.camera_images().items():
            ok, buf = cv2.imencode(".jpg", img[:, :, ::-1], [cv2.IMWRITE_JPEG_QUALITY, quality])
            if ok:
                out[name] = buf.tobytes()
        return out

    def scene_bodies(self) -> list[tuple[str, str, tuple[float, float, float]]]:
        """(id, shape, position) of the end effector and each present block."""
        e = self.end_effector()
        out = [("effector", "sphere", (float(e[0]), float(e[1]), float(e[2])))]
        for n in self.present_objects():
            p = self.physics.object_pos(n)
            out.append((n, "cube", (float(p[0]), float(p[1]), float(p[2]))))
        return out

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    # -- time and actions ----------------------------------------------------------------------
    @property
    def sim_time(self) -> float:
        return float(self.data.time)

    def _unknown_action(self, action: Action) -> EmbodimentError:
        names = sorted({a.name for a in self.actions()})  # type: ignore[attr-defined]
        return EmbodimentError(
            f"action {action} is not in the {self.name} repertoire "
            f"({len(self.actions())} actions: {', '.join(names)} with grid parameters; "  # type: ignore[attr-defined]
            f"e.g. {self.actions()[0]})"  # type: ignore[attr-defined]
        )

    # -- world API -----------------------------------------------------------------------------
    def object_names(self) -> list[str]:
        return list(self.physics.objects)

    def present_objects(self) -> list[str]:
        return [o for o in self.physics.objects if o in self._present]

    def _check_object(self, name: str) -> None:
        if name not in self.physics.objects:
            raise UnknownNameError("object", name, self.physics.objects)

    def _check_table(self, name: str, xyz: tuple[float, float, float]) -> None:
        problem = self._table_problem(name, xyz)
        if problem is not None:
            raise EmbodimentError(problem)

    def _table_problem(self, name: str, xyz: tuple[float, float, float]) -> str | None:
        x0, x1, y0, y1 = self.table
        x, y = xyz[0], xyz[1]
        if not (x0 + BLOCK_HALF <= x <= x1 - BLOCK_HALF and y0 + BLOCK_HALF <= y <= y1 - BLOCK_HALF):
            return (
                f"cannot place {name} at ({x:.3f}, {y:.3f}): off the table "
                f"(x {x0:.2f}..{x1:.2f}, y {y0:.2f}..{y1:.2f})"
            )
        for other in self.present_objects():
            if other == name:
                continue
            p = self.physics.object_pos(other)
            if abs(p[0] - x) < 2 * BLOCK_HALF + 0.002 and abs(p[1] - y) < 2 * BLOCK_HALF + 0.002 and abs(p[2] - xyz[2]) < 2 * BLOCK_HALF:
                return f"cannot place {name} at ({x:.3f}, {y:.3f}): {other} is there"
        return None

    def place_problem(self, name: str, location: Location) -> str | None:
        """Why ``name`` cannot be put at ``location`` now (an object or the robot is there), or
        None. A caregiver choosing a free spot at random skips such places."""
        raise NotImplementedError

    def felt_at(self, name: str, location: Location) -> bool:
        """A block ``name`` put at ``location`` now would be felt by the robot's touch sensor
        (it would lie against the effector). A caregiver choosing a place at random skips such
        places: the robot would feel a touch it did not make (§5.4.1: objects are moved only
        while the robot is not acting, so that it does not learn what the experiment, not the
        world, does). Bodies without a geometric test say False."""
        return False

    def place(self, name: str, location: Location) -> None:
        self._check_object(name)
        problem = self.place_problem(name, location)
        if problem is not None:
            raise EmbodimentError(problem)
        self._do_place(name, location)

    def _do_place(self, name: str, location: Location) -> None:
        raise NotImplementedError

    def remove(self, name: str) -> None:
        """Take an object off the table, out of every camera's view."""
        self._check_object(name)
        i = self.physics.objects.index(name)
        self.physics.set_object(name, (3.0 + 0.2 * i, 3.0, -0.73))
        self._present.discard(name)
        self._where.pop(name, None)
        if self._other == name:
            self._clear_other()
        mujoco.mj_forward(self.model, self.data)

    def locations(self, region: str) -> list[Location]:
        """Placement spots in ``region`` (reachable | unreachable | any), in a fixed order."""
        locs: dict[str, list[Location]] = self._locs  # type: ignore[attr-defined]
        if region == "any":
            return locs["reachable"] + locs["unreachable"]
        if region not in locs:
            raise UnknownNameError("region", region, ["reachable", "unreachable", "any"])
        return list(locs[region])

    def location_of(self, name: str) -> Location | None:
        self._check_object(name)
        return self._where.get(name) if name in self._present else None

    def _put(self, name: str, location: Location) -> None:
        self.physics.set_object(name, location.xyz)
        self._present.add(name)
        self._where[name] = location
        mujoco.mj_forward(self.model, self.data)

    def other_agent_touch(self, name: str) -> None:
        """Exp. 13: another agent's hand touches ``name`` (a cyan hand appears on it)."""
        self._check_object(name)
        if name not in self._present:
            raise EmbodimentError(f"{name} is not on the table, so no one can touch it")
        p = self.physics.object_pos(name)
        self.data.mocap_pos[self.other_mocap] = [p[0], p[1], p[2] + BLOCK_HALF + 0.017]
        self._other = name
        mujoco.mj_forward(self.model, self.data)

    def other_agent_act(self, act: str, name: str,
                        to: tuple[float, float, float] | None = None) -> None:
        """The caregiver's visible arm acts on ``name`` (``pschema.body.other``, issue 26):
        ``approach`` / ``touch`` (the hand rests on it), ``grasp`` (the fingers close round it),
        ``push`` (slid towards the robot by contact), ``move`` (carried to ``to``), ``withdraw``."""
        from pschema.body.other import ACTS, arm_of

        arm = arm_of(self)
        if act in ("approach", "touch"):
            arm.approach(name)
        elif act == "grasp":
            arm.close(name)
        elif act == "push":
            arm.push(name)
        elif act == "move":
            if to is None:
                raise UsageError("the other agent's move needs a place to move the block to")
            arm.move(name, to)
        elif act == "withdraw":
            arm.park()
        else:
            raise UnknownNameError("other agent's act", act, [*ACTS, "approach", "withdraw"])

    def _other_felt(self, name: str) -> list[Observation]:
        """What the other agent's hand on ``name`` is perceived doing (Exp. 13: touching it;
        with the visible arm's fingers round it, holding it)."""
        out = [Observation("touch", id=self.ids[name], by="other")]
        arm = getattr(self, "_other_arm", None)
        if arm is not None and arm.holding == name:
            out.append(Observation("holding", id=self.ids[name], by="other"))
        return out

    def _clear_other(self) -> None:
        self.data.mocap_pos[self.other_mocap] = [3.0, 3.5, -0.6]
        self._other = None
        arm = getattr(self, "_other_arm", None)
        if arm is not None:  # the visible arm withdraws with its hand (pschema.body.other)
            from pschema.body.other import PARK

            for n, p in PARK.items():
                self.data.mocap_pos[arm.mocap[n]] = p
            arm.holding = None

    def _other_touching(self) -> str | None:
        if self._other is None:
            return None
        return self._other if self.physics.touching(self.other_geom, [self._other], 0.008) else None

    def _reset_world(self) -> None:
        self.physics.reset()
        self._present.clear()
        self._where.clear()
        self._clear_other()
        for name, xy in self.params["start_poses"].items():
            self._check_object(name)
            if not isinstance(xy, (list, tuple)) or len(xy) != 2:
                raise UsageError(f"start_poses.{name} must be [x, y], not {xy!r}")
            loc = Location(f"start-{name}", (float(xy[0]), float(xy[1]), BLOCK_HALF), 0, True)
            self._check_table(name, loc.xyz)
            self._put(name, self._relabel(loc))
        mujoco.mj_forward(self.model, self.data)

    def _relabel(self, loc: Location) -> Location:
        return loc

    def _step_motion(self, qadr: np.ndarray, start: np.ndarray, target: np.ndarray, steps: int, during: Any, carry: Any = None, vadr: np.ndarray | None = None) -> None:
        """Move joints along a smooth path, calling ``during(0.5)`` mid-motion, then settle (§4.3).

        ``vadr``: the joints' dof addresses when they differ from ``qadr`` (free joints first)."""
        dof = qadr if vadr is None else vadr
        for k in range(1, steps + 1):
            s = k / steps
            s = s * s * (3 - 2 * s)
            self.data.qpos[qadr] = start + (target - start) * s
            self.data.qvel[dof] = 0.0
            if carry is not None:
                carry()
            mujoco.mj_step(self.model, self.data)
            if during is not None and k == (steps + 1) // 2:
                during(0.5)
        self.data.qpos[qadr] = target

        def hold() -> None:
            self.data.qpos[qadr] = target
            self.data.qvel[dof] = 0.0
            if carry is not None:
                carry()

        self.physics.settle(pre=hold)
        hold()
        mujoco.mj_forward(self.model, self.data)
