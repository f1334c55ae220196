"""`pschema run` from the command line: bad input, interruption, determinism, replay of a real
log (issues: pschema run, MCAP logging)."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pschema.log import read_log
from pschema.run.api import execute, prepare
from tests.spawn import sigint_default

ROOT = Path(__file__).resolve().parents[2]
ICUB = ROOT / "curricula/icub_stacking.yaml"


def pschema(*args: str, cwd: Path | None = None, timeout: float = 300) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "pschema", *args], capture_output=True,
                          text=True, cwd=cwd, env=env, timeout=timeout)


def _write(tmp: Path, name: str, text: str) -> Path:
    p = tmp / name
    p.write_text(text)
    return p


GOOD = """id: tiny
robot: {scene: icub, perception: state, objects: [blue]}
stages:
  - name: babble
    end: {all_actions_tried: true, max_steps: 60}
"""


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("id: tiny\nrobot: {scene: icub\n", r"bad.yaml:\d+:\d+: syntax"),
        (GOOD.replace("stages:", "stagez:"), r"bad.yaml:\d+:\d+: .*stagez.*did you mean 'stages'"),
        (GOOD.replace("max_steps: 60", "max_steps: lots"), r"bad.yaml:5:\d+: stages.0.end.max_steps"),
        (GOOD.replace("scene: icub", "scene: icb"), r"unknown scene 'icb'.*did you mean 'icub'"),
        (GOOD.replace("    end:", "    mode: playy\n    end:"), r"mode.*did you mean 'play'"),
        (GOOD.replace("    end:", "    caregiver:\n      - when: {stage_strat: true}\n"
                      "        do: {say: {words: hi}}\n    end:"), r"did you mean 'stage_start'"),
        (GOOD.replace("    end:", "    caregiver:\n      - when: {stage_start: true}\n"
                      "        do: {place: {object: purple}}\n    end:"), r"purple"),
        (GOOD.replace("    end:", "    mode: goal\n    goals: [[{type: juggling}]]\n    end:"),
         r"juggling"),
    ],
    ids=["syntax", "unknown-key", "wrong-type", "unknown-scene", "unknown-mode",
         "unknown-trigger", "unknown-object", "unknown-goal-type"],
)
def test_bad_curriculum_is_one_error_line_exit_2_and_no_run_dir(tmp_path, text, expected):
    import re

    bad = _write(tmp_path, "bad.yaml", text)
    out = tmp_path / "runs"
    r = pschema("run", str(bad), "--out", str(out))
    assert r.returncode == 2, r.stderr
    lines = [ln for ln in r.stderr.strip().splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("Error: "), r.stderr
    assert re.search(expected, lines[0]), lines[0]
    assert not out.exists() or not any(out.rglob("manifest.json"))


def test_unreadable_from_memory_is_refused_before_running(tmp_path):
    good = _write(tmp_path, "good.yaml", GOOD)
    r = pschema("run", str(good), "--from-memory", str(tmp_path / "nope.json"),
                "--out", str(tmp_path / "runs"))
    assert r.returncode == 2 and r.stderr.startswith("Error: ") and "nope.json" in r.stderr
    assert not (tmp_path / "runs").exists()


def test_print_config_shows_the_resolved_curriculum(tmp_path):
    good = _write(tmp_path, "good.yaml", GOOD)
    r = pschema("run", str(good), "--print-config", "--set", "seed=7")
    assert r.returncode == 0 and "seed: 7" in r.stdout and "max_steps: 60" in r.stdout


def test_same_seed_writes_the_same_log_messages(tmp_path):
    runs = [execute(prepare(ICUB, perception="state", seed=3), tmp_path / f"r{i}") for i in (0, 1)]
    a, b = (read_log(r.run_dir / "log.mcap") for r in runs)
    assert len(a.entries) == len(b.entries) > 100
    for ea, eb in zip(a.entries, b.entries, strict=True):
        assert (ea.topic, ea.log_time, ea.data) == (eb.topic, eb.log_time, eb.data)
    assert runs[0].run_dir != runs[1].run_dir


def test_sigint_mid_stage_leaves_a_readable_log_and_an_interrupted_manifest(tmp_path):
    slow = _write(tmp_path, "slow.yaml", GOOD.replace("perception: state", "perception: rendered")
                  .replace("all_actions_tried: true, max_steps: 60",
                           "saturation: {no_new_schema_for: 100000}, max_steps: 100000"))
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    p = subprocess.Popen([sys.executable, "-m", "pschema", "run", str(slow), "--out",
                          str(tmp_path / "runs"), "--quiet"], env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         preexec_fn=sigint_default)
    deadline = time.time() + 120
    log = None
    while time.time() < deadline:
        found = list((tmp_path / "runs").rglob("log.mcap.partial"))
        if found and found[0].stat().st_size > 30_000:
            log = found[0]
            break
        time.sleep(0.5)
    assert log is not None, "the run never got going"
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    run_dir = log.parent
    manifest = json.loads((run_dir / "manifest.json").read_text())
    assert manifest["status"] == "INTERRUPTED" and "interrupt" in manifest["failure"]
    data = read_log(run_dir / "log.mcap")
    assert data.status["status"] == "interrupted" and len(data.entries) > 50
    assert (run_dir / "memory.json").is_file() and (run_dir / "summary.json").is_file()


def test_replay_at_after_the_touching_stage_shows_the_generalised_touching_schema(tmp_path):
    run = execute(prepare(ICUB, perception="state"), tmp_path)
    touch_end = next(r for r in run.rows if r["stage"] == "learning to touch")
    upto = [r["stage"] for r in run.rows].index("learning to touch") + 1
    step = sum(r["steps"] for r in run.rows[:upto])
    r = pschema("replay", str(run.run_dir / "log.mcap"), "--at", str(step))
    assert r.returncode == 0, r.stderr
    assert "Target" in r.stdout and "$x" in r.stdout and "touch(id=$a)" in r.stdout.replace(" ", "")
    assert touch_end["generalised"] == 1


def test_replay_verify_reproduces_a_recorded_run(tmp_path):
    good = _write(tmp_path, "good.yaml", GOOD)
    run = execute(prepare(good), tmp_path / "runs")
    r = pschema("replay", str(run.run_dir / "log.mcap"), "--verify", cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "reproduced" in (r.stdout + r.stderr).lower()


def test_record_images_writes_camera_frames_and_a_scene_for_foxglove(tmp_path):
    good = _write(tmp_path, "img.yaml", GOOD.replace("perception: state", "perception: rendered"))
    run = execute(prepare(good, record_images=True), tmp_path / "runs")
    data = read_log(run.run_dir / "log.mcap")
    counts = data.counts()
    assert counts.get("/camera/left_eye", 0) == counts.get("/camera/right_eye", 0) > 10
    assert counts.get("/scene", 0) > 10
    frame = next(e for e in data.entries if e.topic == "/camera/left_eye").json()
    assert frame["format"] == "jpeg" and len(frame["data"]) > 100
