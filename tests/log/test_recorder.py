"""Recording: the MCAP layout, determinism and crash safety of :class:`Recorder`."""

from __future__ import annotations

import base64
import json
from pathlib import Path

import pytest
from mcap.reader import make_reader

from pschema.errors import LogError
from pschema.log.reader import read_log
from pschema.log.topics import CONFIG_ATTACHMENT, FIXED_EPOCH, RUN_METADATA
from pschema.log.writer import Recorder
from pschema.run.events import TOPICS, ActionModel, ActionMsg, ExcitationMsg, WorldStateMsg
from tests.log.synth import CONFIG_YAML, METADATA, events, record


def _plain_messages(path: Path) -> list[tuple[str, int, bytes]]:
    with open(path, "rb") as f:
        return [
            (ch.topic, m.log_time, m.data)
            for _, ch, m in make_reader(f).iter_messages(log_time_order=True)
        ]


def test_round_trip_restores_every_message_as_its_model(tmp_path: Path) -> None:
    written = list(events(8))
    path = record(tmp_path / "log.mcap", 8)
    log = read_log(path)
    for topic in TOPICS:
        expected = [m for t, m, _ in written if t == topic]
        assert log.messages(topic) == expected, topic
    assert log.metadata["seed"] == METADATA["seed"]
    assert log.metadata["log_format"] == "1"
    assert log.attachments[CONFIG_ATTACHMENT] == CONFIG_YAML
    assert log.status == {"status": "complete", "messages": str(len(written))}
    assert not log.truncated


def test_plain_mcap_reader_finds_every_topic_with_jsonschema_and_json(log_path: Path) -> None:
    with open(log_path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert summary is not None
        assert summary.chunk_indexes, "chunked with indexes, so replay can seek"
        seen = {ch.topic: ch for ch in summary.channels.values()}
        for topic in TOPICS:
            ch = seen[topic]
            schema = summary.schemas[ch.schema_id]
            assert ch.message_encoding == "json"
            assert schema.encoding == "jsonschema"
            assert json.loads(schema.data)["title"] == TOPICS[topic].__name__
        with_messages = {ch.topic for _, ch, _ in reader.iter_messages()}
        # the synthetic run has no babble stage: /smc/map is registered, its messages are
        # tested on real runs (tests/run/test_babble.py)
        assert set(TOPICS) - {"/smc/map"} <= with_messages
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
        assert meta[RUN_METADATA]["curriculum"] == METADATA["curriculum"]
        assert [a.name for a in reader.iter_attachments()] == [CONFIG_ATTACHMENT]


def test_messages_follow_the_json_schema_of_their_topic(log_path: Path) -> None:
    jsonschema = pytest.importorskip("jsonschema")
    with open(log_path, "rb") as f:
        for schema, _, m in make_reader(f).iter_messages():
            assert schema is not None
            jsonschema.validate(json.loads(m.data), json.loads(schema.data))


def test_same_events_give_byte_identical_messages(tmp_path: Path) -> None:
    a = _plain_messages(record(tmp_path / "a" / "log.mcap", 8, images=True))
    b = _plain_messages(record(tmp_path / "b" / "log.mcap", 8, images=True))
    assert len(a) == len(b) > 0
    for i, (x, y) in enumerate(zip(a, b, strict=True)):
        assert x == y, f"message {i} differs"


def test_log_time_is_sim_time_from_the_fixed_epoch(log_path: Path) -> None:
    msgs = _plain_messages(log_path)
    first_action = next(t for topic, t, _ in msgs if topic == "/agent/action")
    assert first_action == FIXED_EPOCH + 1_020_000_000  # step 1's action at sim time 1.02 s


def test_times_on_a_topic_never_decrease(tmp_path: Path) -> None:
    with Recorder(tmp_path / "log.mcap", metadata={}) as rec:
        for t in (1.0, 0.5, 2.0):
            rec.write("/agent/action", _action(1), t)
    times = [t for _, t, _ in _plain_messages(tmp_path / "log.mcap")]
    assert times == [FIXED_EPOCH + 10**9, FIXED_EPOCH + 10**9, FIXED_EPOCH + 2 * 10**9]


def test_log_is_written_as_partial_and_renamed_on_close(tmp_path: Path) -> None:
    path = tmp_path / "log.mcap"
    rec = Recorder(path, metadata={"seed": "1"})
    rec.write("/agent/action", _action(1), 1.0)
    assert (tmp_path / "log.mcap.partial").exists() and not path.exists()
    assert rec.close() == path
    assert path.exists() and not (tmp_path / "log.mcap.partial").exists()
    assert rec.close() == path  # idempotent
    with pytest.raises(LogError, match="already closed"):
        rec.write("/agent/action", _action(2), 2.0)


def test_exception_inside_recorder_still_leaves_readable_log(tmp_path: Path) -> None:
    path = tmp_path / "log.mcap"
    with pytest.raises(RuntimeError), Recorder(path, metadata=METADATA) as rec:
        for i, (topic, msg, t) in enumerate(events(8)):
            rec.write(topic, msg, t)
            if i == 20:
                raise RuntimeError("simulator exploded")
    log = read_log(path)
    assert not log.truncated
    assert len(log.entries) == 21
    assert log.status is not None and log.status["status"] == "failed"


def test_ctrl_c_inside_recorder_marks_the_log_interrupted(tmp_path: Path) -> None:
    path = tmp_path / "log.mcap"
    with pytest.raises(KeyboardInterrupt), Recorder(path, metadata=METADATA) as rec:
        rec.write("/agent/action", _action(1), 1.0)
        raise KeyboardInterrupt
    log = read_log(path)
    assert log.status is not None and log.status["status"] == "interrupted"
    assert [m.step for m in log.messages("/agent/action")] == [1]


def test_abort_records_its_status(tmp_path: Path) -> None:
    rec = Recorder(tmp_path / "log.mcap", metadata={})
    rec.write("/agent/action", _action(1), 1.0)
    rec.abort("failed")
    assert read_log(tmp_path / "log.mcap").status == {"status": "failed", "messages": "1"}


def test_metadata_values_must_be_strings(tmp_path: Path) -> None:
    with pytest.raises(LogError, match="seed=3"):
        Recorder(tmp_path / "log.mcap", metadata={"seed": 3})  # type: ignore[dict-item]


def test_camera_frames_and_scene_use_foxglove_schemas(log_path: Path) -> None:
    with open(log_path, "rb") as f:
        got = {}
        for schema, ch, m in make_reader(f).iter_messages():
            assert schema is not None
            got.setdefault(ch.topic, (schema.name, json.loads(m.data)))
    name, img = got["/camera/eye"]
    assert name == "foxglove.CompressedImage"
    assert img["format"] == "jpeg"
    assert base64.b64decode(img["data"]).startswith(b"\xff\xd8")
    assert img["timestamp"] == {"sec": FIXED_EPOCH // 10**9 + 1, "nsec": 0}
    name, scene = got["/scene"]
    assert name == "foxglove.SceneUpdate"
    kinds = {e["id"]: (len(e["cubes"]), len(e["spheres"])) for e in scene["entities"]}
    assert kinds == {"block0": (1, 0), "hand": (0, 1)}


def test_all_compressions_read_back(tmp_path: Path) -> None:
    msg = ExcitationMsg(step=1, stage="s", candidates=[])
    for comp in ("zstd", "lz4", "none"):
        path = tmp_path / f"{comp}.mcap"
        with Recorder(path, metadata={}, compression=comp) as rec:  # type: ignore[arg-type]
            rec.write("/agent/excitation", msg, 0.0)
            rec.write(
                "/world/state",
                WorldStateMsg(step=1, stage="s", phase="before", sim_time=0, observations=[]),
                0.0,
            )
        assert read_log(path).messages("/agent/excitation") == [msg]


def _action(step: int) -> ActionMsg:
    return ActionMsg(step=step, stage="s", action=ActionModel(name="reach"), reason="untried")
