"""The scene registry: ``make_embodiment("adept", params, "rendered", seed)`` (Gymnasium-style).

A scene is a folder ``<name>/scene.xml`` + ``robot.yaml`` found by name under the scene
directories (``$PSCHEMA_SCENES``, ``--scenes DIR``, then the shipped ``scenes/``) or given as a
path in ``robot.scene``; no registry edit is needed to add one (docs/ROBOTS.md). The spec's
``hook`` (``module:Class``) names a robot implemented in code; without one the robot is the
generic :class:`pschema.body.generic.SpecEmbodiment` (visual fields) or, with
``perception.gaze``, :class:`pschema.body.gaze.GazeEmbodiment` (gaze reaches), driven by its spec.
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from typing import Any

from pschema import library
from pschema.body.params import resolve
from pschema.body.protocol import Embodiment
from pschema.body.spec import KnownScenes, RobotSpec, find_scene, spec_of
from pschema.errors import PschemaError, RenderingUnavailableError, UnknownNameError

GENERIC = "pschema.body.generic:SpecEmbodiment"
#: a robot that perceives in gaze coordinates and reaches to them (``perception.gaze``)
GAZE = "pschema.body.gaze:GazeEmbodiment"


class _Scenes(KnownScenes, Mapping[str, tuple[str, dict[str, Any]]]):
    """scene name -> ("module:factory", default parameters), read from the scene folders."""

    def __getitem__(self, scene: str) -> tuple[str, dict[str, Any]]:
        try:
            spec = spec_of(scene)
        except UnknownNameError:
            raise KeyError(scene) from None
        return (factory_of(spec), spec.defaults())


#: The scenes found now (a live view of the scene folders).
SCENES: Mapping[str, tuple[str, dict[str, Any]]] = _Scenes()


def make_embodiment(scene: str, params: dict[str, Any] | None = None, perception: str = "rendered", seed: int = 0, *, lenient: bool = False) -> Embodiment:
    """Build a scene's embodiment with validated parameters (``lenient``: a spec robot lists
    its problems in ``.problems`` instead of raising the first, for ``pschema scene check``)."""
    if scene not in SCENES:
        raise UnknownNameError("scene", scene, library.scenes())
    spec: RobotSpec = spec_of(scene)
    resolved = resolve(scene, spec.defaults(), params)
    module, factory = factory_of(spec).split(":")
    try:
        cls = getattr(importlib.import_module(module), factory)
    except RuntimeError as exc:  # mujoco refuses a bad MUJOCO_GL at import time
        raise RenderingUnavailableError(
            f"{exc}; set MUJOCO_GL=egl (Mesa EGL: apt-get install libegl1 libgl1-mesa-dri) or "
            "osmesa (libosmesa6), or use 'perception: state', which needs no GL"
        ) from None
    where = find_scene(scene)
    if spec.hook is None:
        if lenient:
            cls = type(cls.__name__, (cls,), {"lenient": True})
        return cls(spec, where, resolved, perception, seed)  # type: ignore[no-any-return]
    if where.xml.resolve() != _shipped_xml(cls.name):
        # a hook robot in a user's folder (a variant of the shipped scene.xml)
        cls = type(cls.__name__, (cls,), {"scene_xml": where.xml})
    return cls(resolved, perception, seed)  # type: ignore[no-any-return]


def factory_of(spec: RobotSpec) -> str:
    """The class that builds ``spec``'s robot: its hook, else the generic one for its perception."""
    if spec.hook is not None:
        return spec.hook
    return GAZE if spec.perception is not None and spec.perception.gaze is not None else GENERIC


def _shipped_xml(name: str) -> Any:
    try:
        return library.scene_file(name).resolve()
    except PschemaError:
        return None
