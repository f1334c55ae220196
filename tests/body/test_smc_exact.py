"""The babbling's numerical shortcuts (issue 28, fifth round) give the answers of the code they
replace bit for bit: the field map's memoised affine fits and distances, the state babbling's
one projection per outline, and ``Learner._frame_box`` (the old ``_cut_for_sure`` and ``_crop``
in one projection)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from pschema.body import smc
from pschema.body.camera import _AROUND, BLOB_TOLERANCE_PX, Renderer
from pschema.body.registry import make_embodiment
from pschema.body.scene import BLOCK_HALF
from pschema.body.smc import FieldMap


class _Direct(FieldMap):
    """The reference: ``_local``, ``lookup`` and ``correct`` as written before the memo (a norm
    and a least-squares fit per lookup, ``np.append``), over lists stacked anew each time."""

    def _arrays(self) -> tuple[np.ndarray, np.ndarray]:
        return np.asarray(self.inputs), np.asarray(self.outputs)

    def _direct(self, x):
        xs, ys = self._arrays()
        idx = np.argsort(np.linalg.norm(xs - x, axis=1))[: self.k]
        a = np.hstack([xs[idx], np.ones((len(idx), 1))])
        coef, *_ = np.linalg.lstsq(a, ys[idx], rcond=None)
        return coef, idx

    def add(self, x, y):
        if self.inputs and np.linalg.norm(self._arrays()[0] - x, axis=1).min() <= self.radius:
            return False
        self.inputs.append(np.asarray(x, float))
        self.outputs.append(np.asarray(y, float))
        return True

    def lookup(self, x):
        coef, _ = self._direct(np.asarray(x, float))
        return np.append(x, 1.0) @ coef

    def correct(self, x, residual_in, gain=0.8):
        coef, idx = self._direct(np.asarray(x, float))
        i = int(idx[0])
        self.outputs[i] = self.outputs[i] + gain * (residual_in @ coef[:-1])


def test_distances_equal_np_linalg_norm_bit_for_bit():
    rng = np.random.default_rng(28)
    for n in (1, 2, 3, 7, 50, 300):
        for dim in (1, 2, 3, 4):
            xs = rng.normal(size=(n, dim)) * 10.0 ** rng.integers(-6, 6, size=(n, 1))
            x = rng.normal(size=dim) * 10.0 ** rng.integers(-3, 3)
            assert smc.distances(xs, x).tobytes() == np.linalg.norm(xs - x, axis=1).tobytes()
    odd = np.array([[np.nan, 1.0], [np.inf, 0.0], [1e308, 1e308], [-0.0, 0.0], [1e-320, 0.0]])
    with np.errstate(all="ignore"):
        assert smc.distances(odd, np.zeros(2)).tobytes() == np.linalg.norm(odd, axis=1).tobytes()
    ints = np.array([[1, 2], [3, 4]])
    assert smc.distances(ints, np.array([0, 0])).tobytes() == np.linalg.norm(ints, axis=1).tobytes()


@pytest.mark.parametrize("k", [4, 6])
def test_memoised_fits_equal_a_fit_per_lookup_through_adds_and_corrections(k):
    rng = np.random.default_rng(k)
    fast, ref = FieldMap(4.0, k=k), _Direct(4.0, k=k)
    looked = hits = 0
    for step in range(600):
        x, y = rng.uniform(-60, 60, 2), rng.uniform(-40, 40, 2)
        assert fast.add(x, y) == ref.add(x, y)
        if len(ref) < ref.k:
            continue
        centre = rng.uniform(-60, 60, 2)
        before = len(fast._fits)
        # a blob's tolerance around a point, as robust_lookup asks: mostly the same fields
        for du, dv in _AROUND:
            q = centre + BLOB_TOLERANCE_PX * np.array([du, dv])
            for arg in (q, (float(q[0]), float(q[1])), q.astype(np.float32)):
                got, want = fast.lookup(arg), ref.lookup(arg)
                assert got.dtype == want.dtype and got.tobytes() == want.tobytes(), (step, arg)
                looked += 1
        hits += 27 - (len(fast._fits) - before)
        if step % 5 == 0:
            r = rng.uniform(-3, 3, 2)
            fast.correct(centre, r, gain=-0.8)
            ref.correct(centre, r, gain=-0.8)
            assert all(a.tobytes() == b.tobytes() for a, b in zip(fast.outputs, ref.outputs, strict=True))
    assert looked > 10000 and hits > looked / 2  # the memo was used, and through every change
    assert all(a.tobytes() == b.tobytes() for a, b in zip(fast.outputs, ref.outputs, strict=True))
    # lists replaced wholesale (as SMC.from_json does), then a field's output changed in place
    fast.inputs, fast.outputs = list(ref.inputs[:30]), list(ref.outputs[:30])
    ref.inputs, ref.outputs = list(ref.inputs[:30]), list(ref.outputs[:30])
    q = np.array([1.0, -2.0])
    assert fast.lookup(q).tobytes() == ref.lookup(q).tobytes()
    fast.outputs.append(np.zeros(2))
    ref.outputs.append(np.zeros(2))
    fast.inputs.append(np.array([1.5, -2.5]))
    ref.inputs.append(np.array([1.5, -2.5]))
    assert fast.lookup(q).tobytes() == ref.lookup(q).tobytes()


def test_a_fit_shared_by_lookups_cannot_be_changed_through_one():
    fm = FieldMap(0.1, k=3)
    for x in ([0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]):
        fm.add(np.array(x), np.array(x) * 2)
    coef, _ = fm._local(np.array([0.2, 0.2]))
    with pytest.raises(ValueError):
        coef[0, 0] = 5.0


@pytest.fixture(scope="module")
def icub():
    return make_embodiment("icub", {}, "state", 0)


def _learner(body, renderer=None):
    ln = smc.Learner(body.model, body.params, 0, body.hover, BLOCK_HALF, renderer=renderer,
                     stimulus="red" if renderer is not None else None, names=body.gaze_names,
                     agree=True, supersample=4)
    ln.table = body.table
    ln.pose()
    return ln


def _old_cut_for_sure(ln, outlines):
    cam, m = ln.cam, ln.CUT_MARGIN_PX
    for o in outlines:
        rel = (np.atleast_2d(o) - ln.d.cam_xpos[cam.id]) @ ln.d.cam_xmat[cam.id].reshape(3, 3)
        if (rel[:, 2] >= -1e-6).any():
            return False
        uv = cam.project(ln.d, o)
        if (uv[:, 0].min() < -0.5 - m or uv[:, 1].min() < -0.5 - m
                or uv[:, 0].max() > cam.width - 0.5 + m or uv[:, 1].max() > cam.height - 0.5 + m):
            return True
    return False


def _old_crop(ln, outlines):
    cam, s = ln.cam, ln.supersample
    pts = np.concatenate([np.atleast_2d(o) for o in outlines])
    rel = (pts - ln.d.cam_xpos[cam.id]) @ ln.d.cam_xmat[cam.id].reshape(3, 3)
    if (rel[:, 2] >= -1e-6).any():
        return None
    uv = cam.project(ln.d, pts)
    m = ln.CUT_MARGIN_PX
    lo = np.floor((uv.min(axis=0) - m + 0.5) * s - 0.5).astype(int)
    hi = np.ceil((uv.max(axis=0) + m + 0.5) * s - 0.5).astype(int)
    return int(lo[0]), int(lo[1]), int(hi[0]), int(hi[1])


def _box(ln, x):
    bh = ln.block_half
    return smc.shape_outline(int(mujoco.mjtGeom.mjGEOM_BOX), np.array([bh, bh, bh]), np.asarray(x, float),
                             np.eye(3), ln.d.cam_xpos[ln.cam.id])


def test_frame_box_answers_as_cut_for_sure_then_crop(icub):
    ln = _learner(icub)
    rng = np.random.default_rng(5)
    kinds = {"cut": 0, "behind": 0, "box": 0}
    for i in range(1500):
        ln.pose()
        # stimuli around and beyond the view (some behind the eye), and the babbled hand
        x = ln.d.cam_xpos[ln.cam.id] + rng.normal(size=3) * (0.4 if i % 3 else 0.05)
        x[0] += 0.25 * (i % 2)
        q = rng.uniform(ln.arm_lo, ln.arm_hi)
        ln.hand_at(q)
        hand = [ln.cam.outline(ln.d, g) for g in ln.hand_geoms]
        for outlines in ([_box(ln, x)], hand, [_box(ln, x), *hand], [*hand, _box(ln, x)]):
            cut, box = ln._frame_box(outlines)
            assert cut == _old_cut_for_sure(ln, outlines)
            if not cut:
                assert box == _old_crop(ln, outlines)
                kinds["box" if box is not None else "behind"] += 1
            else:
                kinds["cut"] += 1
    assert min(kinds.values()) >= 50, kinds


def _old_sense_point(ln, x):
    # the state branch of sense_point as written before (issue 30's agree rules)
    p = ln.cam.project(ln.d, x)[0]
    box = _box(ln, x)
    if not ln.cam.sees_whole(ln.d, box, ln._border()):
        return None
    p = ln.cam.blob_centroid(ln.d, [box])
    return p if ln.cam.in_view(p) else None


def _old_sense_hand(ln, h):
    p = ln.cam.project(ln.d, h)[0]
    outlines = [ln.cam.outline(ln.d, g) for g in ln.hand_geoms]
    if not all(ln.cam.sees_whole(ln.d, o, ln._border()) for o in outlines):
        return None
    p = ln.cam.blob_centroid(ln.d, outlines)
    return p if ln.cam.in_view(p) else None


def test_state_babbling_sees_as_before_with_one_projection_per_outline(icub):
    ln = _learner(icub)
    rng = np.random.default_rng(9)
    seen = unseen = 0
    for _ in range(800):
        ln.pose()
        x = ln.fovea_point() + np.append(rng.normal(size=2) * 0.25, 0.0)
        a, b = ln.sense_point(x), _old_sense_point(ln, x)
        assert (a is None) == (b is None) and (a is None or a.tobytes() == b.tobytes())
        h = ln.hand_at(rng.uniform(ln.arm_lo, ln.arm_hi))
        a, b = ln.sense_hand(h), _old_sense_hand(ln, h)
        assert (a is None) == (b is None) and (a is None or a.tobytes() == b.tobytes())
        seen += a is not None
        unseen += a is None
    assert seen >= 30 and unseen >= 30


def test_rendered_babbling_asks_frame_box_once_per_babble(icub):
    ln = _learner(icub, renderer=Renderer(icub.model, 640, 480))
    calls = []
    frame_box = ln._frame_box
    ln._frame_box = lambda outlines: calls.append(len(outlines)) or frame_box(outlines)  # type: ignore[method-assign]
    ln.sense_point(ln.fovea_point())
    ln.sense_hand(ln.hand_at((ln.arm_lo + ln.arm_hi) / 2))
    assert calls == [1, len(ln.hand_geoms)]


def test_lookup_all_equals_a_lookup_per_point_bit_for_bit_with_ties():
    rng = np.random.default_rng(11)
    for k, grid in ((6, False), (6, True), (4, True)):
        fm, ref = FieldMap(0.5, k=k), _Direct(0.5, k=k)
        for _ in range(400):
            # on a grid: many fields equidistant from a query point (ties in argsort)
            x = rng.integers(-20, 20, 2).astype(float) if grid else rng.uniform(-80, 80, 2)
            y = rng.normal(size=2) * 30
            assert fm.add(x, y) == ref.add(x, y)
        for _ in range(300):
            c = rng.integers(-20, 20, 2).astype(float) + (0.5 if grid else rng.uniform(-1, 1, 2))
            pts = [(float(c[0]), float(c[1]))] + [(float(c[0]) + 0.6 * du, float(c[1]) + 0.6 * dv)
                                                  for du, dv in _AROUND[1:]]
            got = fm.lookup_all(pts)
            want = [ref.lookup(p) for p in pts]  # the fit per lookup, np.append
            assert all(a.tobytes() == b.tobytes() for a, b in zip(got, want, strict=True))


def test_robust_cell_equals_robust_lookup_through_the_cell_lookup(icub):
    from pschema.body.camera import robust_lookup

    ln = _learner(icub)
    eye = ln.learn_saccades("eye", 400, (45.0, 38.0))
    rest = np.array(ln.head_rest)
    rng = np.random.default_rng(2)
    cells = nones = 0
    for _ in range(1500):
        q = rng.uniform((0, 0), (ln.cam.width, ln.cam.height))
        got = ln._robust_cell_at(eye, rest, q)
        assert got == robust_lookup(ln._cell_of(eye, rest), q)
        cells += got is not None
        nones += got is None
    assert cells >= 100 and nones >= 50, (cells, nones)


@pytest.mark.parametrize("grid", [False, True])
def test_correction_reuses_the_querys_distances_and_finds_the_same_field(grid):
    """SaccadeStage.finish's sequence — lookup p, correct p, the field corrected — against the
    code before (a norm and an argsort per lookup and correction, then ``np.argmin`` of the
    distances again), interleaved with adds (a new field must be seen by the next query of the
    same point) and on a grid (fields equidistant from a query: ties)."""
    rng = np.random.default_rng(6 + grid)
    fast, ref = FieldMap(0.5, k=6), _Direct(0.5, k=6)
    reused = moved = 0
    for step in range(1500):
        x = rng.integers(-15, 15, 2).astype(float) if grid else rng.uniform(-60, 60, 2)
        y = rng.normal(size=2) * 20
        assert fast.add(x, y) == ref.add(x, y)
        if len(ref) < ref.k:
            continue
        p = (rng.integers(-15, 15, 2) + (0.5 if step % 2 else 0.0)) if grid else rng.uniform(-60, 60, 2)
        p = np.asarray(p, float)
        assert fast.lookup(p).tobytes() == ref.lookup(p).tobytes()
        r = rng.uniform(-3, 3, 2)
        fast.correct(p, r, gain=-0.8)
        ref.correct(p, r, gain=-0.8)
        hit = fast._last is not None and fast._last[2] == p.tobytes()
        reused += hit
        want = int(np.argmin(np.linalg.norm(ref._arrays()[0] - p, axis=1)))
        assert fast.nearest(p) == want, step
        assert all(a.tobytes() == b.tobytes() for a, b in zip(fast.outputs, ref.outputs, strict=True))
        # a new field nearer p than any: the next query of p must see it (the memo is stale)
        q = p + 0.01
        fast.inputs.append(q.copy())
        fast.outputs.append(np.zeros(2))
        ref.inputs.append(q.copy())
        ref.outputs.append(np.zeros(2))
        got = fast.nearest(p)
        assert got == int(np.argmin(np.linalg.norm(ref._arrays()[0] - p, axis=1)))
        moved += got == len(fast) - 1
        fast.inputs.pop(), fast.outputs.pop(), ref.inputs.pop(), ref.outputs.pop()
        assert fast.nearest(p) == want
        if step % 3 == 0:  # through add (the stacked copy grows: a new array)
            z = p + 0.3
            assert fast.add(z, np.ones(2)) == ref.add(z, np.ones(2))
            w = int(np.argmin(np.linalg.norm(ref._arrays()[0] - p, axis=1)))
            assert fast.nearest(p) == w
            assert fast.lookup(p).tobytes() == ref.lookup(p).tobytes()
    assert reused > 500 and moved > 500  # the memo was used, and seen stale
