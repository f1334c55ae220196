"""``pschema run --live``: a real WebSocket client speaking foxglove.websocket.v1 on loopback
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
PROTOCOLS = ["foxglove.sdk.v1", "foxglove.websocket.v1"]


async def _client(port: int, topics: tuple[str, ...]) -> tuple[dict, list[tuple[int, int, bytes]]]:
    """Connect (offering the protocol under both its names), read the advertisement, subscribe to ``topics`` in one request and collect
    every messageData frame until the server closes (the run ended)."""
    uri = f"ws://127.0.0.1:{port}"
    frames: list[tuple[int, int, bytes]] = []
    # foxglove-sdk names the foxglove.websocket.v1 protocol foxglove.sdk.v1 (same frames)
    async with websockets.connect(uri, subprotocols=PROTOCOLS, max_size=None) as ws:
        assert ws.subprotocol in PROTOCOLS
        channels: dict[str, dict] = {}
        while not all(t in channels for t in topics):
            msg = json.loads(await ws.recv())
            if msg.get("op") == "advertise":
                channels.update({c["topic"]: c for c in msg["channels"]})
        subs = {i + 1: channels[t] for i, t in enumerate(topics)}
        await ws.send(json.dumps({"op": "subscribe", "subscriptions": [
            {"id": sid, "channelId": ch["id"]} for sid, ch in subs.items()]}))
        try:
            async for frame in ws:
                if isinstance(frame, bytes) and frame[0] == 0x01:  # messageData
                    sid, ts = struct.unpack_from("<IQ", frame, 1)
                    frames.append((sid, ts, frame[13:]))
        except websockets.ConnectionClosed:
            pass
    return {sid: ch for sid, ch in subs.items()}, frames


def test_live_client_receives_what_the_log_records(tmp_path: Path) -> None:
    env = {**os.environ, "PSCHEMA_FULL_ERROR": "1"}
    proc = subprocess.Popen(
        [sys.executable, "-m", "pschema", "run", str(CURRICULUM), "--perception", "state",
         "--live", "--port", "0", "--wait", "--out", str(tmp_path), "--format", "json"],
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
        subs, frames = asyncio.run(asyncio.wait_for(_client(port, TOPICS), 120))
        out, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, err
    run_dir = Path(json.loads(out)["run_dir"])
    if not run_dir.is_absolute():
        run_dir = tmp_path / run_dir
    log = read_log(run_dir / "log.mcap")

    # the advertised schemas are the log's (name, encoding and the JSON Schema itself)
    for ch in subs.values():
        rec = log.channels[ch["topic"]]
        assert ch["schemaName"] == rec.schema_name
        assert ch["schemaEncoding"] == "jsonschema" and ch["encoding"] == "json"
    for sid, ch in subs.items():
        topic = ch["topic"]
        want = [(e.log_time, e.data) for e in log.entries if e.topic == topic]
        got = [(ts, data) for s, ts, data in frames if s == sid]
        assert want, topic
        assert got == want, f"{topic}: {len(got)} live messages, {len(want)} in the log"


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
