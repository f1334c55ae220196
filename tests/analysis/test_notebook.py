"""docs/analysis_example.ipynb runs (nbclient, a real kernel) and its data frames are what
``pschema replay`` prints: the timeline, the memory at a step and the logged messages."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

from pschema.cli.replay import _timeline_lines  # noqa: E402
from pschema.log.timeline import StepRow  # noqa: E402

NOTEBOOK = Path(__file__).resolve().parents[2] / "docs" / "analysis_example.ipynb"

DUMP = """
import json
def _rows(df):
    return json.loads(df.to_json(orient="records", default_handler=str))
json.dump({{"steps": _rows(steps), "stages": _rows(stages), "schemas": _rows(schemas),
           "caregiver": _rows(caregiver), "words": _rows(words),
           "excitation": _rows(excitation)}}, open({path!r}, "w"))
"""


def _replay(*args: str) -> str:
    out = subprocess.run([sys.executable, "-m", "pschema", "replay", *args],
                         capture_output=True, text=True, check=True)
    return out.stdout


@pytest.fixture(scope="module")
def frames(touch_run: Path, tmp_path_factory: pytest.TempPathFactory) -> dict:
    nb = nbformat.read(NOTEBOOK, as_version=4)
    out = tmp_path_factory.mktemp("nb") / "frames.json"
    nb.cells.append(nbformat.v4.new_code_cell(DUMP.format(path=str(out))))
    old = os.environ.get("PSCHEMA_RUN")
    os.environ["PSCHEMA_RUN"] = str(touch_run)
    try:
        nbclient.NotebookClient(nb, timeout=300, kernel_name="python3",
                                resources={"metadata": {"path": str(NOTEBOOK.parent)}}).execute()
    finally:
        if old is None:
            del os.environ["PSCHEMA_RUN"]
        else:
            os.environ["PSCHEMA_RUN"] = old
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs
              if o.output_type == "error"]
    assert not errors, errors
    return json.loads(out.read_text())


def test_the_steps_frame_is_the_replay_timeline(frames: dict, touch_run: Path) -> None:
    printed = _replay(str(touch_run)).splitlines()
    rows = [StepRow(**{k: r[k] for k in StepRow.__dataclass_fields__}) for r in frames["steps"]]
    assert len(rows) > 50
    assert _timeline_lines(rows) == printed


def test_the_schemas_frame_is_the_memory_replay_prints_at_the_last_step(
        frames: dict, touch_run: Path) -> None:
    last = frames["steps"][-1]["step"]
    doc = json.loads(_replay(str(touch_run), "--at", str(last), "--format", "json"))
    assert [r["schema"] for r in frames["schemas"]] == doc["schemas"]
    assert [r["id"] for r in frames["schemas"]] == [s["id"] for s in doc["schemas"]]
    assert [r["trials"] for r in frames["schemas"]] == [s["trials"] for s in doc["schemas"]]


def test_stages_caregiver_and_excitation_are_the_logged_messages(
        frames: dict, touch_run: Path) -> None:
    msgs = [json.loads(line) for line in _replay(str(touch_run), "--format", "ndjson").splitlines()]
    ends = [m["data"]["summary"] for m in msgs
            if m["topic"] == "/curriculum/stage" and m["data"]["event"] == "end"]
    got = [{k: r[k] for k in ("stage", "schemas", "generalised", "actions", "placements",
                              "steps", "end_reason")} for r in frames["stages"]]
    assert got == [{k: e[k] for k in got[0]} for e in ends]
    acts = [m["data"] for m in msgs if m["topic"] == "/caregiver/event"]
    assert [(r["step"], r["rule"], r["response"]) for r in frames["caregiver"]] == \
        [(a["step"], a["rule"], a["response"]) for a in acts]
    sel = [m["data"] for m in msgs if m["topic"] == "/agent/excitation" and m["data"]["selected"]]
    chosen = [r for r in frames["excitation"] if r["selected"]]
    assert [(r["step"], r["schema_id"], r["excitation"]) for r in chosen] == \
        [(x["step"], x["selected"]["schema_id"], x["selected"]["excitation"]) for x in sel]
    heard = [(m["data"]["step"], w) for m in msgs if m["topic"] == "/agent/excitation"
             for w in m["data"]["words"]]
    assert [(r["step"], r["word"]) for r in frames["words"]] == heard
