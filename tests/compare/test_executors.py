"""Executors: the process pool and a local Ray instance give the serial executor's results."""

from __future__ import annotations

import pickle
from pathlib import Path

import pytest

from pschema.run.launchers import run_job, run_jobs
from pschema.run.sweep import plan_sweep

ROOT = Path(__file__).resolve().parents[2]
ADEPT = ROOT / "curricula" / "adept_progression.yaml"


def _specs(out: Path):
    plan = plan_sweep(ADEPT, ablations=["no_generalisation"], seeds=2, perception="state")
    return [type(s)(s.key, s.variant, s.config_yaml, s.source, s.seed, s.perception,
                    str(out / s.key.replace("/", "."))) for s in plan.specs]


def _rows(outcomes):
    return {o.key: [{k: r[k] for k in ("stage", "schemas", "generalised", "actions",
                                       "placements", "steps")} for r in o.rows]
            for o in outcomes}


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    return run_jobs(_specs(out), "serial")


def test_jobs_are_plain_picklable_data(tmp_path):
    spec = _specs(tmp_path)[0]
    assert pickle.loads(pickle.dumps(spec)) == spec
    assert pickle.loads(pickle.dumps(run_job)) is run_job


def test_serial_jobs_complete_with_their_seeds(serial):
    assert [o.status for o in serial] == ["COMPLETED"] * 4
    assert [o.seed for o in serial] == [0, 1, 0, 1]
    assert all(Path(o.run_dir, "log.mcap").exists() for o in serial)


def test_process_pool_gives_the_serial_results(serial, tmp_path):
    got = run_jobs(_specs(tmp_path), "process", jobs=2)
    assert _rows(got) == _rows(serial)
    assert len({o.run_dir for o in got}) == 4


def test_local_ray_instance_gives_the_serial_results(serial, tmp_path, monkeypatch):
    pytest.importorskip("ray", reason="Ray is the optional extra pschema[ray]; not installed")
    monkeypatch.delenv("RAY_ADDRESS", raising=False)
    got = run_jobs(_specs(tmp_path), "ray", jobs=2)
    assert [o.status for o in got] == ["COMPLETED"] * 4, [o.error for o in got]
    assert _rows(got) == _rows(serial)
