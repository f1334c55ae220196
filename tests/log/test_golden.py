"""The committed golden log still reads back to its committed dump, and today's recorder still
writes the same messages. After a deliberate format change: ``python -m tests.golden.regenerate``.
"""

from __future__ import annotations

import json
from pathlib import Path

from pschema.log.reader import read_log
from pschema.log.timeline import dump
from tests.golden.regenerate import GOLDEN_DUMP, GOLDEN_LOG, write_golden
from tests.log.conftest import Cli

HINT = "if the log format changed on purpose, run: python -m tests.golden.regenerate"


def test_golden_log_reads_back_to_its_committed_dump() -> None:
    expected = json.loads(GOLDEN_DUMP.read_text())
    assert dump(read_log(GOLDEN_LOG)) == expected, HINT


def test_replay_json_of_the_golden_log_is_the_committed_dump(cli: Cli) -> None:
    code, out, err = cli("replay", GOLDEN_LOG, "--format", "json")
    assert code == 0, err
    assert json.loads(out) == json.loads(GOLDEN_DUMP.read_text())


def test_recorder_still_writes_the_golden_messages(tmp_path: Path) -> None:
    golden = read_log(GOLDEN_LOG)
    fresh = read_log(write_golden(tmp_path / "small.mcap"))
    assert [e.topic for e in fresh.entries] == [e.topic for e in golden.entries], HINT
    for i, (a, b) in enumerate(zip(golden.entries, fresh.entries, strict=True)):
        assert (a.log_time, a.data) == (b.log_time, b.data), f"message {i} ({a.topic}): {HINT}"
    assert fresh.channels == golden.channels, HINT
