"""Simple image features of a frame of another agent's act (§6.2.5; docs/OBSERVING.md).

The frame is cropped around the other agent's cyan palm (so the features do not depend on
where on the table the act happens) and described by three coarse masks of the crop: the
palm (cyan), skin (the caregiver's arm and fingers: bright, weakly saturated) and block (any
strongly saturated colour but cyan — so not *which* block it is). Each mask is averaged down
to a ``GRID x GRID`` grid: ``3 * GRID * GRID`` numbers in [0, 1].
"""

from __future__ import annotations

import cv2
import numpy as np

from pschema.body.colours import COLOURS

#: crop half-size (px) around the palm, and the grid each mask is averaged to
HALF = 12
GRID = 6
N_FEATURES = 3 * GRID * GRID
OTHER = "cyan"


def decode_png(png: bytes) -> np.ndarray:
    """RGB image from PNG bytes."""
    img = cv2.imdecode(np.frombuffer(png, np.uint8), cv2.IMREAD_COLOR)
    if img is None:
        raise ValueError("not a PNG image")
    return np.ascontiguousarray(img[:, :, ::-1])


def masks(rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(palm, skin, block) boolean masks of an RGB image."""
    hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV)
    h, s, v = hsv[:, :, 0], hsv[:, :, 1], hsv[:, :, 2]
    lo, hi = COLOURS[OTHER].hue
    cyan = (h >= lo) & (h <= hi) & (s >= 120) & (v >= 60)
    skin = (s >= 45) & (s < 120) & (v >= 120)
    block = (s >= 120) & (v >= 60) & ~cyan
    return cyan, skin, block


def features(rgb: np.ndarray) -> np.ndarray:
    """The frame's feature vector (zeros when the palm is not in view)."""
    cyan, skin, block = masks(rgb)
    ys, xs = np.nonzero(cyan)
    out = np.zeros(N_FEATURES)
    if len(xs) == 0:
        return out
    cx, cy = int(round(xs.mean())), int(round(ys.mean()))
    parts = []
    for m in (cyan, skin, block):
        pad = np.pad(m.astype(np.float32), HALF)
        crop = pad[cy: cy + 2 * HALF, cx: cx + 2 * HALF]
        parts.append(cv2.resize(crop, (GRID, GRID), interpolation=cv2.INTER_AREA).ravel())
    return np.concatenate(parts)


def png_features(png: bytes) -> np.ndarray:
    return features(decode_png(png))
