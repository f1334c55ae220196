"""A person as the caregiver, driven through a pseudo-terminal (docs/LIVE.md).

The person of this test behaves as the thesis's operator (Exp. 8, §5.9) on the iCub: puts the
blue block at a new place within reach, says 'touch' while the robot touches it (during its
next two acts after it is first seen touching), lets it
play until it has turned to other things, then says 'touch' again — and the robot touches
again. The session's log replays with ``--verify`` and its exported curriculum re-runs to
the same messages.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

pexpect = pytest.importorskip("pexpect")

from pschema.log.memory import memory_at  # noqa: E402
from pschema.log.reader import read_log  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
CURRICULUM = Path(__file__).with_name("teach_touch.yaml")
ANSI = re.compile(r"\x1b\[[0-9;?]*[A-Za-z]|\x1b[=>]|\r")
_SGR = r"(?:\x1b\[[0-9;]*m)*"
STEP = re.compile(r"· step (\d+) ")
ROBOT = re.compile(r"robot: " + _SGR + r"(.+?)" + _SGR
                   + r" \((touching|pointing|grasping|releasing|other), (\w+)\)")
#: topics that must be identical, message by message, between a session and its re-runs
SAME = ("/agent/action", "/world/state", "/agent/excitation", "/agent/schemas", "/agent/plan")


def _env() -> dict[str, str]:
    return {**os.environ, "PSCHEMA_FULL_ERROR": "1", "NO_COLOR": "1", "TERM": "xterm",
            "PROMPT_TOOLKIT_NO_CPR": "1", "COLUMNS": "200"}


class Person:
    """Types at the pseudo-terminal and reads what the robot did."""

    def __init__(self, child: pexpect.spawn) -> None:
        self.child = child
        self.text = ""

    def send(self, line: str, expect: str) -> None:
        self.child.sendline(line)
        self.child.expect(expect)

    def step(self) -> tuple[int, str, str]:
        """Enter: the robot acts; returns (stage step, action, schema kind)."""
        self.child.sendline("")
        self.child.expect(STEP)
        k = int(self.child.match.group(1))
        self.child.expect(ROBOT)
        action, kind = self.child.match.group(1), self.child.match.group(2)
        return k, action, kind


def _run_session(tmp_path: Path, seed: int = 0) -> tuple[Path, dict[str, int]]:
    child = pexpect.spawn(
        sys.executable, ["-m", "pschema", "run", str(CURRICULUM), "--out", str(tmp_path),
                         "--format", "json", "--seed", str(seed)],
        env=_env(), cwd=str(tmp_path), encoding="utf-8", timeout=180, dimensions=(60, 200),
    )
    child.logfile_read = open(tmp_path / "session.txt", "w")  # noqa: SIM115
    p = Person(child)
    moments: dict[str, int] = {}
    try:
        child.expect("· stage start")
        child.expect(r"teaching touch 0>")
        p.send("plac blue", "unknown command 'plac'")  # a typo: a message, a new prompt
        p.send("place bleu random_unused reachable", "unknown object 'bleu'")
        p.send("place blue random_unused reachable", "done: place blue at ")
        kinds: list[str] = []
        said = 0
        for _ in range(58):
            k, _action, kind = p.step()
            kinds.append(kind)
            if said < 2 and kind == "touching":
                # it touches the block: say the word while it does so again (its next act),
                # twice, as the scripted stage does (curricula/stages/icub_verb_touch.yaml)
                p.send("say touch --during", "will say touch during")
                said += 1
                moments.setdefault("taught", k + 1)
            elif said == 2 and "recalled" not in moments and kinds[-3:] == ["other"] * 3:
                # it has turned to other things: the word alone, before its next decision
                p.send("say touch", "done: say touch")
                moments["recalled"] = k + 1
            elif "recalled" in moments and k >= moments["recalled"]:
                break
        p.send("next", "summary|COMPLETED|run_dir")
        child.expect(pexpect.EOF)
    finally:
        child.close()
    out = ANSI.sub("", (tmp_path / "session.txt").read_text())
    m = re.findall(r'"run_dir": "([^"]+)"', out)
    assert m, out[-2000:]
    run_dir = Path(m[-1])
    return (run_dir if run_dir.is_absolute() else tmp_path / run_dir), moments


def _entries(log_dir: Path, topics: tuple[str, ...] = SAME) -> list[tuple[str, int, bytes]]:
    log = read_log(log_dir / "log.mcap")
    return [(e.topic, e.log_time, e.data) for e in log.entries if e.topic in topics]


def _action_at(log_dir: Path, step: int) -> dict:
    log = read_log(log_dir / "log.mcap", topics=("/agent/action",))
    return next(json.loads(e.data) for e in log.entries
                if json.loads(e.data)["step"] == step)


def test_a_person_teaches_touch_and_the_word_brings_it_back(tmp_path: Path) -> None:
    run_dir, moments = _run_session(tmp_path)
    assert {"taught", "recalled"} <= set(moments), moments
    log = read_log(run_dir / "log.mcap")
    assert log.status is not None and log.status["status"] == "complete"
    stage_start = next(json.loads(e.data)["step"] for e in log.entries
                       if e.topic == "/curriculum/stage"
                       and json.loads(e.data) == {**json.loads(e.data), "event": "start",
                                                  "stage": "teaching touch"})
    taught, recalled = (stage_start + moments[k] for k in ("taught", "recalled"))
    person = [json.loads(e.data) for e in log.entries if e.topic == "/caregiver/event"
              and json.loads(e.data)["trigger"] == "person"]
    assert [p["response"] for p in person] == ["place", "say", "say", "say", "end_stage"]
    assert person[1]["step"] == taught and person[1]["detail"]["phase"] == "during"

    # learnt: the word is associated with the schema that touched when it was said
    touched_by = _action_at(run_dir, taught)
    assert touched_by["schema_kind"] == "touching"
    schemas = memory_at(log, taught)
    words = [a["obs"]["props"]["word"] for a in schemas[touched_by["schema_id"]]["associations"]]
    assert "touch" in words
    # recalled: the word, heard before the decision, brings touching back
    back = _action_at(run_dir, recalled)
    assert back["schema_kind"] == "touching", back
    ex = next(json.loads(e.data) for e in log.entries if e.topic == "/agent/excitation"
              and json.loads(e.data)["step"] == recalled)
    assert ex["words"] == ["touch"]
    assert any("word" in k for k in ex["selected"]["contributions"]), ex["selected"]

    # the session replays from its log
    r = subprocess.run([sys.executable, "-m", "pschema", "replay", str(run_dir / "log.mcap"),
                        "--verify"], capture_output=True, text=True, env=_env(), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "reproduced" in r.stdout

    # the exported curriculum re-runs to the same messages
    session = tmp_path / "session.yaml"
    r = subprocess.run([sys.executable, "-m", "pschema", "caregiver", "export",
                        str(run_dir / "log.mcap"), "-o", str(session)],
                       capture_output=True, text=True, env=_env(), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    text = session.read_text()
    assert "from the session: 'say touch --during'" in text
    r = subprocess.run([sys.executable, "-m", "pschema", "run", str(session), "--out",
                        str(tmp_path / "scripted"), "--format", "json"],
                       capture_output=True, text=True, env=_env(), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    rerun = Path(json.loads(r.stdout)["run_dir"])
    rerun = rerun if rerun.is_absolute() else tmp_path / rerun
    assert _entries(rerun) == _entries(run_dir)

    # without the last word the robot does not touch then: it is the word that brought it back
    control = tmp_path / "control.yaml"
    lines = text.splitlines()
    i = max(j for j, line in enumerate(lines) if "from the session: 'say touch'" in line)
    control.write_text("\n".join(lines[:i] + lines[i + 3:]) + "\n")
    r = subprocess.run([sys.executable, "-m", "pschema", "run", str(control), "--out",
                        str(tmp_path / "control"), "--format", "json"],
                       capture_output=True, text=True, env=_env(), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    ctl = Path(json.loads(r.stdout)["run_dir"])
    ctl = ctl if ctl.is_absolute() else tmp_path / ctl
    assert _action_at(ctl, recalled)["schema_kind"] != "touching"


@pytest.mark.parametrize(("end", "code"), [("quit\r", 0), ("\x04", 0), ("\x03", 130)],
                         ids=["quit", "ctrl-d", "ctrl-c"])
def test_ending_a_session_keeps_a_log_that_replays(tmp_path: Path, end: str, code: int) -> None:
    """``quit`` or Ctrl-D at the prompt ends the run as the person asked (exit 0), Ctrl-C as
    an interruption (exit 130); each prints the stage table of what was done and leaves an
    INTERRUPTED manifest and a closed log that ``replay --verify`` reproduces as far as it
    went."""
    child = pexpect.spawn(
        sys.executable, ["-m", "pschema", "run", str(CURRICULUM), "--out", str(tmp_path)],
        env=_env(), cwd=str(tmp_path), encoding="utf-8", timeout=180, dimensions=(60, 200),
    )
    p = Person(child)
    child.expect(r"teaching touch 0>")
    p.send("place blue random_unused reachable", "done: place blue at ")
    for _ in range(3):
        p.step()
    p.send("say touch --during", "will say touch during")
    p.step()
    child.expect(r"teaching touch \d+>")
    child.send(end)
    child.expect(pexpect.EOF)
    screen = ANSI.sub("", child.before or "")
    child.close()
    assert child.exitstatus == code, screen[-2000:]
    assert "INTERRUPTED" in screen and "teaching touch" in screen.split("INTERRUPTED")[-1]
    assert ("Error: interrupted" in screen) == (code == 130)
    (run_dir,) = (tmp_path / "teach_touch").iterdir()
    manifest = json.loads((run_dir / "manifest.json").read_text())
    assert manifest["status"] == "INTERRUPTED"
    log = read_log(run_dir / "log.mcap")
    assert log.status is not None and log.status["status"] == "interrupted"
    said = [json.loads(e.data) for e in log.entries if e.topic == "/caregiver/event"
            and json.loads(e.data)["trigger"] == "person"]
    assert [s["response"] for s in said] == ["place", "say"]
    assert manifest["steps"] == said[-1]["step"]
    r = subprocess.run([sys.executable, "-m", "pschema", "replay", str(run_dir / "log.mcap"),
                        "--verify"], capture_output=True, text=True, env=_env(), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "reproduced" in r.stdout
