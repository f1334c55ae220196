"""``Physics.objects_moving`` (one numpy call, issue 28) answers what the loop over the blocks
answered, on every kind of velocity, NaN included."""

from __future__ import annotations

import numpy as np

from pschema.body.registry import make_embodiment


def _loop(ph, tol=2e-3) -> bool:  # the loop it replaces
    return any(float(np.abs(ph.data.qvel[ph.vadr[o]: ph.vadr[o] + 6]).max()) > tol
               for o in ph.objects)


def test_objects_moving_equals_the_loop_over_blocks():
    body = make_embodiment("icub", {}, "state", 0)
    ph = body.physics
    assert len(ph.objects) >= 2
    rng = np.random.default_rng(28)
    seen = set()
    for i in range(3000):
        ph.data.qvel[:] = rng.normal(size=ph.data.qvel.shape) * 10.0 ** rng.integers(-6, 0)
        if i % 7 == 0:
            o = ph.objects[int(rng.integers(len(ph.objects)))]
            ph.data.qvel[ph.vadr[o] + int(rng.integers(6))] = np.nan
        if i % 11 == 0:
            ph.data.qvel[:] = 0.0
        for tol in (2e-3, 1e-4, 0.5):
            want = _loop(ph, tol)
            assert ph.objects_moving(tol) is want
            seen.add(want)
    assert seen == {True, False}
    ph.objects = ph.objects[:1]  # fewer blocks: the index follows
    ph.data.qvel[:] = 0.0
    ph.data.qvel[ph.vadr[ph.objects[0]]] = 1.0
    assert ph.objects_moving() is _loop(ph) is True
