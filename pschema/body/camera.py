"""Cameras: pinhole projection from simulator state, offscreen rendering and colour blobs."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

import cv2
import mujoco
import numpy as np

from pschema.body.colours import COLOURS
from pschema.errors import RenderingUnavailableError

#: Geom groups the perception cameras render: 0 table/blocks, 1 finger/hand markers. Arm links
#: (group 2) are not rendered so they never occlude a block (a documented simplification).
PERCEPTION_GROUPS = (0, 1)
#: the effector and hand markers (and the other agent's hand) are in geom group 1
MARKER_GROUP = 1
#: a free geom group, used to render one layer of blocks on its own (see :func:`layered_blobs`)
LAYER_GROUP = 5
MIN_BLOB_PX = 4
#: How far (px) a block's colour blob centroid can be from the projection of its centre: the
#: pixel grid samples a ~10 px block (measured over the Adept's 52 reachable spots: at most
#: 0.45 px). A placement spot is surveyed so that a block seen anywhere this close to its
#: projected centre is in the same visual field, so ``rendered`` and ``state`` agree there.
BLOB_TOLERANCE_PX = 0.6
_AROUND = [(0.0, 0.0)] + [(float(np.cos(a)), float(np.sin(a))) for a in np.linspace(0, 2 * np.pi, 8, endpoint=False)]


def robust_lookup(lookup: Callable[[tuple[float, float]], object], uv: Iterable[float],
                  tol: float = BLOB_TOLERANCE_PX) -> object:
    """``lookup(uv)`` if every point within ``tol`` px of ``uv`` gives the same answer, else None."""
    u, v = (float(x) for x in uv)
    first = lookup((u, v))
    for du, dv in _AROUND[1:]:  # stops at the first point that differs
        if lookup((u + tol * du, v + tol * dv)) != first:
            return None
    return first


class Camera:
    """One named MuJoCo camera of a given image size."""

    def __init__(self, model: mujoco.MjModel, name: str, width: int, height: int) -> None:
        self.model, self.id, self.name = model, model.camera(name).id, name
        self.width, self.height = width, height
        self.f = (height / 2) / np.tan(np.radians(model.cam_fovy[self.id]) / 2)

    def project(self, data: mujoco.MjData, points: np.ndarray) -> np.ndarray:
        """Pixel coordinates (u right, v down; pixel centres at integers) of world points."""
        return self.project_frame(self.to_frame(data, points))

    def to_frame(self, data: mujoco.MjData, points: np.ndarray) -> np.ndarray:
        """World points in the camera frame (x right, y up, -z forward), one row each."""
        # np.atleast_2d returns a 2-d array itself: skip its call for one (issue 28)
        pts = points if type(points) is np.ndarray and points.ndim == 2 else np.atleast_2d(points)
        return (pts - data.cam_xpos[self.id]) @ data.cam_xmat[self.id].reshape(3, 3)

    def project_frame(self, rel: np.ndarray) -> np.ndarray:
        """:meth:`project` of points given in the camera frame (:meth:`to_frame`)."""
        depth = -rel[:, 2]
        u = self.width / 2 + self.f * rel[:, 0] / depth - 0.5
        v = self.height / 2 - self.f * rel[:, 1] / depth - 0.5
        # np.stack([u, v], axis=1): the columns copied into one array of their common type,
        # without its per-call set-up (a babbling run projects ~13,000 outlines, issue 28)
        uv = np.empty((u.shape[0], 2), np.result_type(u, v))
        uv[:, 0] = u
        uv[:, 1] = v
        return uv

    def outline(self, data: mujoco.MjData, geom: int) -> np.ndarray:
        """World points whose projections' convex hull is the image of geom ``geom``."""
        return shape_outline(int(self.model.geom_type[geom]), self.model.geom_size[geom],
                             data.geom_xpos[geom], data.geom_xmat[geom].reshape(3, 3),
                             data.cam_xpos[self.id])

    def in_view(self, uv: np.ndarray) -> bool:
        return bool(0 <= uv[0] < self.width and 0 <= uv[1] < self.height)

    def sees_whole(self, data: mujoco.MjData, outline: np.ndarray, border: float = 0.0) -> bool:
        """The shape whose outline points are ``outline`` is in the image and not cut by its
        border: its projection covers no pixel centre of the border rows and columns (those
        ``border`` px in from the outer pixel centres: a supersampled image's ring), the rule
        :func:`find_blobs` (``whole``) applies to a rendered blob (pixel centres at integers)."""
        return self.whole(self.project(data, outline), border)

    def whole(self, uv: np.ndarray, border: float = 0.0) -> bool:
        """:meth:`sees_whole` of an outline's projection ``uv``."""
        b = float(border)
        return bool(uv[:, 0].min() > b and uv[:, 1].min() > b
                    and uv[:, 0].max() < self.width - 1 - b and uv[:, 1].max() < self.height - 1 - b)

    def blob_centroid(self, data: mujoco.MjData, outlines: Iterable[np.ndarray]) -> np.ndarray:
        """Where the colour blob of convex shapes (each given by its outline points) is centred:
        the area centroid of their projections' convex hulls, area-weighted (shapes apart).

        A blob's centroid is the centroid of the shape's image, not the projection of the
        shape's centre: a block seen obliquely shows a side face, a sphere off the optical axis
        projects to an ellipse centred outwards; in the iCub's 160x120 eye the two are up to
        ~0.3 px apart (median ~0.1 px, issue 30), enough to put a point in the next visual field
        or to make one babbled field where the other mode makes none."""
        return Camera.centroid(self.project(data, o) for o in outlines)

    @staticmethod
    def centroid(projections: Iterable[np.ndarray]) -> np.ndarray:
        """:meth:`blob_centroid` of the outlines' projections."""
        m00 = m10 = m01 = 0.0
        for projected in projections:
            uv = projected.astype(np.float32)
            if len(uv) < 3:
                u, v = (float(x) for x in uv.mean(axis=0))
                return np.array([u, v])  # a degenerate shape: its projected point
            m = cv2.moments(cv2.convexHull(uv.reshape(-1, 1, 2)))
            m00, m10, m01 = m00 + m["m00"], m10 + m["m10"], m01 + m["m01"]
        if m00 <= 0.0:
            raise ValueError("blob_centroid: no shape of positive area")
        return np.array([m10 / m00, m01 / m00])

    def ray(self, data: mujoco.MjData, uv: Iterable[float]) -> tuple[np.ndarray, np.ndarray]:
        """Origin and unit direction (world) of the ray through pixel ``uv``."""
        u, v = uv
        x = (u + 0.5 - self.width / 2) / self.f
        y = -(v + 0.5 - self.height / 2) / self.f
        rot = data.cam_xmat[self.id].reshape(3, 3)
        d = rot @ np.array([x, y, -1.0])
        return data.cam_xpos[self.id].copy(), d / np.linalg.norm(d)


_BOX_SIGNS = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
_CIRCLE = np.linspace(0.0, 2 * np.pi, 64, endpoint=False)


def cross3(a: Any, b: Any) -> np.ndarray:
    """``np.cross`` of two 3-vectors, bit for bit (the same products and differences in
    float64, ``a1*b2 - a2*b1`` ...), without its per-call array set-up: a rendered run asks
    it twice per sphere outline, thousands of times (issue 28)."""
    a0, a1, a2 = float(a[0]), float(a[1]), float(a[2])
    b0, b1, b2 = float(b[0]), float(b[1]), float(b[2])
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def shape_outline(kind: int, size: np.ndarray, pos: np.ndarray, rot: np.ndarray, eye: np.ndarray) -> np.ndarray:
    """Points on a box's corners or a sphere's silhouette (tangent) circle seen from ``eye``."""
    if kind == int(mujoco.mjtGeom.mjGEOM_BOX):
        return pos + (_BOX_SIGNS * size[:3]) @ rot.T
    if kind == int(mujoco.mjtGeom.mjGEOM_SPHERE):
        r = float(size[0])
        to_eye = eye - pos
        d = float(np.linalg.norm(to_eye))
        if d <= r:
            return np.atleast_2d(pos)
        u = to_eye / d
        a = cross3(u, (0.0, 0.0, 1.0) if abs(u[2]) < 0.9 else (1.0, 0.0, 0.0))
        a /= np.linalg.norm(a)
        b = cross3(u, a)
        rho = r * np.sqrt(1.0 - (r / d) ** 2)
        centre = pos + u * (r * r / d)
        return centre + rho * (np.outer(np.cos(_CIRCLE), a) + np.outer(np.sin(_CIRCLE), b))
    return np.atleast_2d(pos)


class Renderer:
    """Offscreen renderer for perception cameras (shadows and multisampling off in the MJCF)."""

    def __init__(self, model: mujoco.MjModel, width: int, height: int) -> None:
        self._args = (model, width, height)
        try:
            self._r = mujoco.Renderer(model, height=height, width=width)
        except Exception as exc:  # noqa: BLE001 - GL failures surface as many types
            raise RenderingUnavailableError(
                f"headless OpenGL rendering is unavailable ({exc}); install Mesa EGL "
                "(apt-get install libegl1 libgl1-mesa-dri) or OSMesa (libosmesa6) and set "
                "MUJOCO_GL=egl|osmesa, or use 'perception: state', which needs no GL"
            ) from None
        self._opt = mujoco.MjvOption()
        self._opt.geomgroup[:] = 0
        for g in PERCEPTION_GROUPS:
            self._opt.geomgroup[g] = 1

    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]:
        # a GL context cannot be pickled: a checkpointed body (pschema.run.checkpoint) gets a
        # new renderer of the same model (shared in the pickle) and size when it is loaded
        return (Renderer, self._args)

    def render(self, data: mujoco.MjData, camera: int) -> np.ndarray:
        self._r.update_scene(data, camera=camera, scene_option=self._opt)
        return self._r.render()

    def render_groups(self, data: mujoco.MjData, camera: int, groups: Iterable[int],
                      box: tuple[int, int, int, int] | None = None) -> np.ndarray:
        """The camera's image of the geoms in ``groups`` alone (``box``: :meth:`render_in`)."""
        opt = mujoco.MjvOption()
        opt.geomgroup[:] = 0
        for g in groups:
            opt.geomgroup[g] = 1
        self._r.update_scene(data, camera=camera, scene_option=opt)
        return self._r.render() if box is None else self.render_in(box)

    def render_geoms(self, model: mujoco.MjModel, data: mujoco.MjData, camera: int, geoms: Iterable[int],
                     box: tuple[int, int, int, int] | None = None) -> np.ndarray:
        """The camera's image of ``geoms`` alone (moved to a free group for the render)."""
        gs = list(geoms)
        was = model.geom_group[gs].copy()
        model.geom_group[gs] = LAYER_GROUP
        try:
            return self.render_groups(data, camera, (LAYER_GROUP,), box=box)
        finally:
            model.geom_group[gs] = was

    def render_in(self, box: tuple[int, int, int, int]) -> np.ndarray:
        """The scene last updated, rendered whole but only the pixels of ``box`` (u0, v0, u1,
        v1, inclusive, image rows top-down) read back, the rest of the image black: the
        same image wherever nothing is drawn outside ``box``, without reading a 640x480
        frame back from the rasteriser for a shape of a few hundred pixels (issue 30)."""
        r = self._r
        u0, v0, u1, v1 = box
        w, h = self._args[1], self._args[2]
        u0, v0, u1, v1 = max(0, u0), max(0, v0), min(w - 1, u1), min(h - 1, v1)
        out = np.zeros((h, w, 3), np.uint8)
        if u1 < u0 or v1 < v0:
            return out
        ctx = r._gl_context  # noqa: SLF001 - mujoco.Renderer keeps its contexts private
        if ctx is not None:
            ctx.make_current()
        con = r._mjr_context  # noqa: SLF001
        mujoco.mjr_render(r._rect, r._scene, con)  # noqa: SLF001
        sub = np.empty((v1 - v0 + 1, u1 - u0 + 1, 3), np.uint8)
        # GL rows count from the bottom
        mujoco.mjr_readPixels(sub, None, mujoco.MjrRect(u0, h - 1 - v1, u1 - u0 + 1, v1 - v0 + 1), con)
        out[v0:v1 + 1, u0:u1 + 1] = sub[::-1]
        return out

    def close(self) -> None:
        self._r.close()


def _image_box(cam: Camera, data: mujoco.MjData, geom: int) -> np.ndarray | None:
    """The pixel bounding box (u0, v0, u1, v1) of a geom's image, or None if out of view."""
    uv = cam.project(data, cam.outline(data, geom))
    box = np.array([uv[:, 0].min(), uv[:, 1].min(), uv[:, 0].max(), uv[:, 1].max()])
    if box[2] < 0 or box[3] < 0 or box[0] >= cam.width or box[1] >= cam.height:
        return None
    return box


def _apart(a: np.ndarray, b: np.ndarray) -> bool:
    return bool(a[0] > b[2] + 1 or b[0] > a[2] + 1 or a[1] > b[3] + 1 or b[1] > a[3] + 1)


def layered_blobs(renderer: Renderer, cam: Camera, data: mujoco.MjData, blocks: dict[str, int],
                  markers: Iterable[str]) -> dict[str, tuple[float, float]]:
    """Colour blobs of the blocks (colour -> geom id) and of the ``markers`` colours, each shape
    seen whole, as ``state`` perception projects them.

    One render finds them all while nothing hides anything; but a finger touching a block hides
    the top of the block from the camera (its blob moves ~0.6 px, enough to put it in the
    neighbouring visual field, Adept), a held block hides the hand above it and the block it is
    held over (iCub), the other agent's hand hides the block it touches (Exp. 13). So when two
    shapes' images overlap, the markers (geom group 1) are rendered on their own and the blocks
    in layers of blocks whose images do not overlap, on a background of nothing: a blob is then
    the image of its own shape only, as the state path's projection is (issue 30, docs/BODY.md).
    """
    markers = list(markers)
    model = cam.model
    boxes: list[tuple[str, np.ndarray]] = []
    for name, g in blocks.items():
        box = _image_box(cam, data, g)
        if box is not None:
            boxes.append((name, box))
    marker_boxes = [b for g in np.flatnonzero(model.geom_group == MARKER_GROUP)
                    if (b := _image_box(cam, data, int(g))) is not None] if markers else []
    every = [b for _, b in boxes] + marker_boxes
    if all(_apart(every[i], every[j]) for i in range(len(every)) for j in range(i + 1, len(every))):
        # one render of the shapes alone: the table and floor are never a blob, and without
        # them the (software) rasteriser shades a few hundred pixels, not the whole image
        shapes = [blocks[n] for n, _ in boxes] + [int(g) for g in np.flatnonzero(model.geom_group == MARKER_GROUP)]
        return find_blobs(renderer.render_geoms(model, data, cam.id, shapes), [*blocks, *markers])
    out: dict[str, tuple[float, float]] = {}
    if markers:
        out.update(find_blobs(renderer.render_groups(data, cam.id, (MARKER_GROUP,)), markers))
    layers: list[list[tuple[str, np.ndarray]]] = []
    for name, box in boxes:
        for layer in layers:
            if all(_apart(box, b) for _, b in layer):
                layer.append((name, box))
                break
        else:
            layers.append([(name, box)])
    for layer in layers:
        names = [n for n, _ in layer]
        img = renderer.render_geoms(model, data, cam.id, [blocks[n] for n in names])
        out.update(find_blobs(img, names))
    return out


def find_blobs(image: np.ndarray, colours: Iterable[str], whole: bool = False,
               ring: int = 1) -> dict[str, tuple[float, float]]:
    """Centroid (u, v) of every pixel of each named colour (one object per colour, §4.1).

    ``whole``: a colour whose pixels reach the image's border is not seen — the frame cuts the
    shape, so its centroid is not the shape's (:meth:`Camera.sees_whole` is the same rule for
    projected shapes; the iCub's babbling, issue 30); ``ring``: the border's width in pixels."""
    # only the box around the pixels bright enough to be a blob (HSV value = max channel >= 60,
    # as ``sat_ok`` requires) is looked at: the perception images hold the shapes on a black
    # background, so this is a few hundred pixels of a 640x480 babbling frame, not all of them;
    # the moments are taken back to the whole image's exactly (integer sums)
    height, width = image.shape[:2]
    c0, c1, c2 = cv2.split(image)
    bright = cv2.findNonZero(cv2.inRange(cv2.max(cv2.max(c0, c1), c2), 60, 255))
    if bright is None:
        return {}
    x0, y0, w, h = cv2.boundingRect(bright)
    hsv = cv2.cvtColor(np.ascontiguousarray(image[y0:y0 + h, x0:x0 + w]), cv2.COLOR_RGB2HSV)
    sat_ok = cv2.inRange(hsv, (0, 120, 60), (180, 255, 255))
    out: dict[str, tuple[float, float]] = {}
    for name in colours:
        lo, hi = COLOURS[name].hue
        if lo <= hi:
            mask = cv2.inRange(hsv[:, :, 0], lo, hi)
        else:
            mask = cv2.bitwise_or(cv2.inRange(hsv[:, :, 0], lo, 180), cv2.inRange(hsv[:, :, 0], 0, hi))
        mask = cv2.bitwise_and(mask, sat_ok)
        if whole and (mask[:max(0, ring - y0)].any() or mask[max(0, height - ring - y0):].any()
                      or mask[:, :max(0, ring - x0)].any() or mask[:, max(0, width - ring - x0):].any()):
            continue
        m = cv2.moments(mask, binaryImage=True)
        n = m["m00"]
        if n >= MIN_BLOB_PX:
            out[name] = ((m["m10"] + x0 * n) / n, (m["m01"] + y0 * n) / n)
    return out
