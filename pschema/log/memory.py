"""The schema memory as it was at any step, rebuilt from ``/agent/schemas`` alone.

Each created / updated / generalised / counter_example / association event carries the full
schema JSON (:meth:`pschema.agent.schema.Schema.to_json`), so the memory after step N is the
latest version of every schema seen in events up to N. Stage-end ``snapshot`` events carry the
whole memory (:func:`pschema.agent.persist.memory_to_json`) and serve as checkpoints.
"""

from __future__ import annotations

from typing import Any

from pschema.errors import LogError
from pschema.log.reader import LogData
from pschema.log.views import StepView
from pschema.messages import SchemaEventMsg

SchemaJson = dict[str, Any]


def step_range(log: LogData) -> tuple[int, int] | None:
    """The first and last step recorded on any pschema topic, or None for an empty log."""
    lo: int | None = None
    hi: int | None = None
    for topic in ("/agent/action", "/world/state", "/agent/excitation", "/agent/schemas"):
        if topic not in log.channels:
            continue
        msgs = log.messages(topic, StepView)
        if msgs:
            first, last = min(m.step for m in msgs), max(m.step for m in msgs)
            lo = first if lo is None else min(lo, first)
            hi = last if hi is None else max(hi, last)
    if lo is None or hi is None:
        return None
    return lo, hi


def check_step(log: LogData, step: int) -> None:
    """Raise LogError for a step outside the recorded range."""
    rng = step_range(log)
    if rng is None:
        raise LogError(f"{log.path}: the log records no steps")
    if step < 0 or step > rng[1]:
        raise LogError(
            f"{log.path}: step {step} is beyond the end of the log (steps {rng[0]}..{rng[1]})"
        )


def memory_at(log: LogData, step: int) -> dict[int, SchemaJson]:
    """The schema memory after step ``step``: schema id -> schema JSON, ordered by id.

    Raises:
        LogError: ``step`` is negative or beyond the last recorded step.
    """
    check_step(log, step)
    events = log.messages("/agent/schemas", SchemaEventMsg)
    upto = [e for e in events if e.step <= step]
    start = 0
    memory: dict[int, SchemaJson] = {}
    for i in range(len(upto) - 1, -1, -1):
        ev = upto[i]
        if ev.kind == "snapshot" and ev.memory is not None:
            memory = {int(s["id"]): s for s in ev.memory.get("schemas", [])}
            start = i + 1
            break
    for ev in upto[start:]:
        if ev.kind == "snapshot":
            continue
        if ev.kind == "association" and ev.schema_id in memory and "with" in ev.detail:
            # a word heard with a schema (§3.2.4): its count as of this step
            s = dict(memory[ev.schema_id])
            assoc = [a for a in s.get("associations") or [] if a["obs"] != ev.detail["with"]]
            s["associations"] = assoc + [{"obs": ev.detail["with"],
                                          "count": int(ev.detail.get("count", 1))}]
            memory[ev.schema_id] = s
            continue
        if ev.schema_ is not None:
            sid = ev.schema_id if ev.schema_id is not None else int(ev.schema_["id"])
            memory[sid] = ev.schema_
    return dict(sorted(memory.items()))


def obs_text(obs: dict[str, Any]) -> str:
    """An observation JSON as the thesis writes it: ``visual(field=$x, id=3)``."""
    props = obs.get("props") or {}
    return f"{obs.get('type', '?')}(" + ", ".join(f"{k}={v}" for k, v in props.items()) + ")"


def words_text(schema: SchemaJson) -> str:
    """The words associated with a schema and how often: ``words: poke ×8, red ×2``."""
    assoc = sorted(
        ((str((a["obs"].get("props") or {}).get("word", obs_text(a["obs"]))), int(a["count"]))
         for a in schema.get("associations") or []),
        key=lambda wn: (-wn[1], wn[0]),
    )
    return "words: " + ", ".join(f"{w} ×{n}" for w, n in assoc) if assoc else ""


def action_text(action: dict[str, Any]) -> str:
    if "target" in action:
        return "Target: " + ", ".join(obs_text(o) for o in action["target"])
    params = action.get("params") or {}
    if not params:
        return str(action.get("name", "?"))
    return f"{action.get('name', '?')}(" + ", ".join(f"{k}={v}" for k, v in params.items()) + ")"


def post_lines(schema: SchemaJson) -> list[str]:
    """Each post-condition alternative with its probability, predicted one first per slot."""
    trials = int(schema.get("trials") or 0)
    lines = []
    for slot in schema.get("post") or []:
        ranked = sorted(enumerate(slot), key=lambda ie: (-int(ie[1]["count"]), ie[0]))
        for _, alt in ranked:
            n = int(alt["count"])
            prob = f" ({n}/{trials})" if trials else ""
            lines.append(obs_text(alt["obs"]) + prob)
    return lines
