"""Jobs of one sweep that share an output folder (``make tables`` runs every seed of a
curriculum into one folder) each run their own seed: a finished run of another seed is never
taken for this job's (docs/ARCHITECTURE.md §8; the resume of a killed worker's job looks for
*its* run only)."""

from __future__ import annotations

import json
from pathlib import Path

from pschema.run.launchers import JobSpec, run_jobs
from pschema.run.sweep import plan_sweep

CURRICULUM = Path(__file__).resolve().parents[2] / "curricula" / "experiments" / "exp01_touch.yaml"


def test_every_seed_of_a_shared_folder_is_run_and_reported_as_itself(tmp_path: Path) -> None:
    plan = plan_sweep(CURRICULUM, seeds=3, perception="state")
    specs = [JobSpec(f"touch/seed-{s.seed}", "touch", s.config_yaml, s.source, s.seed,
                     s.perception, str(tmp_path / "touch")) for s in plan.specs]
    outcomes = run_jobs(specs, "serial")
    assert [o.status for o in outcomes] == ["COMPLETED"] * 3
    dirs = [Path(str(o.run_dir)) for o in outcomes]
    assert len(set(dirs)) == 3  # three runs, not one reported three times
    seeds = [json.loads((d / "manifest.json").read_text())["seed"] for d in dirs]
    assert seeds == [o.seed for o in outcomes] == [0, 1, 2]
    assert len(list((tmp_path / "touch").glob("*/*/log.mcap"))) == 3
