"""The perception-agreement report compares what it says it compares (pschema.report.agreement)."""

from __future__ import annotations

from pathlib import Path

import pytest

from pschema.report import agreement
from pschema.run.api import execute, prepare

ROOT = Path(__file__).resolve().parents[2]


def _row(stage: str, actions: int, end: str, schemas: int = 0) -> dict:
    return {"stage": stage, "schemas": schemas, "generalised": 0, "actions": actions,
            "placements": 0, "steps": 7, "end_reason": end}


def test_a_babbling_stage_is_compared_by_its_counts_not_by_how_it_ended() -> None:
    # eye babbling learns from what the eye sees: rendered saturates at another step than state
    a = [_row("eye saccades", 0, "saturation"), _row("initial learning", 50, "all_actions_tried")]
    b = [_row("eye saccades", 0, "max_steps"), _row("initial learning", 50, "all_actions_tried")]
    assert agreement.table_of(a) == agreement.table_of(b)
    c = [_row("eye saccades", 0, "max_steps"), _row("initial learning", 50, "max_steps")]
    assert agreement.table_of(a) != agreement.table_of(c)


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    out = tmp_path_factory.mktemp("runs")
    dirs = []
    for seed in (0, 1, 0):
        job = prepare(ROOT / "curricula" / "experiments" / "exp01_touch_adept.yaml", seed=seed,
                      perception="state")
        res = execute(job, out / f"s{seed}-{len(dirs)}")
        dirs.append(Path(res.run_dir))
    return dirs


def test_the_same_run_twice_has_no_first_difference(two_runs: list[Path]) -> None:
    assert agreement.first_difference(two_runs[0], two_runs[2]) is None


def test_runs_that_differ_name_the_stage_step_and_topic_of_the_first_difference(two_runs: list[Path]) -> None:
    # seeds 0 and 1 number their visual fields differently from the first step on
    where = agreement.first_difference(two_runs[0], two_runs[1])
    assert where is not None
    assert where.startswith("'") and " step " in where and "/world/state" in where, where
