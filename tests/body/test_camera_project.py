"""``Camera.to_frame`` / ``project_frame`` (issue 28, sixth round: no ``np.atleast_2d`` call for
a 2-d array, the columns copied into one array in place of ``np.stack``) give the arrays of the
code before, bit for bit: values, dtype and shape, over random camera poses and points."""

from __future__ import annotations

import mujoco
import numpy as np

from pschema.body.camera import Camera
from pschema.body.registry import make_embodiment


class _Before(Camera):
    def to_frame(self, data, points):
        return (np.atleast_2d(points) - data.cam_xpos[self.id]) @ data.cam_xmat[self.id].reshape(3, 3)

    def project_frame(self, rel):
        depth = -rel[:, 2]
        u = self.width / 2 + self.f * rel[:, 0] / depth - 0.5
        v = self.height / 2 - self.f * rel[:, 1] / depth - 0.5
        return np.stack([u, v], axis=1)


def _same(a, b):
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def test_projections_equal_the_code_before_bit_for_bit():
    body = make_embodiment("icub", {}, "state", 0)
    m = body.model
    d = mujoco.MjData(m)
    name = body.gaze_names.camera
    new, old = Camera(m, name, 160, 120), _Before(m, name, 160, 120)
    rng = np.random.default_rng(28)
    hinges = [j for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE]
    checked = 0
    for _ in range(300):
        for j in hinges:  # a random pose of every hinge (head and eyes among them)
            d.qpos[m.jnt_qposadr[j]] = rng.uniform(-1.0, 1.0)
        mujoco.mj_kinematics(m, d)
        for n in (1, 2, 8, 64):
            pts = d.cam_xpos[new.id] + rng.normal(size=(n, 3)) * 10.0 ** rng.integers(-3, 2)
            for arg in (pts, pts.astype(np.float32), pts.tolist(), pts[0], tuple(pts[0]),
                        np.asfortranarray(pts), pts[:, :]):
                with np.errstate(all="ignore"):  # points at or behind the eye: inf, NaN
                    a, b = new.to_frame(d, arg), old.to_frame(d, arg)
                    assert _same(a, b)
                    assert _same(new.project_frame(a), old.project_frame(b))
                    assert _same(new.project(d, arg), old.project(d, arg))
                    assert _same(new.project_frame(a.astype(np.float32)),
                                 old.project_frame(b.astype(np.float32)))
                checked += 1
    # the camera frame's own degenerate cases: a point at the eye (depth 0), an empty set
    with np.errstate(all="ignore"):
        eye = d.cam_xpos[new.id][None, :].copy()
        assert _same(new.project(d, eye), old.project(d, eye))
        empty = np.zeros((0, 3))
        assert _same(new.project(d, empty), old.project(d, empty))
    assert checked == 300 * 4 * 7
