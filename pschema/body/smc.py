"""The iCub sensorimotor controller (thesis §4.2.2, appendix A.3).

Maps are learnt by babbling with constraints lifted in turn, eye -> head -> arm (cephalocaudal):
nearest-neighbour fields in an input space, each linked to a motor value, looked up with linear
piecewise interpolation (a local affine fit over the nearest fields) and corrected on error.
The arm stage yields the *reach fields*: gaze-grid cells in which the hand was seen, each linked
to the arm configuration that places the hand there (touching height over the table, or as far
as the arm allows along the gaze direction when the table there is out of reach, §4.2.3).
Learning runs on a private MjData with kinematics only, so it is cheap; results are cached
per parameters and seed.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from pschema.body.camera import (
    _AROUND,
    BLOB_TOLERANCE_PX,
    MARKER_GROUP,
    Camera,
    Renderer,
    find_blobs,
    shape_outline,
)

HAND_COLOUR = "yellow"  # the iCub's hand marker (scenes/icub/robot.yaml body.effector.blob)
#: how many times the eye's image size a babble stage renders (``Learner.supersample``)
BABBLE_SUPERSAMPLE = 4
#: horizontal offsets (m) of a reach's target, nearest first (``agree``, :meth:`Learner.link_reaches`)
_NUDGES = sorted((np.array([dx, dy, 0.0]) for dx in np.linspace(-0.02, 0.02, 17)
                  for dy in np.linspace(-0.02, 0.02, 17)),
                 key=lambda o: (float(np.hypot(o[0], o[1])), float(o[0]), float(o[1])))


#: the most fits a :class:`FieldMap` keeps (then it starts again: a bound, never reached by
#: the maps of a babble stage)
_MAX_FITS = 1 << 14


def distances(xs: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``np.linalg.norm(xs - x, axis=1)`` bit for bit: what it computes for a real array (the
    square root of each row's sum of squares, ``add.reduce``), without its per-call argument
    handling; a babble asks it thousands of times (issue 28)."""
    d = np.asarray(xs - x, float)
    if d.ndim == 2 and 1 <= d.shape[1] <= 3:
        # add.reduce of fewer than 8 terms adds them in order (numpy's pairwise sum starts at
        # 8), so the columns' squares summed left to right are its sums: without its loop
        # over each short row
        c = d[:, 0] * d[:, 0]
        for j in range(1, d.shape[1]):
            c = c + d[:, j] * d[:, j]
        return np.sqrt(c)
    return np.sqrt(np.add.reduce(d * d, axis=1))


class FieldMap:
    """Nearest-neighbour fields of ``radius`` in input space linked to motor outputs."""

    def __init__(self, radius: float, k: int = 6) -> None:
        self.radius, self.k = radius, k
        self.inputs: list[np.ndarray] = []
        self.outputs: list[np.ndarray] = []
        # the lists stacked (what np.asarray of each gives), kept with the lists they stack:
        # a babble looks the map up thousands of times between changes
        self._stacked: tuple[list[np.ndarray], list[np.ndarray], int, np.ndarray,
                             np.ndarray] | None = None
        #: the affine fit of each ordered set of nearest fields looked up since the last change
        #: of a field's output (:meth:`_local`): a fit depends on nothing else, and the lookups
        #: of one babble (a blob's tolerance around a point, ``robust_lookup``) share their
        #: fields (issue 28)
        self._fits: dict[bytes, np.ndarray] = {}
        #: the keys of ``_fits`` over each field (a correction drops only the fits it changes)
        self._fits_of: dict[int, list[bytes]] = {}
        #: the last query's distances to every field and their ``argsort`` order, with the
        #: stacked inputs and the query they were computed from (:meth:`_near`): a correction
        #: on error asks the same point three times (lookup, correct, the field corrected) and
        #: changes only an output (issue 28)
        self._last: tuple[np.ndarray, tuple[int, ...], bytes, np.ndarray, np.ndarray] | None = None

    def __len__(self) -> int:
        return len(self.inputs)

    def _arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """``np.asarray(self.inputs), np.asarray(self.outputs)``, restacked only on a change."""
        c = self._stacked
        if c is None or c[0] is not self.inputs or c[1] is not self.outputs or c[2] != len(
            self.inputs
        ) or c[2] != len(self.outputs):
            c = self._stacked = (self.inputs, self.outputs, len(self.inputs),
                                 np.asarray(self.inputs), np.asarray(self.outputs))
            self._fits, self._fits_of = {}, {}  # restacked: the lists were replaced or changed
        return c[3], c[4]

    def add(self, x: np.ndarray, y: np.ndarray) -> bool:
        """Create a field at ``x`` if it lies outside every existing field."""
        if self.inputs:
            d = distances(self._arrays()[0], x)
            if d.min() <= self.radius:
                return False
        c = self._stacked
        valid = c is not None and c[0] is self.inputs and c[1] is self.outputs and c[2] == len(
            self.inputs) == len(self.outputs)
        self.inputs.append(np.asarray(x, float))
        self.outputs.append(np.asarray(y, float))
        if valid and c is not None and c[3].ndim == 2 and c[4].ndim == 2:
            # the stacked copies grow by the new row (np.asarray of the longer lists); the
            # rows already there, and so the fits over them, are unchanged
            self._stacked = (self.inputs, self.outputs, len(self.inputs),
                             np.vstack([c[3], self.inputs[-1][None, :]]),
                             np.vstack([c[4], self.outputs[-1][None, :]]))
        return True

    def _near(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``distances(xs, x)`` to every field and its ``np.argsort``, kept for the next query
        of the same point: they are made of the stacked inputs and ``x`` alone, so the same
        stacked array (``add`` and a restack make a new one; a correction changes only an
        output) and the same bytes of ``x`` give the same arrays."""
        xs, _ = self._arrays()
        key = x.tobytes()
        c = self._last
        if c is not None and c[0] is xs and c[1] == x.shape and c[2] == key:
            return c[3], c[4]
        d = distances(xs, x)
        order = np.argsort(d)
        self._last = (xs, x.shape, key, d, order)
        return d, order

    def _local(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The affine fit (rows: d output / d input, then the offset) over the ``k`` fields
        nearest ``x``, and their indices, nearest first."""
        idx = self._near(x)[1][: self.k]
        return self._fit(idx), idx

    def nearest(self, x: np.ndarray) -> int:
        """The index of the field nearest ``x``: ``np.argmin(distances(xs, x))`` (the first of
        equally near fields), from the distances of the last query when ``x`` is its point."""
        return int(np.argmin(self._near(np.asarray(x, float))[0]))

    def _fit(self, idx: np.ndarray) -> np.ndarray:
        """The least-squares affine fit over the fields ``idx`` (in that order), memoised."""
        key = idx.tobytes()  # the fields in their order: the fit is made of nothing else
        coef = self._fits.get(key)
        if coef is None:
            xs, ys = self._arrays()
            # np.hstack([xs[idx], np.ones((len(idx), 1))]): the same rows, ones last
            a = np.empty((len(idx), xs.shape[1] + 1), np.promote_types(xs.dtype, np.float64))
            a[:, :-1] = xs[idx]
            a[:, -1] = 1.0
            coef, *_ = np.linalg.lstsq(a, ys[idx], rcond=None)
            coef.flags.writeable = False  # shared by every lookup over the same fields
            if len(self._fits) >= _MAX_FITS:
                self._fits, self._fits_of = {}, {}
            self._fits[key] = coef
            for i in idx.tolist():
                self._fits_of.setdefault(i, []).append(key)
        return coef

    @staticmethod
    def _affine(xf: np.ndarray, coef: np.ndarray) -> np.ndarray:
        # np.append(x, 1.0) @ coef: the same values (x's, converted exactly as @ converts them)
        h = np.empty(len(xf) + 1)
        h[:-1] = xf
        h[-1] = 1.0
        return h @ coef

    def lookup(self, x: np.ndarray) -> np.ndarray:
        """Linear piecewise interpolation: an affine fit over the nearest fields."""
        xf = np.asarray(x, float)
        coef, _ = self._local(xf)
        return self._affine(xf, coef)

    def lookup_all(self, points: Any) -> list[np.ndarray]:
        """:meth:`lookup` of each point (rows), bit for bit: the distances of all the points
        (the same subtraction, squares and row sums) and their orders (``argsort`` sorts each
        row on its own) in one call each; each point's fit and product as ``lookup`` makes it."""
        xs, _ = self._arrays()
        pts = np.asarray(points, float)
        d = xs[None, :, :] - pts[:, None, :]
        order = np.argsort(np.sqrt(np.add.reduce(d * d, axis=2)), axis=1)[:, : self.k]
        return [self._affine(p, self._fit(idx)) for p, idx in zip(pts, order, strict=True)]

    def correct(self, x: np.ndarray, residual_in: np.ndarray, gain: float = 0.8) -> None:
        """Correction on error: shift the nearest field's output by the mapped residual."""
        coef, idx = self._local(np.asarray(x, float))
        jac = coef[:-1]  # d output / d input
        i = int(idx[0])
        self.outputs[i] = self.outputs[i] + gain * (residual_in @ jac)
        c = self._stacked
        if c is not None and c[1] is self.outputs and c[2] == len(self.outputs):
            c[4][i] = self.outputs[i]  # the stacked copy follows the changed output
        for key in self._fits_of.pop(i, ()):  # the fits over field i are stale; no other is
            self._fits.pop(key, None)


@dataclass
class ReachField:
    """A reach in gaze coordinates and the arm configuration that performs it."""

    gaze: tuple[float, float]
    q: np.ndarray
    hand: np.ndarray  # hand position after the reach
    table_spot: np.ndarray  # where the gaze direction meets the table (block centre height)
    reachable: bool  # False: a pointing reach along a gaze beyond the arm's reach


@dataclass
class SMC:
    """Learnt maps of the sensorimotor controller."""

    eye: FieldMap
    head: FieldMap
    rest: np.ndarray  # gaze (deg) of the rest pose: head + eye pan/tilt
    reaches: list[ReachField] = field(default_factory=list)
    stats: dict[str, int] = field(default_factory=dict)

    def to_json(self) -> dict:
        """The maps as JSON (saved with the memory: a developed body, pschema.agent.persist)."""
        def fm(m: FieldMap) -> dict:
            return {"radius": m.radius, "k": m.k, "inputs": [list(map(float, x)) for x in m.inputs],
                    "outputs": [list(map(float, y)) for y in m.outputs]}
        return {
            "kind": "icub_smc", "eye": fm(self.eye), "head": fm(self.head),
            "rest": [float(v) for v in self.rest],
            "reaches": [{"gaze": list(r.gaze), "q": [float(v) for v in r.q],
                         "hand": [float(v) for v in r.hand],
                         "table_spot": [float(v) for v in r.table_spot], "reachable": r.reachable}
                        for r in self.reaches],
            "stats": dict(self.stats),
        }

    @classmethod
    def from_json(cls, d: dict) -> SMC:
        def fm(j: dict) -> FieldMap:
            m = FieldMap(float(j["radius"]), int(j["k"]))
            m.inputs = [np.asarray(x, float) for x in j["inputs"]]
            m.outputs = [np.asarray(y, float) for y in j["outputs"]]
            return m
        reaches = [ReachField((float(r["gaze"][0]), float(r["gaze"][1])), np.asarray(r["q"], float),
                              np.asarray(r["hand"], float), np.asarray(r["table_spot"], float),
                              bool(r["reachable"])) for r in d["reaches"]]
        return cls(fm(d["eye"]), fm(d["head"]), np.asarray(d["rest"], float), reaches,
                   {k: int(v) for k, v in d.get("stats", {}).items()})


@dataclass(frozen=True)
class GazeNames:
    """What the learner babbles, by MJCF name (the spec's ``perception.gaze`` and
    ``actions.reach``, :func:`names_of`); the defaults are our simplified iCub's."""

    camera: str = "left_eye"  # the eye the gaze is computed from
    head: tuple[str, ...] = ("head_pan", "head_tilt")  # pan, tilt
    eyes: tuple[str, ...] = ("eye_pan", "eye_tilt")  # pan, tilt
    arm: tuple[str, ...] = ("shoulder_yaw", "shoulder_pitch", "elbow")
    hand: str = "hand"  # the body whose origin is the hand
    shoulder: str = "upper_arm"  # the centre of reach
    reach_along: tuple[str, ...] = ("forearm", "hand")  # the arm's length: these bodies' offsets
    arm_rest: tuple[float, ...] = (0.0, -1.3, 0.0)  # rad: lowered at the side, out of view
    rest_deg: tuple[float, float] = (0.0, -45.0)  # the head's rest gaze (pan, tilt)
    #: joint group -> joints a babble stage's ``constraints.joints`` lifts (held while absent);
    #: arm joints are held mid-range, others (the torso) at their rest
    groups: tuple[tuple[str, tuple[str, ...]], ...] = (("elbow", ("elbow",)),)
    #: saccade babbling within the joints' limits (the spec's ``gaze.babble_range: limits``)
    within_limits: bool = False
    #: arm babbling near the last babble whose hand was seen, every other babble (the spec's
    #: ``gaze.arm_babble: around_seen``; :meth:`ArmStage.step`)
    around_seen: bool = False
    #: a reach within reach is linked only where the arm also raises the hand a block's height
    #: above it (the spec's ``gaze.reach_raised``; :meth:`Learner.link_reaches`)
    reach_raised: bool = False


def names_of(spec: Any, params: dict) -> GazeNames:
    """The :class:`GazeNames` of a gaze robot's spec (:class:`pschema.body.spec.RobotSpec`)."""
    from pschema.body.spec import resolve_value

    g, body, reach = spec.perception.gaze, spec.body, spec.actions.reach
    head = tuple(g.joints[:2])
    eyes = tuple(g.eyes) if g.eyes is not None else tuple(g.joints[2:4])
    along = tuple(body.reach.along) if body.reach is not None else ()
    hand = body.effector.body or body.effector.geom
    rest = tuple(math.radians(float(resolve_value(body.rest_deg.get(n, 0.0), params))) for n in reach.joints)
    return GazeNames(camera=spec.perception.camera, head=head, eyes=eyes, arm=tuple(reach.joints),
                     hand=hand, shoulder=body.base, reach_along=along, arm_rest=rest,
                     rest_deg=(float(g.rest_deg[0]), float(g.rest_deg[1])),
                     groups=tuple((k, tuple(v)) for k, v in g.joint_groups.items()),
                     within_limits=g.babble_range == "limits", around_seen=g.arm_babble == "around_seen",
                     reach_raised=g.reach_raised)


class Learner:
    table: tuple[float, float, float, float]
    """Runs the babbling stages on the model's kinematics."""

    HEAD_REST_DEG = GazeNames.rest_deg

    def __init__(self, model: mujoco.MjModel, params: dict, seed: int, hover: float, block_half: float,
                 renderer: Renderer | None = None, stimulus: str | None = None,
                 names: GazeNames | None = None, agree: bool = False, supersample: int = 1) -> None:
        self.names = names = names or GazeNames()
        #: the rules that make rendered and state babbling agree (issue 30; the babble stages,
        #: pschema/run/babble.py): a stimulus or hand cut by the image's border is not seen
        #: (:meth:`Camera.sees_whole`, ``find_blobs(whole=True)``); a babbled hand seen within
        #: a blob's tolerance of a gaze cell's edge is not noted (:meth:`hand_cell`); each stage
        #: draws from its own stream of the seed (:meth:`stream`), so a stage that saturates a
        #: step earlier in one mode does not change what the next one babbles. Off for
        #: :func:`learn` (a body developed before the run: projections only, the same in both)
        self.agree, self.seed = agree, seed
        #: rendered: the renderer's images are ``supersample`` times the eye's size, each blob's
        #: centroid brought back to the eye's pixels (:meth:`_blob`): a blob is then within a
        #: few hundredths of a pixel of the shape's projection, not ~0.45 px, so the maps learnt
        #: from blobs and from projections differ less (issue 30); state: the same border rule
        self.supersample = int(supersample)
        self.head_rest = names.rest_deg
        self.m, self.d = model, mujoco.MjData(model)
        #: rendered babbling: stimulus and hand found as colour blobs in the left eye's image
        self.renderer, self.stimulus = renderer, stimulus
        if renderer is not None:
            if stimulus is None:
                raise ValueError("rendered babbling needs a stimulus block")
            for b in range(model.nbody):  # every block out of sight until used as the stimulus
                if model.body_jntnum[b] == 1 and model.jnt_type[model.body_jntadr[b]] == mujoco.mjtJoint.mjJNT_FREE:
                    adr = int(model.jnt_qposadr[model.body_jntadr[b]])
                    self.d.qpos[adr:adr + 3] = (0.0, 0.0, -5.0)
            self.stimulus_adr = int(model.jnt_qposadr[model.body_jntadr[model.body(stimulus).id]])
            self.stimulus_geom = int(model.body_geomadr[model.body(stimulus).id])
        self.p, self.rng = params, np.random.default_rng(seed)
        self.hover, self.block_half = hover, block_half
        w, h = params["image_size"]
        self.cam = Camera(model, names.camera, int(w), int(h))
        self.centre = np.array([w / 2 - 0.5, h / 2 - 0.5])
        j = lambda n: int(model.joint(n).qposadr[0])  # noqa: E731
        self.head_q = [j(n) for n in names.head]
        self.eye_q = [j(n) for n in names.eyes]
        self.arm_q = [j(n) for n in names.arm]
        self.arm_lo = model.jnt_range[[model.joint(n).id for n in names.arm], 0]
        self.arm_hi = model.jnt_range[[model.joint(n).id for n in names.arm], 1]
        self.hand_body = model.body(names.hand).id
        #: the hand's marker geoms (what ``rendered`` sees of the hand)
        self.hand_geoms = [g for g in range(model.ngeom) if int(model.geom_group[g]) == MARKER_GROUP
                           and int(model.geom_bodyid[g]) == self.hand_body]
        #: joints outside the arm that a lifted group moves (the torso): qpos address, range
        self.extra = {n: (j(n), model.jnt_range[model.joint(n).id].copy())
                      for _, js in names.groups for n in js if n not in names.arm}
        if renderer is not None:  # the arm lowered at the side, out of view, as at reset
            self.d.qpos[self.arm_q] = names.arm_rest
        mujoco.mj_kinematics(model, self.d)
        self.shoulder = self.d.xpos[model.body(names.shoulder).id].copy()
        self.reach_len = float(sum(np.linalg.norm(model.body(b).pos) for b in names.reach_along))

    def stream(self, *key: int) -> np.random.Generator:
        """A babble stage's random draws: its own stream of the seed (``agree``), else the
        learner's one stream (:func:`learn`)."""
        return np.random.default_rng([self.seed, *key]) if self.agree else self.rng

    # -- kinematics helpers -------------------------------------------------------------------
    def pose(self, head_deg=None, eye_deg=(0.0, 0.0), arm=None) -> None:
        self.d.qpos[self.head_q] = np.radians(self.head_rest if head_deg is None else head_deg)
        self.d.qpos[self.eye_q] = np.radians(eye_deg)
        if arm is not None:
            self.d.qpos[self.arm_q] = arm
        mujoco.mj_kinematics(self.m, self.d)
        mujoco.mj_camlight(self.m, self.d)

    def fovea_point(self) -> np.ndarray:
        o, d = self.cam.ray(self.d, self.centre)
        if d[2] < -1e-3:
            t = (self.block_half - o[2]) / d[2]
            if t < 3.0:
                return o + t * d
        return o + 1.5 * d

    def sense_point(self, x: np.ndarray) -> np.ndarray | None:
        """Where a stimulus at world point ``x`` is seen on the left retina at rest, or None.

        ``state`` projects; ``rendered`` puts the stimulus block there, renders the eye and
        finds the block by its colour blob, as perception does (§4.2.2)."""
        if self.renderer is None:
            if self.agree:  # the stimulus block seen whole, as a rendered blob must be
                bh = self.block_half
                box = shape_outline(int(mujoco.mjtGeom.mjGEOM_BOX), np.array([bh, bh, bh]),
                                    np.asarray(x, float), np.eye(3), self.d.cam_xpos[self.cam.id])
                uv = self.cam.project(self.d, box)  # projected once, for both questions
                if not self.cam.whole(uv, self._border()):
                    return None
                # where its blob is centred, not its centre's projection (issue 30)
                p = self.cam.centroid([uv])
            else:
                p = self.cam.project(self.d, x)[0]
            return p if self.cam.in_view(p) else None
        crop = None
        if self.agree:
            bh = self.block_half
            box = shape_outline(int(mujoco.mjtGeom.mjGEOM_BOX), np.array([bh, bh, bh]),
                                np.asarray(x, float), np.eye(3), self.d.cam_xpos[self.cam.id])
            cut, crop = self._frame_box([box])
            if cut:
                return None
        adr = self.stimulus_adr
        self.d.qpos[adr:adr + 3] = x
        self.d.qpos[adr + 3:adr + 7] = (1.0, 0.0, 0.0, 0.0)
        mujoco.mj_kinematics(self.m, self.d)
        colour = str(self.stimulus)
        # the stimulus alone (no table, floor or hand): the blob is the same, the render cheaper
        blobs = self._blobs(self.renderer.render_geoms(self.m, self.d, self.cam.id, [self.stimulus_geom],
                                                       box=crop), colour)
        self.d.qpos[adr:adr + 3] = (0.0, 0.0, -5.0)
        mujoco.mj_kinematics(self.m, self.d)
        return np.array(blobs[colour]) if colour in blobs else None

    def sense_hand(self, h: np.ndarray) -> np.ndarray | None:
        """Where the hand (at ``h``, arm already posed) is seen on the left retina, or None."""
        if self.renderer is None:
            if self.agree and self.hand_geoms:
                # each outline projected once, for both questions
                uvs = [self.cam.project(self.d, self.cam.outline(self.d, g)) for g in self.hand_geoms]
                if not all(self.cam.whole(uv, self._border()) for uv in uvs):
                    return None  # the hand seen whole, as a rendered blob must be
                # where its blob is centred, not its body's projection (issue 30)
                p = self.cam.centroid(uvs)
            else:
                p = self.cam.project(self.d, h)[0]
            return p if self.cam.in_view(p) else None
        crop = None
        if self.agree:
            cut, crop = self._frame_box([self.cam.outline(self.d, g) for g in self.hand_geoms])
            if cut:
                return None
        blobs = self._blobs(self.renderer.render_groups(self.d, self.cam.id, (MARKER_GROUP,), box=crop), HAND_COLOUR)
        return np.array(blobs[HAND_COLOUR]) if HAND_COLOUR in blobs else None

    #: how far (eye px) past the image's edge a projected shape must reach for its render to be
    #: known cut: a box's corners are rendered where they project; a sphere's tessellation
    #: (28 slices) is within 0.01 of its radius (~0.05 px here) inside its silhouette
    CUT_MARGIN_PX = 1.0

    def _frame_box(self, outlines: list[np.ndarray]) -> tuple[bool, tuple[int, int, int, int] | None]:
        """Rendered babbling (``agree``): ``(cut, box)``, each outline brought into the camera
        frame and projected once for both answers.

        ``cut``: a shape whose projection reaches :data:`CUT_MARGIN_PX` or more past the image's
        edge is, in the render, cut by the border ring or out of the image: its blob is not
        seen whole, so it is not rendered (the same answer, without the render: a babble misses
        the frame about half the time). The outlines are asked in turn: the first with a point
        at or behind the eye (projection says nothing: render) or reaching past the edge decides.

        ``box``: the supersampled image's pixels the shapes can cover (their projections' box
        and :data:`CUT_MARGIN_PX` more), or None (the whole image) when a point is behind the
        eye (or the shape is cut: nothing is rendered)."""
        cam, m, s = self.cam, self.CUT_MARGIN_PX, self.supersample
        uvs = []
        for o in outlines:
            rel = cam.to_frame(self.d, o)
            if (rel[:, 2] >= -1e-6).any():
                return False, None
            uv = cam.project_frame(rel)
            if (uv[:, 0].min() < -0.5 - m or uv[:, 1].min() < -0.5 - m
                    or uv[:, 0].max() > cam.width - 0.5 + m or uv[:, 1].max() > cam.height - 0.5 + m):
                return True, None
            uvs.append(uv)
        if not uvs:
            return False, None
        # the projections of every outline: the rows of one projection of them all (to_frame's
        # product row by row; a box off by an ulp would still hold every covered pixel, with
        # CUT_MARGIN_PX to spare)
        uv = uvs[0] if len(uvs) == 1 else np.concatenate(uvs)
        # eye px u -> supersampled px (u + 0.5) * s - 0.5
        lo = np.floor((uv.min(axis=0) - m + 0.5) * s - 0.5).astype(int)
        hi = np.ceil((uv.max(axis=0) + m + 0.5) * s - 0.5).astype(int)
        return False, (int(lo[0]), int(lo[1]), int(hi[0]), int(hi[1]))

    def _ring(self) -> int:
        """The border ring (pixels of the supersampled image) a whole blob must not reach."""
        return max(1, self.supersample // 2)

    def _border(self) -> float:
        """Where (eye pixels) that ring's innermost pixel centres are: a projected shape is
        whole when it stays inside them (:meth:`Camera.sees_whole`)."""
        return (self._ring() - 0.5) / self.supersample - 0.5

    def _blobs(self, image: np.ndarray, colour: str) -> dict[str, tuple[float, float]]:
        """``colour``'s blob in a (supersampled) image, in the eye's pixel coordinates."""
        s = self.supersample
        got = find_blobs(image, [colour], whole=self.agree, ring=self._ring())
        return {k: ((u + 0.5) / s - 0.5, (v + 0.5) / s - 0.5) for k, (u, v) in got.items()}

    def hand_at(self, q: np.ndarray) -> np.ndarray:
        self.d.qpos[self.arm_q] = q
        mujoco.mj_kinematics(self.m, self.d)
        return self.d.xpos[self.hand_body].copy()

    # -- stage 1 and 2: eye then head saccade maps --------------------------------------------
    def learn_saccades(self, joints: str, n: int, span: tuple[float, float]) -> FieldMap:
        """The whole stage at once: ``n`` babbles then correction on error (see SaccadeStage)."""
        st = SaccadeStage(self, joints, span)
        for _ in range(n):
            st.step()
        st.finish()
        return st.map

    # -- stage 3: arm, reach fields in gaze space ---------------------------------------------
    def gaze_of(self, eye: FieldMap, rest: np.ndarray, point: np.ndarray, seen: bool = False) -> np.ndarray | None:
        """The gaze (deg) fixating ``point``; ``seen``: the hand there, found as perception does."""
        p = self.sense_hand(point) if seen else self.cam.project(self.d, point)[0]
        if p is None or not self.cam.in_view(p) or len(eye) < eye.k:
            return None
        return rest + eye.lookup(p)

    def robust_cell(self, eye: FieldMap, rest: np.ndarray, point: np.ndarray) -> tuple[float, float] | None:
        """The gaze cell ``point`` projects to, if every point within a blob's tolerance of
        its projection is in it too (else None)."""
        q = self.cam.project(self.d, point)[0]
        if not self.cam.in_view(q) or len(eye) < eye.k:
            return None
        return self._robust_cell_at(eye, rest, q)

    def _cell_of(self, eye: FieldMap, rest: np.ndarray) -> Callable[[tuple[float, float]], tuple[float, float] | None]:
        """The lookup retina pixel -> gaze cell through ``eye`` (None outside the grid)."""
        p = self.p
        step, az, el = float(p["gaze_step_deg"]), p["gaze_az_limits_deg"], p["gaze_el_limits_deg"]
        return lambda uv: quantise(rest + eye.lookup(np.asarray(uv)), step, az, el)

    def hand_cell(self, eye: FieldMap, rest: np.ndarray, h: np.ndarray) -> tuple[float, float] | None:
        """The gaze cell the babbled hand (at ``h``, arm posed) is seen in, or None. ``agree``:
        only if every point within a blob's tolerance of where it is seen is in that cell
        (:func:`~pschema.body.camera.robust_lookup`): a rendered blob is up to that far from the
        hand's projection, so a sample on a cell's edge would be noted in different cells."""
        q = self.sense_hand(h)
        if q is None or not self.cam.in_view(q) or len(eye) < eye.k:
            return None
        if self.agree:
            return self._robust_cell_at(eye, rest, q)
        return self._cell_of(eye, rest)((float(q[0]), float(q[1])))

    def _robust_cell_at(self, eye: FieldMap, rest: np.ndarray, q: np.ndarray) -> tuple[float, float] | None:
        """``robust_lookup(self._cell_of(eye, rest), q)``: the points it asks (``q``, then
        those a blob's tolerance around it), looked up in one :meth:`FieldMap.lookup_all`
        (bit for bit ``lookup``'s); the first cell if every point is in it, else None."""
        p = self.p
        step, az, el = float(p["gaze_step_deg"]), p["gaze_az_limits_deg"], p["gaze_el_limits_deg"]
        u, v = float(q[0]), float(q[1])
        tol = BLOB_TOLERANCE_PX
        pts = [(u, v)] + [(u + tol * du, v + tol * dv) for du, dv in _AROUND[1:]]
        first, *others = (quantise(rest + g, step, az, el) for g in eye.lookup_all(pts))
        return first if all(c == first for c in others) else None

    def ik(self, q0: np.ndarray, target: np.ndarray, iters: int = 30) -> tuple[np.ndarray, float]:
        """Correction on error: Gauss-Newton on a numerically estimated local linear map."""
        q = q0.copy()
        for _ in range(iters):
            h = self.hand_at(q)
            e = target - h
            if np.linalg.norm(e) < 1e-4:
                break
            jac = np.empty((3, len(q)))
            for i in range(len(q)):
                dq = q.copy()
                dq[i] += 1e-4
                jac[:, i] = (self.hand_at(dq) - h) / 1e-4
            q = np.clip(q + np.linalg.lstsq(jac, e, rcond=None)[0], self.arm_lo, self.arm_hi)
        err = float(np.linalg.norm(target - self.hand_at(q)))
        return q, err

    def _raises(self, q: np.ndarray, target: np.ndarray) -> bool:
        """The arm, from ``q`` at ``target``, also puts the hand a block's height above it —
        where a reach carrying a block over another goes (§5.13; ``gaze.reach_raised``). The
        official iCub reaches the table nearest its body with the elbow near its 106 deg limit
        and cannot raise the hand there: the held block was pushed against the other."""
        _, err = self.ik(q, target + np.array([0.0, 0.0, 2 * self.block_half]))
        return err <= 2e-3

    def _point_within_limits(self, q: np.ndarray, o: np.ndarray, d: np.ndarray,
                             target: np.ndarray) -> tuple[np.ndarray, float]:
        """§4.2.3: a pointing reach goes "as far as the arm allows along the gaze direction".
        The arm's length (the links' offsets, :attr:`reach_len`) is how far it reaches only in
        a few directions when its joints have real limits: the official iCub's elbow does not
        straighten (15 deg), its shoulder roll stops at 0 and its shoulder axes do not meet at
        one point, so the hand gets to ~0.98 of that length only sideways and the IK to the
        point at 0.97 of it along most gaze lines ends 2-57 mm short (22 of its pointing cells
        lost). Correction on error along the line of sight instead: the farthest point on it,
        back from ``target`` in 1 cm steps, the arm places the hand at (from where the last
        attempt ended), still above the pointing height; ``(q, err)`` of the last try."""
        err = float("inf")
        t = float((target - o) @ d)
        while t > 0.0:
            t -= 0.01
            p = o + t * d
            if np.linalg.norm(p - self.shoulder) > 0.97 * self.reach_len or p[2] < self.hover + 0.02:
                continue
            q, err = self.ik(q, p)
            if err <= 2e-3:
                break
        return q, err

    def gaze_ray(self, gaze: np.ndarray, rest: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The left eye's optical axis when fixating ``gaze`` with the eyes alone."""
        self.pose(eye_deg=tuple(gaze - rest))
        o, d = self.cam.ray(self.d, self.centre)
        self.pose()
        return o, d

    def link_reaches(self, eye: FieldMap, rest: np.ndarray, seen: dict[tuple[float, float], list[np.ndarray]]) -> list[ReachField]:
        """Link each gaze cell the hand was seen in to a reach (correction on error, §4.2.3)."""
        p = self.p
        step = float(p["gaze_step_deg"])
        lo_az, hi_az = p["gaze_az_limits_deg"]
        lo_el, hi_el = p["gaze_el_limits_deg"]
        reaches = []
        x0, x1, y0, y1 = self.table
        for cell in sorted(seen):
            g = np.array(cell)
            o, d = self.gaze_ray(g, rest)
            if d[2] >= -1e-3:
                continue
            spot = o + (self.block_half - o[2]) / d[2] * d
            if not (x0 + 0.03 <= spot[0] <= x1 - 0.03 and y0 + 0.05 <= spot[1] <= y1 - 0.03):
                continue
            over = spot + np.array([0.0, 0.0, self.hover - self.block_half])
            reachable = np.linalg.norm(over - self.shoulder) <= 0.97 * self.reach_len
            if reachable:
                target = over
            else:  # §4.2.3: as far as the arm allows along the gaze direction (pointing)
                rel = o - self.shoulder
                b = rel @ d
                disc = b * b - (rel @ rel - (0.97 * self.reach_len) ** 2)
                if disc <= 0:
                    continue
                target = o + (-b + math.sqrt(disc)) * d
                if target[2] < self.hover + 0.02:
                    continue
            q0 = min(seen[cell], key=lambda q: float(np.linalg.norm(self.hand_at(q) - target)))
            if self.agree and reachable:
                # the hand where it is seen in the cell by a blob's tolerance (the nearest such
                # point over the spot): on the cell's edge, a rendered blob of the hand a
                # fraction of a pixel from its projection is seen in the next cell (issue 30)
                target = next((t for t in (target + o for o in _NUDGES)
                               if self.robust_cell(eye, rest, t) == cell), target)
            q, err = self.ik(q0, target)
            if err > 2e-3 and not reachable:
                q, err = self._point_within_limits(q, o, d, target)
            if err > 2e-3:
                continue
            if reachable and self.names.reach_raised and not self._raises(q, target):
                continue  # the hand gets there, but cannot carry a block over one there
            hand = self.hand_at(q)
            hg = self.gaze_of(eye, rest, hand)
            if hg is None or quantise(hg, step, (lo_az, hi_az), (lo_el, hi_el)) != cell:
                continue
            if self.agree and self.robust_cell(eye, rest, hand) != cell:
                continue
            reaches.append(ReachField(cell, q, hand, spot, bool(reachable)))
        return reaches

    def learn_reaches(self, eye: FieldMap, rest: np.ndarray) -> tuple[list[ReachField], int]:
        """The whole arm stage at once: babble, then link each seen gaze cell to a reach."""
        st = ArmStage(self, eye, rest)
        for _ in range(int(self.p["babble_samples"])):
            st.step()
        st.finish()
        return st.reaches, len(st.seen)


def quantise(g: np.ndarray, step: float, az: tuple[float, float], el: tuple[float, float]) -> tuple[float, float] | None:
    """The gaze-grid cell centre of ``g`` (deg), or None outside the grid (§4.2.2)."""
    out = []
    for v, (lo, hi) in zip(g, (az, el), strict=False):
        c = lo + round((float(v) - lo) / step) * step
        if c < lo - 1e-9 or c > hi + 1e-9:
            return None
        out.append(round(c, 2))
    return (out[0], out[1])


@dataclass
class MapEvent:
    """One change of a map, for the log (``/smc/map``): a field created in sensor space and
    linked to a motor value, a field's motor value corrected on error, or a reach link."""

    map: str  # eye | head | arm
    kind: str  # field | corrected | link
    sensor: tuple[float, ...]  # eye/head: retina px; arm: gaze (deg)
    motor: tuple[float, ...]  # eye/head: saccade (deg); arm: joint angles (rad)
    fields: int  # the map's size after the change


def _t(v: np.ndarray | tuple) -> tuple[float, ...]:
    return tuple(round(float(x), 4) for x in v)


class SaccadeStage:
    """Stepwise babbling of a saccade map (appendix A.3): each :meth:`step` makes one random
    movement of ``joints`` (eye, or head with the eyes still) and sees where the point it then
    fixated lies on the retina at rest; a field is made there if it is outside every field,
    linked to the movement. :meth:`finish` corrects the fields on error: saccade with the map
    to an early stimulus, measure where it lands, shift the field by the mapped residual."""

    def __init__(self, ln: Learner, joints: str, span: tuple[float, float] = (45.0, 38.0)) -> None:
        self.ln, self.joints, self.span = ln, joints, span
        #: the babble range of each joint: ``span`` about rest, within the joint's real limits
        #: (the official iCub's neck rests at its -40 deg pitch limit: its head babbles upwards only)
        rest = np.array(ln.head_rest if joints == "head" else (0.0, 0.0))
        jids = [ln.m.joint(n).id for n in (ln.names.head if joints == "head" else ln.names.eyes)]
        lim = np.degrees(ln.m.jnt_range[jids]) - rest[:, None]
        limited = ln.m.jnt_limited[jids].astype(bool)
        lo = np.where(limited, np.maximum(-np.asarray(span), lim[:, 0]), -np.asarray(span))
        hi = np.where(limited, np.minimum(np.asarray(span), lim[:, 1]), np.asarray(span))
        self._range = None if not ln.names.within_limits or np.all(lo == -np.asarray(span)) and np.all(hi == np.asarray(span)) else (lo, hi)
        self.map = FieldMap(radius=5.0)
        self.samples: list[tuple[np.ndarray, np.ndarray]] = []
        self.steps = 0
        self.rng = ln.stream(1 if joints == "eye" else 2)

    def _pose_for(self, m: np.ndarray) -> tuple[tuple, tuple]:
        rest = self.ln.head_rest
        head = tuple(np.add(rest, m)) if self.joints == "head" else rest
        eye = tuple(m) if self.joints == "eye" else (0.0, 0.0)
        return head, eye

    def step(self) -> list[MapEvent]:
        ln = self.ln
        self.steps += 1
        m = self.rng.uniform(-1, 1, 2) * np.array(self.span)
        if self._range is not None:  # a joint limit cuts the span: the same draw over the range
            lo, hi = self._range
            m = lo + (m / np.array(self.span) + 1.0) / 2.0 * (hi - lo)
        ln.pose(*self._pose_for(m))
        x = ln.fovea_point()
        ln.pose()
        p = ln.sense_point(x)
        if p is None:
            return []
        self.samples.append((p, x))
        if self.map.add(p, m):
            return [MapEvent(self.joints, "field", _t(p), _t(m), len(self.map))]
        return []

    def finish(self) -> list[MapEvent]:
        ln, fm, out = self.ln, self.map, []
        for p, x in self.samples[: self.steps // 2]:
            if len(fm) < fm.k:
                break
            m = fm.lookup(p)
            ln.pose(*self._pose_for(m))
            landed = ln.sense_point(x)
            if landed is None and ln.agree:
                continue  # not seen where the saccade landed: no error to correct
            if landed is None:
                landed = ln.cam.project(ln.d, x)[0]
            fm.correct(p, ln.centre - landed, gain=-0.8)
            i = fm.nearest(p)  # the field corrected (its input, so its distance, unchanged)
            out.append(MapEvent(self.joints, "corrected", _t(fm.inputs[i]), _t(fm.outputs[i]), len(fm)))
        ln.pose()
        return out


#: :meth:`ArmStage.step` with ``around_seen``: the spread of a babble near the last seen one,
#: per joint, as a fraction of the joint's range
AROUND_SEEN_SD = 0.1


class ArmStage:
    """Stepwise arm babbling (appendix A.3): each :meth:`step` moves the free arm joints at
    random (the elbow held straight while it is constrained) and, by hand regard, notes the gaze
    cell the hand is seen in — a field of the reach map. :meth:`finish` links every seen cell
    to the arm configuration that places the hand there (correction on error from the nearest
    babbled configuration), giving the reach fields."""

    def __init__(self, ln: Learner, eye: FieldMap, rest: np.ndarray) -> None:
        self.ln, self.eye, self.rest = ln, eye, rest
        self.seen: dict[tuple[float, float], list[np.ndarray]] = {}
        self.reaches: list[ReachField] = []
        self.last: tuple[np.ndarray, np.ndarray, tuple[float, float]] | None = None
        self.free = np.ones(len(ln.arm_q), bool)  # the arm joints babbled (ours: shoulder x2, elbow)
        #: a constrained joint is held mid-range (the elbow bent: a straight arm is singular)
        self.held = (ln.arm_lo + ln.arm_hi) / 2
        self.moving: list[str] = []  # joints outside the arm babbled too (a lifted torso)
        self.lifts = 0
        self.rng = ln.stream(3, 0)

    def constrain(self, elbow: bool) -> None:
        """Hold the elbow bent mid-range (True) or let it move (False)."""
        self.lift(None if not elbow else [g for g, _ in self.ln.names.groups if g != "elbow"])

    def lift(self, groups: list[str] | None) -> None:
        """Babble the joints of ``groups`` (None: every joint; a babble stage's
        ``constraints.joints``), holding those of the other groups: arm joints mid-range,
        others (the torso) at rest."""
        names = self.ln.names
        held = {n for g, js in names.groups if groups is not None and g not in groups for n in js}
        self.free = np.array([n not in held for n in names.arm], bool)
        self.moving = [n for n in self.ln.extra if n not in held]
        self.lifts += 1
        self.rng = self.ln.stream(3, self.lifts)  # each arm stage its own draws (``agree``)

    def step(self) -> list[MapEvent]:
        ln = self.ln
        if ln.names.around_seen and self.last is not None and self.rng.random() < 0.5:
            # babbling "relating previous action to current and new" (appendix A, ICDL paper):
            # a movement near the last one whose hand was seen, so the hand stays in view and
            # its edges, which uniform babbling of the official arm's wide joint ranges
            # reaches once in thousands of babbles, are found (the map then saturates, §2.2)
            q = np.clip(self.last[0] + self.rng.normal(0.0, AROUND_SEEN_SD, len(ln.arm_q)) * (ln.arm_hi - ln.arm_lo),
                        ln.arm_lo, ln.arm_hi)
        else:
            q = self.rng.uniform(ln.arm_lo, ln.arm_hi)
        if not self.free.all():
            q = np.where(self.free, q, self.held)
        if self.moving:
            return self._step_moving(q)
        h = ln.hand_at(q)
        if h[2] < ln.hover - 1e-3:
            return []  # the hand would be inside the table
        return self._note(q, h, ln.hand_cell(self.eye, self.rest, h))

    def _step_moving(self, q: np.ndarray) -> list[MapEvent]:
        """A babble with the torso lifted: it moves the shoulder and the eyes with it; the hand
        is seen from there, then the torso goes back to rest (reaches are linked at rest)."""
        ln = self.ln
        for n in self.moving:
            adr, (lo, hi) = ln.extra[n]
            ln.d.qpos[adr] = self.rng.uniform(lo, hi)
        try:
            h = ln.hand_at(q)
            mujoco.mj_camlight(ln.m, ln.d)
            if h[2] < ln.hover - 1e-3:
                return []
            cell = ln.hand_cell(self.eye, self.rest, h)
        finally:
            for n in self.moving:  # back to the model's rest (its posture, models.apply_posture)
                ln.d.qpos[ln.extra[n][0]] = ln.m.qpos0[ln.extra[n][0]]
            mujoco.mj_kinematics(ln.m, ln.d)
            mujoco.mj_camlight(ln.m, ln.d)
        return self._note(q, h, cell)

    def _note(self, q: np.ndarray, h: np.ndarray, cell: tuple[float, float] | None) -> list[MapEvent]:
        if cell is None:
            return []
        new = cell not in self.seen
        self.seen.setdefault(cell, []).append(q)
        self.last = (q, h, cell)  # the sample just seen (for studies of the map's growth)
        return [MapEvent("arm", "field", cell, _t(q), len(self.seen))] if new else []

    def finish(self) -> list[MapEvent]:
        self.reaches = self.ln.link_reaches(self.eye, self.rest, self.seen)
        return [MapEvent("arm", "link", r.gaze, _t(r.q), len(self.reaches)) for r in self.reaches]


_CACHE: dict[tuple, SMC] = {}


def learn(model: mujoco.MjModel, params: dict, seed: int, hover: float, block_half: float,
          table: tuple[float, float, float, float], names: GazeNames | None = None) -> SMC:
    """Babble eye -> head -> arm (constraints lifted in turn) and return the learnt maps."""
    # the model's geometry too: two scenes with the same joint names (a scene and its variant)
    geometry = hash((model.body_pos.tobytes(), model.body_quat.tobytes(), model.jnt_range.tobytes()))
    key = (repr(sorted((k, repr(v)) for k, v in params.items() if k not in ("depth", "forget_after", "objects", "start_poses", "motion_steps"))), seed, names, geometry)
    if key in _CACHE:
        return _CACHE[key]
    ln = Learner(model, params, seed, hover, block_half, names=names)
    ln.table = table
    eye = ln.learn_saccades("eye", 900, (45.0, 38.0))
    head = ln.learn_saccades("head", 300, (45.0, 38.0))
    rest = np.array(ln.head_rest)
    reaches, seen = ln.learn_reaches(eye, rest)
    smc = SMC(eye, head, rest, reaches, {"eye_fields": len(eye), "head_fields": len(head), "hand_cells": seen})
    _CACHE[key] = smc
    return smc
