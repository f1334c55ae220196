"""``pschema.open_run`` / ``open_sweep``: a run's log and a sweep's jobs as typed DataFrames,
read lazily, topic by topic."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import pschema
from pschema.analysis import (
    CAREGIVER_COLUMNS,
    EXCITATION_COLUMNS,
    SCHEMA_COLUMNS,
    STAGE_COLUMNS,
    STEP_COLUMNS,
    WORD_COLUMNS,
)
from pschema.errors import LogError

GOLDEN = Path(__file__).resolve().parents[1] / "golden" / "small.mcap"


def _messages(path: Path, topic: str) -> list[dict]:
    from pschema.log.reader import read_log

    return [json.loads(e.data) for e in read_log(path, topics=[topic]).entries]


def test_tables_have_the_documented_columns_and_types() -> None:
    run = pschema.open_run(GOLDEN)
    for table, cols in (("steps", STEP_COLUMNS), ("schemas", SCHEMA_COLUMNS),
                        ("excitation", EXCITATION_COLUMNS), ("words", WORD_COLUMNS),
                        ("caregiver", CAREGIVER_COLUMNS), ("stages", STAGE_COLUMNS)):
        df = getattr(run, table)
        assert list(df.columns) == list(cols), table
        assert {c: str(t) for c, t in df.dtypes.items()} == cols, table
        assert len(df) > 0, table


def test_a_table_reads_only_the_topics_it_needs() -> None:
    run = pschema.open_run(GOLDEN)
    assert list(run.stages.stage) == ["learning to touch"]
    assert list(run._logs) == [("/curriculum/stage",)]  # no /world/state, no camera frames
    assert run.stages.schemas.tolist() == [4] and run.stages.generalised.tolist() == [1]


def test_words_and_the_selected_instances_are_the_logged_ones() -> None:
    run = pschema.open_run(GOLDEN)
    ex = _messages(GOLDEN, "/agent/excitation")
    assert list(zip(run.words.step, run.words.word, strict=True)) == \
        [(m["step"], w) for m in ex for w in m["words"]]
    assert len(run.words) == 4
    chosen = run.excitation[run.excitation.selected]
    assert list(zip(chosen.step, chosen.schema_id, chosen.excitation, strict=True)) == \
        [(m["step"], m["selected"]["schema_id"], m["selected"]["excitation"]) for m in ex]
    per_step = run.excitation.groupby("step").size().tolist()
    assert per_step == [len(m["candidates"]) for m in ex]


def test_caregiver_acts_carry_their_words() -> None:
    run = pschema.open_run(GOLDEN)
    assert run.caregiver.response.tolist() == ["say red block", "say red block"]
    assert run.caregiver.words.tolist() == [["red", "block"], ["red", "block"]]
    assert run.caregiver.step.tolist() == [3, 6]


def test_schemas_at_a_step_is_the_memory_then() -> None:
    run = pschema.open_run(GOLDEN)
    early, end = run.schemas_at(1), run.schemas
    assert len(early) < len(end) == 4
    assert end.set_index("id").loc[4, "kind"] == "generalised"
    assert end.set_index("id").loc[4, "parent"] == 1


def test_a_missing_run_is_one_clear_error(tmp_path: Path) -> None:
    with pytest.raises(LogError, match="no such file"):
        pschema.open_run(tmp_path / "nothing")
    with pytest.raises(LogError, match="not a sweep directory"):
        pschema.open_sweep(tmp_path)


def test_a_sweep_gives_every_job_and_its_stage_table(tmp_path: Path) -> None:
    from pschema.run.sweep import plan_sweep, run_sweep

    plan = plan_sweep(Path("exp01_touch"), seeds=2, perception="state")
    result = run_sweep(plan, tmp_path, executor="serial", jobs=1)
    sweep = pschema.open_sweep(result.sweep_dir)
    assert len(sweep) == 2
    assert sweep.runs.seed.tolist() == [0, 1]
    assert sweep.runs.status.tolist() == ["COMPLETED", "COMPLETED"]
    for seed in (0, 1):
        run = sweep.run("base", seed)
        assert run.seed == seed
        mine = sweep.stages[sweep.stages.seed == seed].drop(columns=["variant", "seed"])
        assert mine.reset_index(drop=True).equals(run.stages.reset_index(drop=True))
    assert [r.seed for r in sweep] == [0, 1]
    with pytest.raises(LogError, match="no job base/7"):
        sweep.run("base", 7)
