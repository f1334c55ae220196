"""Reading pschema MCAP logs back (``pschema replay``, docs/LOG_FORMAT.md).

:func:`read_log` uses the indexed (seeking) mcap reader on a finished log. A log cut short by a
crash has no footer or summary and ends in a broken chunk: it is read with a non-seeking stream
reader that stops at the first broken record, keeping everything before it
(:attr:`LogData.truncated`). Files that are not pschema logs raise :class:`LogError`.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any, TypeVar

from mcap.reader import make_reader
from mcap.records import Attachment, Channel, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from pydantic import BaseModel, ValidationError

from pschema.errors import LogError
from pschema.log.topics import RUN_METADATA, STATUS_METADATA, topic_model
from pschema.log.writer import partial_path

MAGIC = b"\x89MCAP0\r\n"
M = TypeVar("M", bound=BaseModel)


@dataclass(frozen=True)
class Entry:
    """One recorded message: its topic, log time (ns), write sequence and raw JSON bytes."""

    topic: str
    log_time: int
    sequence: int
    data: bytes

    def json(self) -> Any:
        return json.loads(self.data)


@dataclass(frozen=True)
class ChannelInfo:
    topic: str
    schema_name: str
    schema_encoding: str
    message_encoding: str


@dataclass
class LogData:
    """A pschema log in memory: metadata, attachments and messages in log-time order."""

    path: Path
    metadata: dict[str, str]
    status: dict[str, str] | None
    attachments: dict[str, bytes]
    channels: dict[str, ChannelInfo]
    entries: list[Entry]
    truncated: bool = False
    metadata_records: list[str] = field(default_factory=list)
    #: messages a truncated log yielded on every topic (``entries`` may hold only some topics)
    recovered: int = 0
    _decoded: dict[tuple[str, type[BaseModel]], list[BaseModel]] = field(
        default_factory=dict, repr=False
    )

    @property
    def epoch_ns(self) -> int:
        return int(self.metadata.get("epoch_ns", "0"))

    def counts(self) -> dict[str, int]:
        """Messages per topic (every channel listed, also those with no message)."""
        out = dict.fromkeys(self.channels, 0)
        for e in self.entries:
            out[e.topic] = out.get(e.topic, 0) + 1
        return out

    def messages(self, topic: str, model: type[M] | None = None) -> list[M]:
        """The messages on ``topic`` decoded as its pydantic model, in log-time order.

        ``model`` decodes with another model instead, e.g. a view with ``extra="ignore"`` that
        reads only the fields it needs (much faster on the large ``/agent/excitation``).
        """
        cls: type[BaseModel] | None = model or topic_model(topic)
        if cls is None:
            raise LogError(f"{self.path}: {topic} is not a pschema message topic")
        key = (topic, cls)
        got = self._decoded.get(key)
        if got is None:
            got = []
            for e in self.entries:
                if e.topic == topic:
                    try:
                        got.append(cls.model_validate_json(e.data))
                    except ValidationError as exc:
                        first = exc.errors()[0]
                        loc = ".".join(str(p) for p in first["loc"])
                        raise LogError(
                            f"{self.path}: {topic} message at log time {e.log_time}: "
                            f"{loc}: {first['msg']}"
                        ) from None
            self._decoded[key] = got
        return got  # type: ignore[return-value]

    @property
    def sim_seconds(self) -> float:
        return (self.entries[-1].log_time - self.epoch_ns) / 1e9 if self.entries else 0.0


def resolve_log_path(path: Path) -> Path:
    """A run directory means its ``log.mcap``; a missing log is an error with a hint."""
    path = Path(path)
    if path.is_dir():
        folder, path = path, path / "log.mcap"
        if not path.exists() and partial_path(path).is_file():
            return partial_path(path)  # an unfinished run: read what it recorded
        runs = sorted({p.parent for p in folder.glob("*/log.mcap*")}
                      | {p.parent for p in folder.glob("*/*/log.mcap*")})
        if not path.exists() and runs:  # e.g. runs/exp01_touch: a folder of runs
            raise LogError(
                f"{folder}: a folder of {len(runs)} run(s), not a run directory; replay one of "
                f"them, e.g. pschema replay {runs[-1]} (or tabulate them: pschema compare "
                f"{folder})")
    if not path.exists():
        part = partial_path(path)
        if part.exists():
            raise LogError(
                f"{path}: no such file; {part.name} exists (an unfinished run): "
                f"replay {part} to recover what it recorded"
            )
        raise LogError(f"{path}: no such file")
    if not path.is_file():
        raise LogError(f"{path}: not a file")
    return path


def read_log(path: Path, *, topics: Iterable[str] | None = None) -> LogData:
    """Read a pschema log, keeping only ``topics`` (all when None).

    A truncated log is recovered as far as possible and returned with ``truncated=True``;
    raising :class:`~pschema.errors.TruncatedLogError` is left to the caller, which has
    something to show first.

    Raises:
        LogError: missing file, not MCAP, or an MCAP without the ``pschema.run`` metadata.
    """
    path = resolve_log_path(path)
    wanted = None if topics is None else set(topics)
    with open(path, "rb") as f:
        head = f.read(len(MAGIC))
        if head != MAGIC:
            raise LogError(f"{path}: not an MCAP file")
        f.seek(-len(MAGIC), 2)
        finished = f.tell() >= len(MAGIC) and f.read(len(MAGIC)) == MAGIC
        f.seek(0)
        data = None
        if finished:
            try:
                data = _read_indexed(f, path, wanted)
            except LogError:
                raise
            except Exception:  # a damaged summary: read what the data section holds
                data = None
        if data is None:
            f.seek(0)
            data = _read_stream(f, path, wanted)
    if RUN_METADATA not in data.metadata_records:
        if data.truncated and not data.entries:
            raise LogError(f"{path}: a truncated MCAP file with no pschema.run metadata")
        raise LogError(
            f"{path}: an MCAP file without {RUN_METADATA} metadata (not written by pschema)"
        )
    data.entries.sort(key=lambda e: (e.log_time, e.sequence))
    return data


def _finish_meta(
    records: list[Metadata],
) -> tuple[dict[str, str], dict[str, str] | None, list[str]]:
    run: dict[str, str] = {}
    status: dict[str, str] | None = None
    names = []
    for m in records:
        names.append(m.name)
        if m.name == RUN_METADATA:
            run = dict(m.metadata)
        elif m.name == STATUS_METADATA:
            status = dict(m.metadata)
    return run, status, names


def _channel_info(ch: Channel, schema: Schema | None) -> ChannelInfo:
    return ChannelInfo(
        ch.topic,
        schema.name if schema else "",
        schema.encoding if schema else "",
        ch.message_encoding,
    )


def _read_indexed(f: IO[bytes], path: Path, wanted: set[str] | None) -> LogData:
    reader = make_reader(f)
    summary = reader.get_summary()
    if summary is None:
        raise ValueError("no summary")
    run, status, names = _finish_meta(list(reader.iter_metadata()))
    attachments = {a.name: a.data for a in reader.iter_attachments()}
    channels = {
        ch.topic: _channel_info(ch, summary.schemas.get(ch.schema_id))
        for ch in summary.channels.values()
    }
    entries = [
        Entry(ch.topic, m.log_time, m.sequence, m.data)
        for _, ch, m in reader.iter_messages(topics=wanted, log_time_order=False)
    ]
    return LogData(path, run, status, attachments, channels, entries, metadata_records=names)


def _records(f: IO[bytes]) -> Iterator[Any]:
    yield from StreamReader(f, validate_crcs=True, record_size_limit=1 << 30).records


def _read_stream(f: IO[bytes], path: Path, wanted: set[str] | None) -> LogData:
    schemas: dict[int, Schema] = {}
    chans: dict[int, Channel] = {}
    meta: list[Metadata] = []
    attachments: dict[str, bytes] = {}
    entries: list[Entry] = []
    n = 0
    truncated = True
    it = _records(f)
    while True:
        try:
            rec = next(it)
        except StopIteration:
            truncated = False  # reached the footer: a complete log (without summary)
            break
        except Exception:  # the first broken record: a crash cut the file here
            break
        if isinstance(rec, Message):
            n += 1
            ch = chans.get(rec.channel_id)
            if ch is not None and (wanted is None or ch.topic in wanted):
                entries.append(Entry(ch.topic, rec.log_time, rec.sequence, rec.data))
        elif isinstance(rec, Channel):
            chans[rec.id] = rec
        elif isinstance(rec, Schema):
            schemas[rec.id] = rec
        elif isinstance(rec, Metadata):
            meta.append(rec)
        elif isinstance(rec, Attachment):
            attachments[rec.name] = rec.data
    run, status, names = _finish_meta(meta)
    channels = {ch.topic: _channel_info(ch, schemas.get(ch.schema_id)) for ch in chans.values()}
    return LogData(
        path,
        run,
        status,
        attachments,
        channels,
        entries,
        truncated,
        metadata_records=names,
        recovered=n,
    )
