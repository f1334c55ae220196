"""The shipped Foxglove layout: every panel is placed and configured, and every message path
it shows names a topic a run logs and a field that topic's schema has."""

from __future__ import annotations

import json
from typing import Any

import pytest

from pschema.live.server import LAYOUT
from pschema.log.topics import CAMERA_PREFIX, SCENE_TOPIC
from pschema.messages import TOPICS

LOGGED = {t: m.model_json_schema(by_alias=True) for t, m in TOPICS.items()}


def _panels(node: Any) -> list[str]:
    if isinstance(node, str):
        return [node]
    return _panels(node["first"]) + _panels(node["second"])


def _has_path(schema: dict[str, Any], fields: list[str], defs: dict[str, Any]) -> bool:
    node = schema
    for f in fields:
        while True:  # follow $ref / anyOf (Optional) to the object that holds the field
            if "$ref" in node:
                node = defs[node["$ref"].split("/")[-1]]
            elif "anyOf" in node:
                node = next((a for a in node["anyOf"] if a.get("type") != "null"), {})
            else:
                break
        props = node.get("properties") or {}
        if f not in props:
            return False
        node = props[f]
    return True


def _check_path(path: str) -> None:
    topic, *fields = path.split(".")
    assert topic in LOGGED, f"{path}: {topic} is not a logged topic"
    schema = LOGGED[topic]
    assert _has_path(schema, fields, schema.get("$defs", {})), f"{path}: no such field"


@pytest.fixture(scope="module")
def layout() -> dict[str, Any]:
    return json.loads(LAYOUT.read_text())


def test_every_panel_is_placed_and_configured(layout: dict[str, Any]) -> None:
    placed = _panels(layout["layout"])
    assert sorted(placed) == sorted(layout["configById"])
    kinds = {p.split("!")[0] for p in placed}
    assert {"3D", "Image", "Plot", "Table", "RawMessages"} <= kinds


def test_every_message_path_is_a_logged_field(layout: dict[str, Any]) -> None:
    cfg = layout["configById"]
    paths = [p["value"] for c in cfg.values() for p in c.get("paths", [])]
    paths += [c["topicPath"] for c in cfg.values() if "topicPath" in c]
    assert "/agent/excitation.selected.excitation" in paths
    assert "/agent/excitation.words" in paths
    for path in paths:
        _check_path(path)
    with pytest.raises(AssertionError):
        _check_path("/agent/excitation.selected.excitement")  # the check itself bites


def test_images_and_scene_show_the_recorded_image_topics(layout: dict[str, Any]) -> None:
    cfg = layout["configById"]
    images = [c["imageMode"]["imageTopic"] for k, c in cfg.items() if k.startswith("Image!")]
    assert images == [CAMERA_PREFIX + "left_eye", CAMERA_PREFIX + "right_eye"]
    scene = next(c for k, c in cfg.items() if k.startswith("3D!"))
    assert list(scene["topics"]) == [SCENE_TOPIC]
