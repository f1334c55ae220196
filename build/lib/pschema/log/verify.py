"""``pschema replay --verify``: re-run a log's attached curriculum with its seed and compare.

Two runs with the same seed must write the same messages (DESIGN.md §7): same topics, same log
times, same bytes, message by message.
"""

from __future__ import annotations

import json
import tempfile
from dataclasses import dataclass
from pathlib import Path

from pschema.errors import LogError, PschemaError
from pschema.log.reader import Entry, LogData, read_log
from pschema.log.topics import CONFIG_ATTACHMENT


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


def compare(recorded: LogData, rerun: LogData) -> Difference | None:
    """The first differing message between two logs, or None when they are identical."""
    a, b = recorded.entries, rerun.entries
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


def verify(log: LogData, *, workdir: Path | None = None) -> tuple[Difference | None, int]:
    """Re-run ``log``'s curriculum; returns the first difference (or None) and messages compared.

    Raises:
        LogError: the log lacks the seed or the attached curriculum.
        PschemaError: the run API is not available.
    """
    config = log.attachments.get(CONFIG_ATTACHMENT)
    if config is None:
        raise LogError(f"{log.path}: no {CONFIG_ATTACHMENT} attached; cannot re-run")
    seed = log.metadata.get("seed")
    if seed is None or not seed.lstrip("-").isdigit():
        raise LogError(f"{log.path}: pschema.run metadata has no integer 'seed'; cannot re-run")
    try:
        from pschema.run.api import run_to_dir  # lazy: the runner pulls in the simulator
    except ImportError:
        raise PschemaError(
            "--verify needs pschema.run.api.run_to_dir, which this pschema does not have yet"
        ) from None
    perception = log.metadata.get("perception") or None
    with tempfile.TemporaryDirectory(prefix="pschema-verify-", dir=workdir) as tmp:
        run_dir = run_to_dir(
            config.decode(), seed=int(seed), out=Path(tmp), perception=perception, quiet=True
        )
        rerun = read_log(Path(run_dir) / "log.mcap")
    return compare(log, rerun), len(log.entries)
