"""Reproduction of the thesis's Tables 5.1-5.4 and the orderings of Fig. 5.31-5.32, 5.38-5.41.

One module-scoped set of real runs (state perception, seed 0, on a process pool) is shared by
every test; Exp. 3 scenario 3 is the long pole (several minutes on 2 cores).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from pschema.curriculum.thesis import load_thesis_results
from pschema.report import tables

pytestmark = pytest.mark.reproduction


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict:
    return tables.run_all(tmp_path_factory.mktemp("thesis"), executor="process", jobs=2)


@pytest.fixture(scope="module")
def scenarios(runs: dict) -> list[tables.ScenarioResult]:
    return tables.scenario_results(runs, tables.reachable_fields())


@pytest.mark.parametrize("table,key", [("table_5_3", "table_5_3"), ("table_5_4", "table_5_4")])
def test_progression_schemas_and_generalised_per_stage_equal_the_thesis(runs, table, key):
    thesis = load_thesis_results()[table]["rows"]
    rows = runs[key].rows
    assert [r["stage"] for r in rows] == [t["stage"] for t in thesis]
    for r, t in zip(rows, thesis, strict=True):
        assert (r["schemas"], r["generalised"]) == (t["schemas"], t["generalised"]), r["stage"]
        assert r["actions"] >= r["schemas"]  # actions are reported, cumulative


def test_table_5_3_actions_equal_the_thesis(runs):
    thesis = load_thesis_results()["table_5_3"]["rows"]
    assert [r["actions"] for r in runs["table_5_3"].rows] == [t["actions"] for t in thesis]


def test_table_5_1_scenario_1_lt_2_lt_3_in_schemas(scenarios):
    s1, s2, s3 = (s.schemas for s in scenarios)
    assert s1 < s2 < s3


def test_table_5_1_scenario_3_has_at_least_20_times_the_schemas_of_scenario_1(scenarios):
    assert scenarios[2].schemas >= 20 * scenarios[0].schemas


def test_table_5_1_scenario_3_needs_thousands_of_actions(scenarios):
    assert scenarios[2].actions >= 1000 > scenarios[0].actions


def test_table_5_2_scenario_1_needs_2_placements(scenarios):
    assert scenarios[0].placements_needed == 2


def test_table_5_2_scenarios_2_and_3_need_one_placement_per_reachable_field(scenarios):
    for s in scenarios[1:]:
        assert s.placements_needed == s.reachable_fields == 52


def test_make_tables_writes_every_results_file(runs, scenarios, tmp_path: Path):
    tables.write_progression(tmp_path / "table_5_3.md", "table_5_3", runs["table_5_3"], "")
    tables.write_table_5_1(tmp_path / "table_5_1.md", scenarios)
    tables.write_table_5_2(tmp_path / "table_5_2.md", scenarios)
    assert "| learning to point | 135 | 135 |" in (tmp_path / "table_5_3.md").read_text()
    assert "19244" in (tmp_path / "table_5_1.md").read_text()
    # the language figures come from runs: pschema.report.language, tested in tests/language


def test_fig_5_31_5_32_5_38_41_orderings_hold():
    from pschema.report import figures as f

    ok = f.orderings(f.fig_5_31(), f.fig_5_32(), f.fig_5_38_41())
    assert ok == {k: True for k in ("fig_5_31", "fig_5_32", "fig_5_38", "fig_5_39", "fig_5_40",
                                    "fig_5_41")}
