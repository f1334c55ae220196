"""A person asks the robot in the interactive caregiver (docs/LANGUAGE.md, docs/LIVE.md): the
answer is shown at the prompt, logged on /agent/answer, replayed, verified and exported."""

from __future__ import annotations

import io
import json
from pathlib import Path

import pytest
from rich.console import Console

from pschema.live.console import RunView, TerminalPerson
from pschema.live.export import export_session
from pschema.log import read_log
from pschema.log.verify import verify
from pschema.run.api import execute, prepare, prepare_yaml

CURRICULUM = Path(__file__).with_name("ask_session.yaml")
LINES = [
    "ask red",  # not on the table yet: refused
    "place red random reachable",
    "place green random reachable",
    "ask red in xx",
    "ask what is green called in yy",
    "ask what is zorb in yy",
    "ask what is vand in xx",
    "ask blue in yy",  # not on the table: refused
    "place blue random reachable",
    "ask blue in yy",
    "ask doing",
    "next",
]


@pytest.fixture(scope="module")
def session(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    out = io.StringIO()
    person = TerminalPerson(RunView(), stdin=io.StringIO("\n".join(LINES) + "\n"),
                            console=Console(file=out, width=200, color_system=None))
    job = prepare(CURRICULUM)
    res = execute(job, tmp_path_factory.mktemp("ask"), person=person)
    return Path(res.run_dir), out.getvalue()


def _answers(run_dir: Path) -> list[dict]:
    return [e.json() for e in read_log(run_dir / "log.mcap").entries
            if e.topic == "/agent/answer"]


def test_the_person_sees_the_robots_answers_at_the_prompt(session) -> None:
    _, shown = session
    assert "red is not on the table: the robot cannot see it" in shown
    assert "what is red called in xx? robot: zorb (" in shown
    assert "what is green called in yy? robot: quil (" in shown
    # translation through the block in view: zorb (xx) names the red block, so does vand (yy)
    assert "what is 'zorb' in yy? robot: vand (" in shown
    assert "what is 'vand' in xx? robot: zorb (" in shown
    assert "blue is not on the table: the robot cannot see it" in shown
    assert "what is blue called in yy? robot: don't know" in shown  # never named
    assert "what are you doing? robot: don't know" in shown  # nothing done yet


def test_the_answers_are_logged_and_replayed(session, capsys: pytest.CaptureFixture[str]) -> None:
    run_dir, _ = session
    got = [(a["text"], a["answer"], a["answer_lang"], a["rule"]) for a in _answers(run_dir)]
    assert got == [
        ("what is red called in xx?", "zorb", "xx", -2),
        ("what is green called in yy?", "quil", "yy", -2),
        ("what is 'zorb' in yy?", "vand", "yy", -2),
        ("what is 'vand' in xx?", "zorb", "xx", -2),
        ("what is blue called in yy?", None, None, -2),
        ("what are you doing?", None, None, -2),
    ]
    from pschema.cli import main

    capsys.readouterr()
    try:
        main(["replay", str(run_dir / "log.mcap")])
        code = 0
    except SystemExit as exc:
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    assert code == 0, err
    assert "asking: what is 'zorb' in yy?  robot: vand [yy]" in out
    diff, n = verify(read_log(run_dir / "log.mcap"))
    assert diff is None and n > 0


def test_the_exported_curriculum_asks_the_same_and_gets_the_same_answers(
    session, tmp_path: Path,
) -> None:
    run_dir, _ = session
    text = export_session(read_log(run_dir / "log.mcap"))
    assert '"ask": {"question": "translate"' in text
    assert "the robot answered: vand" in text
    again = execute(prepare_yaml(text), tmp_path).run_dir
    strip = ("rule",)  # exported rules are the stage's own rules now
    a = [{k: v for k, v in m.items() if k not in strip} for m in _answers(run_dir)]
    b = [{k: v for k, v in m.items() if k not in strip} for m in _answers(Path(again))]
    assert json.dumps(a) == json.dumps(b)


@pytest.mark.parametrize(("line", "spec"), [
    ("ask", {"question": "name"}),
    ("ask red in cy", {"question": "name", "object": "red", "lang": "cy"}),
    ("ask what is this called in cy?", {"question": "name", "lang": "cy"}),
    ("ask what is fruit in cy", {"question": "translate", "word": "fruit", "lang": "cy"}),
    ("ask what are you doing", {"question": "doing"}),
])
def test_ask_is_the_rule_a_curriculum_would_write(line: str, spec: dict) -> None:
    import numpy as np

    from pschema.body.registry import make_embodiment
    from pschema.curriculum import load_curriculum
    from pschema.run.caregiver import PersonCaregiver, PersonError

    cur = load_curriculum(CURRICULUM)
    body = make_embodiment(cur.robot.scene, dict(cur.robot.params), "state", 0)
    care = PersonCaregiver(body, cur.stage("asking"), np.random.default_rng(0), set(),
                           TerminalPerson(RunView()), cur.robot.objects)
    cmd = care.parse(line)
    assert cmd.rule is not None and cmd.rule.do.kind == "ask"
    got = cmd.rule.do.model_dump(mode="json", by_alias=True, exclude_none=True)["ask"]
    assert {k: got[k] for k in spec} == spec
    assert not ({"object", "word", "lang"} - set(spec)) & set(got)
    with pytest.raises(PersonError, match="ask ... in LANG: which language"):
        care.parse("ask red in")
