"""SIGINT at random moments of a long run: whatever moment it lands, the run directory's
manifest, summary and log agree (actions, steps, schemas) and its memory.json starts a new run
(``--from-memory``). Real signals to a real ``pschema run`` process."""

from __future__ import annotations

import json
import random
import signal
import time
from pathlib import Path

import pytest

from pschema.agent.persist import load_memory
from pschema.log import read_log
from pschema.messages import ActionMsg, SchemaEventMsg, StageMsg
from pschema.run.api import prepare
from tests.spawn import icub_play, log_appeared, reaped, spawn, wait_for

LONG = icub_play("long", 100000)

#: moments (seconds after the log appears; negative: after the process starts)
_rng = random.Random(20261212)
MOMENTS = [round(_rng.uniform(-2.5, 6.0), 2) for _ in range(20)]


def _interrupt_at(tmp: Path, moment: float) -> tuple[int, str]:
    cur = tmp / "long.yaml"
    cur.write_text(LONG)
    with reaped(spawn("run", str(cur), "--out", str(tmp / "runs"), "--quiet", cwd=tmp)) as p:
        if moment < 0:
            time.sleep(2.5 + moment)  # while python starts, imports, builds the scene
        else:
            wait_for(lambda: log_appeared(tmp / "runs"), timeout=120, every=0.05)
            time.sleep(moment)
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=120)
    return p.returncode, err


def _check_agreement(tmp: Path) -> None:
    runs = [m.parent for m in (tmp / "runs").rglob("manifest.json")]
    if not runs:  # interrupted before the run directory: nothing may be left behind
        assert not list((tmp / "runs").rglob("*.*")) if (tmp / "runs").exists() else True
        return
    (run,) = runs
    manifest = json.loads((run / "manifest.json").read_text())
    summary = json.loads((run / "summary.json").read_text())
    assert manifest["status"] == summary["status"] == "INTERRUPTED"
    log = read_log(run / "log.mcap")
    assert not log.truncated and log.status is not None
    assert log.status["status"] == "interrupted"
    actions = log.messages("/agent/action", ActionMsg) if "/agent/action" in log.channels else []
    ends = [m for m in log.messages("/curriculum/stage", StageMsg) if m.event == "end"]
    events = log.messages("/agent/schemas", SchemaEventMsg) if "/agent/schemas" in log.channels \
        else []
    made = sum(e.kind in ("created", "generalised") for e in events)
    memory = load_memory(run / "memory.json")
    # actions: the manifest, the summary, the log's messages and its last stage row
    assert manifest["actions"] == summary["actions"] == len(actions)
    if ends:
        last = ends[-1].summary
        assert last is not None
        assert last.actions == manifest["actions"] and ends[-1].step == manifest["steps"]
        assert summary["stages"][-1] == last.model_dump()
        assert last.schemas + last.generalised == len(memory.schemas)
    # steps: no message of a step beyond the one the manifest counts
    steps = [json.loads(e.data).get("step", 0) for e in log.entries]
    assert max(steps, default=0) <= manifest["steps"] == summary["steps"]
    # schemas: the memory, the summary's counts and the log's creation events
    counts = summary["memory_counts"]
    assert counts["schemas"] + counts["generalised"] == len(memory.schemas) == made
    # and the memory starts a new run
    prepare(tmp / "long.yaml", from_memory=run / "memory.json")


def _moment_params(n: int) -> list:
    return [pytest.param(m, id=f"t{m:+.2f}s") for m in MOMENTS[:n]]


@pytest.mark.parametrize("moment", _moment_params(4))
def test_sigint_at_a_random_moment_leaves_agreeing_records(tmp_path: Path, moment: float) -> None:
    code, err = _interrupt_at(tmp_path, moment)
    assert code == 130, err
    assert err.strip().splitlines()[-1] == "Error: interrupted"
    _check_agreement(tmp_path)


@pytest.mark.reproduction
@pytest.mark.parametrize("moment", _moment_params(20)[4:])
def test_sigint_at_twenty_random_moments(tmp_path: Path, moment: float) -> None:
    code, err = _interrupt_at(tmp_path, moment)
    assert code == 130, err
    _check_agreement(tmp_path)


def test_an_interrupted_run_verifies_against_a_re_run_stopped_at_the_same_step(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from pschema.cli import main

    code, err = _interrupt_at(tmp_path, 1.5)
    assert code == 130, err
    (log,) = (tmp_path / "runs").rglob("log.mcap")
    capsys.readouterr()
    with pytest.raises(SystemExit) as info:
        main(["replay", str(log), "--verify"])
        raise SystemExit(0)
    out = capsys.readouterr().out.strip()
    assert info.value.code in (0, None), out
    n = len(read_log(log).entries)
    assert out == (f"reproduced: {n} messages identical (the recorded run was interrupted: "
                   f"compared with the re-run's first {n})")


def test_verify_re_runs_with_the_recorded_memory_and_images(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from pschema.cli import main
    from pschema.run.api import execute

    cur = tmp_path / "short.yaml"
    cur.write_text(LONG.replace("max_steps: 100000", "max_steps: 8"))
    first = execute(prepare(cur), tmp_path / "a")
    second = execute(prepare(cur, from_memory=first.run_dir / "memory.json",
                             record_images=True), tmp_path / "b")
    log = second.run_dir / "log.mcap"
    assert any(t.startswith("/camera/") or t == "/scene" for t in read_log(log).channels)
    capsys.readouterr()
    with pytest.raises(SystemExit) as info:
        main(["replay", str(log), "--verify"])
        raise SystemExit(0)
    out = capsys.readouterr().out.strip()
    assert info.value.code in (0, None), out
    assert out == f"reproduced: {len(read_log(log).entries)} messages identical"
