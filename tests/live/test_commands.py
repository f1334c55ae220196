"""The person's commands: parsed into the scripted caregiver's rules, or refused in one line."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pschema.body.registry import make_embodiment
from pschema.curriculum import load_curriculum
from pschema.run.caregiver import PersonCaregiver, PersonError

CURRICULUM = Path(__file__).with_name("teach_touch.yaml")


class _Silent:
    quit = False

    def ask(self, care, stage_step):  # type: ignore[no-untyped-def]
        return None

    def tell(self, text: str) -> None:
        self.last = text


@pytest.fixture(scope="module")
def care() -> PersonCaregiver:
    cur = load_curriculum(CURRICULUM)
    stage = cur.stage("teaching touch")
    assert stage.interactive and stage.caregiver == []
    body = make_embodiment(cur.robot.scene, dict(cur.robot.params), "state", 0)
    return PersonCaregiver(body, stage, np.random.default_rng(0), set(), _Silent(),
                           cur.robot.objects)


@pytest.mark.parametrize(("line", "kind", "spec"), [
    ("say touch", "say", {"words": "touch"}),
    ("say touch --during", "say", {"words": "touch", "timing": "during"}),
    ("place blue", "place", {"object": "blue", "at": "random_unused", "region": "any"}),
    ("place blue random reachable", "place", {"object": "blue", "at": "random",
                                              "region": "reachable"}),
    ("move blue near-12", "move", {"object": "blue", "at": "near-12"}),
    ("remove blue", "remove", {"object": "blue"}),
    ("fetch", "fetch", {"to": "random_unused", "region": "reachable"}),
    ("goal touch blue", "request_goal", [{"type": "touch", "props": {"id": 1}}]),
    ("goal holding id=3 and touch", "request_goal",
     [{"type": "holding", "props": {"id": 3}}, {"type": "touch", "props": {}}]),
    ("other blue", "other_agent", {"touch": "blue"}),
])
def test_a_command_is_the_rule_a_curriculum_would_write(care, line, kind, spec) -> None:
    cmd = care.parse(line)
    assert cmd.rule is not None and cmd.rule.do.kind == kind
    got = cmd.rule.do.model_dump(mode="json", by_alias=True, exclude_none=True)[kind]
    if isinstance(spec, dict):
        assert {k: got[k] for k in spec} == spec
    else:
        assert got == spec


@pytest.mark.parametrize(("line", "message"), [
    ("plac blue", "unknown command 'plac'; did you mean 'place'?"),
    ("place bleu", "unknown object 'bleu'; did you mean 'blue'?"),
    ("place blue near-99", "unknown location 'near-99'"),
    ("say hello", "this stage hears only touch"),
    ("say", "say what?"),
    ("step 0", "step N: N is a number of steps"),
    ("remove blue --during", "--during is for say, place and move"),
    ("goal flying blue", "unknown observation type 'flying'"),
    ("place blue near-1 far-2 any", "give one place"),
])
def test_a_bad_command_is_refused_in_one_line(care, line, message) -> None:
    with pytest.raises(PersonError) as err:
        care.parse(line)
    assert message in str(err.value) and "\n" not in str(err.value)


def test_control_words(care) -> None:
    assert care.parse("").control == "step"
    assert care.parse("step 5").count == 5
    assert care.parse("next").control == "next"
