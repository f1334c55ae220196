"""``pschema caregiver export``: a recorded session as a scripted curriculum (docs/LIVE.md).

A person's act logged on ``/caregiver/event`` (``trigger: person``) carries the caregiver rule
it was (``detail.do``), the stage step it happened at and whether it was done between steps
or during the robot's act. Each becomes a rule of its stage firing at that moment, after the
stage's own rules (as in the session): ``stage_start`` for the stage's start,
``step: N`` between steps and ``step: N`` with ``timing: during`` during step N's act. A
person's ``next`` (or the end of the session) becomes the stage's step budget. The random
choices (``random_unused`` places) are left to the same seeded draws, so the curriculum
re-runs to the session's messages.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import yaml

from pschema.errors import LogError
from pschema.log.reader import LogData
from pschema.log.topics import CONFIG_ATTACHMENT
from pschema.run.caregiver import PERSON_TRIGGER


def _flow(value: Any) -> str:
    """A value as one line of YAML (JSON is YAML)."""
    return json.dumps(value, ensure_ascii=False)


def _rule_lines(event: dict[str, Any]) -> list[str]:
    d = event["detail"]
    k, phase = int(d["stage_step"]), d.get("phase", "between")
    when: dict[str, Any] = {"stage_start": True} if k == 0 and phase == "between" else {"step": k}
    moment = ("at the stage start" if "stage_start" in when
              else f"during step {k}'s act" if phase == "during" else f"after step {k}")
    done = ""
    if d.get("location"):
        done = f"; it went to {d['location']}"
    if d.get("words"):
        done = f"; said: {' '.join(d['words'])}"
    if event.get("response") == "ask":  # §6.2.4: what the robot answered in the session
        done = f"; the robot answered: {d.get('answer') or 'do not know'}"
    return [
        f"    # from the session: '{d['command']}' {moment} (global step {event['step']}){done}",
        f"    - when: {_flow(when)}",
        f"      do: {_flow(d['do'])}",
    ]


def session_events(log: LogData) -> list[dict[str, Any]]:
    return [m for m in (json.loads(e.data) for e in log.entries
                        if e.topic == "/caregiver/event") if m.get("trigger") == PERSON_TRIGGER]


def export_session(log: LogData) -> str:
    """The YAML text of a scripted curriculum reproducing the session recorded in ``log``."""
    config = log.attachments.get(CONFIG_ATTACHMENT)
    if config is None:
        raise LogError(f"{log.path}: no {CONFIG_ATTACHMENT} attached; cannot export")
    cur = yaml.safe_load(config.decode())
    events = session_events(log)
    if not any(s.get("interactive") for s in cur["stages"]):
        raise LogError(f"{log.path}: not a session with a person as the caregiver "
                       "(no interactive stage)")
    ends: dict[str, dict[str, Any]] = {}
    started: set[str] = set()
    for entry in log.entries:
        if entry.topic == "/curriculum/stage":
            m = json.loads(entry.data)
            if m["event"] == "start":
                started.add(m["stage"])
            elif m.get("summary"):
                ends[m["stage"]] = m["summary"]
    seed = log.metadata.get("seed", str(cur.get("seed", 0)))
    status = (log.status or {}).get("status", "complete")
    head = {k: v for k, v in cur.items() if k != "stages"}
    head["id"] = f"{cur['id']}_session"
    head["seed"] = int(seed)
    head["description"] = (f"The session recorded in {Path(log.path).name} "
                           f"({cur['id']}, seed {seed}), as a scripted curriculum")
    out = [
        f"# Exported by 'pschema caregiver export' from {log.path} ({status}).",
        "# Every rule marked 'from the session' is an act the person did, at the moment it was",
        "# done; a stage the person ended ('next') has that many steps as its budget.",
        yaml.safe_dump(head, sort_keys=False, allow_unicode=True, width=100,
                       default_flow_style=None).rstrip(),
        "stages:",
    ]
    for stage in cur["stages"]:
        name = stage["name"]
        if name not in started:
            out.append(f"  # stage {name!r} was not reached in the session")
            break
        interactive = stage.pop("interactive", False)
        rules = stage.pop("caregiver", [])
        mine = [e for e in events if e["stage"] == name and e["response"] != "end_stage"]
        row = ends.get(name) or {}
        if interactive and row.get("end_reason") in ("caregiver", "interrupted"):
            stage.setdefault("end", {})["max_steps"] = max(1, int(row["steps"]))
            why = "the person ended it ('next')" if row["end_reason"] == "caregiver" else \
                "the session ended"
            out.append(f"  # {name}: {why} after {row['steps']} steps")
        body = yaml.safe_dump(stage, sort_keys=False, allow_unicode=True, width=100,
                              default_flow_style=None).rstrip().splitlines()
        out.append("  - " + body[0])
        out += ["    " + line for line in body[1:]]
        if rules or mine:
            out.append("    caregiver:")
            out += [f"    - {_flow(r)}" for r in rules]
            for e in mine:
                out += _rule_lines(e)
        else:
            out.append("    caregiver: []")
        if interactive and row.get("end_reason") == "interrupted":
            out.append("  # the session ended here")
            break
    return "\n".join(out) + "\n"
