"""``pschema replay``: timeline, --at, --topics, formats, ranges, plots, bad input, truncation."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from mcap.writer import Writer

from pschema.errors import LogError
from pschema.log.memory import memory_at
from pschema.log.reader import read_log
from pschema.log.writer import Recorder
from tests.log.conftest import Cli
from tests.log.synth import CONFIG_YAML, GENERALISE_AT, METADATA, events, record


def test_timeline_has_one_row_per_step_with_its_columns(cli: Cli, log_path: Path) -> None:
    code, out, err = cli("replay", log_path)
    assert code == 0, err
    lines = out.splitlines()
    assert lines[0].split() == [
        "step",
        "stage",
        "action",
        "schema",
        "excitation",
        "created",
        "caregiver",
        "words",
    ]
    rows = [ln for ln in lines[2:] if ln.strip()]
    assert len(rows) == 8
    step3 = rows[2]
    assert "reach(x=3, y=-66)" in step3 and "#1 touching" in step3 and "0.897" in step3
    assert "#3" in step3 and "say red block" in step3 and step3.endswith("red block")
    assert "#4g" in rows[GENERALISE_AT - 1]  # created by generalisation
    assert "8 steps" in err


def test_run_directory_means_its_log(cli: Cli, log_path: Path) -> None:
    code, out, _ = cli("replay", log_path.parent)
    assert code == 0 and "reach(x=8, y=-66)" in out


def test_at_shows_the_generalised_schema_with_its_variables(cli: Cli, log_path: Path) -> None:
    code, out, err = cli("replay", log_path, "--at", GENERALISE_AT)
    assert code == 0, err
    assert "Pre-conditions" in out and "Action" in out and "Post-conditions" in out
    assert "#4 generalised (from #1)" in out
    assert "visual(colour=$x, id=$y)" in out and "touch(id=$y)" in out
    assert "4 schemas after step 4" in err


def test_at_before_the_generalisation_has_only_specific_schemas(cli: Cli, log_path: Path) -> None:
    code, out, _ = cli("replay", log_path, "--at", GENERALISE_AT - 1, "--format", "json")
    assert code == 0
    doc = json.loads(out)
    assert [s["id"] for s in doc["schemas"]] == [1, 2, 3]
    assert all("$" not in json.dumps(s["pre"]) for s in doc["schemas"])


def test_memory_at_follows_updates_and_matches_the_stage_snapshot(log_path: Path) -> None:
    log = read_log(log_path)
    assert memory_at(log, 5)[4]["trials"] == 3  # generalised with 2, updated once at step 5
    assert memory_at(log, 7)[4]["trials"] == 5
    snapshot = log.messages("/agent/schemas")[-1]
    assert snapshot.kind == "snapshot" and snapshot.memory is not None
    rebuilt = memory_at(log, 8)
    assert list(rebuilt.values()) == snapshot.memory["schemas"]


def test_memory_at_without_snapshots_replays_events_from_the_start(tmp_path: Path) -> None:
    path = tmp_path / "log.mcap"
    with Recorder(path, metadata=METADATA) as rec:
        for topic, msg, t in events(8):
            if getattr(msg, "kind", None) != "snapshot":
                rec.write(topic, msg, t)
    assert memory_at(read_log(path), 8)[4]["trials"] == 6


def test_topics_lists_counts_and_schema_names(cli: Cli, log_path: Path) -> None:
    code, out, _ = cli("replay", log_path, "--topics")
    assert code == 0
    rows = {ln.split()[0]: ln.split() for ln in out.splitlines()[2:]}
    assert rows["/agent/action"][1:] == ["pschema.ActionMsg", "jsonschema/json", "8"]
    assert rows["/world/state"][-1] == "16"
    assert rows["/camera/eye"][1] == "foxglove.CompressedImage"
    assert rows["/scene"][1] == "foxglove.SceneUpdate"
    code, out, _ = cli("replay", log_path, "--topics", "--format", "json")
    assert json.loads(out)["/agent/excitation"]["messages"] == 8


def test_ndjson_is_one_message_per_line_within_the_step_range(cli: Cli, log_path: Path) -> None:
    code, out, _ = cli("replay", log_path, "--format", "ndjson", "--from", "3", "--to", "4")
    assert code == 0
    msgs = [json.loads(line) for line in out.splitlines()]
    steps = {m["data"]["step"] for m in msgs if "step" in m["data"]}
    assert steps == {3, 4}
    assert {m["topic"] for m in msgs} >= {"/agent/action", "/camera/eye", "/scene"}
    assert [m["log_time"] for m in msgs] == sorted(m["log_time"] for m in msgs)


def test_range_in_seconds_selects_by_sim_time(cli: Cli, log_path: Path) -> None:
    code, out, _ = cli("replay", log_path, "--from", "5s", "--to", "6.1s")
    assert code == 0
    rows = [ln.split()[0] for ln in out.splitlines()[2:] if ln.strip()]
    assert rows == ["5", "6"]


def test_json_dump_holds_metadata_topics_and_messages(cli: Cli, log_path: Path) -> None:
    code, out, _ = cli("replay", log_path, "--format", "json")
    doc = json.loads(out)
    assert doc["format"] == "pschema.log.dump"
    assert doc["metadata"]["seed"] == "7"
    assert doc["status"]["status"] == "complete"
    assert len(doc["messages"]) == sum(t["messages"] for t in doc["topics"].values())


@pytest.mark.parametrize("kind", ["excitation", "words"])
def test_plots_write_png_files(cli: Cli, log_path: Path, tmp_path: Path, kind: str) -> None:
    out_png = tmp_path / f"{kind}.png"
    code, _, err = cli("replay", log_path, "--plot", kind, "-o", out_png)
    assert code == 0, err
    assert out_png.read_bytes().startswith(b"\x89PNG")
    assert f"wrote {out_png}" in err


def test_plot_without_output_is_a_usage_error(cli: Cli, log_path: Path) -> None:
    code, _, err = cli("replay", log_path, "--plot", "words")
    assert (code, err) == (2, "Error: --plot needs -o FILE.png\n")


# -- bad input ---------------------------------------------------------------------------------


def test_not_mcap_is_a_one_line_error(cli: Cli, tmp_path: Path) -> None:
    bad = tmp_path / "notes.mcap"
    bad.write_text("hello")
    code, out, err = cli("replay", bad)
    assert (code, out, err) == (2, "", f"Error: {bad}: not an MCAP file\n")


def test_mcap_from_another_tool_is_a_one_line_error(cli: Cli, tmp_path: Path) -> None:
    other = tmp_path / "other.mcap"
    with open(other, "wb") as f:
        w = Writer(f)
        w.start()
        sid = w.register_schema("x", "jsonschema", b"{}")
        cid = w.register_channel("/chatter", "json", sid)
        w.add_message(cid, 0, b"{}", 0)
        w.finish()
    code, _, err = cli("replay", other)
    assert code == 2
    assert (
        err
        == f"Error: {other}: an MCAP file without pschema.run metadata (not written by pschema)\n"
    )


def test_missing_file_is_a_one_line_error(cli: Cli, tmp_path: Path) -> None:
    code, _, err = cli("replay", tmp_path / "nope.mcap")
    assert (code, err) == (2, f"Error: {tmp_path / 'nope.mcap'}: no such file\n")


def test_step_beyond_the_end_is_a_one_line_error(cli: Cli, log_path: Path) -> None:
    code, out, err = cli("replay", log_path, "--at", "99")
    assert (code, out) == (2, "")
    assert err == f"Error: {log_path}: step 99 is beyond the end of the log (steps 1..8)\n"


def test_bad_range_is_a_one_line_error(cli: Cli, log_path: Path) -> None:
    code, _, err = cli("replay", log_path, "--from", "soon")
    assert code == 2
    assert err == "Error: --from 'soon': expected a step (e.g. 120) or seconds (e.g. 12.5s)\n"


# -- truncation --------------------------------------------------------------------------------


def _big_log(tmp_path: Path) -> Path:
    return record(tmp_path / "big" / "log.mcap", 60, chunk_size=16 * 1024, candidates=20)


def test_truncated_log_is_recovered_and_replay_exits_3(cli: Cli, tmp_path: Path) -> None:
    full = _big_log(tmp_path)
    total = len(read_log(full).entries)
    cut = tmp_path / "cut.mcap"
    data = full.read_bytes()
    cut.write_bytes(data[: len(data) // 2])  # a crash mid-chunk
    log = read_log(cut)
    assert log.truncated and 0 < len(log.entries) < total
    assert log.metadata["seed"] == METADATA["seed"]  # metadata is written first
    assert log.attachments["config.resolved.yaml"] == CONFIG_YAML
    code, out, err = cli("replay", cut)
    assert code == 3
    assert "reach(x=1, y=-66)" in out  # what could be read is shown
    assert err.splitlines()[-1] == (
        f"Error: {cut}: truncated log (the run stopped mid-chunk): recovered "
        f"{len(log.entries)} messages; the rest is lost"
    )


def test_every_cut_point_recovers_without_crashing(tmp_path: Path) -> None:
    full = _big_log(tmp_path)
    data = full.read_bytes()
    cut = tmp_path / "cut.mcap"
    counts = []
    for frac in (0.1, 0.3, 0.5, 0.7, 0.9, 0.99):
        cut.write_bytes(data[: int(len(data) * frac)])
        counts.append(len(read_log(cut).entries))
    assert counts == sorted(counts) and counts[-1] > counts[0]


def test_partial_log_of_a_killed_run_is_recoverable(cli: Cli, tmp_path: Path) -> None:
    path = tmp_path / "run" / "log.mcap"
    rec = Recorder(path, metadata=METADATA, chunk_size=8 * 1024)
    for topic, msg, t in events(40, candidates=20):
        rec.write(topic, msg, t)
    rec._file.flush()
    killed = tmp_path / "killed"
    killed.mkdir()
    shutil.copy(rec.partial, killed / "log.mcap.partial")  # as SIGKILL would leave it
    rec.close()
    code, _, err = cli("replay", killed / "log.mcap")
    assert code == 2 and "log.mcap.partial exists (an unfinished run)" in err
    code, _, err = cli("replay", killed / "log.mcap.partial")
    assert code == 3 and "recovered" in err


def test_truncated_other_tool_file_is_still_rejected(tmp_path: Path) -> None:
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(b"\x89MCAP0\r\n\x01")
    with pytest.raises(LogError, match="no pschema.run metadata"):
        read_log(cut)


# -- verify ------------------------------------------------------------------------------------


def test_verify_reproduces_a_real_run(cli: Cli, tmp_path: Path) -> None:
    from pschema.curriculum import load_curriculum, resolved_yaml
    from pschema.run.api import run_to_dir

    root = Path(__file__).resolve().parents[2]
    config = resolved_yaml(load_curriculum(root / "curricula/icub_stacking.yaml"))
    config = config.replace("perception: rendered", "perception: state")
    run_dir = run_to_dir(config, seed=3, out=tmp_path, quiet=True)
    code, out, err = cli("replay", Path(run_dir) / "log.mcap", "--verify")
    assert code == 0, err
    assert out.startswith("reproduced: ")


def test_compare_reports_the_first_differing_field(tmp_path: Path) -> None:
    from pschema.log.verify import compare

    a = read_log(record(tmp_path / "a.mcap", 6))
    b_path = tmp_path / "b.mcap"
    with Recorder(b_path, metadata=METADATA) as rec:
        for topic, msg, t in events(6):
            if topic == "/agent/action" and msg.step == 5:  # type: ignore[attr-defined]
                msg = msg.model_copy(update={"reason": "bored"})
            rec.write(topic, msg, t)
    diff = compare(a, read_log(b_path))
    assert diff is not None and diff.topic == "/agent/action"
    assert str(diff).endswith('reason: recorded "excitation", re-run "bored" at step 5')
    assert compare(a, a) is None
