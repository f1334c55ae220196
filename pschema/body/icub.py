"""The simplified iCub embodiment (thesis §4.2, §5.1.2): SMC reaches, press/grasp/release, stereo."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np

from pschema.agent.observation import Action, Observation, Ontology, WorldState
from pschema.body.base import MujocoEmbodiment
from pschema.body.camera import Camera, find_blobs
from pschema.body.protocol import Location
from pschema.body.scene import BLOCK_HALF
from pschema.body.smc import SMC, learn, quantise

HAND_R = 0.012
HOVER = 2 * BLOCK_HALF + HAND_R + 0.003  # §4.2: the iCub reaches slightly above an object
HAND_COLOUR, OTHER_COLOUR = "yellow", "cyan"


class ICub(MujocoEmbodiment):
    """A humanoid that reaches in gaze coordinates, presses, grasps (virtually) and releases."""

    name = "icub"

    def __init__(self, params: dict[str, Any], perception: str, seed: int) -> None:
        super().__init__(params, perception, seed)
        self.ontology = Ontology(self_ids=frozenset({("visual", "id", "hand")}))
        w, h = (int(v) for v in params["image_size"])
        self.eyes = (Camera(self.model, "left_eye", w, h), Camera(self.model, "right_eye", w, h))
        j = lambda n: int(self.model.joint(n).qposadr[0])  # noqa: E731
        self.head_q = np.array([j("head_pan"), j("head_tilt"), j("eye_pan"), j("eye_tilt")])
        self.arm_q = np.array([j("shoulder_yaw"), j("shoulder_pitch"), j("elbow")])
        self.hand_geom = self.model.geom("hand_geom").id
        self.hand_body = self.model.body("hand").id
        self.smc: SMC = learn(self.model, params, int(params["smc_seed"]), HOVER, BLOCK_HALF, self.table)
        self.step = float(params["gaze_step_deg"])
        self._reach = {Action.of("reach", x=r.gaze[0], y=r.gaze[1]): r for r in self.smc.reaches}
        self._actions = [*self._reach, Action.of("press"), Action.of("grasp"), Action.of("release")]
        self.shoulder = self.model.body("upper_arm").pos.copy()
        self.reset(seed)
        self._locs = self._survey()

    def develop(self, smc: SMC) -> None:
        """Use maps learnt in babble stages (pschema.run.babble): perception reads the learnt
        eye map, the reaches are the learnt reach fields, the places are surveyed again."""
        self.smc = smc
        if smc.reaches:
            self._reach = {Action.of("reach", x=r.gaze[0], y=r.gaze[1]): r for r in smc.reaches}
            self._actions = [*self._reach, Action.of("press"), Action.of("grasp"), Action.of("release")]
            self._reach_now = smc.reaches[0]
        self._locs = self._survey()
        self.developed = True

    def develop_from_json(self, data: dict) -> None:
        """A developed body from the maps saved with a memory (``--from-memory``)."""
        self.develop(SMC.from_json(data))

    # -- actions (§5.1.2) -----------------------------------------------------------------------
    def actions(self) -> list[Action]:
        return list(self._actions)

    def reset(self, seed: int) -> None:
        self.seed = seed
        for n in self.physics.objects:
            self._collide(n, True)
        self._reset_world()
        self.data.qpos[self.head_q] = np.radians([*self.smc.rest, 0.0, 0.0])
        # the arm starts lowered at the side, out of both eyes' view, so the first reach of
        # initial learning is seen to move the hand like every other (§5.1.2)
        self.data.qpos[self.arm_q] = np.array([0.0, -1.3, 0.0])[: len(self.arm_q)]
        self._held: str | None = None
        self._offset = np.zeros(3)
        self._grasp_empty = False
        self._memory: dict[str, tuple[Observation, float]] = {}
        self._reach_now = self.smc.reaches[0]
        mujoco.mj_forward(self.model, self.data)

    def execute(self, action: Action, during: Callable[[float], None] | None = None) -> None:
        if action not in self._actions:
            raise self._unknown_action(action)
        self._clear_other()
        self._grasp_empty = False
        steps = int(self.params["motion_steps"])
        start = self.data.qpos[self.arm_q].copy()
        if action.name == "reach":
            r = self._reach[action]
            target = r.q
            if self._held is not None:  # carry the held block above the table and other blocks
                target = self._lifted(r)
            self._step_motion(self.arm_q, start, target, steps, during, self._carry)
            self._reach_now = r
        elif action.name == "press":  # no effect (§5.1.2): a small dip and back
            self._step_motion(self.arm_q, start, start, steps, during, self._carry)
        elif action.name == "grasp":
            hits = self.physics.touching(self.hand_geom, self.present_objects())
            if self._held is None and hits:
                self._held = hits[0]
                self._offset = self.physics.object_pos(hits[0]) - self._hand()
                self._collide(hits[0], False)
            elif self._held is None:
                self._grasp_empty = True  # the hand closes on itself (§5.1.2)
            self._step_motion(self.arm_q, start, start, steps, during, self._carry)
        elif action.name == "release":
            held, self._held = self._held, None
            if held is not None:
                self._collide(held, True)
                self._where.pop(held, None)
            self._step_motion(self.arm_q, start, start, steps, during)

    def _lifted(self, r: Any) -> np.ndarray:
        """The reach to ``r`` while holding a block: raised to clear the blocks on the table.

        §4.2.3: a reach goes "as close as possible to an object along a given gaze direction".
        Straight up from ``r``'s hand position can leave the gaze cell it reaches to (the eyes
        look down obliquely), so the raised hand goes to the point at the clearance height that
        is still in ``r``'s gaze cell and nearest the point straight above: moving towards the
        eye along the line of sight until the cell is reached. The hand over the lower block is
        then seen at its gaze, as in Fig. 5.44.
        """
        from pschema.body.smc import Learner

        lift = 2 * BLOCK_HALF + 0.003
        hand = np.asarray(r.hand, dtype=float)
        up = hand + np.array([0.0, 0.0, lift])
        eye = self.data.cam_xpos[self.eyes[0].id]
        along = hand + (eye - hand) * (lift / float(eye[2] - hand[2]))  # same line of sight
        target = along
        for s in np.linspace(0.0, 1.0, 21):
            p = up + (along - up) * s
            if self._gaze_of_point(p) == r.gaze:
                target = p
                break
        ln = Learner(self.model, self.params, 0, HOVER, BLOCK_HALF)
        q, _ = ln.ik(r.q, target)
        return q

    def _hand(self) -> np.ndarray:
        return self.data.xpos[self.hand_body].copy()

    # -- world API -----------------------------------------------------------------------------
    def _survey(self) -> dict[str, list[Location]]:
        near: list[Location] = []
        far: list[Location] = []
        for r in self.smc.reaches:
            if r.reachable:
                xyz = (float(r.hand[0]), float(r.hand[1]), BLOCK_HALF)
            else:
                xyz = (float(r.table_spot[0]), float(r.table_spot[1]), float(r.table_spot[2]))
            if self._gaze_of_point(np.array(xyz)) != r.gaze:
                continue
            lst = near if r.reachable else far
            lst.append(Location(f"{'near' if r.reachable else 'far'}-{len(lst) + 1}", (round(xyz[0], 4), round(xyz[1], 4), BLOCK_HALF), r.gaze, r.reachable))
        return {"reachable": near, "unreachable": far}

    def place_problem(self, name: str, location: Location) -> str | None:
        x, y, z = (float(v) for v in location.xyz)
        xyz = (x, y, max(z, BLOCK_HALF))
        if y < 0.06 or (abs(x) < 0.12 and y < 0.1):
            return f"cannot place {name} at ({x:.3f}, {y:.3f}): inside the robot (its torso)"
        problem = self._table_problem(name, xyz)
        if problem is not None:
            return problem
        h = self._hand()
        if abs(h[0] - x) < BLOCK_HALF + HAND_R and abs(h[1] - y) < BLOCK_HALF + HAND_R and h[2] - HAND_R < xyz[2] + BLOCK_HALF:
            return f"cannot place {name} at ({x:.3f}, {y:.3f}): inside the robot (its hand is there)"
        return None

    def _do_place(self, name: str, location: Location) -> None:
        x, y, z = (float(v) for v in location.xyz)
        xyz = (x, y, max(z, BLOCK_HALF))
        if self._held == name:
            self._held = None
            self._collide(name, True)
        reach = bool(np.linalg.norm(np.array([x, y, HOVER]) - self.shoulder) <= 0.97 * self.smc_reach_len())
        self._put(name, Location(location.name, xyz, location.label, reach))
        self.physics.settle()

    def smc_reach_len(self) -> float:
        return float(self.model.body("forearm").pos[1] + self.model.body("hand").pos[1])

    def remove(self, name: str) -> None:
        """Take an object away — out of the hand too, if it is being held."""
        if self._held == name:
            self._held = None
            self._collide(name, True)
        super().remove(name)

    def held(self) -> str | None:
        return self._held

    def cameras(self) -> list[Any]:
        return list(self.eyes)

    def end_effector(self) -> np.ndarray:
        return np.asarray(self._hand()).copy()

    def touching(self) -> str | None:
        """The block the hand is touching (not the one it holds), without perceiving."""
        hits = [n for n in self.physics.touching(self.hand_geom, self.present_objects())
                if n != self._held]
        return hits[0] if hits else None

    def pointed_at(self) -> str | None:
        if self._reach_now.reachable or self.physics.touching(self.hand_geom, self.present_objects()):
            return None
        for n in self.present_objects():
            if n != self._held and self._gaze_of_point(self.physics.object_pos(n)) == self._reach_now.gaze:
                return n
        return None

    # -- perception (§4.2.2, §5.3) -------------------------------------------------------------
    def _gaze(self, uv: tuple[float, float]) -> tuple[float, float] | None:
        g = self.smc.rest + self.smc.eye.lookup(np.asarray(uv))
        return quantise(g, self.step, self.params["gaze_az_limits_deg"], self.params["gaze_el_limits_deg"])

    def _gaze_of_point(self, p: np.ndarray) -> tuple[float, float] | None:
        uv = self.eyes[0].project(self.data, p)[0]
        return self._gaze((float(uv[0]), float(uv[1]))) if self.eyes[0].in_view(uv) else None

    def _pixels(self) -> list[dict[str, tuple[float, float]]]:
        names = [*self.present_objects(), "hand"]
        out: list[dict[str, tuple[float, float]]] = []
        for cam in self.eyes:
            if self.perception == "rendered":
                w, h = self.params["image_size"]
                img = self.renderer(int(w), int(h)).render(self.data, cam.id)
                blobs = find_blobs(img, [*self.present_objects(), HAND_COLOUR])
                if HAND_COLOUR in blobs:
                    blobs["hand"] = blobs.pop(HAND_COLOUR)
                out.append(blobs)
            else:
                d = {}
                for n in names:
                    p = self._hand() if n == "hand" else self.physics.object_pos(n)
                    uv = cam.project(self.data, p)[0]
                    if cam.in_view(uv):
                        d[n] = (float(uv[0]), float(uv[1]))
                out.append(d)
        return out

    def _reachable(self, uv_l: tuple[float, float], uv_r: tuple[float, float] | None) -> bool:
        """Stereo disparity -> depth -> within the arm's reach (§4.2.3)."""
        if uv_r is None:
            return False
        cam = self.eyes[0]
        disparity = uv_l[0] - uv_r[0]
        if disparity <= 0.1:
            return False
        base = float(np.linalg.norm(self.data.cam_xpos[self.eyes[1].id] - self.data.cam_xpos[cam.id]))
        depth = cam.f * base / disparity
        o, d = cam.ray(self.data, uv_l)
        axis = -self.data.cam_xmat[cam.id].reshape(3, 3)[:, 2]
        p = o + d * depth / float(d @ axis)
        over = np.array([p[0], p[1], HOVER])
        return bool(np.linalg.norm(over - self.shoulder) <= 0.97 * self.smc_reach_len())

    def perceive(self) -> WorldState:
        left, right = self._pixels()
        obs: list[Observation] = []
        now = self.sim_time
        if "hand" in left:
            g = self._gaze(left["hand"])
            if g is not None:
                obs.append(Observation("visual", id="hand", colour="yellow", x=g[0], y=g[1]))
        for n in self.present_objects():
            g = self._gaze(left[n]) if n in left else None
            if g is None:
                continue
            props: dict[str, Any] = {"id": self.ids[n], "colour": n, "x": g[0], "y": g[1]}
            if self.params["depth"]:
                props["reachable"] = self._reachable(left[n], right.get(n))
            o = Observation("visual", props)
            self._memory[n] = (o, now)
            obs.append(o)
        # §3.2.3: short-term memory keeps unseen objects for forget_after s, then reports them gone
        seen = {self.ids[n] for n in self.present_objects() if n in left and self._gaze(left[n]) is not None}
        for n, (o, t) in list(self._memory.items()):
            if self.ids[n] in seen:
                continue
            if now - t <= float(self.params["forget_after"]):
                obs.append(o)
            else:
                obs.append(self.ontology.disappearance(o))
                del self._memory[n]
        if self._held is not None:
            obs.append(Observation("holding", id=self.ids[self._held]))
        for n in self.physics.touching(self.hand_geom, self.present_objects()):
            if n != self._held:
                obs.append(Observation("touch", id=self.ids[n]))
        if self._grasp_empty:
            # felt once as the empty grasp closes (§5.1.2); the hand then relaxes open, so the
            # sensation is not a standing context for whatever the robot does next (Fig. 5.42)
            obs.append(Observation("touch", id="hand"))
            self._grasp_empty = False
        obs.extend(self._stacks())
        other = self._other_touching()
        if other is not None:
            g = self._gaze_of_point(self.data.mocap_pos[self.other_mocap]) if self.perception == "state" else None
            if self.perception == "rendered" and OTHER_COLOUR in (b := self._other_blob()):
                g = self._gaze(b[OTHER_COLOUR])
            if g is not None:
                obs.append(Observation("visual", id="other_hand", x=g[0], y=g[1]))
            obs.append(Observation("touch", id=self.ids[other], by="other"))
        return WorldState(obs)

    def _other_blob(self) -> dict[str, tuple[float, float]]:
        w, h = self.params["image_size"]
        img = self.renderer(int(w), int(h)).render(self.data, self.eyes[0].id)
        return find_blobs(img, [OTHER_COLOUR])

    def _stacks(self) -> list[Observation]:
        """``stacked`` from resting contact between two blocks (§5.13)."""
        out = []
        geoms = {self.physics.geom[n]: n for n in self.present_objects() if n != self._held}
        pairs = set()
        for c in self.data.contact[: self.data.ncon]:
            a, b = geoms.get(int(c.geom1)), geoms.get(int(c.geom2))
            if a and b and a != b:
                pairs.add(tuple(sorted((a, b))))
        for a, b in sorted(pairs):
            pa, pb = self.physics.object_pos(a), self.physics.object_pos(b)
            top, bottom = (a, b) if pa[2] > pb[2] else (b, a)
            if abs(pa[2] - pb[2]) > BLOCK_HALF:
                out.append(Observation("stacked", top=self.ids[top], bottom=self.ids[bottom]))
        return out
