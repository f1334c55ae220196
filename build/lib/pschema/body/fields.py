"""Adept visual fields: 10 px circles created where the finger is seen outside every field (§4.1.2)."""

from __future__ import annotations

import numpy as np


class VisualFields:
    """Circular visual fields with seeded random, non-contiguous integer ids (§5.3.1)."""

    def __init__(self, radius: float, seed: int, id_max: int = 999) -> None:
        self.radius = radius
        self._ids = [int(i) for i in np.random.default_rng(seed).permutation(np.arange(1, id_max + 1))]
        self.centres: list[tuple[float, float]] = []
        self.ids: list[int] = []

    def _nearest(self, uv: tuple[float, float]) -> tuple[int, float]:
        if not self.centres:
            return -1, float("inf")
        d = np.hypot(*(np.asarray(self.centres) - np.asarray(uv)).T)
        i = int(np.argmin(d))
        return i, float(d[i])

    def finger(self, uv: tuple[float, float]) -> int:
        """The field the finger (or, with ``object_fields``, a block) is seen in, creating one
        if it is outside all fields."""
        i, d = self._nearest(uv)
        if d <= self.radius:
            return self.ids[i]
        if len(self.ids) >= len(self._ids):
            raise RuntimeError("visual field ids exhausted; raise field_id_max")
        self.centres.append((float(uv[0]), float(uv[1])))
        self.ids.append(self._ids[len(self.ids)])
        return self.ids[-1]

    def lookup(self, uv: tuple[float, float]) -> int | None:
        """An object's field: nearest within radius, else nearest within 2 radii, else None."""
        i, d = self._nearest(uv)
        return self.ids[i] if d <= 2 * self.radius else None

    def centre(self, field: int) -> tuple[float, float]:
        return self.centres[self.ids.index(field)]
