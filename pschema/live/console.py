"""A person as the caregiver: the terminal between the robot's steps (docs/LIVE.md).

:class:`TerminalPerson` is the :class:`~pschema.run.caregiver.Person` of
``pschema run --caregiver interactive``: before each prompt it shows what the robot just did
and its most excited schemas (from the messages the log records: it is a tap on the
recorder), then reads a command with completion of commands, objects, locations and words.
What a command does, and its checks, are the caregiver's (:mod:`pschema.run.caregiver`).
"""

from __future__ import annotations

import json
import sys
from typing import TYPE_CHECKING, Any, TextIO

from rich import box
from rich.console import Console
from rich.table import Table

from pschema.log.memory import action_text, obs_text, words_text
from pschema.run.caregiver import PERSON_COMMANDS

if TYPE_CHECKING:
    from pschema.run.caregiver import PersonCaregiver

_VERBS = [c.split()[0] for c in PERSON_COMMANDS] + ["help", "show", "quit"]
_TARGETS = ["random", "random_unused", "random_used"]
_REGIONS = ["reachable", "unreachable", "any"]


class RunView:
    """What the person is shown, kept up to date from the log's messages (a recorder tap)."""

    def __init__(self) -> None:
        self.schemas: dict[int, dict[str, Any]] = {}
        self.action: dict[str, Any] | None = None
        self.excitation: dict[str, Any] | None = None
        self.acts: list[dict[str, Any]] = []
        self.words: set[str] = set()
        self.stage_rows: list[dict[str, Any]] = []

    def __call__(self, topic: str, schema_name: str, schema: bytes, log_time: int,
                 data: bytes) -> None:
        if topic not in ("/agent/action", "/agent/excitation", "/agent/schemas",
                         "/caregiver/event", "/curriculum/stage"):
            return
        msg = json.loads(data)
        if topic == "/agent/action":
            self.action, self.acts = msg, []
        elif topic == "/agent/excitation":
            self.excitation = msg
        elif topic == "/agent/schemas":
            if msg.get("schema"):
                self.schemas[int(msg["schema"]["id"])] = msg["schema"]
            elif msg.get("kind") == "association" and msg.get("schema_id") in self.schemas:
                # a word heard with a schema: keep its associations (shown with the schema)
                s = self.schemas[msg["schema_id"]]
                w = (msg.get("detail") or {}).get("with")
                assoc = [a for a in s.get("associations") or [] if a["obs"] != w]
                s["associations"] = [*assoc, {"obs": w, "count": msg["detail"].get("count", 1)}]
            for s in (msg.get("memory") or {}).get("schemas", []):
                self.schemas[int(s["id"])] = s
        elif topic == "/caregiver/event":
            self.acts.append(msg)
            self.words.update((msg.get("detail") or {}).get("words") or [])
        elif topic == "/curriculum/stage":
            if msg.get("event") == "start":
                self.action, self.excitation, self.acts = None, None, []
            else:
                self.stage_rows.append(msg.get("summary") or {})

    def schema_text(self, sid: int | None, binding: dict[str, Any] | None = None) -> str:
        if sid is None:
            return "(an untried action)"
        s = self.schemas.get(sid)
        if s is None:
            return f"#{sid}"
        pre = ", ".join(obs_text(o) for o in s.get("pre", [])) or "-"
        text = f"#{sid} {pre} -> {action_text(s.get('action', {}))}"
        if binding:
            text += " with " + ", ".join(f"{k}={v}" for k, v in binding.items())
        w = words_text(s)
        return text + (f"  [{w}]" if w else "")


class TerminalPerson:
    """Reads a person's commands at a terminal (prompt_toolkit when stdin is a terminal,
    plain lines otherwise) and shows the robot's last step with rich."""

    def __init__(self, view: RunView, *, stdin: TextIO | None = None,
                 console: Console | None = None, top: int = 3) -> None:
        self.view = view
        self.quit = False
        #: how the person ended the run: "quit" (the command), "eof" (Ctrl-D); None: not
        #: (Ctrl-C, or the run went on to its end)
        self.ended_by: str | None = None
        self.stdin = stdin or sys.stdin
        self.console = console or Console(highlight=False)
        self.top = top
        self._session: Any = None
        self._shown: tuple[str, int] | None = None

    # -- Person ------------------------------------------------------------------------------
    def tell(self, text: str) -> None:
        self.console.print(text, style="green" if text.startswith("done:") else "yellow")

    def ask(self, care: PersonCaregiver, stage_step: int) -> str | None:
        key = (care.stage.name, stage_step)
        if self._shown != key:
            self._shown = key
            self.show(care, stage_step)
        while True:
            line = self._read(care, stage_step)
            if line is None:
                self.ended_by = "eof"
                return None
            word = line.strip().split()[0].lower() if line.strip() else ""
            if word == "help":
                self.help()
            elif word == "show":
                self.show(care, stage_step)
            elif word == "quit":
                self.ended_by = "quit"
                return None
            else:
                return line

    # -- display -----------------------------------------------------------------------------
    def help(self) -> None:
        t = Table(show_header=False, box=None, pad_edge=False)
        for cmd, what in PERSON_COMMANDS.items():
            t.add_row(f"[bold]{cmd}[/]", what)
        t.add_row("[bold]show[/]", "show the robot's last step and its top schemas again")
        t.add_row("[bold]help[/] / [bold]quit[/]", "this list / end the run (Ctrl-D, Ctrl-C)")
        self.console.print(t)

    def show(self, care: PersonCaregiver, stage_step: int) -> None:
        v = self.view
        c = self.console
        where = "stage start" if stage_step == 0 else f"step {stage_step}"
        c.rule(f"[bold]{care.stage.name}[/] · {where}", style="cyan")
        a = v.action
        if stage_step > 0 and a is not None:
            act = action_text(a["action"])
            kind = a.get("schema_kind") or "other"
            c.print(f"robot: [bold]{act}[/] ({kind}, {a.get('reason')}) "
                    f"by {v.schema_text(a.get('schema_id'), a.get('binding'))}")
        for e in v.acts:
            d = e.get("detail") or {}
            what = " ".join(str(x) for x in (d.get("object"), d.get("location"),
                                              " ".join(d.get("words") or [])) if x)
            who = "you" if e.get("trigger") == "person" else f"rule {e.get('rule')}"
            if e.get("response") == "ask":  # a question and the robot's answer (§6.2.4)
                said = d.get("answer") or "don't know"
                c.print(f"caregiver ({who}): {d.get('text')}  robot: {said} "
                        f"({float(d.get('score') or 0):.2f})")
                continue
            c.print(f"caregiver ({who}): {e.get('response')} {what}".rstrip())
        ex = v.excitation
        if stage_step > 0 and ex is not None and ex.get("candidates"):
            t = Table(title="top schemas", title_justify="left", box=box.SIMPLE_HEAD,
                      pad_edge=False, show_edge=False)
            t.add_column("excitation", justify="right")
            t.add_column("schema")
            cands = sorted(ex["candidates"], key=lambda x: -float(x["excitation"]))
            for cand in cands[: self.top]:
                t.add_row(f"{cand['excitation']:.3f}",
                          v.schema_text(cand["schema_id"], cand.get("binding")))
            c.print(t)
        objs = ", ".join(f"{o} at {care.body.location_of(o).name}"  # type: ignore[union-attr]
                         for o in care.body.present_objects()
                         if care.body.location_of(o) is not None)
        c.print(f"table: {objs or 'empty'} · schemas: {len(v.schemas)} · "
                f"'help' lists commands, Enter lets the robot act")

    # -- input -------------------------------------------------------------------------------
    def _read(self, care: PersonCaregiver, stage_step: int) -> str | None:
        prompt = f"{care.stage.name} {stage_step}> "
        if not self.stdin.isatty():
            self.console.print(prompt, end="")
            line = self.stdin.readline()
            if not line:
                return None
            return line.rstrip("\n")
        from prompt_toolkit import PromptSession

        if self._session is None:
            self._session = PromptSession()
        try:
            return str(self._session.prompt(prompt, completer=_Completer(care, self.view)))
        except EOFError:
            return None
        # KeyboardInterrupt goes up: the caregiver ends the run cleanly after this moment


def _completer_base() -> Any:
    from prompt_toolkit.completion import Completer

    return Completer


class _Completer(_completer_base()):  # type: ignore[misc]
    """Completes the command word, then objects, locations, regions and words."""

    def __init__(self, care: PersonCaregiver, view: RunView) -> None:
        self.care = care
        self.view = view

    def get_completions(self, document: Any, complete_event: Any) -> Any:
        from prompt_toolkit.completion import Completion

        text = document.text_before_cursor
        parts = text.split()
        if not text.endswith(" ") and parts:
            current, before = parts[-1], parts[:-1]
        else:
            current, before = "", parts
        if not before:
            options = _VERBS
        else:
            verb = before[0].lower()
            care = self.care
            locs = [loc.name for loc in care.body.locations("any")]
            if verb == "say":
                options = sorted(set(care.words or []) | self.view.words) + ["--during"]
            elif verb in ("place", "move", "interfere"):
                options = care.objects if len(before) == 1 else _TARGETS + _REGIONS + locs + (
                    ["--during"] if verb != "interfere" else [])
            elif verb in ("remove", "other"):
                options = care.objects
            elif verb == "fetch":
                options = _TARGETS + _REGIONS + locs
            elif verb == "goal":
                options = ["touch", "holding", "stacked", "visual", "and", *care.objects]
            elif verb == "ask":
                options = ["doing", "in", *care.objects, *sorted(self.view.words)]
            else:
                options = []
        for o in options:
            if o.startswith(current):
                yield Completion(o, start_position=-len(current))
