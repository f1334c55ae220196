"""What a user sees of words: ``replay --at`` lists each schema's words with their counts as of
that step, and the words plot draws a colour word in its own colour."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from pschema.log import read_log
from pschema.log.memory import memory_at, words_text
from pschema.log.plots import _word_colours
from pschema.run.api import execute, prepare

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def exp11_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    job = prepare(REPO / "curricula" / "experiments" / "exp11_sentences.yaml", perception="state")
    return execute(job, tmp_path_factory.mktemp("exp11")).run_dir


def test_replay_at_shows_word_counts_as_of_the_step(exp11_run: Path) -> None:
    log = read_log(exp11_run / "log.mcap")
    events = [m for m in log.messages("/agent/schemas") if m.kind == "association"
              and m.schema_id is not None and m.detail["with"]["props"]["word"] == "touch"]
    first, last = events[0], events[-1]
    sid = first.schema_id
    assert sid is not None
    at_first = words_text(memory_at(log, first.step)[sid])
    assert f"touch ×{first.detail['count']}" in at_first
    later = [e for e in events if e.schema_id == sid][-1]
    assert f"touch ×{later.detail['count']}" in words_text(memory_at(log, last.step)[sid])
    res = subprocess.run(
        [sys.executable, "-m", "pschema", "replay", str(exp11_run), "--at", str(first.step)],
        capture_output=True, text=True, env={**os.environ, "COLUMNS": "400"}, check=False)
    assert res.returncode == 0, res.stderr
    assert f"words: touch ×{first.detail['count']}" in res.stdout


def test_a_colour_word_is_drawn_in_its_colour() -> None:
    c = _word_colours(["green", "is", "purple", "red", "this", "touch"])
    assert c[0] == "green" and c[2] == "purple" and c[3] == "red"
    others = {c[1], c[4], c[5]}
    assert len(others) == 3 and not others & {"tab:green", "tab:purple", "tab:red"}
