"""CLI manners (issue 29): Ctrl-C on a plain run still prints the table of what was done,
``--help`` shows no value for a flag."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from tests.spawn import log_appeared, reaped, spawn, wait_for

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
    with reaped(spawn("run", str(cur), "--out", str(tmp_path / "runs"), "--quiet",
                      cwd=tmp_path)) as p:
        wait_for(lambda: log_appeared(tmp_path / "runs"), timeout=120, every=0.05)
        time.sleep(3.0)  # into the second stage (the first is 50 actions, well under 1 s)
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=120)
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


def test_compare_rounds_every_mean_and_sd_to_one_decimal() -> None:
    from pschema.report.compare import Stat

    assert Stat([19, 26, 33]).text() == "26.0 ± 7.0"
    assert Stat([130, 137, 143]).text() == "136.7 ± 6.5"
    assert Stat([135, 135]).text() == "135.0 ± 0.0"
    assert Stat([4]).text() == "4"  # one seed: the value itself


def test_list_gives_whole_first_sentences() -> None:
    from pschema.cli.listing import entries

    desc = dict(entries("ablations"))
    assert desc["no_words"].endswith("but the robot hears no word.")
    assert desc["no_generalisation"] == ("Exp. 3 scenario 2 (§5.4.2): the same curriculum with "
                                         "generalisation disabled.")
    for name, text in desc.items():
        assert text.endswith((".", ")")), (name, text)


def test_replay_footer_counts_the_runs_steps_not_only_the_listed_ones(tmp_path: Path) -> None:
    from pschema.log.writer import Recorder
    from pschema.messages import MapMsg, StageMsg

    log = tmp_path / "log.mcap"
    with Recorder(log, metadata={"seed": "0", "curriculum": "synthetic_babble"}) as rec:
        rec.write("/curriculum/stage", StageMsg(step=0, stage="eyes", event="start", index=0), 0)
        for k in (3, 7):  # 10 babble steps, two of them made a field
            rec.write("/smc/map", MapMsg(step=k, stage="eyes", map="eye", kind="field",
                                         sensor=[1.0, 2.0], motor=[0.0, 0.0], fields=k), k / 10)
        rec.write("/curriculum/stage", StageMsg(step=10, stage="eyes", event="end", index=0), 1)
    r = subprocess.run([sys.executable, "-m", "pschema", "replay", str(log)],
                       capture_output=True, text=True, check=True)
    assert r.stderr.startswith("2 steps listed of the run's 10 (")
    assert "babble steps that changed no map record nothing" in r.stderr


def test_replay_at_says_how_its_count_is_the_tables(tmp_path: Path) -> None:
    """``replay --at`` counts generalised schemas among the schemas; the run's table counts
    them apart; the footer gives both numbers, and they are the table's."""
    import json

    out = subprocess.run([sys.executable, "-m", "pschema", "run", "exp01_touch", "--perception",
                          "state", "--out", str(tmp_path), "--format", "json", "--quiet"],
                         capture_output=True, text=True, check=True, cwd=tmp_path).stdout
    doc = json.loads(out)
    last = doc["stages"][-1]
    run_dir = Path(doc["run_dir"])
    steps = json.loads((run_dir / "summary.json").read_text())["steps"]
    err = subprocess.run([sys.executable, "-m", "pschema", "replay", str(run_dir), "--at",
                          str(steps)], capture_output=True, text=True, check=True).stderr
    total = last["schemas"] + last["generalised"]
    assert last["generalised"] > 0
    assert err.strip() == (f"{total} schemas after step {steps} ({last['generalised']} "
                           f"generalised; the run's table counts them apart: schemas "
                           f"{last['schemas']}, generalised {last['generalised']})")
