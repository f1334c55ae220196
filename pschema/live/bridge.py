"""Every Foxglove client: one address that speaks the protocol under all of its names.

``foxglove-sdk`` (0.30) negotiates the Foxglove WebSocket protocol only under its current
names, ``foxglove.sdk.v1`` / ``foxglove.sdk.v1.1``; a client offering only the older
``foxglove.websocket.v1`` (Lichtblick before its PR #819, old Foxglove Studio,
``@foxglove/ws-protocol``) gets HTTP 400. The frames are the same under every name, so
:class:`ProtocolBridge` listens where the run is served, accepts any of the names, and
relays each client, frame for frame and byte for byte, to the SDK server on a private
loopback port. It also ends every client cleanly (close code 1000) when the run ends, which
the SDK server does not: it drops the socket.
"""

from __future__ import annotations

import asyncio
import contextlib
import threading
from typing import Any

#: Subprotocols a client may offer, in order of preference (the SDK's names first).
SUBPROTOCOLS = ("foxglove.sdk.v1.1", "foxglove.sdk.v1", "foxglove.websocket.v1")
#: What the bridge offers the SDK server for a client that spoke the old name.
SDK_SUBPROTOCOL = "foxglove.sdk.v1"
#: Close code and reason sent to every client when the run ends.
CLOSE_CODE = 1000
CLOSE_REASON = "the run ended"


class ProtocolBridge:
    """A WebSocket server on ``host:port`` relaying each client to ``ws://127.0.0.1:upstream``.

    Runs its own asyncio loop in a daemon thread (the run itself is synchronous).

    Args:
        host: interface to bind.
        port: TCP port; 0 picks a free one (see :attr:`port`).
        upstream: the port of the foxglove-sdk server on loopback.
    """

    def __init__(self, host: str, port: int, upstream: int) -> None:
        self.upstream = upstream
        self.clients = 0
        self._tasks: set[asyncio.Task[None]] = set()
        self._loop = asyncio.new_event_loop()
        self._thread = threading.Thread(target=self._loop.run_forever, name="pschema-live",
                                        daemon=True)
        self._thread.start()
        try:
            self._server = asyncio.run_coroutine_threadsafe(
                self._serve(host, port), self._loop).result(timeout=30)
        except BaseException:
            self._loop.call_soon_threadsafe(self._loop.stop)
            self._thread.join(timeout=5)
            raise
        self.port = int(self._server.sockets[0].getsockname()[1])

    async def _serve(self, host: str, port: int) -> Any:
        from websockets.asyncio.server import serve

        return await serve(self._handle, host, port,
                           subprotocols=list(SUBPROTOCOLS),  # type: ignore[arg-type]
                           select_subprotocol=_select,  # type: ignore[arg-type]
                           compression=None, max_size=None,
                           ping_interval=None)

    async def _handle(self, client: Any) -> None:
        from websockets.asyncio.client import connect
        from websockets.exceptions import ConnectionClosed

        task = asyncio.current_task()
        assert task is not None
        self._tasks.add(task)  # type: ignore[arg-type]
        self.clients += 1
        proto = str(client.subprotocol or SDK_SUBPROTOCOL)
        wanted = proto if proto.startswith("foxglove.sdk.") else SDK_SUBPROTOCOL
        try:
            try:
                upstream = await connect(f"ws://127.0.0.1:{self.upstream}",
                                         subprotocols=[wanted], compression=None,  # type: ignore[list-item]
                                         max_size=None, ping_interval=None, open_timeout=10)
            except Exception:
                await client.close(1011, "the live server is not available")
                return

            async def relay(src: Any, dst: Any) -> None:
                with contextlib.suppress(ConnectionClosed):
                    async for frame in src:
                        await dst.send(frame)

            down = asyncio.create_task(relay(upstream, client))
            up = asyncio.create_task(relay(client, upstream))
            done, _ = await asyncio.wait({down, up}, return_when=asyncio.FIRST_COMPLETED)
            if down in done:  # the SDK server stopped: the run ended, everything is relayed
                up.cancel()
                await client.close(CLOSE_CODE, CLOSE_REASON)
            else:  # the client left
                down.cancel()
                await upstream.close()
        finally:
            self._tasks.discard(task)  # type: ignore[arg-type]

    def close(self, timeout: float = 30.0) -> None:
        """After the SDK server has stopped: let every client's relay finish (close 1000),
        then stop listening."""

        async def finish() -> None:
            tasks = set(self._tasks)
            if tasks:
                await asyncio.wait(tasks, timeout=timeout)
            self._server.close(close_connections=True)
            await self._server.wait_closed()

        try:
            asyncio.run_coroutine_threadsafe(finish(), self._loop).result(timeout=timeout + 5)
        finally:
            self._loop.call_soon_threadsafe(self._loop.stop)
            self._thread.join(timeout=5)


def _select(connection: Any, offered: Any) -> str | None:
    """The first of :data:`SUBPROTOCOLS` the client offered (None: refused, HTTP 400)."""
    for name in SUBPROTOCOLS:
        if name in offered:
            return name
    return None
