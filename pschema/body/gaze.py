"""A robot that reaches in gaze coordinates, from its spec (``perception.gaze`` + ``actions.reach``).

The iCub's machinery (§4.2, §5.1.2) generalised to a spec: objects are located by the gaze that
would fixate them, quantised to a grid (§4.2.2), through maps learnt by sensorimotor babbling
(the spec's ``gaze.learner`` hook; babble stages replace them as they are learnt, :meth:`develop`).
The gaze strategy of :class:`pschema.body.hand.HandEmbodiment` (which has the press / virtual
grasp / release, §5.1.2): the actions are one reach per reach field of those maps, then the
gripper's; carrying a block (``gripper.lift: reach``), a reach is raised clear of the blocks on the table and takes the
held block to its gaze cell, over a block seen there, the hand seen with the block it holds
(the lifted carry, §4.2.3, §5.6.1, through the ``actions.reach.ik`` hook). A second camera
gives a stereo ``reachable`` flag (``perception.stereo``, §5.3) and a short-term memory keeps
unseen objects a while (``perception.memory``, §3.2.3). Placement spots are surveyed from the
reach fields: reachable ones under the hand, unreachable ones where the gaze meets the table.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np

from pschema.agent.observation import Action, Observation, WorldState
from pschema.body.camera import Camera, layered_blobs, robust_lookup, shape_outline
from pschema.body.hand import OTHER_COLOUR, HandEmbodiment
from pschema.body.protocol import Location
from pschema.body.scene import BLOCK_HALF
from pschema.body.smc import names_of, quantise
from pschema.body.spec import Gaze, GazeReach, RobotSpec, SceneDir

#: offsets over a block's top face (within 4 mm of its edges), nearest its centre first
_FOOTPRINT = sorted((np.array([dx, dy, 0.0]) for dx in np.linspace(-0.016, 0.016, 9)
                     for dy in np.linspace(-0.016, 0.016, 9)),
                    key=lambda o: (float(np.hypot(o[0], o[1])), float(o[0]), float(o[1])))


#: how far (m) a held block's centre may be from the point straight above the block a reach
#: carrying it goes to (``raised_reach: over_block``): half a block's half-width, so the released
#: block rests on the other's top face (measured: released 2.1-2.9 cm off, it slid off)
OVER_TOLERANCE = BLOCK_HALF / 2
#: where a reach carrying a block may put the held block's centre over the block seen in the
#: cell it reaches to (``raised_reach: over_seen``): the lower block's top face within 4 mm of
#: its edges, on a 4 mm grid, nearest straight above first — the set :meth:`GazeEmbodiment._aim`
#: searches for the empty hand over a block. A block released with its centre over the other's
#: top face rests on it, its centre of mass over the support (measured, 3 place pairs: released
#: at each corner and edge midpoint of this set it stays stacked; 2 cm off, at the edge, it
#: slides off)
_OVER_TOP_FACE = _FOOTPRINT


class GazeEmbodiment(HandEmbodiment):
    """A robot that sees in gaze coordinates and reaches to them, driven by its spec (the gaze
    strategy of :class:`~pschema.body.hand.HandEmbodiment`)."""

    def __init__(self, spec: RobotSpec, scene: SceneDir, params: dict[str, Any], perception: str, seed: int) -> None:
        super().__init__(spec, scene, params, perception, seed)
        perc, acts, body = self.perc, self.acts, self.bodyspec
        assert acts.reach is not None and perc.gaze is not None
        self.reach_spec: GazeReach = acts.reach
        self.gaze_spec: Gaze = perc.gaze
        eff = body.effector
        w, h = self.image_size
        eyes = [perc.camera] + ([perc.stereo.camera] if perc.stereo is not None else [])
        self.eyes = tuple(Camera(self.model, c, w, h) for c in eyes)
        self.stereo = perc.stereo is not None and bool(self.v(perc.stereo.reachable))
        self.forget_after = float(self.v(perc.memory.forget_after)) if perc.memory is not None else 0.0
        j = lambda n: int(self.model.joint(n).qposadr[0])  # noqa: E731
        self.head_q = np.array([j(n) for n in self.gaze_spec.joints])
        self.arm_q = np.array([j(n) for n in self.reach_spec.joints])
        # the hand's gripper actions hold the arm still (its joints have no free joint before them)
        self.qadr = self.vadr = self.arm_q
        self.rest_arm = np.radians([float(self.v(body.rest_deg.get(n, 0.0))) for n in self.reach_spec.joints])
        self.hand_geom = self.effector_geom
        self.hand_body = self.model.body(eff.body).id if eff.body is not None else None
        self.hand_r = float(self.v(self.reach_spec.hand_radius))
        #: §4.2: the hand reaches slightly above an object
        self.hover = 2 * BLOCK_HALF + self.hand_r + float(self.v(self.reach_spec.hover_gap))
        self.lift = 2 * BLOCK_HALF + float(self.v(self.reach_spec.lift_gap))
        self._ik = self._hook(self.reach_spec.ik, ("actions", "reach", "ik"))
        self._maps_cls = self._hook(self.gaze_spec.maps, ("perception", "gaze", "maps"))
        learner = self._hook(self.gaze_spec.learner, ("perception", "gaze", "learner"))
        self.gaze_names = names_of(spec, self.params)  # what the learner babbles, from the spec
        self.smc: Any = learner(self.model, self.params, int(self.v(self.gaze_spec.seed)), self.hover,
                                BLOCK_HALF, self.table, names=self.gaze_names)
        self.step = float(self.v(self.gaze_spec.step_deg))
        self.az_limits = self.v(self.gaze_spec.az_limits_deg)
        self.el_limits = self.v(self.gaze_spec.el_limits_deg)
        self._set_reaches(self.smc.reaches)
        rest_data = mujoco.MjData(self.model)
        mujoco.mj_kinematics(self.model, rest_data)
        self.shoulder = rest_data.xpos[self.model.body(body.base).id].copy()  # the centre of reach
        reach = body.reach
        self.reach_len = (sum(float(np.linalg.norm(self.model.body(b).pos)) for b in reach.along)
                          if reach is not None else 0.0)
        self.reach_fraction = float(self.v(reach.fraction)) if reach is not None else 1.0
        self.reset(seed)
        self._locs = self._survey()

    def _set_reaches(self, reaches: list[Any]) -> None:
        name = self.reach_spec.action
        self._reach = {Action.of(name, x=r.gaze[0], y=r.gaze[1]): r for r in reaches}
        self._actions = [*self._reach, *self._gripper_acts]

    #: mechanism switches (pschema.run.loop.apply_body_switches, docs/ALGORITHMS.md)
    raised_reach = "over_seen"  # or "gaze_cell", "over_block", "line_of_sight"
    hand_when_holding = "with_object"  # or "own_blob"
    spot_survey = "seen_in_field"  # or "at_effector"

    def resurvey(self) -> None:
        """Survey the placement spots again (after ``spot_survey`` changed)."""
        self._locs = self._survey()

    def develop(self, smc: Any) -> None:
        """Use maps learnt in babble stages (pschema.run.babble): perception reads the learnt
        eye map, the reaches are the learnt reach fields, the places are surveyed again."""
        self.smc = smc
        if smc.reaches:
            self._set_reaches(smc.reaches)
            self._reach_now = smc.reaches[0]
        self._locs = self._survey()
        self.developed = True

    def develop_from_json(self, data: dict) -> None:
        """A developed body from the maps saved with a memory (``--from-memory``)."""
        self.develop(self._maps_cls.from_json(data))

    # -- actions (§5.1.2) -----------------------------------------------------------------------
    def reset(self, seed: int) -> None:
        self.seed = seed
        for n in self.physics.objects:
            self._collide(n, True)
        self._reset_world()
        rest = [*self.smc.rest]
        self.data.qpos[self.head_q] = np.radians([*rest, *[0.0] * (len(self.head_q) - len(rest))])
        # the arm starts at its rest pose (the iCub's lowered at the side, out of both eyes'
        # view, so the first reach of initial learning is seen to move the hand, §5.1.2)
        self.data.qpos[self.arm_q] = self.rest_arm
        self._reset_hand()
        self._memory: dict[str, tuple[Observation, float]] = {}
        self._reach_now = self.smc.reaches[0]
        mujoco.mj_forward(self.model, self.data)

    def _move(self, action: Action, start: np.ndarray, steps: int, during: Callable[[float], None] | None) -> bool:
        if action.name != self.reach_spec.action or action not in self._reach:
            return False
        r = self._reach[action]
        aim = self._aim(r)
        target = r.q if aim is None else aim[1]
        if self._held is not None:  # carry the held block above the table and other blocks
            target = self._lifted(r, None if aim is None else aim[0])
        self._step_motion(self.arm_q, start, target, steps, during, self._carry)
        self._reach_now = r
        return True

    def _aim(self, r: Any) -> tuple[np.ndarray, np.ndarray] | None:
        """Reach what is seen (§4.2.3, appendix A.3): the eyes fixate the block seen in ``r``'s
        gaze cell and the hand goes "as close as possible to an object along a given gaze
        direction" — above the block itself, from ``r``'s configuration (the nearest learnt
        one along that gaze) corrected on error. None (``r`` as learnt) when no block is seen
        in the cell, the cell is a pointing one, the block is where ``r`` already goes, or the
        hand cannot get above it (``params.reach_seen: false`` turns this off: reaches go to
        the learnt cell centres only)."""
        if not r.reachable or not bool(self.params.get("reach_seen", True)):
            return None
        top = self._seen_in(r)
        if top is None:
            return None
        over = np.array([float(top[0]), float(top[1]), float(top[2]) - BLOCK_HALF + float(r.hand[2])])
        if float(np.hypot(over[0] - r.hand[0], over[1] - r.hand[1])) < 1e-3 and \
                abs(float(over[2] - r.hand[2])) < 1e-3:
            return None  # the block is where the learnt reach goes
        # the hand over the block's top face (touching it), at the point nearest its centre
        # that is still seen in the block's gaze cell: the eyes look down obliquely, so right
        # above a block near a cell's edge the hand is seen in the next cell
        point = next((p for p in (over + off for off in _FOOTPRINT)
                      if self._gaze_of_point(p, robust=True) == r.gaze), over)
        if not self._within_reach(float(point[0]), float(point[1])):
            return None
        return point, np.asarray(self._ik(self, r.q, point))

    def _seen_in(self, r: Any) -> np.ndarray | None:
        """The top block (not the held one) perception sees in ``r``'s gaze cell (rendered: its
        colour blob in the left eye), or None."""
        left = self._pixels()[0]
        seen = [self.physics.object_pos(n) for n in self.present_objects()
                if n != self._held and n in left and self._gaze(left[n]) == r.gaze]
        return max(seen, key=lambda p: float(p[2])) if seen else None

    def location_at(self, x: float, y: float) -> Location | None:
        """A continuous place on the table at ``(x, y)`` (``at: random_place``): labelled with
        the gaze cell it is seen in, reachable when the hand can get above it; None if it is
        off the table, inside the robot, out of the gaze grid, or in a cell the babbling linked
        no reach of its kind to (touching within the arm's length, pointing beyond it)."""
        xyz = (float(x), float(y), BLOCK_HALF)
        if self._inside(xyz[0], xyz[1]):
            return None
        x0, x1, y0, y1 = self.table
        if not (x0 + BLOCK_HALF <= x <= x1 - BLOCK_HALF and y0 + BLOCK_HALF <= y <= y1 - BLOCK_HALF):
            return None
        # in its cell by a blob's tolerance: a block put on a cell's edge is seen in either cell,
        # its rendered blob a fraction of a pixel from its projected centre (issue 30)
        g = self._gaze_of_point(np.array(xyz), robust=True)
        if g is None:
            return None
        if bool(self.params.get("place_seen_whole", True)) and not self._seen_whole(xyz):
            return None
        within = self._within_reach(xyz[0], xyz[1])
        if not any(r.reachable == within and r.gaze == g for r in self._reach.values()):
            # a gaze cell the babbling linked no reach (within the arm's length) or no pointing
            # reach (beyond it) to: outside the work area this body developed, where it can
            # neither touch nor point
            return None
        return Location(f"at-{xyz[0]:.3f},{xyz[1]:.3f}", (round(xyz[0], 4), round(xyz[1], 4), BLOCK_HALF),
                        g, within)

    def _seen_whole(self, xyz: tuple[float, float, float]) -> bool:
        """A block at ``xyz`` is seen whole by the eyes perception reads (the left eye; the
        right one too with stereo): not cut by an image's border. The babbling's rule for a
        stimulus (``Learner(agree=True)``, issue 30): a cut blob's centroid is pulled inwards, so
        a block cut by the border is seen in a cell its centre is not in (rendered) and its
        stereo disparity is off; and the hand over it, higher, is out of the image altogether
        (issue 23: official iCub seeds 102, 108, red at the right edge, touched with the hand
        unseen, so its touching schema could not generalise with blue's)."""
        out = []
        for cam in self.eyes if self.stereo else self.eyes[:1]:
            box = shape_outline(int(mujoco.mjtGeom.mjGEOM_BOX), np.array([BLOCK_HALF] * 3),
                                np.asarray(xyz, float), np.eye(3), self.data.cam_xpos[cam.id])
            out.append(cam.whole(cam.project(self.data, box)))
        return all(out)

    def _lifted(self, r: Any, over: np.ndarray | None = None) -> np.ndarray:
        """The reach to ``r`` while holding a block: raised to clear the blocks on the table.

        §4.2.3: a reach goes "as close as possible to an object along a given gaze direction".
        Straight up from ``r``'s hand position can leave the gaze cell it reaches to (the eyes
        look down obliquely), so the raised hand goes to the point at the clearance height that
        is still in ``r``'s gaze cell and nearest the point straight above: moving towards the
        eye along the line of sight until the cell is reached (``gaze_cell``).

        ``raised_reach: over_seen`` (ours): what goes to the gaze cell is the held block — the
        hand and the object it holds are "in the same location" (§5.6.1; Fig. 5.44: "Obj. 3 at
        -3.64, 80.09 … Hand at -3.64, 80.09"), which is where perception sees the hand while
        holding (``hand_when_holding: with_object``), and the robot reaches what it sees
        (chapter 4): the eyes fixate the block seen in the cell and the arm brings the hand —
        seen where the held block is — to it. Over a block seen in the cell, the held block goes
        over it (§5.13 "when the robot holds the first object over the second"): its centre over
        the other's top face (:data:`_OVER_TOP_FACE`), at the point nearest straight above where
        it is still seen in the cell — what the robot sees confirms "over it". The eyes look down
        at 40-70° and a gaze cell is 8°, so the held block, a block's height above the other, is
        seen up to ~2.5° further than the block under it; near a cell's far edge the point must
        move towards the eye over the top face. Where no point on the top face is seen in the
        cell (the lower block within ~1° of the cell's far edge, ~5% of random places), straight
        over it, seen one cell further. With no block seen in the cell, the held block at the
        clearance height in the cell, as ``gaze_cell`` does for the hand.

        ``over_block``: the hand's point in the cell, unless the held block would then not be
        over the block the reach goes to — its centre more than :data:`OVER_TOLERANCE` from the
        point straight above (a block released further off slides from the other's top face):
        then the held block straight over the other. ``gaze_cell``: always the hand's point in
        the cell (the held block 2-5 cm off the other at a third to a half of the places);
        ``line_of_sight`` (literal): along the gaze line all the way.
        """
        lift = self.lift
        hand = np.asarray(r.hand if over is None else over, dtype=float)
        up = hand + np.array([0.0, 0.0, lift])
        eye = self.data.cam_xpos[self.eyes[0].id]
        along = hand + (eye - hand) * (lift / float(eye[2] - hand[2]))  # same line of sight
        target = along
        if self.raised_reach == "line_of_sight":  # switch: along the gaze line all the way
            return np.asarray(self._ik(self, r.q, target))
        # the held block hangs at the grasp's offset from the hand
        held = np.asarray(self._offset, dtype=float) if self.raised_reach == "over_seen" else np.zeros(3)
        off = np.array([float(self._offset[0]), float(self._offset[1]), 0.0])
        if self.raised_reach == "over_seen" and (below := self._seen_in(r)) is not None:
            above = np.array([float(below[0]), float(below[1]), float(up[2])]) - off
            for d in _OVER_TOP_FACE:
                if self._gaze_of_point(above + d + held, robust=True) == r.gaze:
                    return np.asarray(self._ik(self, r.q, above + d))
            return np.asarray(self._ik(self, r.q, above))
        for s in np.linspace(0.0, 1.0, 21):
            p = up + (along - up) * s
            # in the cell with a margin: the first point in it is on the cell's edge, where the
            # hand's blob, a fraction of a pixel from its projected centre, may be seen in the
            # next cell (rendered and state perception then disagree, issue 30)
            if self._gaze_of_point(p + held, robust=True) == r.gaze:
                target = p
                break
        if self.raised_reach == "over_block":
            block = target + off
            if float(np.hypot(block[0] - up[0], block[1] - up[1])) > OVER_TOLERANCE:
                target = up - off
        return np.asarray(self._ik(self, r.q, target))

    def _hand(self) -> np.ndarray:
        if self.hand_body is not None:
            return self.data.xpos[self.hand_body].copy()
        return self.data.geom_xpos[self.hand_geom].copy()

    # -- world API -----------------------------------------------------------------------------
    def _survey(self) -> dict[str, list[Location]]:
        near: list[Location] = []
        far: list[Location] = []
        for r in self.smc.reaches:
            if r.reachable:
                xyz = (float(r.hand[0]), float(r.hand[1]), BLOCK_HALF)
            else:
                xyz = (float(r.table_spot[0]), float(r.table_spot[1]), float(r.table_spot[2]))
            if self.spot_survey == "seen_in_field" and self._gaze_of_point(np.array(xyz)) != r.gaze:
                continue
            lst = near if r.reachable else far
            lst.append(Location(f"{'near' if r.reachable else 'far'}-{len(lst) + 1}", (round(xyz[0], 4), round(xyz[1], 4), BLOCK_HALF), r.gaze, r.reachable))
        return {"reachable": near, "unreachable": far}

    def _inside(self, x: float, y: float) -> bool:
        """On the robot's side of the table, or in one of its keep-out regions."""
        b = self.bodyspec
        if y < float(self.v(b.min_y)):
            return True
        for k in b.keep_out_boxes:
            if abs(x - float(self.v(k.x0))) < float(self.v(k.half_x)) and y < float(self.v(k.max_y)):
                return True
        return any(np.hypot(x - float(self.v(k.x)), y - float(self.v(k.y))) < float(self.v(k.r)) for k in b.keep_out)

    def _in_robot(self, xyz: tuple[float, float, float]) -> bool:
        return self._inside(xyz[0], xyz[1])

    def _effector_in_the_way(self, xyz: tuple[float, float, float]) -> str | None:
        h = self._hand()
        r = self.hand_r
        if abs(h[0] - xyz[0]) < BLOCK_HALF + r and abs(h[1] - xyz[1]) < BLOCK_HALF + r and h[2] - r < xyz[2] + BLOCK_HALF:
            return f"its {self.effector_id} is there"
        return None

    def felt_at(self, name: str, location: Location) -> bool:
        """The hand's sphere within the touch sensor's range (``touch.within``) of the block's
        box put at ``location`` (axis-aligned, resting on the table): the caregiver would put
        the block against the robot's hand (issue 23: seed 107 of the official iCub, red put
        0.005 m from the hand that had just touched blue, felt before the robot acted, so its
        touch taught nothing new)."""
        x, y, z = (float(v) for v in location.xyz)
        c = np.array([x, y, max(z, BLOCK_HALF)])
        h = self.data.geom_xpos[self.hand_geom]  # the touch sensor's sphere (Physics.touching)
        r = float(self.model.geom_size[self.hand_geom][0])
        nearest = np.clip(h, c - BLOCK_HALF, c + BLOCK_HALF)
        return bool(float(np.linalg.norm(h - nearest)) - r < self.within)

    def _spot_reachable(self, xyz: tuple[float, float, float]) -> bool:
        return self._within_reach(xyz[0], xyz[1])

    def _within_reach(self, x: float, y: float) -> bool:
        """The hand can get above (x, y): hovering there is within the arm's reach."""
        return bool(np.linalg.norm(np.array([x, y, self.hover]) - self.shoulder) <= self.reach_fraction * self.reach_len)

    def _do_place(self, name: str, location: Location) -> None:
        super()._do_place(name, location)
        self.physics.settle()

    def cameras(self) -> list[Any]:
        return list(self.eyes)

    @property
    def camera(self) -> Camera:
        """The camera gaze is computed from (``perception.camera``)."""
        return self.eyes[0]

    def end_effector(self) -> np.ndarray:
        return np.asarray(self._hand()).copy()

    def _felt(self) -> list[str]:
        """The blocks the hand touches, not the one it holds."""
        return [n for n in self.physics.touching(self.hand_geom, self.present_objects(), self.within)
                if n != self._held]

    def pointed_at(self) -> str | None:
        if self._reach_now.reachable or self.physics.touching(self.hand_geom, self.present_objects(), self.within):
            return None
        for n in self.present_objects():
            if n != self._held and self._gaze_of_point(self.physics.object_pos(n)) == self._reach_now.gaze:
                return n
        return None

    # -- perception (§4.2.2, §5.3) -------------------------------------------------------------
    def _gaze(self, uv: tuple[float, float]) -> tuple[float, float] | None:
        g = self.smc.rest + self.smc.eye.lookup(np.asarray(uv))
        return quantise(g, self.step, self.az_limits, self.el_limits)

    def _gaze_of_point(self, p: np.ndarray, robust: bool = False) -> tuple[float, float] | None:
        """The gaze cell a point is seen in; ``robust``: only if a blob seen up to
        :data:`~pschema.body.camera.BLOB_TOLERANCE_PX` from its projection is in that cell too."""
        uv = self.eyes[0].project(self.data, p)[0]
        if not self.eyes[0].in_view(uv):
            return None
        if robust:
            return robust_lookup(self._gaze, uv)  # type: ignore[return-value]
        return self._gaze((float(uv[0]), float(uv[1])))

    def _pixels(self) -> list[dict[str, tuple[float, float]]]:
        eff = self.effector_id
        names = [*self.present_objects(), eff]
        out: list[dict[str, tuple[float, float]]] = []
        # the second eye only for the stereo ``reachable`` flag: without it, nothing reads what
        # it sees, so it is not rendered (issue 30: only the cameras perception needs)
        for cam in self.eyes if self.stereo else self.eyes[:1]:
            if self.perception == "rendered":
                w, h = self.image_size
                blobs = layered_blobs(self.renderer(w, h), cam, self.data,
                                      {n: self.physics.geom[n] for n in self.present_objects()}, [self.blob])
                if self.blob in blobs:
                    blobs[eff] = blobs.pop(self.blob)
                out.append(blobs)
            else:
                d = {}
                for n in names:
                    p = self._hand() if n == eff else self.physics.object_pos(n)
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
        return self._within_reach(p[0], p[1])

    def perceive(self) -> WorldState:
        pixels = self._pixels()
        left = pixels[0]
        right = pixels[1] if len(pixels) > 1 else {}
        eff = self.effector_id
        obs: list[Observation] = []
        now = self.sim_time
        # §5.6.1: holding, "the hand and object [are] in the same location" (the simulator's
        # virtual grasp attaches the object to the hand, §4.2.1; Fig. 5.44 prints the hand at
        # the held object's coordinates): ``hand_when_holding: with_object`` sees the hand at
        # the held block's blob; ``own_blob``: at its own, a block's height above it
        seen_at = (self._held if self.hand_when_holding == "with_object" and self._held is not None
                   and self._held in left else eff)
        # ``gaze.held_seen_at: reach_field``: holding, the hand and the block it holds are where
        # the arm's reach put them in the combined gaze/reach space (§4.2.2, Fig. 5.44)
        in_reach = self._held if self.gaze_spec.held_seen_at == "reach_field" else None
        if in_reach is not None:
            g = self._reach_now.gaze
            obs.append(Observation("visual", id=eff, colour=self.reported_colour, x=g[0], y=g[1]))
        elif seen_at in left:
            g = self._gaze(left[seen_at])
            if g is not None:
                obs.append(Observation("visual", id=eff, colour=self.reported_colour, x=g[0], y=g[1]))
        for n in self.present_objects():
            if n == in_reach:
                g = self._reach_now.gaze
            else:
                g = self._gaze(left[n]) if n in left else None
            if g is None:
                continue
            props: dict[str, Any] = {"id": self.ids[n], "colour": n, "x": g[0], "y": g[1]}
            if self.stereo:
                props["reachable"] = (bool(self._reach_now.reachable) if n == in_reach
                                      else self._reachable(left[n], right.get(n)))
            o = Observation("visual", props)
            self._memory[n] = (o, now)
            obs.append(o)
        # §3.2.3: short-term memory keeps unseen objects for forget_after s, then reports them gone
        seen = {self.ids[n] for n in self.present_objects()
                if n == in_reach or (n in left and self._gaze(left[n]) is not None)}
        for n, (o, t) in list(self._memory.items()):
            if self.ids[n] in seen:
                continue
            if now - t <= self.forget_after:
                obs.append(o)
            else:
                obs.append(self.ontology.disappearance(o))
                del self._memory[n]
        if self._held is not None:
            obs.append(Observation("holding", id=self.ids[self._held]))
        for n in self._felt():
            obs.append(Observation("touch", id=self.ids[n]))
        if self._grasp_empty:
            # felt once as the empty grasp closes (§5.1.2); the hand then relaxes open, so the
            # sensation is not a standing context for whatever the robot does next (Fig. 5.42)
            obs.append(Observation("touch", id=eff))
            self._grasp_empty = False
        obs.extend(self._stacks())
        other = self._other_touching()
        if other is not None:
            g = self._gaze_of_point(self.data.mocap_pos[self.other_mocap]) if self.perception == "state" else None
            if self.perception == "rendered" and OTHER_COLOUR in (b := self._other_blob()):
                g = self._gaze(b[OTHER_COLOUR])
            if g is not None:
                obs.append(Observation("visual", id="other_hand", x=g[0], y=g[1]))
            obs.extend(self._other_felt(other))  # touch (+ holding), by="other"
        return WorldState(obs)

    def _other_blob(self) -> dict[str, tuple[float, float]]:
        return layered_blobs(self.renderer(*self.image_size), self.eyes[0], self.data, {}, [OTHER_COLOUR])
