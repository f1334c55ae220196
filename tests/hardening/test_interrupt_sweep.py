"""Ctrl-C on a sweep, on each executor, with a real SIGINT to ``pschema compare``: queued
jobs are never started, running ones close their run as INTERRUPTED, ``sweep.yaml`` tells each
job's real state, and ``pschema compare <sweep dir>`` tabulates the jobs that finished."""

from __future__ import annotations

import json
import signal
from pathlib import Path

import pytest
import yaml

from tests.spawn import icub_play, reaped, spawn, wait_for

LONG = icub_play("long", 800, place_first=False)
SEEDS = 5


def _sweep_doc(tmp: Path) -> dict | None:
    found = list((tmp / "runs").glob("long/*/sweep.yaml"))
    if not found:
        return None
    try:
        return yaml.safe_load(found[0].read_text())
    except (OSError, yaml.YAMLError):
        return None


@pytest.mark.parametrize("executor", ["serial", "process", "ray"])
def test_ctrl_c_on_a_sweep_leaves_a_truthful_sweep_yaml(tmp_path: Path, executor: str) -> None:
    if executor == "ray":
        pytest.importorskip("ray")
    (tmp_path / "long.yaml").write_text(LONG)
    with reaped(spawn("compare", "long.yaml", "--seeds", str(SEEDS), "--executor", executor,
                      "--jobs", "2", "--perception", "state", "--out", "runs",
                      cwd=tmp_path)) as p:
        # wait until sweep.yaml (rewritten as each job ends) shows a finished job
        def one_completed() -> bool:
            doc = _sweep_doc(tmp_path)
            return bool(doc and any(j["status"] == "COMPLETED" for j in doc["jobs"]))

        wait_for(one_completed, timeout=400, every=0.2, alive=p)
        assert p.poll() is None, p.communicate()[1]
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=300)
    assert p.returncode == 130, err
    assert err.strip().splitlines()[-1] == "Error: interrupted"
    assert "Traceback" not in err and "(raylet)" not in err and "INFO" not in err

    doc = _sweep_doc(tmp_path)
    assert doc is not None and doc["status"] == "INTERRUPTED"
    sweep_dir = next((tmp_path / "runs").glob("long/*/sweep.yaml")).parent
    states = [j["status"] for j in doc["jobs"]]
    assert set(states) <= {"COMPLETED", "INTERRUPTED", "CANCELLED"}, states
    assert "COMPLETED" in states and set(states) != {"COMPLETED"}
    for j in doc["jobs"]:
        runs = list((sweep_dir / j["out_dir"]).glob("*/*/manifest.json"))
        if j["status"] == "CANCELLED":  # never started: no run directory at all
            assert runs == [] and not j.get("run_dir")
            continue
        (manifest,) = runs
        assert json.loads(manifest.read_text())["status"] == j["status"]
        assert (sweep_dir / j["run_dir"]) == manifest.parent
    # no run anywhere is left RUNNING or marked FAILED for the interrupt
    for m in (tmp_path / "runs").rglob("manifest.json"):
        assert json.loads(m.read_text())["status"] in ("COMPLETED", "INTERRUPTED")

    # compare on the sweep directory: the finished jobs tabulated, the others listed
    q = spawn("compare", str(sweep_dir), "--format", "json", cwd=tmp_path)
    out, err2 = q.communicate(timeout=120)
    assert q.returncode == 3, err2  # a partial result
    rows = json.loads(out)
    done = states.count("COMPLETED")
    assert {r["stage"] for r in rows if r["status"] == "COMPLETED"} == {"babble", "play"}
    assert all(r["n"] == done for r in rows if r["status"] == "COMPLETED")
    assert sorted(r["status"] for r in rows if r["status"] != "COMPLETED") == \
        sorted(s for s in states if s != "COMPLETED")
