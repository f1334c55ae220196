"""Sweeps that survive a killed worker and resume after a killed sweep (issue 27): a
process-pool worker or a Ray worker SIGKILLed mid-job is retried (the pool's resubmission;
Ray's own ``max_retries``) and its crashed run continued, a sweep whose
process was killed is finished by ``pschema compare --resume SWEEP_DIR`` running only the jobs
that did not complete — and either way the table equals an undisturbed sweep's."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
import yaml

from pschema.cli import main
from pschema.report.compare import aggregate, render
from pschema.report.runs import records_from_outcomes
from pschema.run.sweep import plan_sweep, run_sweep
from tests.spawn import icub_play

ROOT = Path(__file__).resolve().parents[2]

CURRICULUM = icub_play("swept", 100)


def _table(outcomes: list) -> str:  # type: ignore[type-arg]
    return render(aggregate(records_from_outcomes("swept", outcomes)), "json")


@pytest.fixture(scope="module")
def undisturbed(tmp_path_factory: pytest.TempPathFactory) -> str:
    d = tmp_path_factory.mktemp("undisturbed")
    (d / "swept.yaml").write_text(CURRICULUM)
    res = run_sweep(plan_sweep(d / "swept.yaml", seeds=2), d / "runs")
    assert [o.status for o in res.outcomes] == ["COMPLETED", "COMPLETED"]
    return _table(res.outcomes)


def _running_manifest(root: Path, steps: int) -> dict | None:  # type: ignore[type-arg]
    for m in root.rglob("manifest.json"):
        try:
            data = json.loads(m.read_text())
        except (OSError, ValueError):
            continue
        if data.get("status") == "RUNNING" and int(data.get("steps", 0)) >= steps:
            return data
    return None


@pytest.mark.parametrize("executor", ["process", "ray"])
def test_a_sigkilled_worker_is_retried_and_the_table_is_unchanged(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, undisturbed: str, executor: str,
) -> None:
    monkeypatch.setenv("PSCHEMA_HEARTBEAT_SECONDS", "0")  # inherited by the spawned workers
    monkeypatch.setenv("PSCHEMA_CHECKPOINT_STEPS", "20")  # the retry goes on from a checkpoint
    monkeypatch.setenv("RAY_USAGE_STATS_ENABLED", "0")
    (tmp_path / "swept.yaml").write_text(CURRICULUM)
    plan = plan_sweep(tmp_path / "swept.yaml", seeds=2)
    box: dict[str, object] = {}

    def sweep() -> None:
        try:
            box["res"] = run_sweep(plan, tmp_path / "runs", executor=executor, jobs=2)
        except BaseException as exc:  # noqa: BLE001 - reported by the assertion below
            box["exc"] = exc

    t = threading.Thread(target=sweep)
    t.start()
    deadline = time.monotonic() + 300
    victim = None
    while victim is None and time.monotonic() < deadline and t.is_alive():
        victim = _running_manifest(tmp_path / "runs", 40)
        time.sleep(0.01)
    assert victim is not None, box
    assert victim["pid"] != os.getpid()  # a worker process, not this one
    os.kill(int(victim["pid"]), signal.SIGKILL)
    t.join(timeout=600)
    assert "exc" not in box, box.get("exc")
    res = box["res"]
    assert [o.status for o in res.outcomes] == ["COMPLETED", "COMPLETED"]  # type: ignore[attr-defined]
    assert _table(res.outcomes) == undisturbed  # type: ignore[attr-defined]
    resumed = [json.loads(m.read_text()) for m in (tmp_path / "runs").rglob("manifest.json")]
    retried = [m for m in resumed if m.get("resumed")]
    # continued, not started again, from its checkpoint; Ray retries the task whose worker
    # died alone (a broken process pool: every job it held)
    (killed,) = [m for m in retried if m["resumed"][0]["previous_pid"] == victim["pid"]]
    assert killed["resumed"][0]["from_step"] >= 20  # 40 steps done: 20 or 40 written
    if executor == "ray":
        assert retried == [killed]
    assert all(m["status"] == "COMPLETED" for m in resumed)


def test_compare_resume_runs_only_the_jobs_that_did_not_complete(
    tmp_path: Path, undisturbed: str, capsys: pytest.CaptureFixture[str],
) -> None:
    (tmp_path / "swept.yaml").write_text(CURRICULUM)
    env = dict(os.environ, PYTHONPATH=str(ROOT), PSCHEMA_HEARTBEAT_SECONDS="0")
    p = subprocess.Popen([sys.executable, "-m", "pschema", "compare", "swept.yaml", "--seeds",
                          "2", "--out", "runs"], cwd=tmp_path, env=env,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 300
        # the first job done, the second 30 steps in: kill the whole sweep
        while time.monotonic() < deadline and p.poll() is None:
            sweeps = list((tmp_path / "runs").glob("swept/*/sweep.yaml"))
            if sweeps:
                doc = yaml.safe_load(sweeps[0].read_text()) or {}
                done = [j for j in doc.get("jobs", []) if j.get("status") == "COMPLETED"]
                if done and _running_manifest(tmp_path / "runs", 30):
                    break
            time.sleep(0.01)
        p.send_signal(signal.SIGKILL)
        p.wait(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
    (sweep_dir,) = [s.parent for s in (tmp_path / "runs").glob("swept/*/sweep.yaml")]
    doc = yaml.safe_load((sweep_dir / "sweep.yaml").read_text())
    assert [j["status"] for j in doc["jobs"]] == ["COMPLETED", "PENDING"]
    first = next((sweep_dir / "base.seed-0").rglob("log.mcap"))
    before = first.stat().st_mtime_ns
    capsys.readouterr()
    try:
        main(["compare", "--resume", str(sweep_dir), "--format", "json"])
        code = 0
    except SystemExit as exc:
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    assert code == 0, err
    assert "resume: 1 job(s) completed before, 1 to run" in err
    assert out == undisturbed
    assert first.stat().st_mtime_ns == before  # the completed job was not run again
    doc = yaml.safe_load((sweep_dir / "sweep.yaml").read_text())
    assert doc["status"] == "COMPLETED"
    assert [j["status"] for j in doc["jobs"]] == ["COMPLETED", "COMPLETED"]
