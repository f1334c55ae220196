"""``camera.cross3`` is ``np.cross`` of 3-vectors bit for bit (issue 28: the sphere outline
asks it thousands of times a rendered run), and the outline built with it is unchanged."""

from __future__ import annotations

import mujoco
import numpy as np

from pschema.body import camera


def test_cross3_equals_np_cross_bit_for_bit():
    rng = np.random.default_rng(28)
    vecs = [rng.normal(size=3) * 10.0 ** rng.integers(-8, 8) for _ in range(3000)]
    vecs += [np.array(v, float) for v in ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [-0.0, 0.0, -0.0],
                                            [1e308, -1e308, 1e-308], [np.nan, 1.0, np.inf])]
    for i, a in enumerate(vecs):
        b = vecs[(7 * i + 3) % len(vecs)]
        for other in (b, [0.0, 0.0, 1.0], (1.0, 0.0, 0.0)):
            with np.errstate(all="ignore"):
                want = np.cross(a, other)
                got = camera.cross3(a, other)
            assert got.dtype == want.dtype and got.shape == want.shape
            assert got.tobytes() == want.tobytes(), (a, other)


def _outline_with_np_cross(size, pos, eye):
    # shape_outline's sphere branch as it was written with np.cross
    r = float(size[0])
    to_eye = eye - pos
    d = float(np.linalg.norm(to_eye))
    u = to_eye / d
    a = np.cross(u, [0.0, 0.0, 1.0] if abs(u[2]) < 0.9 else [1.0, 0.0, 0.0])
    a /= np.linalg.norm(a)
    b = np.cross(u, a)
    rho = r * np.sqrt(1.0 - (r / d) ** 2)
    centre = pos + u * (r * r / d)
    return centre + rho * (np.outer(np.cos(camera._CIRCLE), a) + np.outer(np.sin(camera._CIRCLE), b))


def test_sphere_outline_is_unchanged():
    rng = np.random.default_rng(7)
    sphere = int(mujoco.mjtGeom.mjGEOM_SPHERE)
    for _ in range(500):
        size = np.array([rng.uniform(0.01, 0.1), 0.0, 0.0])
        pos, eye = rng.normal(size=3), rng.normal(size=3) * 2
        if abs((eye - pos)[2]) > 0.95 * np.linalg.norm(eye - pos):  # both branches met
            eye[0] += 0.01
        if np.linalg.norm(eye - pos) <= size[0]:
            continue
        got = camera.shape_outline(sphere, size, pos, np.eye(3), eye)
        assert got.tobytes() == _outline_with_np_cross(size, pos, eye).tobytes()
    # the other branch: the eye straight above
    got = camera.shape_outline(sphere, np.array([0.05, 0, 0]), np.zeros(3), np.eye(3),
                               np.array([0.0, 0.0, 1.0]))
    want = _outline_with_np_cross(np.array([0.05, 0, 0]), np.zeros(3), np.array([0.0, 0.0, 1.0]))
    assert got.tobytes() == want.tobytes()
