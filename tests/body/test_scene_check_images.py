"""``pschema scene check`` images show what perception works with: the visual fields, the
placement spots (reachable green, unreachable red) and their names, not a bare frame."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from pschema.body.registry import make_embodiment
from pschema.run.scenecheck import (
    FIELD_RGB,
    MIN_WIDTH,
    REACHABLE_RGB,
    UNREACHABLE_RGB,
    check_robot,
    spots_in_view,
)

pytestmark = pytest.mark.rendered


def _near(png: np.ndarray, x: int, y: int, rgb: tuple[int, int, int]) -> bool:
    patch = png[max(0, y - 1): y + 2, max(0, x - 1): x + 2].reshape(-1, 3)
    return any(tuple(int(c) for c in p) == rgb for p in patch)


def test_planar3_check_image_draws_fields_and_spots(tmp_path: Path) -> None:
    import cv2

    report = check_robot("planar3", tmp_path)
    (path,) = report.images
    png = cv2.imread(path)[:, :, ::-1]
    body = make_embodiment("planar3", {}, "state", 0, lenient=True)
    try:
        near, far = body.locations("reachable"), body.locations("unreachable")
        cam = body.camera
        k = png.shape[1] // cam.width
        assert png.shape[1] >= MIN_WIDTH and png.shape[1] == cam.width * k

        def px(uv: tuple[float, float]) -> tuple[int, int]:
            return int(round((uv[0] + 0.5) * k - 0.5)), int(round((uv[1] + 0.5) * k - 0.5))

        seen = spots_in_view(cam, body, near)
        assert len(seen) == len(near) > 0
        for _loc, uv in seen:  # each spot's marker is at its pixel, in its colour
            x, y = px(uv)
            assert tuple(int(c) for c in png[y, x]) == REACHABLE_RGB
        for _loc, uv in spots_in_view(cam, body, far):
            x, y = px(uv)
            assert tuple(int(c) for c in png[y, x]) == UNREACHABLE_RGB
        fields = body.survey_fields
        assert fields.ids
        r = fields.radius * k
        for uv in fields.centres:  # each field's circle is drawn around its centre
            cx, cy = px(uv)
            on = sum(_near(png, int(round(cx + r * math.cos(a))), int(round(cy + r * math.sin(a))),
                           FIELD_RGB) for a in np.linspace(0, 2 * math.pi, 16, endpoint=False))
            assert on >= 8, (uv, on)
    finally:
        body.close()
