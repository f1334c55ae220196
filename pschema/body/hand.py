"""A robot from its spec (``scene.xml`` + ``robot.yaml``, docs/ROBOTS.md): what every spec
robot shares, whatever way it locates things and moves.

:class:`HandEmbodiment` reads the spec's common head — the table, the effector (its geom, the id
and colour perception reports, its rendered blob), touch sensing, the image size — and owns the
hand: press / virtual grasp / release (§5.1.2, as the iCub simulator's grasp, §4.2.1), carrying
the held block (§5.13), and ``stacked`` from resting contact between two blocks (§5.13). What
lifts a held block clear of the others is the spec's choice (``actions.gripper.lift``): the grasp
(a joint-grid robot) or the reach that carries it (a gaze robot's raised reach, §4.2.3).

The two strategies over it: :class:`pschema.body.generic.SpecEmbodiment` (a joint grid and
visual fields, the Adept's machinery, §4.1) and :class:`pschema.body.gaze.GazeEmbodiment`
(reaches in gaze coordinates learnt by babbling, the iCub's, §4.2). Each adds its repertoire,
perception and placement survey and calls :meth:`HandEmbodiment._hand_act` for the gripper
actions.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np

from pschema.agent.observation import Action, Observation, Ontology
from pschema.body.base import MujocoEmbodiment
from pschema.body.colours import COLOURS
from pschema.body.protocol import Location
from pschema.body.scene import BLOCK_COLOURS, BLOCK_HALF
from pschema.body.spec import RobotSpec, SceneDir, resolve_value, spec_error
from pschema.errors import UnknownNameError, suggest

#: the other agent's hand's colour (Exp. 13): no robot's effector may be drawn in it
OTHER_COLOUR = "cyan"
#: ``gripper.lift: grasp``: a grasped block hangs this far above where it was taken (m, over
#: one block height), clear of the blocks on the table while it is carried
GRASP_LIFT_GAP = 0.003


class HandEmbodiment(MujocoEmbodiment):
    """A robot driven by its :class:`~pschema.body.spec.RobotSpec`, with an effector that
    presses, grasps and releases (the strategies add how it moves and perceives).

    A strategy sets ``qadr`` / ``vadr`` (the qpos / dof addresses of the joints its actions
    drive; the gripper actions hold them still while the hand acts) and ``_actions`` (its
    repertoire, ending with :meth:`_gripper_actions`), and implements :meth:`_move`."""

    #: ``pschema scene check`` builds robots leniently: problems are listed, not raised
    lenient = False
    qadr: np.ndarray
    vadr: np.ndarray
    _actions: list[Action]

    def __init__(self, spec: RobotSpec, scene: SceneDir, params: dict[str, Any], perception: str, seed: int) -> None:
        assert spec.actions is not None and spec.perception is not None and spec.body is not None
        self.spec, self.scene_dir = spec, scene
        self.name = spec.name
        self.scene_xml = scene.xml
        params = dict(params)
        params["table_size"] = [float(resolve_value(x, params)) for x in resolve_value(spec.table.size, params)]
        super().__init__(params, perception, seed)
        self.acts, self.perc, self.bodyspec = spec.actions, spec.perception, spec.body
        eff = self.bodyspec.effector
        self.effector_id, self.blob = eff.id, eff.blob
        self.reported_colour = eff.colour or eff.blob
        self._check_blob()
        self.ontology = Ontology(self_ids=frozenset({("visual", "id", self.effector_id)}))
        w, h = (int(self.v(x)) for x in self.v(self.perc.image_size))
        self.image_size = (w, h)
        self.effector_geom = self._id(mujoco.mjtObj.mjOBJ_GEOM, eff.geom, "geom", ("body", "effector", "geom"))
        self.within = float(self.v(self.bodyspec.touch.within))
        gr = self.acts.gripper
        #: what lifts a held block clear (``actions.gripper.lift``): the grasp or the reach
        self.grasp_lifts = gr is not None and (gr.lift or ("reach" if self.acts.reach is not None else "grasp")) == "grasp"
        self._gripper_acts = self._gripper_actions()
        self._held: str | None = None
        self._offset = np.zeros(3)
        self._grasp_empty = False

    def _check_blob(self) -> None:
        """The effector's blob colour is told apart from the blocks and the other agent's hand."""
        if self.blob not in COLOURS or self.blob in BLOCK_COLOURS or self.blob == OTHER_COLOUR:
            raise spec_error(self.scene_dir.spec_file, ("body", "effector", "blob"),
                             f"the effector's blob colour {self.blob!r} must be a colour of "
                             "pschema/body/colours.py that is not a block's nor the other agent's (cyan)"
                             f"{suggest(self.blob, [c for c in COLOURS if c not in (*BLOCK_COLOURS, OTHER_COLOUR)])}")

    # -- spec values, names and hooks ----------------------------------------------------------
    def v(self, value: Any) -> Any:
        """A spec value with its ``$param`` resolved."""
        return resolve_value(value, self.params)

    def _id(self, kind: Any, name: str, what: str, path: tuple[Any, ...] = ()) -> int:
        """The MJCF id of ``name``; a missing name is an error at the spec's ``path``."""
        i = mujoco.mj_name2id(self.model, kind, name)
        if i < 0:
            names = [mujoco.mj_id2name(self.model, kind, k) for k in range(_count(self.model, kind))]
            msg = f"no {what} {name!r} in {self.scene_dir.xml.name}{suggest(name, [n for n in names if n])}"
            if path:
                raise spec_error(self.scene_dir.spec_file, path, msg)
            raise UnknownNameError(f"{what} in {self.scene_dir.xml.name}", name, [n for n in names if n])
        return int(i)

    def _hook(self, ref: str, path: tuple[Any, ...]) -> Any:
        """The code a spec names as ``module:name``."""
        module, _, attr = ref.partition(":")
        try:
            return getattr(importlib.import_module(module), attr)
        except (ImportError, AttributeError, ValueError) as exc:
            raise spec_error(self.scene_dir.spec_file, path, f"cannot load hook {ref!r} ({exc}); "
                             "write it as module:name") from None

    # -- the hand (§5.1.2, §5.13) --------------------------------------------------------------
    def _gripper_actions(self) -> list[Action]:
        """press / grasp / release, as the spec's gripper has them."""
        gr = self.acts.gripper
        if gr is None:
            return []
        out = []
        if gr.press:
            out.append(Action.of("press"))
        if gr.grasp is not None:
            out.append(Action.of("grasp"))
        if gr.release:
            out.append(Action.of("release"))
        return out

    def _reset_hand(self) -> None:
        self._held = None
        self._offset = np.zeros(3)
        self._grasp_empty = False

    def actions(self) -> list[Action]:
        return list(self._actions)

    def execute(self, action: Action, during: Callable[[float], None] | None = None) -> None:
        """One action (§4.3): the strategy's move (:meth:`_move`) or a gripper action."""
        if action not in self._actions:
            raise self._unknown_action(action)
        self._clear_other()
        self._grasp_empty = False
        steps = int(self.params["motion_steps"])
        start = self.data.qpos[self.qadr].copy()
        if not self._move(action, start, steps, during):
            self._hand_act(action, start, steps, during)

    def _move(self, action: Action, start: np.ndarray, steps: int, during: Callable[[float], None] | None) -> bool:
        """The strategy's moving action from ``start`` (the driven joints' positions); False
        when ``action`` is not one (a gripper action)."""
        raise NotImplementedError

    def _hand_act(self, action: Action, start: np.ndarray, steps: int, during: Callable[[float], None] | None) -> None:
        """A gripper action: the driven joints stay at ``start`` while the hand acts.

        ``grasp`` (virtual, §4.2.1): a touched block is held at its offset from the effector with
        its collisions off (lifted one block height above it when ``gripper.lift: grasp``); with
        nothing touched the hand closes on itself, felt once (§5.1.2). ``release``: the held
        block collides again and settles where it is. ``press``: no effect (§5.1.2)."""
        if action.name == "grasp":
            hits = self.physics.touching(self.effector_geom, self.present_objects(), self.within)
            if self._held is None and hits:
                self._held = hits[0]
                self._offset = self.physics.object_pos(hits[0]) - self.end_effector()
                if self.grasp_lifts:  # lift clear
                    self._offset[2] = max(self._offset[2], 0.0) + 2 * BLOCK_HALF + GRASP_LIFT_GAP
                self._collide(hits[0], False)
            elif self._held is None:
                self._grasp_empty = True  # the hand closes on itself (§5.1.2)
            self._gripper(True)
            self._step_motion(self.qadr, start, start, steps, during, self._carry, self.vadr)
        elif action.name == "release":
            held, self._held = self._held, None
            if held is not None:
                self._collide(held, True)
                self._where.pop(held, None)
            self._gripper(False)
            self._step_motion(self.qadr, start, start, steps, during, vadr=self.vadr)
        else:  # press: no effect (§5.1.2)
            self._step_motion(self.qadr, start, start, steps, during, self._carry, self.vadr)

    def _gripper(self, closed: bool) -> None:
        """Close / open the spec's gripper actuator (cosmetic: the grasp is virtual)."""
        gr = self.acts.gripper
        if gr is None or gr.actuator is None:
            return
        a = self._id(mujoco.mjtObj.mjOBJ_ACTUATOR, gr.actuator, "actuator", ("actions", "gripper", "actuator"))
        self.data.ctrl[a] = float(self.v(gr.closed if closed else gr.open))

    # -- placing (the caregiver's world API) ----------------------------------------------------
    def place_problem(self, name: str, location: Location) -> str | None:
        x, y, z = (float(v) for v in location.xyz)
        xyz = (x, y, max(z, BLOCK_HALF))
        if self._in_robot(xyz):
            return f"cannot place {name} at ({x:.3f}, {y:.3f}): inside the robot ({self.bodyspec.inside})"
        problem = self._table_problem(name, xyz)
        if problem is not None:
            return problem
        at = self._effector_in_the_way(xyz)
        if at is not None:
            return f"cannot place {name} at ({x:.3f}, {y:.3f}): inside the robot ({at})"
        return None

    def _do_place(self, name: str, location: Location) -> None:
        x, y, z = (float(v) for v in location.xyz)
        xyz = (x, y, max(z, BLOCK_HALF))
        self._drop(name)
        self._put(name, Location(location.name, xyz, location.label, self._spot_reachable(xyz)))

    def _in_robot(self, xyz: tuple[float, float, float]) -> bool:
        """``xyz`` is on the robot's side of the table or in one of its keep-out regions."""
        raise NotImplementedError

    def _effector_in_the_way(self, xyz: tuple[float, float, float]) -> str | None:
        """Where the effector is in the way of a block put at ``xyz`` (e.g. "under its hand"), or None."""
        raise NotImplementedError

    def _spot_reachable(self, xyz: tuple[float, float, float]) -> bool:
        """The robot can touch a block at ``xyz``."""
        raise NotImplementedError

    def _drop(self, name: str) -> None:
        """``name`` is no longer held (placed or taken away by the caregiver)."""
        if self._held == name:
            self._held = None
            self._collide(name, True)

    def remove(self, name: str) -> None:
        """Take an object away — out of the hand too, if it is being held."""
        self._drop(name)
        super().remove(name)

    def held(self) -> str | None:
        return self._held

    def touching(self) -> str | None:
        """The block the effector is touching, without perceiving (:meth:`_felt`'s first)."""
        hits = self._felt()
        return hits[0] if hits else None

    def _felt(self) -> list[str]:
        """The blocks the effector feels now (the strategy says how holding a block changes it)."""
        raise NotImplementedError

    def _stacks(self) -> list[Observation]:
        """``stacked`` from resting contact between two blocks (§5.13), for a robot with a gripper."""
        if self.acts.gripper is None:
            return []
        geoms = {self.physics.geom[n]: n for n in self.present_objects() if n != self._held}
        pairs = set()
        for c in self.data.contact[: self.data.ncon]:
            a, b = geoms.get(int(c.geom1)), geoms.get(int(c.geom2))
            if a and b and a != b:
                pairs.add(tuple(sorted((a, b))))
        out = []
        for a, b in sorted(pairs):
            pa, pb = self.physics.object_pos(a), self.physics.object_pos(b)
            top, bottom = (a, b) if pa[2] > pb[2] else (b, a)
            if abs(pa[2] - pb[2]) > BLOCK_HALF:
                out.append(Observation("stacked", top=self.ids[top], bottom=self.ids[bottom]))
        return out


def _count(model: mujoco.MjModel, kind: Any) -> int:
    return {
        mujoco.mjtObj.mjOBJ_GEOM: model.ngeom, mujoco.mjtObj.mjOBJ_BODY: model.nbody,
        mujoco.mjtObj.mjOBJ_JOINT: model.njnt, mujoco.mjtObj.mjOBJ_CAMERA: model.ncam,
        mujoco.mjtObj.mjOBJ_ACTUATOR: model.nu,
    }.get(kind, 0)
