"""Embodiments: the Adept arm and the iCub humanoid in MuJoCo (thesis chapter 4).

Importing this package never imports MuJoCo or OpenCV; :func:`pschema.body.registry.make_embodiment`
does, lazily. Headless rendering defaults to EGL (set ``MUJOCO_GL=osmesa`` to override).
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])
