"""The scene registry: ``make_embodiment("adept", params, "rendered", seed)`` (Gymnasium-style)."""

from __future__ import annotations

import importlib
from typing import Any

from pschema.body.params import ADEPT_DEFAULTS, ICUB_DEFAULTS, resolve
from pschema.body.protocol import Embodiment
from pschema.errors import RenderingUnavailableError, UnknownNameError

#: scene id -> ("module:factory", default parameters). Modules import MuJoCo lazily.
SCENES: dict[str, tuple[str, dict[str, Any]]] = {
    "adept": ("pschema.body.adept:Adept", ADEPT_DEFAULTS),
    "icub": ("pschema.body.icub:ICub", ICUB_DEFAULTS),
}


def make_embodiment(scene: str, params: dict[str, Any] | None = None, perception: str = "rendered", seed: int = 0) -> Embodiment:
    """Build a scene's embodiment with validated parameters."""
    if scene not in SCENES:
        raise UnknownNameError("scene", scene, SCENES)
    entry, defaults = SCENES[scene]
    resolved = resolve(scene, defaults, params)
    module, factory = entry.split(":")
    try:
        cls = getattr(importlib.import_module(module), factory)
    except RuntimeError as exc:  # mujoco refuses a bad MUJOCO_GL at import time
        raise RenderingUnavailableError(
            f"{exc}; set MUJOCO_GL=egl (Mesa EGL: apt-get install libegl1 libgl1-mesa-dri) or "
            "osmesa (libosmesa6), or use 'perception: state', which needs no GL"
        ) from None
    return cls(resolved, perception, seed)  # type: ignore[no-any-return]
