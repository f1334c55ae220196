"""``pschema replay --verify``: re-run a log's attached curriculum with its seed and compare.

Two runs with the same seed must write the same messages (docs/ARCHITECTURE.md, Determinism):
same topics, same log times, same bytes, message by message. The re-run uses the options the
run was recorded with (perception, ``--record-images``, ``--from-memory``) or says why it
cannot; a log that stopped early (interrupted, failed) is compared with the same number of
messages of the re-run; a truncated log cannot be verified (exit 3).
"""

from __future__ import annotations

import json
import tempfile
from dataclasses import dataclass
from pathlib import Path

from pschema.errors import LogError, PschemaError, TruncatedLogError
from pschema.log.reader import Entry, LogData, read_log
from pschema.log.topics import CAMERA_PREFIX, CONFIG_ATTACHMENT, SCENE_TOPIC


@dataclass(frozen=True)
class Difference:
    """The first message at which two logs differ."""

    index: int  # position in log-time order
    topic: str
    what: str  # human-readable description

    def __str__(self) -> str:
        return f"message {self.index} ({self.topic}): {self.what}"


def _first_field_diff(a: object, b: object, path: str = "") -> str:
    if isinstance(a, dict) and isinstance(b, dict):
        for k in list(a) + [k for k in b if k not in a]:
            if k not in a or k not in b or a[k] != b[k]:
                return _first_field_diff(a.get(k), b.get(k), f"{path}.{k}" if path else str(k))
    if isinstance(a, list) and isinstance(b, list):
        for i, (x, y) in enumerate(zip(a, b, strict=False)):
            if x != y:
                return _first_field_diff(x, y, f"{path}[{i}]")
        if len(a) != len(b):
            return f"{path or 'value'}: {len(a)} items recorded, {len(b)} re-run"
    return f"{path or 'value'}: recorded {json.dumps(a)[:80]}, re-run {json.dumps(b)[:80]}"


def _step(e: Entry) -> str:
    try:
        d = json.loads(e.data)
    except ValueError:
        return ""
    return f" at step {d['step']}" if isinstance(d, dict) and "step" in d else ""


def _step_of(e: Entry) -> int | None:
    try:
        d = json.loads(e.data)
    except ValueError:
        return None
    step = d.get("step") if isinstance(d, dict) else None
    return step if isinstance(step, int) else None


def compare(recorded: LogData, rerun: LogData, *, prefix: bool = False) -> Difference | None:
    """The first differing message between two logs, or None when they are identical.

    ``prefix``: the recorded run stopped early; only its messages are compared."""
    a, b = recorded.entries, rerun.entries
    if prefix:
        b = b[: len(a)]
    for i, (x, y) in enumerate(zip(a, b, strict=False)):
        if x.topic != y.topic:
            return Difference(i, x.topic, f"re-run wrote {y.topic} instead{_step(x)}")
        if x.log_time != y.log_time:
            return Difference(
                i, x.topic, f"log time {x.log_time} recorded, {y.log_time} re-run{_step(x)}"
            )
        if x.data != y.data:
            what = _first_field_diff(json.loads(x.data), json.loads(y.data))
            return Difference(i, x.topic, what + _step(x))
    if len(a) != len(b):
        i = min(len(a), len(b))
        longer = a if len(a) > len(b) else b
        who = "recorded log" if len(a) > len(b) else "re-run"
        return Difference(
            i, longer[i].topic, f"only the {who} has it ({len(a)} recorded, {len(b)} re-run)"
        )
    return None


def recorded_options(log: LogData) -> dict[str, object]:
    """The options the run was recorded with, from its metadata (older logs: from its topics)."""
    meta = log.metadata
    images = meta.get("record_images")
    if images is None:
        images = str(any(t.startswith(CAMERA_PREFIX) or t == SCENE_TOPIC
                         for t in log.channels)).lower()
    memory = meta.get("from_memory") or None
    return {"perception": meta.get("perception") or None,
            "record_images": images == "true", "from_memory": memory}


def verify(log: LogData, *, workdir: Path | None = None) -> tuple[Difference | None, int]:
    """Re-run ``log``'s curriculum; returns the first difference (or None) and messages compared.

    Raises:
        TruncatedLogError: the log was cut short (exit 3): there is no whole run to compare.
        LogError: the log lacks the seed or the attached curriculum, or the memory file it
            started from is gone.
        PschemaError: the run API is not available.
    """
    if log.truncated:
        raise TruncatedLogError(
            f"{log.path}: truncated log (the run stopped mid-chunk): cannot verify it; "
            f"{log.recovered} messages recovered"
        )
    config = log.attachments.get(CONFIG_ATTACHMENT)
    if config is None:
        raise LogError(f"{log.path}: no {CONFIG_ATTACHMENT} attached; cannot re-run")
    seed = log.metadata.get("seed")
    if seed is None or not seed.isdigit():
        raise LogError(f"{log.path}: pschema.run metadata has no integer 'seed'; cannot re-run")
    opts = recorded_options(log)
    memory = opts["from_memory"]
    if memory is not None and not Path(str(memory)).is_file():
        raise LogError(
            f"{log.path}: recorded with --from-memory {memory}, which is not there any more; "
            "cannot re-run"
        )
    try:
        from pschema.run.api import run_to_dir  # lazy: the runner pulls in the simulator
    except ImportError:
        raise PschemaError(
            "--verify needs pschema.run.api.run_to_dir, which this pschema does not have yet"
        ) from None
    status = (log.status or {}).get("status", "complete")
    last = None
    if status != "complete":  # re-run only as far as the recorded run went
        steps = [_step_of(e) for e in log.entries]
        last = max((x for x in steps if x is not None), default=0)
    with tempfile.TemporaryDirectory(prefix="pschema-verify-", dir=workdir) as tmp:
        run_dir = run_to_dir(
            config.decode(), seed=int(seed), out=Path(tmp),
            perception=opts["perception"],  # type: ignore[arg-type]
            record_images=bool(opts["record_images"]),
            from_memory=Path(str(memory)) if memory is not None else None,
            stop_after_step=last, quiet=True,
            # a person's acts (interactive stages) are carried out again from the log
            caregiver_events=[json.loads(e.data) for e in log.entries
                              if e.topic == "/caregiver/event"],
        )
        rerun = read_log(Path(run_dir) / "log.mcap")
    return compare(log, rerun, prefix=status != "complete"), len(log.entries)
