"""Mid-run checkpoints (pschema.run.checkpoint): a run resumed from one finishes with the log of
the uninterrupted run — also with rendered perception (a GL renderer in the pickle) — and a
checkpoint that does not load falls back to re-executing from the start."""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest

from pschema.cli import main
from pschema.log import read_log
from pschema.run import checkpoint as ckpt
from pschema.run.api import StepLimit, execute, prepare
from pschema.run.loop import LOOP_STATE, Runner
from tests.spawn import icub_play

CURRICULUM = icub_play("checkpointed", 30, perception="rendered")

Message = tuple[str, int, bytes]


def _messages(path: Path) -> list[Message]:
    log = read_log(path)
    return [(e.topic, e.log_time, e.data) for e in sorted(log.entries, key=lambda e: e.sequence)]


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> list[Message]:
    d = tmp_path_factory.mktemp("reference")
    (d / "c.yaml").write_text(CURRICULUM)
    res = execute(prepare(d / "c.yaml"), d / "runs")
    assert res.status == "COMPLETED"
    assert not (res.run_dir / ckpt.CHECKPOINT).exists()
    return _messages(res.run_dir / "log.mcap")


def _interrupted(tmp: Path, monkeypatch: pytest.MonkeyPatch, at: int) -> Path:
    monkeypatch.setenv("PSCHEMA_CHECKPOINT_STEPS", "10")
    (tmp / "c.yaml").write_text(CURRICULUM)
    with pytest.raises(StepLimit) as stop:
        execute(prepare(tmp / "c.yaml"), tmp / "runs", stop_after_step=at)
    run = stop.value.run_dir
    assert (run / ckpt.CHECKPOINT).is_file()
    return run


def _resume(run: Path, capsys: pytest.CaptureFixture[str]) -> tuple[dict, str]:  # type: ignore[type-arg]
    capsys.readouterr()
    with pytest.raises(SystemExit) as exc:
        main(["run", "--resume", str(run), "--quiet", "--format", "json"])
        raise SystemExit(0)
    err = capsys.readouterr().err
    assert exc.value.code == 0, err
    return json.loads((run / "manifest.json").read_text()), err


def test_a_rendered_run_resumed_from_its_checkpoint_gives_the_uninterrupted_log(
    tmp_path: Path, reference: list[Message], capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    run = _interrupted(tmp_path, monkeypatch, 65)  # mid-way through the play stage
    man, _ = _resume(run, capsys)
    resumed = man["resumed"][0]
    assert resumed["from_step"] == 60 and resumed["from_message"] > 0
    assert _messages(run / "log.mcap") == reference
    assert man["checkpoints"]["count"] >= 1


def test_a_checkpoint_that_does_not_load_falls_back_to_re_execution(
    tmp_path: Path, reference: list[Message], capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    run = _interrupted(tmp_path, monkeypatch, 25)
    (run / ckpt.CHECKPOINT).write_bytes(b"not a pickle")
    man, err = _resume(run, capsys)
    assert "resume: not from the checkpoint (checkpoint.pkl does not load (" in err
    assert err.splitlines()[0].endswith("): re-executing from the start")
    resumed = man["resumed"][0]
    assert resumed["from_step"] == 0 and "checkpoint_unusable" in resumed
    assert _messages(run / "log.mcap") == reference


def test_the_stage_loop_carries_no_state_a_checkpoint_would_miss() -> None:
    """Every local of the stage loop is either its keyword arguments (saved, LOOP_STATE) or
    one recomputed every step. A new loop-carried local must become an argument."""
    code = Runner._stage_loop.__code__
    per_step = {"st", "words", "spec", "g", "info", "created", "finished", "n_created"}
    assert "stage" in LOOP_STATE and "care" in LOOP_STATE  # the stage as it runs, its caregiver
    args = set(code.co_varnames[:code.co_argcount]) | set(LOOP_STATE)
    assert set(code.co_varnames) - args == per_step


def test_checkpoints_wait_long_enough_to_cost_at_most_five_percent(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    now = [100.0]
    monkeypatch.setattr(ckpt, "_now", lambda: now[0])
    c = ckpt.Checkpointer(Path("/nonexistent"), None, "h", every_seconds=5.0)
    assert not c.due(1)
    now[0] += 5.0
    assert c.due(2)
    c._last, c._last_cost = now[0], 1.0  # a checkpoint that took 1 s: the next in 20 s
    now[0] += 19.9
    assert not c.due(3)
    now[0] += 0.2
    assert c.due(4)
    assert ckpt.Checkpointer(Path("/x"), None, "h", every_steps=10).due(20)
    assert not ckpt.Checkpointer(Path("/x"), None, "h", every_steps=10).due(21)
    assert not ckpt.Checkpointer(Path("/x"), None, "h", every_seconds=None).due(10)


def test_the_checkpoint_clock_is_the_process_cpu_time_not_the_wall() -> None:
    # a sweep on a loaded machine stretches a run's wall time, not its CPU: checkpoints on CPU
    # time are as many as on an idle machine (issue 28)
    c = ckpt.Checkpointer(Path("/nonexistent"), None, "h", every_seconds=0.05)
    time.sleep(0.2)  # wall time passes, next to no CPU
    assert not c.due(1)
    t = time.process_time()
    while time.process_time() - t < 0.1:
        pass
    assert c.due(2)


def test_a_checkpoint_of_other_code_with_the_same_release_is_not_continued(tmp_path: Path) -> None:
    """A checkpoint pickles the code's objects: one written by other sources (a checkout that
    moved on, same release number) is refused, so the resume re-executes from the start
    instead of failing on attributes the old objects lack."""
    import pickle

    from pschema import __version__
    from pschema.run import checkpoint

    def write(code: str) -> None:
        doc = {"format": checkpoint.FORMAT, "pschema": __version__, "code": code,
               "checkpoint": None}
        (tmp_path / checkpoint.CHECKPOINT).write_bytes(pickle.dumps(doc))

    write("0" * 64)
    with pytest.raises(checkpoint.CheckpointUnusable, match="other pschema code"):
        checkpoint.load(tmp_path)
    write(checkpoint.code_digest())  # this code's: past the check (and then: no checkpoint)
    with pytest.raises(checkpoint.CheckpointUnusable, match="holds no checkpoint"):
        checkpoint.load(tmp_path)
