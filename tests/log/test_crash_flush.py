"""What a hard crash (SIGKILL) leaves: the recorder closes its chunk at every step end (and every
second), so the ``.partial`` file on disk at any moment holds every finished step; a RUNNING
manifest whose process is gone reads as CRASHED (issue 27)."""

from __future__ import annotations

import json
import socket
import subprocess
import sys
import time
from pathlib import Path

from pschema.log.reader import read_log
from pschema.log.writer import Recorder
from pschema.run.rundir import STALE_SECONDS, Manifest, manifest_status, read_manifest
from tests.log.conftest import Cli
from tests.log.synth import CONFIG_YAML, METADATA, events


def _on_disk(rec: Recorder, tmp: Path) -> Path:
    """A copy of the bytes a SIGKILL now would leave (the recorder still open)."""
    copy = tmp / "killed" / "log.mcap.partial"
    copy.parent.mkdir(exist_ok=True)
    copy.write_bytes(rec.partial.read_bytes())
    return copy


def _record_steps(tmp: Path, n: int, **kw: object) -> tuple[Recorder, dict[int, int]]:
    """Record ``n`` synthetic steps, ending each; messages recorded by the end of each step."""
    rec = Recorder(tmp / "run" / "log.mcap", metadata=METADATA,
                   attachments={"config.resolved.yaml": CONFIG_YAML}, **kw)  # type: ignore[arg-type]
    by_step: dict[int, int] = {}
    step = 0
    for topic, msg, t in events(n, candidates=20):
        s = getattr(msg, "step", step)
        if s != step:
            rec.end_step()
            by_step[step] = rec.message_count
            step = s
        rec.write(topic, msg, t)
    return rec, by_step


def test_a_kill_after_a_step_keeps_every_message_of_the_finished_steps(tmp_path: Path) -> None:
    rec, by_step = _record_steps(tmp_path, 30, flush_seconds=None)
    log = read_log(_on_disk(rec, tmp_path))
    assert log.truncated
    # all the messages of steps 0..29 are there, none of the step still going is lost unseen
    assert log.recovered == by_step[29]
    assert [json.loads(e.data).get("step") for e in log.entries][-1] in (29, 30)
    rec.close()


def test_without_step_flushes_a_kill_loses_the_whole_chunk(tmp_path: Path) -> None:
    # the old behaviour: 30 steps fit in one 256 KiB chunk, a SIGKILL loses them all
    rec, by_step = _record_steps(tmp_path, 30, flush_steps=False, flush_seconds=None)
    log = read_log(_on_disk(rec, tmp_path))
    assert log.truncated and log.recovered == 0 < by_step[29]
    assert log.metadata["seed"] == METADATA["seed"]  # what the log is, even so
    rec.close()


def test_within_a_long_step_the_chunk_is_closed_after_flush_seconds(tmp_path: Path) -> None:
    rec, _ = _record_steps(tmp_path, 3, flush_steps=False, flush_seconds=0.0)
    # flush_seconds=0: each message closes its chunk as soon as it is written
    assert read_log(_on_disk(rec, tmp_path)).recovered == rec.message_count
    rec.close()


def test_replay_of_a_killed_run_directory_reads_the_partial_and_exits_3(
    cli: Cli, tmp_path: Path
) -> None:
    run = tmp_path / "runs" / "x" / "20260101T000000Z-01234567"
    run.mkdir(parents=True)
    rec = Recorder(run / "log.mcap", metadata=METADATA, flush_seconds=None)
    for topic, msg, t in events(5, candidates=5):
        rec.write(topic, msg, t)
    rec.end_step()
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True)
    (run / "manifest.json").write_text(json.dumps({
        "status": "RUNNING", "pid": int(dead.stdout), "host": socket.gethostname()}))
    code, out, err = cli("replay", run)
    assert code == 3
    assert "reach" in out  # the recovered timeline is shown
    assert err.splitlines()[-1] == (
        f"Error: {run / 'log.mcap.partial'}: truncated log (the run CRASHED: process "
        f"{int(dead.stdout)} on {socket.gethostname()} is gone): recovered {rec.message_count} "
        f"messages up to step 5; continue it with: pschema run --resume {run}"
    )
    rec.close()


def test_a_running_manifest_of_a_dead_process_is_crashed(tmp_path: Path) -> None:
    child = subprocess.run(
        [sys.executable, "-c",
         "import sys; from pathlib import Path; from pschema.run.rundir import Manifest; "
         "Manifest(Path(sys.argv[1]), seed=0)", str(tmp_path)],
        capture_output=True, text=True,
    )
    assert child.returncode == 0, child.stderr
    recorded = json.loads((tmp_path / "manifest.json").read_text())
    assert recorded["status"] == "RUNNING" and recorded["host"] == socket.gethostname()
    man = read_manifest(tmp_path)
    assert man is not None and man["status"] == "CRASHED" and man["recorded_status"] == "RUNNING"


def test_a_running_manifest_of_a_live_process_stays_running(tmp_path: Path) -> None:
    Manifest(tmp_path, seed=0)  # this process
    assert read_manifest(tmp_path)["status"] == "RUNNING"  # type: ignore[index]
    mine = json.loads((tmp_path / "manifest.json").read_text())
    # the same pid started at another time is another process: the run's one is gone
    assert manifest_status({**mine, "pid_start": "1"}) == "CRASHED"
    # a finished status is never second-guessed
    assert manifest_status({**mine, "status": "COMPLETED", "pid": 1 << 30}) == "COMPLETED"


def test_another_hosts_run_is_crashed_once_its_heartbeat_is_stale() -> None:
    now = time.time()
    other = {"status": "RUNNING", "pid": 1, "host": "elsewhere.invalid"}
    assert manifest_status({**other, "heartbeat_unix": now - 5}, now) == "RUNNING"
    assert manifest_status({**other, "heartbeat_unix": now - STALE_SECONDS - 1}, now) == \
        "CRASHED"


def test_the_heartbeat_rewrites_the_manifest_with_progress(tmp_path: Path, monkeypatch) -> None:
    import pschema.run.rundir as rundir

    m = Manifest(tmp_path, seed=0)
    first = json.loads((tmp_path / "manifest.json").read_text())["heartbeat_unix"]
    m.heartbeat(steps=3)  # too soon: nothing written
    assert "steps" not in json.loads((tmp_path / "manifest.json").read_text())
    monkeypatch.setattr(rundir, "HEARTBEAT_SECONDS", 0.0)
    time.sleep(0.01)
    m.heartbeat(steps=4)
    data = json.loads((tmp_path / "manifest.json").read_text())
    assert data["steps"] == 4 and data["heartbeat_unix"] > first
