"""``kill -9`` at seeded random moments of a real ``pschema run``: the ``.partial`` log replays
up to within one step of the kill, the manifest reads CRASHED (never RUNNING), and
``pschema run --resume`` completes the run to a log whose messages equal those of the
uninterrupted run with the same seed (issue 27). 4 moments here, 16 more under
``-m reproduction``: 20 in all.

The killed run writes a checkpoint every :data:`EVERY` steps (``PSCHEMA_CHECKPOINT_STEPS``):
the resume goes on from the last one written before the kill (the manifest's ``from_step``),
not from the start, and the steps between it and the kill are re-executed and checked.

The moments are steps (the manifest's heartbeat, every step here via
``PSCHEMA_HEARTBEAT_SECONDS=0``) plus a random delay inside the next step, so the test kills
at the same places however fast the machine is.
"""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import time
from pathlib import Path

import pytest

from pschema.cli import main
from pschema.log import read_log
from pschema.run.api import RESUME_BASE, execute, prepare
from pschema.run.rundir import read_manifest
from tests.spawn import Message, icub_play, messages, pschema_env, reaped, spawn, wait_for

#: the play stage long enough that every moment (steps 0-169) falls well inside the run: the
#: babbling stage ends once the body's repertoire is tried (46-51 actions: each run seed
#: babbles its own body), and with 120 the run had 170 steps, so the kill at step 166 raced
#: the run's end under load (the manifest already said COMPLETED); the reference asserts it
CURRICULUM = icub_play("killed", 140)

_rng = random.Random(27)
#: (steps finished, extra seconds into the next step) at which the run is killed
MOMENTS = [(_rng.randrange(0, 170), round(_rng.uniform(0.0, 0.05), 3)) for _ in range(20)]

#: steps between checkpoints in the killed runs
EVERY = 20


_messages = messages


def _step(m: Message) -> int | None:
    step = json.loads(m[2]).get("step")
    return step if isinstance(step, int) else None


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> list[Message]:
    """The uninterrupted run's messages."""
    d = tmp_path_factory.mktemp("reference")
    (d / "killed.yaml").write_text(CURRICULUM)
    res = execute(prepare(d / "killed.yaml"), d / "runs")
    assert res.status == "COMPLETED"
    man = read_manifest(res.run_dir)
    assert man is not None and int(man["steps"]) > max(s for s, _ in MOMENTS) + 1, man
    return _messages(res.run_dir / "log.mcap")


def _kill_at(tmp: Path, steps: int, delay: float) -> tuple[Path, int]:
    """Start a real run, SIGKILL it once ``steps`` steps are done plus ``delay`` s."""
    (tmp / "killed.yaml").write_text(CURRICULUM)
    env = pschema_env(PSCHEMA_HEARTBEAT_SECONDS="0", PSCHEMA_CHECKPOINT_STEPS=str(EVERY))

    def steps_done() -> bool:
        mans = list((tmp / "runs").glob("*/*/manifest.json"))
        if not mans or not list((tmp / "runs").glob("*/*/log.mcap.partial")):
            return False
        try:
            return int(json.loads(mans[0].read_text()).get("steps", 0)) >= steps
        except (ValueError, OSError):  # caught between write and rename: try again
            return False

    with reaped(spawn("run", str(tmp / "killed.yaml"), "--out", str(tmp / "runs"), "--quiet",
                      cwd=tmp, env=env, stdout=subprocess.DEVNULL)) as p:
        wait_for(steps_done, every=0.005, alive=p)
        time.sleep(delay)
        assert p.poll() is None, f"the run ended before the kill: {p.stderr.read()}"  # type: ignore[union-attr]
        p.send_signal(signal.SIGKILL)
        p.wait(timeout=60)
    (run,) = [m.parent for m in (tmp / "runs").glob("*/*/manifest.json")]
    return run, p.returncode


def _check(tmp: Path, steps: int, delay: float, reference: list[Message],
           capsys: pytest.CaptureFixture[str]) -> None:
    run, code = _kill_at(tmp, steps, delay)
    assert code == -signal.SIGKILL
    # the manifest was left saying RUNNING; every reader sees CRASHED
    recorded = json.loads((run / "manifest.json").read_text())
    assert recorded["status"] == "RUNNING"
    man = read_manifest(run)
    assert man is not None and man["status"] == "CRASHED"
    done = int(recorded.get("steps", 0))
    assert done >= steps
    # the partial replays: a prefix of the uninterrupted run, holding every finished step
    assert not (run / "log.mcap").exists() and (run / "log.mcap.partial").exists()
    log = read_log(run)
    assert log.truncated
    got = _messages(run / "log.mcap.partial")
    assert got == reference[: len(got)]
    finished_before = sum(1 for m in reference if (_step(m) or 0) < done)
    assert len(got) >= finished_before, (len(got), finished_before, done)
    capsys.readouterr()
    with pytest.raises(SystemExit) as exc:
        main(["replay", str(run), "--topics"])
    assert exc.value.code == 3
    assert "truncated log (the run CRASHED" in capsys.readouterr().err
    # resumed: the finished log's messages equal the uninterrupted run's
    with pytest.raises(SystemExit) as exc:
        main(["run", "--resume", str(run), "--format", "json", "--quiet"])
        raise SystemExit(0)
    out, err = capsys.readouterr()
    assert exc.value.code == 0, err
    assert json.loads(out)["status"] == "COMPLETED"
    assert _messages(run / "log.mcap") == reference
    assert not (run / "log.mcap.partial").exists() and not (run / RESUME_BASE).exists()
    final = json.loads((run / "manifest.json").read_text())
    assert final["status"] == "COMPLETED" and len(final["resumed"]) == 1
    resumed = final["resumed"][0]
    assert resumed["previous_status"] == "CRASHED"
    # from the last checkpoint before the kill (one may have been cut off while written)
    assert "checkpoint_unusable" not in resumed
    start = resumed["from_step"]
    assert start % EVERY == 0 and done - EVERY <= start <= done, (start, done)
    if done >= 2 * EVERY:
        assert start > 0 and resumed["from_message"] > 0
    assert not (run / "checkpoint.pkl").exists()  # completed: removed
    assert json.loads((run / "summary.json").read_text())["status"] == "COMPLETED"


def _params(moments: list[tuple[int, float]]) -> list[object]:
    return [pytest.param(s, d, id=f"step{s}+{d:.3f}s") for s, d in moments]


@pytest.mark.parametrize(("steps", "delay"), _params(MOMENTS[:4]))
def test_kill_9_then_resume_gives_the_uninterrupted_log(
    steps: int, delay: float, tmp_path: Path, reference: list[Message],
    capsys: pytest.CaptureFixture[str],
) -> None:
    _check(tmp_path, steps, delay, reference, capsys)


@pytest.mark.reproduction
@pytest.mark.parametrize(("steps", "delay"), _params(MOMENTS[4:]))
def test_kill_9_then_resume_at_16_more_moments(
    steps: int, delay: float, tmp_path: Path, reference: list[Message],
    capsys: pytest.CaptureFixture[str],
) -> None:
    _check(tmp_path, steps, delay, reference, capsys)


def test_resume_refuses_a_completed_run_and_a_running_one(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "killed.yaml").write_text(CURRICULUM.replace("max_steps: 120", "max_steps: 3"))
    run = execute(prepare(tmp_path / "killed.yaml"), tmp_path / "runs").run_dir
    for argv, line in (
        (["run", "--resume", str(run)], f"Error: --resume {run}: the run is already COMPLETED"),
        (["run", "--resume", str(run), "--seed", "3"],
         "Error: --resume continues a run with its own curriculum and options: drop --seed"),
        (["run", "--resume", str(tmp_path)], f"Error: --resume {tmp_path}: not a run directory "
         "(no manifest.json and config.resolved.yaml)"),
    ):
        capsys.readouterr()
        with pytest.raises(SystemExit) as exc:
            main(argv)
        assert exc.value.code == 2
        assert capsys.readouterr().err.strip() == line
    man = json.loads((run / "manifest.json").read_text())
    (run / "manifest.json").write_text(json.dumps({**man, "status": "RUNNING",
                                                   "pid": os.getpid()}))
    with pytest.raises(SystemExit) as exc:
        main(["run", "--resume", str(run)])
    assert exc.value.code == 2
    assert "the run is still going" in capsys.readouterr().err


def test_resume_of_an_interrupted_run_gives_the_uninterrupted_log(
    tmp_path: Path, reference: list[Message], capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from pschema.run.api import StepLimit

    monkeypatch.setenv("PSCHEMA_CHECKPOINT_STEPS", str(EVERY))
    (tmp_path / "killed.yaml").write_text(CURRICULUM)
    with pytest.raises(StepLimit) as stop:  # closed as an interrupt would close it
        execute(prepare(tmp_path / "killed.yaml"), tmp_path / "runs", stop_after_step=90)
    run = stop.value.run_dir
    assert json.loads((run / "manifest.json").read_text())["status"] == "INTERRUPTED"
    capsys.readouterr()
    with pytest.raises(SystemExit) as exc:
        main(["run", "--resume", str(run), "--quiet", "--format", "json"])
        raise SystemExit(0)
    assert exc.value.code == 0, capsys.readouterr().err
    assert _messages(run / "log.mcap") == reference
    resumed = json.loads((run / "manifest.json").read_text())["resumed"][0]
    assert resumed["from_step"] == 80  # the last checkpoint before step 90
