"""``pschema compare``: sweeps over variants x seeds, tables from existing runs, bad input."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
import yaml

from pschema.cli import main

ROOT = Path(__file__).resolve().parents[2]
ADEPT = ROOT / "curricula" / "adept_progression.yaml"


def cli(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    try:
        main([str(a) for a in args])
        code = 0
    except SystemExit as exc:
        code = int(exc.code or 0)
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.fixture(scope="module")
def sweep(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, list[dict]]:
    """base + no_generalisation, 2 seeds each, on a process pool (state perception)."""
    out = tmp_path_factory.mktemp("sweep")
    mp = pytest.MonkeyPatch()
    try:
        import io
        import sys

        buf, err = io.StringIO(), io.StringIO()
        mp.setattr(sys, "stdout", buf)
        mp.setattr(sys, "stderr", err)
        try:
            main(["compare", str(ADEPT), "--ablate", "no_generalisation", "--seeds", "2",
                  "--perception", "state", "--executor", "process", "--jobs", "2",
                  "--format", "json", "--out", str(out)])
        except SystemExit as exc:
            assert not exc.code, err.getvalue()
    finally:
        mp.undo()
    (sweep_dir,) = (out / "adept_progression").iterdir()
    return sweep_dir, json.loads(buf.getvalue())


def _table(rows: list[dict]) -> dict[tuple[str, str], dict]:
    return {(r["variant"], r["stage"]): r for r in rows}


def test_sweep_runs_every_variant_and_seed_into_one_sweep_directory(sweep):
    sweep_dir, _ = sweep
    doc = yaml.safe_load((sweep_dir / "sweep.yaml").read_text())
    assert [v["name"] for v in doc["variants"]] == ["base", "no_generalisation"]
    assert doc["seeds"] == [0, 1] and doc["status"] == "COMPLETED"
    assert len(doc["jobs"]) == 4
    for job in doc["jobs"]:
        run = sweep_dir / job["run_dir"]
        assert (run / "summary.json").exists() and (run / "log.mcap").exists()
        assert json.loads((run / "summary.json").read_text())["seed"] == job["seed"]


def test_base_variant_reproduces_table_5_3_pattern_with_thesis_values_alongside(sweep):
    # the stages end on saturation, so the counts are outcomes: the test is the per-stage
    # pattern (which counts rise in which stage), with the thesis's values shown beside them
    _, rows = sweep
    t = _table(rows)
    babbled = t[("base", "motor babbling")]["actions"]["values"]  # before the thesis's stages
    thesis = {"initial learning": (111, 0, 111), "learning to touch": (113, 1, 113),
              "learning to point": (135, 1, 135)}
    init = t[("base", "initial learning")]
    # initial learning exercises the joint grid once (an input): one schema per action
    assert [x - b for x, b in zip(init["actions"]["values"], babbled, strict=True)] == \
        init["schemas"]["values"]
    prev = init
    for stage, rises in (("learning to touch", (True, True)), ("learning to point", (True, False))):
        r = t[("base", stage)]
        assert r["n"] == 2
        for seed in range(2):
            got = (r["schemas"]["values"][seed] > prev["schemas"]["values"][seed],
                   r["generalised"]["values"][seed] > prev["generalised"]["values"][seed])
            assert got == rises, (stage, seed)
        prev = r
    for stage, (s, g, a) in thesis.items():
        assert t[("base", stage)]["thesis"] == {"schemas": s, "generalised": g, "actions": a}


def test_ablation_variant_is_its_own_row_without_the_base_thesis_values(sweep):
    _, rows = sweep
    r = _table(rows)[("no_generalisation", "learning to point")]
    assert r["generalised"]["values"] == [0, 0] and r["thesis"] == {}


def test_compare_of_existing_run_dirs_and_logs_gives_the_same_table(sweep, capsys):
    sweep_dir, rows = sweep
    code, out, _ = cli(capsys, "compare", sweep_dir, "--format", "json")
    assert code == 0 and json.loads(out) == rows
    logs = sorted(sweep_dir.glob("base.seed-*/*/*/log.mcap"))
    code, out, _ = cli(capsys, "compare", *logs, "--format", "json")
    from_logs = _table(json.loads(out))
    for stage in ("initial learning", "learning to touch", "learning to point"):
        for m in ("schemas", "generalised", "actions", "placements"):
            assert from_logs[("base", stage)][m] == _table(rows)[("base", stage)][m]


def test_csv_and_markdown_formats_have_one_row_per_stage_and_variant(sweep, capsys):
    sweep_dir, _ = sweep
    code, out, _ = cli(capsys, "compare", sweep_dir, "--format", "csv")
    lines = out.strip().splitlines()
    assert code == 0 and lines[0].startswith("variant,stage,n,schemas,thesis schemas")
    # 2 variants x 4 stages (motor babbling, then the thesis's three)
    assert len(lines) == 1 + 8
    assert re.search(r"^base,learning to point,2,[0-9.]+ ± [0-9.]+,135,", out, re.M), out
    code, out, _ = cli(capsys, "compare", sweep_dir, "--format", "markdown")
    assert out.count("\n") == 2 + 8


def test_a_failing_job_is_reported_and_exit_code_is_3_while_the_others_complete(
    tmp_path, capsys, monkeypatch
):
    # a job that fails at run time (input errors are caught before any job starts): the
    # runner of the variant marked below raises, as a body refusing a placement would
    from pschema.errors import EmbodimentError
    from pschema.run.loop import Runner

    real = Runner.run

    def run(self):  # type: ignore[no-untyped-def]
        if self.cur.description == "fails":
            raise EmbodimentError("no placement 'nowhere' in this scene")
        return real(self)

    monkeypatch.setattr(Runner, "run", run)
    bad = tmp_path / "bad_place.yaml"
    bad.write_text("description: fails\n")
    code, out, err = cli(capsys, "compare", ADEPT, "--ablate", bad, "--perception", "state",
                         "--format", "csv", "--out", tmp_path / "runs")
    assert code == 3
    assert re.search(r"^base,learning to point,1,\d+,135,", out, re.M), out
    assert "bad_place,seed 0,0" in out and "FAILED" in out and "nowhere" in out
    assert "1 job(s) failed" in err
    doc = yaml.safe_load(next((tmp_path / "runs").glob("*/*/sweep.yaml")).read_text())
    assert doc["status"] == "PARTIAL"
    assert [j["status"] for j in doc["jobs"]] == ["COMPLETED", "FAILED"]


def test_unknown_ablation_suggests_the_closest_and_runs_nothing(tmp_path, capsys):
    code, out, err = cli(capsys, "compare", ADEPT, "--ablate", "no_generalisaton",
                         "--out", tmp_path)
    assert code == 2 and out == ""
    assert err.startswith("Error: ") and "did you mean 'no_generalisation'?" in err
    assert err.count("\n") == 1 and not any(tmp_path.iterdir())


def test_a_bad_second_variant_stops_the_sweep_before_any_job_starts(tmp_path, capsys):
    bad = tmp_path / "grasp.yaml"  # the Adept curriculum has no grasping stage
    bad.write_text('stages:\n  "learning to grasp": {end: {max_steps: 3}}\n')
    code, _, err = cli(capsys, "compare", ADEPT, "--ablate", "no_generalisation", "--ablate",
                       bad, "--out", tmp_path / "runs")
    assert code == 2 and "unknown stage 'learning to grasp'" in err and err.count("\n") == 1
    assert not (tmp_path / "runs").exists()


def test_a_run_directory_without_summary_is_a_one_line_error(tmp_path, capsys):
    code, out, err = cli(capsys, "compare", tmp_path)
    assert code == 2 and out == ""
    assert err == f"Error: {tmp_path}: no summary.json (not a pschema run directory, or a run " \
                  "still going)\n"


def test_runs_of_different_curricula_cannot_be_mixed(sweep, tmp_path, capsys):
    sweep_dir, _ = sweep
    other = tmp_path / "other"
    other.mkdir()
    (other / "summary.json").write_text(json.dumps(
        {"curriculum": "icub_stacking", "seed": 0, "status": "COMPLETED", "stages": []}))
    code, _, err = cli(capsys, "compare", sweep_dir, other)
    assert code == 2
    assert err.startswith("Error: cannot compare runs of different curricula: adept_progression, "
                          "icub_stacking")


def test_sweep_options_need_a_curriculum_file(sweep, capsys):
    sweep_dir, _ = sweep
    code, _, err = cli(capsys, "compare", sweep_dir, "--ablate", "no_stages")
    assert code == 2 and "--ablate needs a curriculum file" in err


def test_unknown_executor_and_format_are_usage_errors(capsys):
    code, _, err = cli(capsys, "compare", ADEPT, "--executor", "slurm")
    assert code == 2 and "unknown executor 'slurm'" in err
    code, _, err = cli(capsys, "compare", ADEPT, "--format", "xml")
    assert code == 2 and "unknown format 'xml'" in err
