"""CLI manners (issue 29): Ctrl-C on a plain run still prints the table of what was done,
``--help`` shows no value for a flag."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

LONG = """id: long
robot: {scene: icub, perception: state, objects: [blue, red]}
stages:
  - name: babble
    end: {all_actions_tried: true, max_steps: 60}
  - name: play
    caregiver:
      - when: {every: 3}
        do: {place: {object: blue, at: random_unused, region: reachable}}
    end: {max_steps: 100000}
"""


def test_ctrl_c_on_a_plain_run_prints_the_table_of_what_was_done(tmp_path: Path) -> None:
    cur = tmp_path / "long.yaml"
    cur.write_text(LONG)
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    p = subprocess.Popen([sys.executable, "-m", "pschema", "run", str(cur), "--out",
                          str(tmp_path / "runs"), "--quiet"], env=env, cwd=tmp_path,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        start = time.time()
        while time.time() - start < 120 and not list((tmp_path / "runs").rglob("log.mcap*")):
            time.sleep(0.05)
        time.sleep(3.0)  # into the second stage (the first is 50 actions, well under 1 s)
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=120)
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == 130, err
    assert err.strip().endswith("Error: interrupted")
    lines = out.splitlines()
    assert "(INTERRUPTED," in lines[0]
    rows = {line.split()[0]: line.split() for line in lines[3:] if line.strip()}
    assert rows["babble"][-1] == "all_actions_tried"
    assert rows["play"][-1] == "interrupted"


def test_flags_show_no_value_in_help() -> None:
    env = dict(os.environ, COLUMNS="120")
    for args in (["--help"], ["run", "--help"]):
        out = subprocess.run([sys.executable, "-m", "pschema", *args], capture_output=True,
                             text=True, env=env, check=True).stdout
        assert "--version" in out or "--quiet" in out
        assert "<bool>" not in out, out
