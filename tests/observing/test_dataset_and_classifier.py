"""Schema-tagged frames, ``pschema dataset`` (read back with plain Python) and the classifier
changing what the robot does (§6.2.5, docs/OBSERVING.md)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from pschema.log import read_log

pytestmark = pytest.mark.rendered
ROOT = Path(__file__).resolve().parents[2]
EXP15 = ROOT / "curricula" / "experiments" / "exp15_classifier.yaml"

PLAIN_READER = r'''
import csv, struct, sys, zlib
from pathlib import Path
out = Path(sys.argv[1])
rows = list(csv.DictReader(open(out / "labels.csv", newline="")))
kinds = {}
for r in rows:
    data = (out / r["file"]).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", r["file"]
    length, tag = struct.unpack(">I4s", data[8:16])
    w, h = struct.unpack(">II", data[16:24])
    assert tag == b"IHDR" and zlib.crc32(data[12:16 + length]) == struct.unpack(">I", data[16 + length:20 + length])[0]
    if r["schema_id"]:
        kinds[(r["act"], r["phase"])] = r["action_kind"]
print(len(rows), w, h, sorted(kinds.items()))
'''


def _run(tmp: Path, yaml_text: str, name: str, perception: str = "rendered") -> Path:
    cur = tmp / f"{name}.yaml"
    cur.write_text(yaml_text.replace("../stages/", str(EXP15.parent.parent / "stages") + "/"))
    out = tmp / f"runs-{name}"
    r = subprocess.run([sys.executable, "-m", "pschema", "run", str(cur), "--quiet",
                        "--perception", perception, "--out", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    (run,) = list((out / "exp15_classifier").iterdir())
    return run


@pytest.fixture(scope="module")
def exp15(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return _run(tmp_path_factory.mktemp("exp15"), EXP15.read_text(), "base")


def test_dataset_opens_with_plain_python(exp15: Path, tmp_path: Path):
    out = tmp_path / "ds"
    r = subprocess.run([sys.executable, "-m", "pschema", "dataset", str(exp15 / "log.mcap"),
                        "-o", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    # a fresh interpreter that cannot import pschema: -I ignores the environment and the
    # user site, and the script runs from the dataset folder
    r = subprocess.run([sys.executable, "-I", "-S", "-c", PLAIN_READER, str(out)],
                       capture_output=True, text=True, cwd=out)
    assert r.returncode == 0, r.stderr
    n, w, h, kinds = r.stdout.split(" ", 3)
    # 8 watched + 6 held-out + 1 imitated acts, a before and an after frame each
    assert int(n) == 2 * (8 + 6 + 1)
    assert (int(w), int(h)) == (160, 120)
    assert "(('grasp', 'after'), 'grasp')" in kinds and "(('touch', 'after'), 'reach')" in kinds


def test_frames_are_tagged_with_the_interpreting_schema(exp15: Path):
    memory = json.loads((exp15 / "memory.json").read_text())
    by_id = {s["id"]: s for s in memory["schemas"]}
    frames = read_log(exp15 / "log.mcap", topics=["/observe/frame"]).messages("/observe/frame")
    watched = [f for f in frames if f.stage == "watching the caregiver"]
    assert len(watched) == 16 and all(f.source == "memory" for f in watched)
    for f in watched:
        assert f.bound_objects == [f.object]
        post = json.dumps(by_id[f.schema_id]["post"])
        assert ('"holding"' in post) == (f.act == "grasp")


def test_the_classifier_is_saved_beside_the_memory(exp15: Path):
    clf = json.loads((exp15 / "classifier.json").read_text())
    assert clf["format"] == "pschema-act-classifier"
    assert clf["classes"] == ["grasp", "reach"] and clf["trained_on"] == 8


def _stage_actions(run: Path, stage: str) -> list[str]:
    log = read_log(run / "log.mcap", topics=["/agent/action"])
    return [m.action.name for m in log.messages("/agent/action") if m.stage == stage]


def test_the_classifier_makes_the_robot_do_what_it_saw(exp15: Path, tmp_path: Path):
    """In 'doing what it saw' only the classifier can recognise the unfelt grasp: with it the
    robot reaches for the orange block and grasps it; without it, it does neither."""
    stage = "doing what it saw"
    with_clf = _stage_actions(exp15, stage)
    text = EXP15.read_text()
    marker = "felt: false, classify: true, imitate: true"
    assert text.count(marker) == 1
    without = _run(tmp_path, text.replace(marker, "felt: false, classify: false, imitate: true"),
                   "noclf")
    assert with_clf == ["reach", "grasp"]
    assert "grasp" not in _stage_actions(without, stage)
    plans = read_log(exp15 / "log.mcap", topics=["/agent/plan"]).messages("/agent/plan")
    achieved = [p for p in plans if p.stage == stage and p.event == "achieved"]
    assert achieved and achieved[0].goal[0].props == {"id": 4}  # holding orange


def test_a_later_run_from_the_memory_uses_the_classifier_saved_beside_it(exp15: Path,
                                                                        tmp_path: Path):
    """A run started --from-memory loads classifier.json from beside memory.json: the unfelt
    grasp is recognised (and imitated) though this run has tagged no frame of its own."""
    import yaml

    cfg = yaml.safe_load(EXP15.read_text())
    cfg["stages"] = [s for s in cfg["stages"] if s.get("name") == "doing what it saw"]
    cur = tmp_path / "later.yaml"
    cur.write_text(yaml.safe_dump(cfg))
    r = subprocess.run([sys.executable, "-m", "pschema", "run", str(cur), "--quiet",
                        "--from-memory", str(exp15 / "memory.json"), "--out", str(tmp_path)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    (run,) = list((tmp_path / "exp15_classifier").iterdir())
    (seen,) = json.loads((run / "summary.json").read_text())["observations"]
    assert seen["source"] == "classifier" and seen["interpreted_as"] == "grasp"
    assert _stage_actions(run, "doing what it saw") == ["reach", "grasp"]
