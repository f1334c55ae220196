"""The iCub's babble stages follow the same rules in rendered and state perception (issue 30):
a shape cut by the image border is not seen in either mode, a babbled hand on a gaze cell's
edge (within a blob's tolerance) is not noted, each stage draws from its own stream, and a reach
puts the hand inside its cell by a blob's tolerance. So both modes develop the same reach map.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from pschema.body import smc
from pschema.body.camera import BLOB_TOLERANCE_PX, Camera, Renderer, find_blobs, shape_outline
from pschema.body.registry import make_embodiment
from pschema.body.scene import BLOCK_HALF

pytestmark = pytest.mark.rendered


@pytest.fixture(scope="module")
def icub():
    return make_embodiment("icub", {}, "state", 0)


def _learner(body, seed=0, rendered=False, agree=True, renderer=None):
    r = (renderer or Renderer(body.model, 160, 120)) if rendered else None
    ln = smc.Learner(body.model, body.params, seed, body.hover, BLOCK_HALF, renderer=r,
                     stimulus="red" if rendered else None, names=body.gaze_names, agree=agree)
    ln.table = body.table
    ln.pose()  # the head at its rest gaze
    return ln


def _at_bottom_edge(ln, v):
    """A table point (block height) seen at row ``v`` of the image's centre column."""
    ln.pose()
    o, d = ln.cam.ray(ln.d, (79.5, v))
    return o + (BLOCK_HALF - o[2]) / d[2] * d


def test_a_blob_reaching_the_image_border_is_not_seen_whole():
    img = np.zeros((120, 160, 3), np.uint8)
    img[110:120, 50:60] = (255, 0, 0)  # a red block cut by the bottom border
    assert "red" in find_blobs(img, ["red"])
    assert "red" not in find_blobs(img, ["red"], whole=True)
    img[110:120] = 0
    img[100:110, 50:60] = (255, 0, 0)  # inside the frame
    assert find_blobs(img, ["red"], whole=True) == find_blobs(img, ["red"])


def test_a_stimulus_cut_by_the_border_is_unseen_in_both_modes_and_whole_is_seen_in_both(icub):
    state, rendered = _learner(icub), _learner(icub, rendered=True)
    old = _learner(icub, rendered=True, agree=False)
    cut = _at_bottom_edge(state, 117.0)  # its centre 3 px from the border: ~5 px of it cut off
    # before: the rendered blob of the cut block was seen, its centroid pulled ~1 px inwards
    p_old = old.sense_point(cut)
    assert p_old is not None
    assert np.linalg.norm(p_old - state.cam.project(state.d, cut)[0]) > BLOB_TOLERANCE_PX
    assert state.sense_point(cut) is None
    assert rendered.sense_point(cut) is None
    inside = _at_bottom_edge(state, 100.0)
    a, b = state.sense_point(inside), rendered.sense_point(inside)
    assert a is not None and b is not None
    assert np.linalg.norm(a - b) < BLOB_TOLERANCE_PX


def test_sees_whole_is_the_rendered_border_rule_for_a_block_sweeping_across_the_border(icub):
    ln = _learner(icub, rendered=True)
    cam: Camera = ln.cam
    agree = 0
    for v in np.linspace(100.0, 125.0, 26):
        x = _at_bottom_edge(ln, float(v))
        box = shape_outline(int(mujoco.mjtGeom.mjGEOM_BOX), np.full(3, BLOCK_HALF), x, np.eye(3),
                            ln.d.cam_xpos[cam.id])
        low = float(cam.project(ln.d, box)[:, 1].max())
        if abs(low - (cam.height - 1)) < 1.0:
            continue  # within a pixel of the border row: pixel sampling decides
        assert cam.sees_whole(ln.d, box) == (ln.sense_point(x) is not None), v
        agree += 1
    assert agree >= 20


def test_a_babbled_hand_on_a_cell_edge_is_not_noted(icub):
    ln = _learner(icub)
    eye = smc.SaccadeStage(ln, "eye")
    for _ in range(600):
        eye.step()
    rest = np.array(ln.head_rest)
    step, el = float(ln.p["gaze_step_deg"]), ln.p["gaze_el_limits_deg"]
    # walk down the centre column of the image until the gaze crosses a cell's edge
    edge = None
    prev = None
    for v in np.linspace(60.0, 100.0, 801):
        g = rest + eye.map.lookup(np.array([79.5, v]))
        c = smc.quantise(g, step, ln.p["gaze_az_limits_deg"], el)
        if prev is not None and c != prev and c is not None:
            edge = v
            break
        prev = c
    assert edge is not None
    cell = lambda uv: smc.quantise(rest + eye.map.lookup(np.asarray(uv)), step,  # noqa: E731
                                   ln.p["gaze_az_limits_deg"], el)
    near = np.array([79.5, edge - 0.2])  # 0.2 px from the edge: a blob may be either side
    far = np.array([79.5, edge - 3.0])
    # the hand seen there (sense_hand: where the hand's blob / projection is)
    ln.sense_hand = lambda h: h  # type: ignore[assignment,method-assign]
    assert cell(near) is not None and ln.hand_cell(eye.map, rest, near) is None
    assert ln.hand_cell(eye.map, rest, far) == cell(far)
    old = _learner(icub, agree=False)
    old.sense_hand = lambda h: h  # type: ignore[assignment,method-assign]
    assert old.hand_cell(eye.map, rest, near) == cell(near)  # before: noted in either cell


def test_a_stage_draws_the_same_whatever_the_length_of_the_one_before(icub):
    got = []
    for n in (300, 301):
        ln = _learner(icub, seed=4)
        eye = smc.SaccadeStage(ln, "eye")
        for _ in range(n):
            eye.step()
        arm = smc.ArmStage(ln, eye.map, np.array(ln.head_rest))
        got.append(arm.rng.uniform(size=5))
    assert np.array_equal(got[0], got[1])
    old = []
    for n in (300, 301):
        ln = _learner(icub, seed=4, agree=False)
        eye = smc.SaccadeStage(ln, "eye")
        for _ in range(n):
            eye.step()
        old.append(smc.ArmStage(ln, eye.map, np.array(ln.head_rest)).rng.uniform(size=5))
    assert not np.array_equal(old[0], old[1])  # before: one stream for every stage


def _babble(ln, eye_steps=1200, arm_steps=(700, 700)):
    eye = smc.SaccadeStage(ln, "eye")
    for _ in range(eye_steps):
        eye.step()
    eye.finish()
    arm = smc.ArmStage(ln, eye.map, np.array(ln.head_rest))
    arm.constrain(elbow=True)
    for _ in range(arm_steps[0]):
        arm.step()
    arm.lift(None)
    for _ in range(arm_steps[1]):
        arm.step()
    arm.finish()
    return ln, eye, arm


def test_rendered_and_state_babbling_develop_the_same_reach_map(icub):
    (sl, se, sa), (rl, re, ra) = _babble(_learner(icub, seed=0)), _babble(_learner(icub, seed=0, rendered=True))
    assert sorted(sa.seen) == sorted(ra.seen)
    assert [r.gaze for r in sa.reaches] == [r.gaze for r in ra.reaches]
    assert len(sa.reaches) > 30
    for ln, eye, arm in ((sl, se, sa), (rl, re, ra)):
        for r in arm.reaches:  # the hand inside its cell by a blob's tolerance
            if r.reachable:
                assert ln.robust_cell(eye.map, np.array(ln.head_rest), r.hand) == r.gaze


def _blobs_whole_image(image, colours, whole=False, ring=1):
    """find_blobs as it was: every pixel of the image converted and masked."""
    import cv2

    from pschema.body.colours import COLOURS

    hsv = cv2.cvtColor(image, cv2.COLOR_RGB2HSV)
    sat_ok = cv2.inRange(hsv, (0, 120, 60), (180, 255, 255))
    out = {}
    for name in colours:
        lo, hi = COLOURS[name].hue
        if lo <= hi:
            mask = cv2.inRange(hsv[:, :, 0], lo, hi)
        else:
            mask = cv2.bitwise_or(cv2.inRange(hsv[:, :, 0], lo, 180), cv2.inRange(hsv[:, :, 0], 0, hi))
        mask = cv2.bitwise_and(mask, sat_ok)
        if whole and (mask[:ring].any() or mask[-ring:].any() or mask[:, :ring].any() or mask[:, -ring:].any()):
            continue
        m = cv2.moments(mask, binaryImage=True)
        if m["m00"] >= 4:
            out[name] = (m["m10"] / m["m00"], m["m01"] / m["m00"])
    return out


def test_find_blobs_looking_only_around_bright_pixels_gives_exactly_the_whole_image_answer():
    from pschema.body.colours import COLOURS

    rng = np.random.default_rng(0)
    colours = list(COLOURS)
    for _ in range(400):
        img = np.zeros((120, 160, 3), np.uint8)
        for _ in range(int(rng.integers(0, 4))):
            x, y = int(rng.integers(-5, 160)), int(rng.integers(-5, 120))
            w, h = (int(v) for v in rng.integers(1, 15, 2))
            img[max(0, y):y + h, max(0, x):x + w] = rng.integers(0, 256, 3)
        if rng.random() < 0.2:
            img = rng.integers(0, 256, img.shape).astype(np.uint8)
        for whole, ring in ((False, 1), (True, 1), (True, 2)):
            assert find_blobs(img, colours, whole=whole, ring=ring) == _blobs_whole_image(img, colours, whole, ring)


def test_a_continuous_place_on_a_gaze_cells_edge_is_not_used(icub):
    # a block put there is seen in either cell (its blob a fraction of a pixel from its
    # projected centre): state labelled it in one cell, rendered saw it in the next
    ys = np.arange(0.15, 0.6, 0.0005)
    found = 0
    for x, a, b in ((x, a, b) for x in (-0.2, 0.2) for a, b in zip(ys, ys[1:], strict=False)):
        ca = icub._gaze_of_point(np.array([x, a, BLOCK_HALF]))
        cb = icub._gaze_of_point(np.array([x, b, BLOCK_HALF]))
        if ca is None or cb is None or ca == cb:
            continue
        if icub.location_at(x, a - 0.01) is None or icub.location_at(x, b + 0.01) is None:
            continue  # a cell without a reach of its kind: not a place anyway
        assert icub.location_at(x, float(a)) is None and icub.location_at(x, float(b)) is None
        found += 1
    assert found >= 2


#: how far (eye px) a blob's centroid in a 4x supersampled image can be from the centroid of
#: the shape's image: a quarter-pixel grid sampling a ~10 px shape (40 supersampled px across)
#: puts it within a few hundredths of a pixel; a sixth of the blob tolerance
CENTROID_PX = BLOB_TOLERANCE_PX / 6


def _table_points(ln, n=40, seed=1):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        o, d = ln.cam.ray(ln.d, (float(rng.uniform(10, 150)), float(rng.uniform(10, 110))))
        yield o + (BLOCK_HALF - o[2]) / d[2] * d


def test_state_babbling_sees_the_stimulus_where_its_rendered_blob_is_centred(icub):
    # a block seen obliquely shows a side face: its blob's centroid is not the projection of
    # its centre (0.1-0.3 px off in the iCub's eye), so a field made from the projection is made
    # elsewhere, or not at all, by the rendered babbling (seed 14's eye maps, issue 30)
    state = _learner(icub)
    rendered = _learner(icub, rendered=True, renderer=Renderer(icub.model, 640, 480))
    rendered.supersample = 4
    projection_off = 0
    for x in _table_points(state):
        a, b = state.sense_point(x), rendered.sense_point(x)
        if a is None or b is None:
            continue
        assert np.abs(a - b).max() < CENTROID_PX, x
        projection_off += np.abs(state.cam.project(state.d, x)[0] - b).max() > CENTROID_PX
    assert projection_off >= 5  # before: state saw the projection of the block's centre


def test_state_babbling_sees_the_hand_where_its_rendered_blob_is_centred(icub):
    state = _learner(icub)
    rendered = _learner(icub, rendered=True, renderer=Renderer(icub.model, 640, 480))
    rendered.supersample = 4
    rng = np.random.default_rng(2)
    seen = projection_off = 0
    for _ in range(200):
        q = rng.uniform(state.arm_lo, state.arm_hi)
        hs, hr = state.hand_at(q), rendered.hand_at(q)
        a, b = state.sense_hand(hs), rendered.sense_hand(hr)
        if a is None or b is None:
            continue
        seen += 1
        assert np.abs(a - b).max() < CENTROID_PX, q
        projection_off += np.abs(state.cam.project(state.d, hs)[0] - b).max() > CENTROID_PX
    assert seen >= 20 and projection_off >= 3  # before: the hand body's projection


def test_blob_centroid_is_the_centroid_of_a_rendered_shapes_pixels():
    # a projected square: the area centroid of the hull is the centroid of its pixels
    cam = type("C", (), {})()
    cam.project = lambda data, pts: np.asarray(pts, float)[:, :2]  # noqa: E731
    square = np.array([[10.0, 20.0, 0], [30.0, 20.0, 0], [30.0, 30.0, 0], [10.0, 30.0, 0], [20.0, 25.0, 0]])
    tri = np.array([[0.0, 0.0, 0], [6.0, 0.0, 0], [0.0, 6.0, 0]])
    c = Camera.blob_centroid(cam, None, [square])  # type: ignore[arg-type]
    assert np.allclose(c, (20.0, 25.0))
    both = Camera.blob_centroid(cam, None, [square, tri])  # type: ignore[arg-type]
    assert np.allclose(both, ((200 * 20 + 18 * 2) / 218, (200 * 25 + 18 * 2) / 218))


def test_rendered_babbling_renders_only_what_can_change_its_answer_and_answers_the_same(icub):
    # a shape projected a pixel past the frame is not rendered (known cut), and only its box
    # is read back from the supersampled frame: every answer as with the whole frame rendered
    fast = _learner(icub, rendered=True, renderer=Renderer(icub.model, 640, 480))
    full = _learner(icub, rendered=True, renderer=Renderer(icub.model, 640, 480))
    fast.supersample = full.supersample = 4
    full._frame_box = lambda outlines: (False, None)  # type: ignore[method-assign]
    skipped = [0]
    frame_box = fast._frame_box

    def counting(outlines):
        r = frame_box(outlines)
        skipped[0] += r[0]
        return r

    fast._frame_box = counting  # type: ignore[method-assign]
    seen = 0
    for v in np.linspace(96.0, 126.0, 61):  # across the bottom border and past it
        x = _at_bottom_edge(fast, float(v))
        _at_bottom_edge(full, float(v))
        a, b = fast.sense_point(x), full.sense_point(x)
        assert (a is None) == (b is None), v
        if a is not None:
            assert np.array_equal(a, b), v
            seen += 1
    rng = np.random.default_rng(3)
    for _ in range(150):
        q = rng.uniform(fast.arm_lo, fast.arm_hi)
        a, b = fast.sense_hand(fast.hand_at(q)), full.sense_hand(full.hand_at(q))
        assert (a is None) == (b is None) and (a is None or np.array_equal(a, b)), q
        seen += a is not None
    assert seen >= 20 and skipped[0] >= 10
