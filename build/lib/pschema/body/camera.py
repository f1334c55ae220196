"""Cameras: pinhole projection from simulator state, offscreen rendering and colour blobs."""

from __future__ import annotations

from collections.abc import Iterable

import cv2
import mujoco
import numpy as np

from pschema.body.colours import COLOURS
from pschema.errors import RenderingUnavailableError

#: Geom groups the perception cameras render: 0 table/blocks, 1 finger/hand markers. Arm links
#: (group 2) are not rendered so they never occlude a block (a documented simplification).
PERCEPTION_GROUPS = (0, 1)
MIN_BLOB_PX = 4


class Camera:
    """One named MuJoCo camera of a given image size."""

    def __init__(self, model: mujoco.MjModel, name: str, width: int, height: int) -> None:
        self.model, self.id, self.name = model, model.camera(name).id, name
        self.width, self.height = width, height
        self.f = (height / 2) / np.tan(np.radians(model.cam_fovy[self.id]) / 2)

    def project(self, data: mujoco.MjData, points: np.ndarray) -> np.ndarray:
        """Pixel coordinates (u right, v down; pixel centres at integers) of world points."""
        pos = data.cam_xpos[self.id]
        rot = data.cam_xmat[self.id].reshape(3, 3)
        rel = (np.atleast_2d(points) - pos) @ rot  # camera frame: x right, y up, -z forward
        depth = -rel[:, 2]
        u = self.width / 2 + self.f * rel[:, 0] / depth - 0.5
        v = self.height / 2 - self.f * rel[:, 1] / depth - 0.5
        return np.stack([u, v], axis=1)

    def in_view(self, uv: np.ndarray) -> bool:
        return bool(0 <= uv[0] < self.width and 0 <= uv[1] < self.height)

    def ray(self, data: mujoco.MjData, uv: Iterable[float]) -> tuple[np.ndarray, np.ndarray]:
        """Origin and unit direction (world) of the ray through pixel ``uv``."""
        u, v = uv
        x = (u + 0.5 - self.width / 2) / self.f
        y = -(v + 0.5 - self.height / 2) / self.f
        rot = data.cam_xmat[self.id].reshape(3, 3)
        d = rot @ np.array([x, y, -1.0])
        return data.cam_xpos[self.id].copy(), d / np.linalg.norm(d)


class Renderer:
    """Offscreen renderer for perception cameras (shadows and multisampling off in the MJCF)."""

    def __init__(self, model: mujoco.MjModel, width: int, height: int) -> None:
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

    def render(self, data: mujoco.MjData, camera: int) -> np.ndarray:
        self._r.update_scene(data, camera=camera, scene_option=self._opt)
        return self._r.render()

    def close(self) -> None:
        self._r.close()


def find_blobs(image: np.ndarray, colours: Iterable[str]) -> dict[str, tuple[float, float]]:
    """Centroid (u, v) of every pixel of each named colour (one object per colour, §4.1)."""
    hsv = cv2.cvtColor(image, cv2.COLOR_RGB2HSV)
    sat_ok = cv2.inRange(hsv, (0, 120, 60), (180, 255, 255))
    out: dict[str, tuple[float, float]] = {}
    for name in colours:
        lo, hi = COLOURS[name].hue
        if lo <= hi:
            mask = cv2.inRange(hsv[:, :, 0], lo, hi)
        else:
            mask = cv2.bitwise_or(cv2.inRange(hsv[:, :, 0], lo, 180), cv2.inRange(hsv[:, :, 0], 0, hi))
        mask = cv2.bitwise_and(mask, sat_ok)
        m = cv2.moments(mask, binaryImage=True)
        if m["m00"] >= MIN_BLOB_PX:
            out[name] = (m["m10"] / m["m00"], m["m01"] / m["m00"])
    return out
