"""Colour names, render colours and HSV thresholds for blob detection (§4.1: objects by colour)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Colour:
    """A named colour: its render RGBA and its OpenCV hue band (0-180)."""

    name: str
    rgba: tuple[float, float, float, float]
    hue: tuple[int, int]  # inclusive OpenCV hue band; lo > hi wraps through 0 (red)


COLOURS: dict[str, Colour] = {
    c.name: c
    for c in (
        Colour("red", (0.95, 0.05, 0.05, 1.0), (172, 6)),
        Colour("orange", (1.0, 0.45, 0.0, 1.0), (10, 19)),
        Colour("yellow", (0.95, 0.9, 0.05, 1.0), (24, 36)),
        Colour("green", (0.05, 0.85, 0.1, 1.0), (50, 72)),
        Colour("cyan", (0.05, 0.85, 0.9, 1.0), (84, 96)),
        Colour("blue", (0.05, 0.15, 0.95, 1.0), (110, 126)),
        Colour("purple", (0.5, 0.05, 0.9, 1.0), (132, 142)),
        Colour("magenta", (0.9, 0.1, 0.9, 1.0), (146, 156)),
    )
}
