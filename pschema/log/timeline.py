"""Per-step views of a log: the replay timeline, step/time filters and JSON dumps."""

from __future__ import annotations

import hashlib
import json
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

from pschema.errors import LogError
from pschema.log.reader import Entry, LogData
from pschema.log.topics import topic_model
from pschema.log.views import ExcitationView
from pschema.messages import ActionMsg, CaregiverMsg, MapMsg, SchemaEventMsg

#: Topics the timeline needs (replay reads only these for speed).
TIMELINE_TOPICS = ("/agent/action", "/agent/excitation", "/agent/schemas", "/caregiver/event",
                   "/smc/map")
DUMP_FORMAT = "pschema.log.dump"
DUMP_VERSION = 1
_CREATING = {"created": "", "generalised": "g", "counter_example": "c"}


@dataclass
class Bound:
    """One end of a ``--from``/``--to`` range: a step, or simulated seconds (``12.5s``)."""

    value: float
    seconds: bool

    @classmethod
    def parse(cls, text: str, option: str) -> Bound:
        t = text.strip()
        secs = t.endswith("s")
        try:
            v = float(t[:-1]) if secs else int(t)
        except ValueError:
            raise LogError(
                f"{option} {text!r}: expected a step (e.g. 120) or seconds (e.g. 12.5s)"
            ) from None
        return cls(float(v), secs)


@dataclass
class StepRange:
    lo: Bound | None = None
    hi: Bound | None = None

    def keeps(self, step: int | None, sim_time: float) -> bool:
        for b, is_lo in ((self.lo, True), (self.hi, False)):
            if b is None:
                continue
            if b.seconds:
                v: float | None = sim_time
            else:
                v = step
            if v is None:
                return False
            if (is_lo and v < b.value) or (not is_lo and v > b.value):
                return False
        return True


@dataclass
class StepRow:
    """One row of the replay timeline."""

    step: int
    stage: str = ""
    sim_time: float = 0.0
    action: str = ""
    reason: str = ""
    schema_id: int | None = None
    schema_kind: str = ""
    excitation: float | None = None
    created: list[str] = field(default_factory=list)
    caregiver: list[str] = field(default_factory=list)
    words: list[str] = field(default_factory=list)
    #: sensorimotor map changes in a babble stage: ``eye+283`` (a field; the map's size
    #: after), ``eye~150`` (fields corrected on error), ``arm=47`` (reach links made)
    maps: list[str] = field(default_factory=list)

    def to_json(self) -> dict[str, Any]:
        return {
            "step": self.step,
            "stage": self.stage,
            "sim_time": self.sim_time,
            "action": self.action,
            "reason": self.reason,
            "schema_id": self.schema_id,
            "schema_kind": self.schema_kind,
            "excitation": self.excitation,
            "created": self.created,
            "caregiver": self.caregiver,
            "words": self.words,
            "maps": self.maps,
        }


def _action_text(msg: ActionMsg) -> str:
    a = msg.action
    if not a.params:
        return a.name
    return f"{a.name}(" + ", ".join(f"{k}={v}" for k, v in a.params.items()) + ")"


def timeline(log: LogData, rng: StepRange | None = None) -> list[StepRow]:
    """One row per recorded step, from actions, excitation, schema and caregiver events."""
    rows: dict[int, StepRow] = {}
    epoch = log.epoch_ns

    def row(step: int, stage: str) -> StepRow:
        r = rows.get(step)
        if r is None:
            r = rows[step] = StepRow(step, stage)
        return r

    topics = log.channels
    times: dict[int, float] = {}  # a step's sim time: that of its action
    if "/agent/action" in topics:
        act_entries = [e for e in log.entries if e.topic == "/agent/action"]
        for e, a in zip(act_entries, log.messages("/agent/action", ActionMsg), strict=True):
            r = row(a.step, a.stage)
            r.action, r.reason = _action_text(a), a.reason
            r.schema_id, r.schema_kind = a.schema_id, a.schema_kind
            times.setdefault(a.step, (e.log_time - epoch) / 1e9)
    if "/agent/excitation" in topics:
        for x in log.messages("/agent/excitation", ExcitationView):
            r = row(x.step, x.stage)
            if x.selected is not None:
                r.excitation = x.selected.excitation
            r.words = list(x.words)
    if "/agent/schemas" in topics:
        for m in log.messages("/agent/schemas", SchemaEventMsg):
            mark = _CREATING.get(m.kind)
            if mark is not None and m.schema_id is not None:
                row(m.step, m.stage).created.append(f"#{m.schema_id}{mark}")
    if "/caregiver/event" in topics:
        for c in log.messages("/caregiver/event", CaregiverMsg):
            row(c.step, c.stage).caregiver.append(c.response)
    if "/smc/map" in topics:
        counts: dict[tuple[int, str, str], int] = {}
        for mm in log.messages("/smc/map", MapMsg):
            r = row(mm.step, mm.stage)
            r.reason = r.reason or "babble"
            if mm.kind == "field":
                r.maps.append(f"{mm.map}+{mm.fields}")
            else:  # corrections and links come together at the stage's end: one count each
                key = (mm.step, mm.map, mm.kind)
                counts[key] = counts.get(key, 0) + 1
        for (step, name, kind), n in counts.items():
            rows[step].maps.append(f"{name}{'~' if kind == 'corrected' else '='}{n}")
    out = []
    for step in sorted(rows):
        r = rows[step]
        r.sim_time = times.get(step, 0.0)
        if rng is None or rng.keeps(step, r.sim_time):
            out.append(r)
    return out


def run_steps(log: LogData) -> int | None:
    """How many steps the run took: the step of its last stage message (steps count over the
    whole run, babble steps too); None for a log with no ``/curriculum/stage`` read."""
    if "/curriculum/stage" not in log.channels:
        return None
    steps = [int(e.json()["step"]) for e in log.entries if e.topic == "/curriculum/stage"]
    return max(steps) if steps else None


def timeline_footer(log: LogData, rows: list[StepRow], ranged: bool) -> str:
    """The line under the timeline: what it lists and why that may be fewer than the run's
    steps (a babble step is recorded only when it changed a map)."""
    total = run_steps(log)
    read = f"{len(log.entries)} messages read"
    if total is None or (len(rows) == total and not ranged):
        return f"{len(rows)} steps, {read}"
    listed = f"{len(rows)} steps listed of the run's {total}"
    why = []
    if ranged:
        why.append("those in --from/--to")
    if any(r.reason == "babble" for r in rows):
        why.append("a step is listed when it recorded something; babble steps that changed "
                   "no map record nothing")
    return f"{listed} ({'; '.join(why)}), {read}"


def iter_entries(log: LogData, rng: StepRange | None = None) -> Iterator[tuple[Entry, Any]]:
    """Every entry with its decoded JSON, filtered by step/time.

    Messages without a ``step`` (camera frames, scene updates) belong to the latest step
    recorded before them.
    """
    step: int | None = None
    epoch = log.epoch_ns
    for e in log.entries:
        data = e.json()
        if topic_model(e.topic) is not None and isinstance(data, dict) and "step" in data:
            step = int(data["step"])
        if rng is None or rng.keeps(step, (e.log_time - epoch) / 1e9):
            yield e, data


def entry_json(e: Entry, data: Any, epoch: int) -> dict[str, Any]:
    return {
        "topic": e.topic,
        "log_time": e.log_time,
        "sim_time": round((e.log_time - epoch) / 1e9, 9),
        "data": data,
    }


def dump(log: LogData, rng: StepRange | None = None) -> dict[str, Any]:
    """The whole log as one JSON document (``--format json``; the golden dump)."""
    counts = log.counts()
    return {
        "format": DUMP_FORMAT,
        "version": DUMP_VERSION,
        "metadata": dict(sorted(log.metadata.items())),
        "status": log.status,
        "truncated": log.truncated,
        "attachments": {
            name: {"size": len(data), "sha256": hashlib.sha256(data).hexdigest()}
            for name, data in sorted(log.attachments.items())
        },
        "topics": {
            t: {
                "schema": c.schema_name,
                "schema_encoding": c.schema_encoding,
                "message_encoding": c.message_encoding,
                "messages": counts.get(t, 0),
            }
            for t, c in sorted(log.channels.items())
        },
        "messages": [entry_json(e, d, log.epoch_ns) for e, d in iter_entries(log, rng)],
    }


def dumps(doc: Any) -> str:
    return json.dumps(doc, indent=1, sort_keys=False, ensure_ascii=False)
