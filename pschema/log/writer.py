"""Recording a run as an MCAP log (docs/ARCHITECTURE.md §7, docs/LOG_FORMAT.md).

:class:`Recorder` writes JSON messages with JSON Schemas generated from the pydantic models of
:mod:`pschema.messages`. Log time is simulated time from a fixed epoch, so two runs with the
same seed write the same messages. The file is written as ``<name>.partial`` and renamed when
finished; used as a context manager it finishes and renames even when the block raises, so what
was recorded survives Ctrl-C and exceptions (docs/ARCHITECTURE.md §7).

A hard crash (SIGKILL, power loss) cannot finish the file; what it costs is bounded by closing
the chunk under way and handing it to the operating system at every :meth:`Recorder.end_step`
(the runner calls it when a step is complete) and, within a long step, whenever
``flush_seconds`` of wall time passed since the last flush. A ``.partial`` log therefore holds
every message up to the last finished step (or second), readable by ``pschema replay``.
"""

from __future__ import annotations

import base64
import contextlib
import json
import os
import signal
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from types import TracebackType
from typing import IO, Literal

from mcap.writer import CompressionType, Writer
from pydantic import BaseModel

from pschema import __version__
from pschema.errors import LogError
from pschema.log.topics import (
    CAMERA_PREFIX,
    COMPRESSED_IMAGE_SCHEMA,
    FIXED_EPOCH,
    IMAGE_SCHEMA_NAME,
    LOG_FORMAT_VERSION,
    MESSAGE_ENCODING,
    RUN_METADATA,
    SCENE_SCHEMA_NAME,
    SCENE_TOPIC,
    SCENE_UPDATE_SCHEMA,
    SCHEMA_ENCODING,
    STATUS_METADATA,
    SceneBody,
    foxglove_schema_bytes,
    foxglove_time,
    model_schema_bytes,
    scene_update,
    schema_name,
)
from pschema.messages import TOPICS

Status = Literal["complete", "interrupted", "failed"]

_COMPRESSION = {
    "zstd": CompressionType.ZSTD,
    "lz4": CompressionType.LZ4,
    "none": CompressionType.NONE,
}

#: Chunk size: the most a chunk holds when no step ends or second passes before it fills.
DEFAULT_CHUNK_SIZE = 256 * 1024

#: Wall seconds after which the chunk under way is closed even within a step.
DEFAULT_FLUSH_SECONDS = 1.0


def partial_path(path: Path) -> Path:
    """Where a log is written until it is finished: ``log.mcap`` -> ``log.mcap.partial``."""
    return path.with_name(path.name + ".partial")


class Recorder:
    """Write one run's MCAP log.

    Args:
        path: the finished log's path (``<run dir>/log.mcap``); written as ``path.partial``.
        metadata: string fields of the ``pschema.run`` metadata record (seed, curriculum id,
            config hash, git commit, versions); ``log_format`` and ``epoch_ns`` are added.
        attachments: files to attach, name -> bytes, e.g. ``{"config.resolved.yaml": ...}``.
        epoch_ns: log time of simulated time 0.
        compression: chunk compression, ``zstd`` (default), ``lz4`` or ``none``.
        chunk_size: bytes of messages per chunk.
        flush_seconds: close the chunk under way (and flush it to the OS) when this many wall
            seconds passed since the last flush; ``None``: only at :meth:`end_step` / a full
            chunk.
        flush_steps: close the chunk at every :meth:`end_step` (the default); ``False`` keeps
            the old behaviour (chunks closed only when full), for the benchmark.

    Example::

        with Recorder(run_dir / "log.mcap", metadata={"seed": "3"}, attachments={}) as rec:
            rec.write("/agent/action", ActionMsg(...), sim_time=1.5)
    """

    def __init__(
        self,
        path: Path,
        *,
        metadata: Mapping[str, str],
        attachments: Mapping[str, bytes] | None = None,
        epoch_ns: int = FIXED_EPOCH,
        compression: Literal["zstd", "lz4", "none"] = "zstd",
        chunk_size: int = DEFAULT_CHUNK_SIZE,
        flush_seconds: float | None = DEFAULT_FLUSH_SECONDS,
        flush_steps: bool = True,
    ) -> None:
        self.path = Path(path)
        self.partial = partial_path(self.path)
        self.epoch_ns = int(epoch_ns)
        self.status: Status | None = None
        self.message_count = 0
        #: messages handed to the OS (in closed chunks): what a SIGKILL now would leave
        self.flushed_count = 0
        self.flushes = 0
        self.flush_seconds = flush_seconds
        self.flush_steps = flush_steps
        self._last_flush = time.monotonic()
        self._last_time: dict[int, int] = {}
        self._channels: dict[str, int] = {}
        self._schemas: dict[str, int] = {}
        #: channel id -> (topic, schema name, schema bytes), for the taps
        self.channel_info: dict[int, tuple[str, str, bytes]] = {}
        #: called with (topic, schema name, schema, log time, data) for every message written:
        #: the one fan-out point (a live view sees exactly what the log records)
        self.taps: list[Callable[[str, str, bytes, int, bytes], None]] = []
        bad = {k: v for k, v in metadata.items() if not isinstance(v, str)}
        if bad:
            raise LogError(
                "log metadata values must be strings: "
                + ", ".join(f"{k}={v!r}" for k, v in sorted(bad.items()))
            )
        self.partial.parent.mkdir(parents=True, exist_ok=True)
        self._file: IO[bytes] = open(self.partial, "wb")  # noqa: SIM115 - closed in close()
        try:
            self._writer = Writer(
                self._file, chunk_size=chunk_size, compression=_COMPRESSION[compression]
            )
            self._writer.start(profile="", library=f"pschema {__version__}")
            meta = dict(metadata)
            meta["log_format"] = LOG_FORMAT_VERSION
            meta["epoch_ns"] = str(self.epoch_ns)
            # Metadata and attachments go first so even a truncated log says what it is.
            self._writer.add_metadata(RUN_METADATA, dict(sorted(meta.items())))
            for name, data in (attachments or {}).items():
                self._writer.add_attachment(
                    create_time=self.epoch_ns,
                    log_time=self.epoch_ns,
                    name=name,
                    media_type=_media_type(name),
                    data=bytes(data),
                )
            for topic, model in TOPICS.items():
                self._channel(topic, schema_name(model), model_schema_bytes(model))
            self._file.flush()  # metadata, config and channels: on disk before the first step
        except BaseException:
            self._file.close()
            raise

    # -- channels ----------------------------------------------------------------------------
    def _channel(self, topic: str, name: str, schema: bytes) -> int:
        cid = self._channels.get(topic)
        if cid is None:
            sid = self._schemas.get(name)
            if sid is None:
                sid = self._schemas[name] = self._writer.register_schema(
                    name=name, encoding=SCHEMA_ENCODING, data=schema
                )
            cid = self._channels[topic] = self._writer.register_channel(
                topic=topic, message_encoding=MESSAGE_ENCODING, schema_id=sid
            )
            self.channel_info[cid] = (topic, name, schema)
        return cid

    def _time(self, cid: int, sim_time: float) -> int:
        t = self.epoch_ns + round(sim_time * 1e9)
        last = self._last_time.get(cid)
        if last is not None and t < last:
            t = last  # non-decreasing per topic: clamp rounding jitter, never reorder
        self._last_time[cid] = t
        return t

    def _add(self, cid: int, t: int, data: bytes) -> None:
        if self.status is not None:
            raise LogError(f"{self.path}: the log is already closed")
        # sequence: one counter over the whole log, so readers can restore write order on ties
        self._writer.add_message(
            channel_id=cid, log_time=t, data=data, publish_time=t, sequence=self.message_count
        )
        self.message_count += 1
        if self.flush_seconds is not None and \
                time.monotonic() - self._last_flush >= self.flush_seconds:
            self.flush()
        if self.taps:
            topic, name, schema = self.channel_info[cid]
            for tap in self.taps:
                tap(topic, name, schema, t, data)

    # -- messages ----------------------------------------------------------------------------
    def write(self, topic: str, msg: BaseModel, sim_time: float) -> None:
        """Record one pschema message on ``topic`` at simulated time ``sim_time`` seconds."""
        cid = self._channels.get(topic)
        if cid is None:
            model = type(msg)
            cid = self._channel(topic, schema_name(model), model_schema_bytes(model))
        self._add(cid, self._time(cid, sim_time), msg.model_dump_json(by_alias=True).encode())

    def write_image(self, camera: str, jpeg: bytes, sim_time: float) -> None:
        """Record a JPEG camera frame on ``/camera/<camera>`` as ``foxglove.CompressedImage``."""
        topic = CAMERA_PREFIX + camera
        cid = self._channels.get(topic) or self._channel(
            topic, IMAGE_SCHEMA_NAME, foxglove_schema_bytes(COMPRESSED_IMAGE_SCHEMA)
        )
        t = self._time(cid, sim_time)
        body = {
            "timestamp": foxglove_time(t),
            "frame_id": camera,
            "data": base64.b64encode(jpeg).decode("ascii"),
            "format": "jpeg",
        }
        self._add(cid, t, json.dumps(body, separators=(",", ":")).encode())

    def write_scene(self, entities: Sequence[SceneBody], sim_time: float) -> None:
        """Record the blocks (cubes) and end effector (sphere) on ``/scene``."""
        cid = self._channels.get(SCENE_TOPIC) or self._channel(
            SCENE_TOPIC, SCENE_SCHEMA_NAME, foxglove_schema_bytes(SCENE_UPDATE_SCHEMA)
        )
        t = self._time(cid, sim_time)
        body = scene_update(list(entities), t)
        self._add(cid, t, json.dumps(body, separators=(",", ":")).encode())

    def write_recorded(self, topic: str, log_time: int, data: bytes) -> None:
        """Copy one message of an earlier log of this run as it was recorded (a run resumed
        from a checkpoint begins its new log with the messages written before it)."""
        cid = self._channels.get(topic)
        if cid is None:
            if topic.startswith(CAMERA_PREFIX):
                name, schema = IMAGE_SCHEMA_NAME, foxglove_schema_bytes(COMPRESSED_IMAGE_SCHEMA)
            elif topic == SCENE_TOPIC:
                name, schema = SCENE_SCHEMA_NAME, foxglove_schema_bytes(SCENE_UPDATE_SCHEMA)
            else:
                raise LogError(f"{self.path}: no schema for the recorded topic {topic}")
            cid = self._channel(topic, name, schema)
        self._last_time[cid] = max(self._last_time.get(cid, log_time), log_time)
        self._add(cid, log_time, bytes(data))

    # -- bounding what a crash loses ---------------------------------------------------------
    def flush(self) -> None:
        """Close the chunk under way and hand everything written so far to the OS.

        After it, a SIGKILL of this process loses nothing recorded (an OS crash may still lose
        what the kernel had not written: no fsync, which would cost a disk round trip).
        """
        if self.status is not None:
            return
        if self.message_count != self.flushed_count:
            # finishes the chunk, writes it and its message indexes; a Ctrl-C waits until the
            # chunk is whole (one landing half-way would leave the writer writing it twice)
            with _signals_deferred():
                self._writer.flush()
            self.flushes += 1
        self._file.flush()
        self.flushed_count = self.message_count
        self._last_flush = time.monotonic()

    def end_step(self) -> None:
        """A step is complete: close its chunk, so a crash from now on keeps the whole step."""
        if self.flush_steps:
            self.flush()

    # -- finishing ---------------------------------------------------------------------------
    def close(self, status: Status = "complete") -> Path:
        """Finish the MCAP (summary, indexes), record ``status`` and rename to :attr:`path`.

        Idempotent: a second call returns the path without writing anything.
        """
        if self.status is not None:
            return self.path
        self.status = status
        try:
            try:
                self._writer.add_metadata(
                    STATUS_METADATA,
                    {"status": status, "messages": str(self.message_count)},
                )
            finally:
                self._writer.finish()
        finally:
            self._file.close()
        os.replace(self.partial, self.path)
        return self.path

    def abort(self, status: Status = "interrupted") -> Path:
        """Finish and rename like :meth:`close`, recording that the run did not complete."""
        return self.close(status)

    def __enter__(self) -> Recorder:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if exc_type is None:
            self.close("complete")
        elif issubclass(exc_type, KeyboardInterrupt):
            self.close("interrupted")
        else:
            self.close("failed")


_DEFERRED = {signal.SIGINT, signal.SIGTERM}


@contextlib.contextmanager
def _signals_deferred() -> Iterator[None]:
    """Hold SIGINT/SIGTERM for this thread while a chunk is written; delivered right after."""
    old = signal.pthread_sigmask(signal.SIG_BLOCK, _DEFERRED)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


def _media_type(name: str) -> str:
    if name.endswith((".yaml", ".yml")):
        return "application/yaml"
    if name.endswith(".json"):
        return "application/json"
    return "application/octet-stream"
