"""Table 5.3/5.4 as written by ``make tables``: rows matched by stage name, per-stage
distributions with their increments, and the actions of stages the thesis does not count (the
Adept's blind motor babbling) left out of the first stage's increment."""

from __future__ import annotations

from pschema.report.tables import Sweep, progression_table


def _rows(babble: int) -> list[dict]:
    # cumulative rows of one run: motor babbling, then the thesis's three Adept stages
    out = [{"stage": "motor babbling", "schemas": 111, "generalised": 0, "actions": babble,
            "steps": babble, "end_reason": "saturation"}]
    prev = babble
    for stage, sch, gen, act in (("initial learning", 111, 0, 111),
                                 ("learning to touch", 113, 1, 113),
                                 ("learning to point", 135, 1, 135)):
        out.append({"stage": stage, "schemas": sch, "generalised": gen,
                    "actions": babble + act, "steps": babble + act - prev,
                    "end_reason": "saturation"})
        prev = babble + act
    return out


def _section(text: str, metric: str) -> str:
    return text.split(f"**{metric}**", 1)[1].split("\n\n**", 1)[0]


def test_actions_are_also_counted_from_the_end_of_babbling() -> None:
    sw = Sweep("table_5_3", [0, 1], facts={0: {"rows": _rows(131)}, 1: {"rows": _rows(133)}})
    text, summary = progression_table(sw, "table_5_3")
    assert summary["schemas_and_generalised_exact"] == 2
    assert summary["pattern"] == 2
    actions = _section(text, "actions")
    # the cumulative totals as run, and the first stage's increment from the end of babbling
    assert "| initial learning | 111 | 243.0 ± 1.0 (242-244) | 111.0 ± 0.0 (111) | input |" in actions
    assert "| learning to point | 135 | 267.0 ± 1.0 (266-268) | 22.0 ± 0.0 (22) | outcome |" in actions
    assert "motor babbling" not in text  # not a thesis stage


def test_a_seed_whose_stage_adds_nothing_misses_the_pattern() -> None:
    flat = _rows(0)[1:]
    flat[2] = dict(flat[2], schemas=113)  # pointing adds no schema
    sw = Sweep("table_5_3", [0, 1], facts={0: {"rows": _rows(0)[1:]}, 1: {"rows": flat}})
    text, summary = progression_table(sw, "table_5_3")
    assert summary["pattern"] == 1
    assert "seed 1: learning to point =+" not in text and "seed 1: learning to point ==" in text
