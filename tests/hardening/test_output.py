"""What a user reads: the run table when piped, ``--format json|csv``, the excitation plot."""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import pytest

from pschema.cli import main
from pschema.log import read_log
from pschema.log.plots import _stage_spans, _with_gaps

TWO = """id: two_stages_with_a_long_name_to_be_wider_than_eighty_columns
robot: {scene: icub, perception: state, objects: [blue]}
stages:
  - name: babbling with a rather long stage name
    end: {all_actions_tried: true, max_steps: 60}
  - name: playing with the blue block for a while
    caregiver:
      - when: {stage_start: true}
        do: {place: {object: blue, at: random_unused, region: reachable}}
      - when: {every: 4}
        do: {say: {words: look}}
    end: {max_steps: 12}
"""


def _main(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    capsys.readouterr()
    try:
        main(list(argv))
        code = 0
    except SystemExit as exc:
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture
def run_dir(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "two.yaml").write_text(TWO)
    return tmp_path


def test_the_run_table_piped_is_plain_text_with_every_column_uncut(run_dir, capsys) -> None:
    code, out, err = _main(capsys, "run", "two.yaml", "--quiet")
    assert code == 0, err
    lines = out.splitlines()
    (summary,) = run_dir.glob("runs/*/*/summary.json")
    stages = json.loads(summary.read_text())["stages"]
    assert lines[0].startswith(str(summary.parent.relative_to(run_dir)))
    assert lines[1].split()[:7] == ["stage", "schemas", "generalised", "actions", "placements",
                                    "steps", "ended"]
    assert "…" not in out and "\x1b[" not in out  # nothing truncated, no terminal codes
    for row, st in zip(lines[3:], stages, strict=True):
        assert row.startswith(st["stage"]) and row.rstrip().endswith(st["end_reason"])
        assert f" {st['actions']} " in f" {row} "


def test_run_format_json_and_csv_give_the_summary_rows(run_dir, capsys) -> None:
    code, out, _ = _main(capsys, "run", "two.yaml", "--quiet", "--format", "json")
    doc = json.loads(out)
    summary = json.loads((Path(doc["run_dir"]) / "summary.json").read_text())
    assert code == 0 and doc["status"] == "COMPLETED" and doc["stages"] == summary["stages"]
    code, out, _ = _main(capsys, "run", "two.yaml", "--quiet", "--format", "csv")
    rows = list(csv.DictReader(io.StringIO(out)))
    assert [r["stage"] for r in rows] == [s["stage"] for s in summary["stages"]]
    assert [int(r["actions"]) for r in rows] == [s["actions"] for s in summary["stages"]]


def test_missing_steps_break_the_plotted_line() -> None:
    xs, idx = _with_gaps([1, 2, 3, 7, 8])
    assert [x for x in xs if not math.isnan(x)] == [1, 2, 3, 7, 8]
    assert math.isnan(xs[3]) and idx == [0, 1, 2, -1, 3, 4]
    assert not any(math.isnan(x) for x in _with_gaps([4, 5, 6])[0])


def test_the_excitation_plot_has_the_stages_and_is_written(run_dir, capsys) -> None:
    code, out, err = _main(capsys, "run", "two.yaml", "--quiet", "--format", "json")
    run = Path(json.loads(out)["run_dir"])
    spans = _stage_spans(read_log(run / "log.mcap"))
    summary = json.loads((run / "summary.json").read_text())["stages"]
    assert [s for s, _, _ in spans] == [s["stage"] for s in summary]
    assert [last - first + 1 for _, first, last in spans] == [s["steps"] for s in summary]
    code, _, err = _main(capsys, "replay", str(run), "--plot", "excitation", "-o", "e.png")
    assert code == 0, err
    assert (run_dir / "e.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_foxglove_doc_names_the_scene_entity_ids_and_cameras_the_log_has(run_dir) -> None:
    from pschema.run.api import execute, prepare

    res = execute(prepare(run_dir / "two.yaml", record_images=True), run_dir / "runs")
    log = read_log(res.run_dir / "log.mcap")
    ids = {e["id"] for m in log.entries if m.topic == "/scene" for e in m.json()["entities"]}
    cams = {t for t in log.channels if t.startswith("/camera/")}
    assert ids == {"effector", "blue"} and cams == {"/camera/left_eye", "/camera/right_eye"}
    doc = (Path(__file__).resolve().parents[2] / "docs/FOXGLOVE.md").read_text()
    for name in (*ids, *cams):
        assert f"`{name}`" in doc, name
