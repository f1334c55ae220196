"""Log topics and their JSON Schemas (docs/ARCHITECTURE.md §7, docs/LOG_FORMAT.md).

The pschema topics take their schemas from the pydantic models in :mod:`pschema.messages`
(one definition for run, log and replay). The optional Foxglove topics (``/camera/<name>``,
``/scene``) use hand-written JSON Schemas of the well-known ``foxglove.*`` types so Foxglove's
Image and 3D panels recognise them by schema name.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import cache
from typing import Any, Literal

from pydantic import BaseModel

from pschema.messages import ON_DEMAND_TOPICS, TOPICS

#: Name of the metadata record every pschema log carries (replay refuses files without it).
RUN_METADATA = "pschema.run"
#: Name of the metadata record written by :meth:`Recorder.close` (absent after a hard crash).
STATUS_METADATA = "pschema.status"
#: Attachment holding the resolved curriculum YAML (``pschema replay --verify`` re-runs it).
CONFIG_ATTACHMENT = "config.resolved.yaml"
#: Version of this log layout; bump when topics or fields change incompatibly.
LOG_FORMAT_VERSION = "1"
#: Log time of simulated time 0: 2000-01-01T00:00:00Z, fixed so equal seeds give equal logs.
FIXED_EPOCH = 946_684_800 * 1_000_000_000

SCHEMA_ENCODING = "jsonschema"
MESSAGE_ENCODING = "json"
CAMERA_PREFIX = "/camera/"
SCENE_TOPIC = "/scene"
IMAGE_SCHEMA_NAME = "foxglove.CompressedImage"
SCENE_SCHEMA_NAME = "foxglove.SceneUpdate"


def schema_name(model: type[BaseModel]) -> str:
    """The MCAP schema name of a pschema message model, e.g. ``pschema.ActionMsg``."""
    return f"pschema.{model.__name__}"


@cache
def model_schema_bytes(model: type[BaseModel]) -> bytes:
    """The JSON Schema of ``model`` as compact, key-sorted bytes (deterministic)."""
    schema = model.model_json_schema(by_alias=True)
    return json.dumps(schema, sort_keys=True, separators=(",", ":")).encode()


def topic_model(topic: str) -> type[BaseModel] | None:
    """The pydantic model of a pschema topic, or None for Foxglove and unknown topics."""
    return TOPICS.get(topic) or ON_DEMAND_TOPICS.get(topic)


# -- Foxglove well-known schemas ----------------------------------------------------------------

_TIME = {
    "type": "object",
    "title": "time",
    "properties": {"sec": {"type": "integer", "minimum": 0}, "nsec": {"type": "integer"}},
}
_DURATION = {
    "type": "object",
    "title": "duration",
    "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}},
}
_VEC3 = {
    "type": "object",
    "title": "foxglove.Vector3",
    "properties": {k: {"type": "number"} for k in ("x", "y", "z")},
}
_QUAT = {
    "type": "object",
    "title": "foxglove.Quaternion",
    "properties": {k: {"type": "number"} for k in ("x", "y", "z", "w")},
}
_POSE = {
    "type": "object",
    "title": "foxglove.Pose",
    "properties": {"position": _VEC3, "orientation": _QUAT},
}
_COLOR = {
    "type": "object",
    "title": "foxglove.Color",
    "properties": {k: {"type": "number", "minimum": 0, "maximum": 1} for k in "rgba"},
}


def _primitive(title: str) -> dict[str, Any]:
    return {
        "type": "object",
        "title": title,
        "properties": {"pose": _POSE, "size": _VEC3, "color": _COLOR},
    }


COMPRESSED_IMAGE_SCHEMA: dict[str, Any] = {
    "title": IMAGE_SCHEMA_NAME,
    "description": "A compressed image",
    "$comment": "Generated to match foxglove-sdk schemas/jsonschema/CompressedImage.json",
    "type": "object",
    "properties": {
        "timestamp": _TIME,
        "frame_id": {"type": "string"},
        "data": {"type": "string", "contentEncoding": "base64"},
        "format": {"type": "string"},
    },
}

SCENE_UPDATE_SCHEMA: dict[str, Any] = {
    "title": SCENE_SCHEMA_NAME,
    "description": "An update to the entities displayed in a 3D scene",
    "$comment": "Generated to match foxglove-sdk schemas/jsonschema/SceneUpdate.json (subset)",
    "type": "object",
    "properties": {
        "deletions": {
            "type": "array",
            "items": {
                "type": "object",
                "title": "foxglove.SceneEntityDeletion",
                "properties": {
                    "timestamp": _TIME,
                    "type": {"type": "integer"},
                    "id": {"type": "string"},
                },
            },
        },
        "entities": {
            "type": "array",
            "items": {
                "type": "object",
                "title": "foxglove.SceneEntity",
                "properties": {
                    "timestamp": _TIME,
                    "frame_id": {"type": "string"},
                    "id": {"type": "string"},
                    "lifetime": _DURATION,
                    "frame_locked": {"type": "boolean"},
                    "metadata": {
                        "type": "array",
                        "items": {
                            "type": "object",
                            "title": "foxglove.KeyValuePair",
                            "properties": {
                                "key": {"type": "string"},
                                "value": {"type": "string"},
                            },
                        },
                    },
                    "arrows": {"type": "array", "items": {"type": "object"}},
                    "cubes": {"type": "array", "items": _primitive("foxglove.CubePrimitive")},
                    "spheres": {"type": "array", "items": _primitive("foxglove.SpherePrimitive")},
                    "cylinders": {"type": "array", "items": {"type": "object"}},
                    "lines": {"type": "array", "items": {"type": "object"}},
                    "triangles": {"type": "array", "items": {"type": "object"}},
                    "texts": {"type": "array", "items": {"type": "object"}},
                    "models": {"type": "array", "items": {"type": "object"}},
                },
            },
        },
    },
}


def foxglove_schema_bytes(schema: dict[str, Any]) -> bytes:
    return json.dumps(schema, sort_keys=True, separators=(",", ":")).encode()


@dataclass(frozen=True)
class SceneBody:
    """One body drawn on ``/scene``: a block (cube) or the end effector (sphere).

    Positions and sizes are in metres in the ``world`` frame; ``size`` is the edge length of a
    cube or the diameter of a sphere along each axis; ``color`` is RGBA in [0, 1].
    """

    id: str
    shape: Literal["cube", "sphere"]
    position: tuple[float, float, float]
    size: tuple[float, float, float]
    color: tuple[float, float, float, float] = (0.6, 0.6, 0.6, 1.0)
    orientation: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)  # x, y, z, w


def foxglove_time(log_time_ns: int) -> dict[str, int]:
    sec, nsec = divmod(log_time_ns, 1_000_000_000)
    return {"sec": sec, "nsec": nsec}


def scene_update(bodies: list[SceneBody] | tuple[SceneBody, ...], log_time_ns: int) -> dict:
    """A ``foxglove.SceneUpdate`` dict with one entity per body."""
    ts = foxglove_time(log_time_ns)
    entities = []
    for b in bodies:
        prim = {
            "pose": {
                "position": dict(zip("xyz", b.position, strict=True)),
                "orientation": dict(zip("xyzw", b.orientation, strict=True)),
            },
            "size": dict(zip("xyz", b.size, strict=True)),
            "color": dict(zip("rgba", b.color, strict=True)),
        }
        entities.append(
            {
                "timestamp": ts,
                "frame_id": "world",
                "id": b.id,
                "lifetime": {"sec": 0, "nsec": 0},
                "frame_locked": False,
                "metadata": [],
                "arrows": [],
                "cubes": [prim] if b.shape == "cube" else [],
                "spheres": [prim] if b.shape == "sphere" else [],
                "cylinders": [],
                "lines": [],
                "triangles": [],
                "texts": [],
                "models": [],
            }
        )
    return {"deletions": [], "entities": entities}
