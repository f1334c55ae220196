"""Reproduction of Tables 5.1-5.4 and every experiment's statement, over seeds.

One session-scoped sweep (the one ``make tables`` runs: every curriculum on seeds 0-19, Exp. 3
scenario 3 on seeds 0-2, state perception, a process pool, then the language figures of
:mod:`pschema.report.language`) is shared by every test. The first
test regenerates ``results/`` from it and requires the committed files to be byte-identical —
so ``results/`` always shows what the code produces — and the others check the thesis's
claims on the distributions, with the acceptance bars of the seed-robustness work: a result
that holds on one seed is not a result.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from pschema.report import tables

pytestmark = pytest.mark.reproduction
RESULTS = Path(__file__).resolve().parents[2] / "results"


@pytest.fixture(scope="session")
def written(sweeps, tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    """results/ as ``make tables`` writes it: the tables, the language figures, then both
    readings of Fig. 5.39 and Exp. 11 against its no-words control (the session's ``sweeps``,
    tests/reproduction/conftest.py; the thesis_literal file has its own test)."""
    from pschema.report.language import write_language

    out = tmp_path_factory.mktemp("results")
    summary = tables.write_all(sweeps, out)
    write_language(out, range(20), executor="process", jobs=2)
    tables.readings_and_control(sweeps, tables.run_control(20, executor="process", jobs=2), out)
    return out, summary


def test_results_folder_is_what_make_tables_writes_byte_for_byte(written):
    out, _ = written
    made = sorted(p.name for p in out.iterdir())
    assert made, "make tables wrote nothing"
    for name in made:
        committed = RESULTS / name
        assert committed.is_file(), f"results/{name} is not committed: run `make tables`"
        assert committed.read_bytes() == (out / name).read_bytes(), (
            f"results/{name} differs from what the code produces now: run `make tables`")


def test_writing_the_same_sweeps_twice_gives_the_same_bytes(sweeps, written, tmp_path):
    out, _ = written
    tables.write_all(sweeps, tmp_path)
    for p in tmp_path.iterdir():
        if p.name == "experiments.md":  # the readings and the control are appended to it
            assert (out / p.name).read_text().startswith(p.read_text()), p.name
            continue
        assert (out / p.name).read_bytes() == p.read_bytes(), p.name


def test_every_run_of_the_sweep_completed(sweeps):
    failed = {k: {s: f["failed"] for s, f in sw.facts.items() if "failed" in f}
              for k, sw in sweeps.items()}
    assert {k: v for k, v in failed.items() if v} == {}


@pytest.mark.parametrize("table", ["table_5_3", "table_5_4"])
def test_progression_follows_the_thesis_per_stage_pattern_on_18_of_20_seeds(written, table):
    # stages end on saturation and each seed babbles its own body, so the counts are outcomes:
    # what is checked is which counts rise in which stage (Tables 5.3/5.4), not the numbers
    _, summary = written
    s = summary[table]
    assert s["seeds"] == 20
    assert s["pattern"] >= 18, s


def test_table_5_4_forms_a_stack_with_blocks_at_continuous_places_on_18_of_20_seeds(written):
    _, summary = written
    assert summary["table_5_4"]["stack_formed"] >= 18, summary["table_5_4"]


def test_progression_tables_mark_inputs_and_show_distributions(written):
    out, _ = written
    for table in ("table_5_3", "table_5_4"):
        text = (out / f"{table}.md").read_text()
        assert "| initial learning |" in text and "| input |" in text and "| outcome |" in text
        assert "step of its first generalisation" in text and "increment" in text


def test_generalised_schemas_take_the_thesis_figures_forms_on_9_of_10_seeds(written):
    # Fig. 5.3/5.7, 5.10, 5.14, 5.44 with every place drawn at random (the bar: 9 of 10, here
    # scaled to 18 of 20)
    _, summary = written
    forms = {(t, k): v for t in ("table_5_3", "table_5_4") for k, v in summary[t].items()
             if k.startswith("form ")}
    assert len(forms) == 5
    low = {k for k, v in forms.items() if v < 18}
    assert low == set(), forms


#: experiments below the bar, each with its cause (docs/REPRODUCTION.md "Remaining misses").
#: Not a floor: the test fails when one of them reaches the bar (remove it here) as when
#: another falls below it, and the miss itself is printed in results/experiments.md.
BELOW_BAR: dict[str, str] = {
    # exp09_noisy_verbs reached the bar (15/20 -> 20/20, issue 22e): a word heard while acting
    # is associated with the schema only (docs/ALGORITHMS.md, `words_while_acting`)
}


def test_every_experiment_shows_its_thesis_behaviour_on_18_of_20_seeds(written):
    _, summary = written
    exps = summary["experiments"]
    assert len(exps) >= 13
    low = {k for k, v in exps.items() if v < 18}
    assert low == set(BELOW_BAR), {k: exps[k] for k in low ^ set(BELOW_BAR)}


def test_table_5_1_scenario_1_lt_2_lt_3_and_scenario_3_has_20_times_scenario_1(written, sweeps):
    _, summary = written
    t = summary["table_5_1"]
    assert t["ordering"] is True
    assert t["scenario_3"]["schemas_mean"] >= 20 * t["scenario_1"]["schemas_mean"]
    actions = [f["rows"][-1]["actions"] for f in sweeps["scenario_3"].facts.values()]
    assert min(actions) >= 1000


def test_table_5_2_generalisation_needs_2_placements_and_no_generalisation_one_per_field(sweeps):
    # Table 5.2 measured from the memories: scenario 1 is complete after 2 placements on every
    # seed; without generalisation (scenario 2) every reachable field needs its own placement
    for n, want in ((1, lambda p: 2), (2, lambda p: p["fields"])):
        facts = sweeps[f"scenario_{n}"].facts.values()
        got = [(f["placements"]["needed"], want(f["placements"])) for f in facts]
        assert all(a == b for a, b in got), (n, got)
        assert all(f["placements"]["covered"] == f["placements"]["fields"] for f in facts)
