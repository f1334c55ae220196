"""``pschema run --live``: the run's topics over the Foxglove WebSocket protocol (docs/LIVE.md).

The server is a tap on the :class:`~pschema.log.writer.Recorder`: every message the log
records (same topic, same JSON Schema, same bytes, same log time) is logged on a
``foxglove-sdk`` channel of its own context, so a live view shows exactly what the log holds.
Clients connect to a :class:`~pschema.live.bridge.ProtocolBridge` in front of the SDK server,
which accepts the protocol under its old name too (``foxglove.websocket.v1``) and closes
cleanly (code 1000) at the run's end. Nothing here changes what is recorded.
"""

from __future__ import annotations

import threading
import time
from pathlib import Path
from typing import Any

from pschema.errors import UsageError

#: The shipped Foxglove layout (3-D scene, cameras, excitation plot, schema events, words and
#: the caregiver's acts): in Foxglove, Layouts -> Import from file (docs/LIVE.md).
LAYOUT = Path(__file__).resolve().parents[1] / "data" / "foxglove_layout.json"


class LiveServer:
    """A Foxglove WebSocket server fed by a recorder's tap.

    Args:
        host: interface to bind (loopback by default: a run is not published to the network
            unless asked).
        port: TCP port; 0 picks a free one (see :attr:`port`).
    """

    def __init__(self, host: str = "127.0.0.1", port: int = 8765) -> None:
        import foxglove
        from foxglove.websocket import Capability

        self._foxglove = foxglove
        self.context = foxglove.Context()
        self._subscribed = threading.Event()
        self._last_subscribe = 0.0
        self.subscriptions: set[str] = set()
        from pschema.live.bridge import ProtocolBridge

        # the SDK server listens on a private loopback port; clients reach it via the bridge
        self.server = foxglove.start_server(
            name="pschema", host="127.0.0.1", port=0, context=self.context,
            capabilities=[Capability.Time], server_listener=self,  # type: ignore[arg-type]
            message_backlog_size=1 << 16,  # a slow client is not dropped messages
        )
        try:
            self.bridge = ProtocolBridge(host, port, int(self.server.port))
        except OSError as exc:
            self.server.stop()
            raise UsageError(f"--live: cannot serve on {host}:{port}: {exc.strerror or exc}"
                             ) from None
        self.host = host
        self._channels: dict[str, Any] = {}
        self.messages = 0

    @property
    def port(self) -> int:
        return self.bridge.port

    @property
    def url(self) -> str:
        return f"ws://{self.host}:{self.port}"

    # -- foxglove ServerListener -------------------------------------------------------------
    def on_subscribe(self, client: Any, channel: Any) -> None:
        self.subscriptions.add(str(channel.topic))
        self._last_subscribe = time.monotonic()
        self._subscribed.set()

    def on_unsubscribe(self, client: Any, channel: Any) -> None:
        self.subscriptions.discard(str(channel.topic))

    def wait_for_client(self, settle: float = 0.5, timeout: float | None = None) -> bool:
        """Block until a client subscribed to something and then subscribed to nothing more
        for ``settle`` seconds (a Foxglove layout subscribes panel by panel)."""
        if not self._subscribed.wait(timeout):
            return False
        while time.monotonic() - self._last_subscribe < settle:
            time.sleep(settle / 5)
        return True

    # -- the recorder's tap -----------------------------------------------------------------
    def advertise(self, topic: str, schema_name: str, schema: bytes) -> Any:
        ch = self._channels.get(topic)
        if ch is None:
            fg = self._foxglove
            ch = self._channels[topic] = fg.Channel(
                topic, message_encoding="json", context=self.context,
                schema=fg.Schema(name=schema_name, encoding="jsonschema", data=schema),
            )
        return ch

    def __call__(self, topic: str, schema_name: str, schema: bytes, log_time: int,
                 data: bytes) -> None:
        self.advertise(topic, schema_name, schema).log(data, log_time=log_time)
        self.server.broadcast_time(log_time)
        self.messages += 1

    def close(self) -> None:
        """End the session: every message logged so far reaches the clients, then each gets a
        close frame (1000, "the run ended")."""
        for ch in self._channels.values():
            ch.close()
        self.server.stop()
        self.bridge.close()


class Pacer:
    """A recorder tap that paces a run (``--realtime FACTOR``): simulated time passes at most
    ``factor`` times as fast as wall-clock time. Time spent elsewhere (a person at the
    prompt) is not made up for: the clock restarts."""

    def __init__(self, factor: float = 1.0) -> None:
        if factor <= 0:
            raise UsageError(f"--realtime must be more than 0, not {factor}")
        self.factor = factor
        self._anchor: tuple[int, float] | None = None

    def __call__(self, topic: str, schema_name: str, schema: bytes, log_time: int,
                 data: bytes) -> None:
        now = time.monotonic()
        if self._anchor is None:
            self._anchor = (log_time, now)
            return
        t0, w0 = self._anchor
        due = w0 + (log_time - t0) / 1e9 / self.factor
        if due > now:
            time.sleep(due - now)
        elif now - due > 0.5:  # behind (the run waited): restart the clock here
            self._anchor = (log_time, now)
