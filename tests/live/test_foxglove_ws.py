"""``pschema run --live``: real WebSocket clients (either name of the protocol) on loopback
receives exactly the messages the run's log records (docs/LIVE.md)."""

from __future__ import annotations

import asyncio
import json
import os
import re
import struct
import subprocess
import sys
from pathlib import Path

import pytest

websockets = pytest.importorskip("websockets")

from pschema.log.reader import read_log  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
CURRICULUM = REPO / "curricula" / "experiments" / "exp01_touch.yaml"
TOPICS = ("/agent/action", "/world/state")
IMAGE_TOPICS = ("/scene", "/camera/left_eye", "/camera/right_eye")


async def _client(port: int, topics: tuple[str, ...] | None, protocol: str
                  ) -> tuple[dict, dict, list[tuple[int, int, bytes]], int | None]:
    """Connect offering only ``protocol``, read the first advertisement, subscribe to
    ``topics`` (None: every channel of it) in one request and collect every messageData frame
    until the server closes (the run ended).

    Returns the first advertisement's channels by topic, the subscriptions, the frames and
    the close code the server sent."""
    uri = f"ws://127.0.0.1:{port}"
    frames: list[tuple[int, int, bytes]] = []
    async with websockets.connect(uri, subprotocols=[protocol], max_size=None) as ws:
        assert ws.subprotocol == protocol
        first: dict[str, dict] = {}
        while not first:
            msg = json.loads(await ws.recv())
            if msg.get("op") == "advertise":
                first = {c["topic"]: c for c in msg["channels"]}
        wanted = tuple(sorted(first)) if topics is None else topics
        assert all(t in first for t in wanted), sorted(first)
        subs = {i + 1: first[t] for i, t in enumerate(wanted)}
        await ws.send(json.dumps({"op": "subscribe", "subscriptions": [
            {"id": sid, "channelId": ch["id"]} for sid, ch in subs.items()]}))
        # a clean close ends the iteration; an abnormal one (no close frame) raises here
        async for frame in ws:
            if isinstance(frame, bytes) and frame[0] == 0x01:  # messageData
                sid, ts = struct.unpack_from("<IQ", frame, 1)
                frames.append((sid, ts, frame[13:]))
        code = ws.close_code
    return first, subs, frames, code


def _serve_run(tmp_path: Path, protocol: str, topics: tuple[str, ...] | None,
               *extra: str) -> tuple[dict, dict, list, int | None, Path]:
    env = {**os.environ, "PSCHEMA_FULL_ERROR": "1"}
    proc = subprocess.Popen(
        [sys.executable, "-m", "pschema", "run", str(CURRICULUM), "--perception", "state",
         "--live", "--port", "0", "--wait", "--out", str(tmp_path), "--format", "json",
         *extra],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env, cwd=tmp_path,
    )
    try:
        assert proc.stderr is not None
        port = None
        for line in proc.stderr:
            m = re.search(r"ws://127\.0\.0\.1:(\d+)", line)
            if m:
                port = int(m.group(1))
                break
        assert port is not None, "the run did not say where it serves"
        first, subs, frames, code = asyncio.run(
            asyncio.wait_for(_client(port, topics, protocol), 300))
        out, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, err
    run_dir = Path(json.loads(out)["run_dir"])
    if not run_dir.is_absolute():
        run_dir = tmp_path / run_dir
    return first, subs, frames, code, run_dir / "log.mcap"


def _assert_same_as_log(log_path: Path, subs: dict, frames: list) -> None:
    log = read_log(log_path)
    # the advertised schemas are the log's (name, encoding and the JSON Schema itself)
    for ch in subs.values():
        rec = log.channels[ch["topic"]]
        assert ch["schemaName"] == rec.schema_name
        assert ch["schemaEncoding"] == "jsonschema" and ch["encoding"] == "json"
    for sid, ch in subs.items():
        topic = ch["topic"]
        want = [(e.log_time, e.data) for e in log.entries if e.topic == topic]
        got = [(ts, data) for s, ts, data in frames if s == sid]
        assert want or topic not in TOPICS + IMAGE_TOPICS, topic
        assert got == want, f"{topic}: {len(got)} live messages, {len(want)} in the log"


@pytest.mark.parametrize("protocol", ["foxglove.websocket.v1", "foxglove.sdk.v1"])
def test_live_client_receives_what_the_log_records(tmp_path: Path, protocol: str) -> None:
    """A client offering only the old name (Lichtblick < PR #819, @foxglove/ws-protocol) and
    one offering only the SDK's both get the log's messages, byte for byte, and a clean
    close (1000) when the run ends."""
    _, subs, frames, code, log = _serve_run(tmp_path, protocol, TOPICS)
    _assert_same_as_log(log, subs, frames)
    assert code == 1000


@pytest.mark.rendered
def test_camera_and_scene_channels_are_advertised_before_the_first_frame(
        tmp_path: Path) -> None:
    """With --record-images the cameras and /scene are in the first advertisement, so a
    client subscribing to all of it gets every frame, the first included."""
    first, subs, frames, code, log = _serve_run(
        tmp_path, "foxglove.websocket.v1", None, "--record-images")
    assert set(IMAGE_TOPICS) <= set(first)
    assert set(read_log(log).channels) == set(first)
    _assert_same_as_log(log, subs, frames)
    assert code == 1000


def test_serving_and_pacing_change_nothing_in_the_log(tmp_path: Path) -> None:
    """A run served live (no client) and paced writes the same messages as a plain run."""
    from pschema.live.session import run_live
    from pschema.run.api import execute, prepare

    job = prepare(CURRICULUM, perception="state")
    plain = execute(job, tmp_path / "plain").run_dir
    live = run_live(job, tmp_path / "live", live=True, port=0, realtime=1000.0,
                    quiet=True).run_dir
    a, b = read_log(plain / "log.mcap"), read_log(live / "log.mcap")
    assert [(e.topic, e.log_time, e.data) for e in a.entries] == \
        [(e.topic, e.log_time, e.data) for e in b.entries]
