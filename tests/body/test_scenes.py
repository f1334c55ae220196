"""Every registered scene: compiles, steps without warnings, is deterministic; bad input is explained."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from pschema.body.camera import find_blobs
from pschema.body.registry import SCENES, make_embodiment
from pschema.body.scene import MJCFError, load_spec
from pschema.errors import UnknownNameError, UsageError


@pytest.mark.parametrize("scene", sorted(SCENES))
def test_scene_compiles_steps_without_warnings_and_is_deterministic(scene):
    runs = []
    for _ in range(2):
        e = make_embodiment(scene, {}, "state", 5)
        locs = e.locations("any")
        e.place("blue", locs[0])
        e.place("red", locs[-1])
        for _ in range(int(1.0 / e.model.opt.timestep)):
            mujoco.mj_step(e.model, e.data)
        assert not e.physics.check_warnings()
        states = []
        for a in e.actions()[:12]:
            e.execute(a)
            states.append(e.perceive())
        runs.append(states)
    assert runs[0] == runs[1]


@pytest.mark.parametrize("scene", sorted(SCENES))
def test_blob_detection_finds_every_block_in_random_layouts(scene):
    e = make_embodiment(scene, {}, "rendered", 0)
    cam = e.cameras()[0]
    rng = np.random.default_rng(11)
    x0, x1, y0, y1 = e.table
    w, h = e.params["image_size"]
    for _ in range(8):
        for name in e.object_names():
            while True:
                xyz = (rng.uniform(-0.4, 0.4), rng.uniform(0.2, 1.0), 0.02)
                try:
                    e.place(name, type(e.locations("any")[0])("r", xyz, 0, True))
                    break
                except Exception:  # noqa: BLE001 - occupied/refused spots: draw again
                    continue
        img = e.renderer(int(w), int(h)).render(e.data, cam.id)
        blobs = find_blobs(img, e.object_names())
        for name in e.object_names():
            uv = cam.project(e.data, e.physics.object_pos(name))[0]
            if cam.in_view(uv):
                assert np.hypot(*(np.array(blobs[name]) - uv)) < 3.0, name


def test_unknown_scene_suggests_the_closest():
    with pytest.raises(UnknownNameError, match="did you mean 'icub'"):
        make_embodiment("icup", {}, "state", 0)


def test_unknown_parameter_suggests_the_closest():
    with pytest.raises(UsageError, match="did you mean 'grid_step_deg'"):
        make_embodiment("adept", {"grid_stepdeg": 5}, "state", 0)


def test_mjcf_error_names_file_and_line(tmp_path):
    bad = tmp_path / "scene.xml"
    bad.write_text("<mujoco>\n  <worldbody>\n    <geom name='g' type='sphere' size='x'/>\n  </worldbody>\n</mujoco>\n")
    with pytest.raises(MJCFError, match=r"scene\.xml:3:"):
        load_spec(bad)
