"""Shared runs (``make tables``, issue 28): a job recurring across sweeps is run once, its
outcome handed to every caller under the caller's key, and one pool serves every sweep."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from pschema.log import read_log
from pschema.run import launchers
from pschema.run.launchers import job_identity, run_jobs, shared_runs
from pschema.run.sweep import plan_sweep

ROOT = Path(__file__).resolve().parents[2]
ADEPT = ROOT / "curricula" / "adept_progression.yaml"


def _specs(out: Path, variant: str):
    plan = plan_sweep(ADEPT, seeds=2, perception="state")
    return [replace(s, key=f"{variant}/{s.key}", variant=variant, out_dir=str(out / variant))
            for s in plan.specs]


def _messages(run_dir: str) -> list[tuple[str, str]]:
    return [(e.topic, e.data.decode() if isinstance(e.data, bytes) else str(e.data))
            for e in read_log(Path(run_dir) / "log.mcap").entries]


def test_identity_is_curriculum_seed_perception_and_source(tmp_path):
    a, b = _specs(tmp_path / "x", "one")
    assert job_identity(a) == job_identity(replace(a, key="k", variant="v", out_dir="/else"))
    assert job_identity(a) != job_identity(b)  # another seed
    assert job_identity(a) != job_identity(replace(a, perception="rendered"))
    assert job_identity(a) != job_identity(replace(a, config_yaml=a.config_yaml + "\n# x\n"))


def test_a_recurring_job_is_run_once_and_shared(tmp_path):
    fresh = run_jobs(_specs(tmp_path / "fresh", "alone"), "serial")
    with shared_runs(tmp_path / "shared") as shared:
        first = run_jobs(_specs(tmp_path / "a", "first"), "process", jobs=2)
        pool = shared.pool
        again = run_jobs(_specs(tmp_path / "b", "again"), "process", jobs=2)
        # one more distinct job: run on the same pool, not a new one
        plan = plan_sweep(ADEPT, seeds=1, first_seed=2, perception="state")
        third = run_jobs(plan.specs, "process", jobs=2)
        assert shared.pool is pool and pool is not None
        assert (shared.ran, shared.reused) == (3, 2)
        assert [o.key for o in again] == ["again/base/seed-0", "again/base/seed-1"]
        assert [o.variant for o in again] == ["again", "again"]
        assert [o.run_dir for o in again] == [o.run_dir for o in first]
        assert all(Path(o.run_dir).is_relative_to(tmp_path / "shared") for o in first + third)
        # the shared run is the run a job makes alone: the same rows, the same log
        assert [o.rows for o in again] == [o.rows for o in fresh]
        for s, f in zip(again, fresh, strict=True):
            assert _messages(str(s.run_dir)) == _messages(str(f.run_dir))
    assert launchers._SHARED is None
    assert shared.pool is None  # shut down with the context


def test_a_failed_job_is_not_shared(tmp_path):
    bad = replace(_specs(tmp_path, "x")[0], config_yaml="id: broken\nstages: 3\n")
    with shared_runs(tmp_path / "shared") as shared:
        one = run_jobs([bad], "serial")
        two = run_jobs([bad], "serial")
    assert one[0].status == two[0].status == "FAILED"
    assert shared.ran == 2 and shared.reused == 0


def test_progress_counts_every_spec_when_a_job_recurs_within_one_batch(tmp_path):
    # the same job asked twice in one batch runs once, but each spec is reported (review of
    # issue 28: the count stopped at the distinct jobs, short of the batch's length)
    a, b = _specs(tmp_path, "x")
    twice = replace(a, key="y/base/seed-0", variant="y")
    seen: list[tuple[str, int, int]] = []
    with shared_runs(tmp_path / "shared") as shared:
        outs = run_jobs([a, twice, b], "serial",
                        progress=lambda o, k, total: seen.append((o.key, k, total)))
    assert shared.ran == 2
    assert sorted(key for key, _, _ in seen) == sorted([a.key, twice.key, b.key])
    assert [(k, total) for _, k, total in seen] == [(1, 3), (2, 3), (3, 3)]
    assert [o.key for o in outs] == [a.key, twice.key, b.key]
    assert outs[0].run_dir == outs[1].run_dir
