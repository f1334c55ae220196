"""A field map's stacked arrays (issue 28) follow every change: the same lookups and
corrections as stacking the lists anew each time."""

from __future__ import annotations

import numpy as np

from pschema.body.smc import FieldMap


class _Restacking(FieldMap):
    """The reference: np.asarray of the lists at every use (the code before the cache)."""

    def _arrays(self) -> tuple[np.ndarray, np.ndarray]:
        return np.asarray(self.inputs), np.asarray(self.outputs)


def test_stacked_field_map_equals_restacking_through_adds_and_corrections() -> None:
    rng = np.random.default_rng(7)
    fast, ref = FieldMap(0.05, k=4), _Restacking(0.05, k=4)
    looked = 0
    for step in range(400):
        x, y = rng.uniform(-1, 1, 2), rng.uniform(-2, 2, 3)
        assert fast.add(x, y) == ref.add(x, y)
        if len(ref) >= ref.k:
            q = rng.uniform(-1, 1, 2)
            assert np.array_equal(fast.lookup(q), ref.lookup(q))
            looked += 1
            if step % 3 == 0:
                r = rng.uniform(-0.1, 0.1, 2)
                fast.correct(q, r)
                ref.correct(q, r)
    assert looked > 100
    assert all(np.array_equal(a, b) for a, b in zip(fast.outputs, ref.outputs, strict=True))
    # lists replaced wholesale (as from_json does) are restacked
    fast.inputs, fast.outputs = list(ref.inputs[:10]), list(ref.outputs[:10])
    ref.inputs, ref.outputs = list(ref.inputs[:10]), list(ref.outputs[:10])
    q = np.array([0.1, -0.2])
    assert np.array_equal(fast.lookup(q), ref.lookup(q))
