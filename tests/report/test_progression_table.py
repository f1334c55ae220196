"""Table 5.3/5.4 as written by ``make tables``: rows matched by stage name, and the actions of
stages the thesis does not count (the Adept's blind motor babbling) shown apart."""

from __future__ import annotations

from pschema.report.tables import Sweep, progression_table


def _rows(babble: int) -> list[dict]:
    # cumulative rows of one run: motor babbling, then the thesis's three Adept stages
    out = [{"stage": "motor babbling", "schemas": 111, "generalised": 0, "actions": babble,
            "end_reason": "saturation"}]
    for stage, sch, gen, act in (("initial learning", 111, 0, 111),
                                 ("learning to touch", 113, 1, 113),
                                 ("learning to point", 135, 1, 135)):
        out.append({"stage": stage, "schemas": sch, "generalised": gen,
                    "actions": babble + act, "end_reason": "saturation"})
    return out


def test_actions_are_also_counted_from_the_end_of_babbling() -> None:
    sw = Sweep("table_5_3", [0, 1], facts={0: {"rows": _rows(131)}, 1: {"rows": _rows(133)}})
    text, summary = progression_table(sw, "table_5_3")
    assert summary["schemas_and_generalised_exact"] == 2
    totals, _, apart = text.partition("**actions from the end of the stages")
    assert "| initial learning | 111 | 242 | " in totals  # the cumulative totals, as run
    assert "132.0 ± 1.0 actions in those stages" in apart
    assert "| initial learning | 111 | 111 | 111 | 111.0 ± 0.0 | 2/2 |" in apart
    assert "| learning to point | 135 | 135 | 135 | 135.0 ± 0.0 | 2/2 |" in apart


def test_no_extra_table_without_stages_before_the_thesis() -> None:
    rows = _rows(0)[1:]
    text, _ = progression_table(Sweep("table_5_3", [0], facts={0: {"rows": rows}}), "table_5_3")
    assert "actions from the end of the stages" not in text
