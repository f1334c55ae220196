"""The sections ``make tables`` appends for issue 22: the thesis_literal column, both readings
of Fig. 5.39 and Exp. 11 against its no-words control (from made-up sweeps: no runs)."""

from pschema.report import checks
from pschema.report.tables import Sweep, literal_section, readings_and_control, write_thesis_literal


def _sweep(key, rows_per_seed, **extra):
    sw = Sweep(key, list(range(len(rows_per_seed))))
    for s, rows in enumerate(rows_per_seed):
        sw.facts[s] = {"rows": [{"stage": st, "schemas": a, "generalised": g, "actions": n}
                                for st, a, g, n in rows], **extra}
    return sw


def test_literal_section_puts_ours_beside_thesis_literal_per_stage():
    ours = _sweep("t", [[("touch", 52, 1, 10)], [("touch", 52, 1, 12)]])
    lit = _sweep("t", [[("touch", 53, 0, 10)], [("touch", 55, 0, 14)]])
    text = literal_section(ours, lit, [{"stage": "touch", "schemas": 52, "generalised": 1}])
    line = next(ln for ln in text.splitlines() if ln.startswith("| touch"))
    assert line == ("| touch | 52.0 ± 0.0 | 54.0 ± 1.0 | 1.0 ± 0.0 | 0.0 ± 0.0 | 11.0 ± 1.0 "
                    "| 12.0 ± 2.0 | 52 / 1 |")


def test_thesis_literal_has_a_section_for_every_table_on_its_own_seeds(tmp_path):
    ours = {"table_5_3": _sweep("a", [[("x", 1, 0, 1)]] * 3),
            "table_5_4": _sweep("b", [[("babble", 0, 0, 9), ("learning to touch", 1, 0, 1)]] * 3),
            **{f"scenario_{n}": _sweep("s", [[("play", 5, 1, 9)]] * 3) for n in (1, 2, 3)},
            "exp01_touch": _sweep("e", [[("x", 1, 0, 1)]] * 3, check=None)}
    ours["table_5_4"].facts[2]["rows"][1]["schemas"] = 99  # a seed thesis_literal did not run
    lit = {k: _sweep(k, [[(r["stage"], 2, 0, 1) for r in v.facts[0]["rows"]]] * 2, check="miss")
           for k, v in ours.items()}
    text = write_thesis_literal(ours, lit, tmp_path).read_text()
    for head in ("## Table 5.3", "## Table 5.4", "## Tables 5.1 and 5.2", "### Scenario 3",
                 "## Experiments"):
        assert head in text, head
    assert "| exp01_touch | 2/2 | 0/2 |" in text  # ours on the literal's seeds only
    assert "| learning to touch | 1.0 ± 0.0 | 2.0 ± 0.0 |" in text
    assert "| babble |" not in text  # the thesis's stages only
    assert "per-stage pattern: ours **0/2**, thesis_literal **0/2**" in text
    assert "99" not in text


def test_exp11_is_judged_against_its_control_with_the_margin():
    yes = {"touch red": True, "touch green": True, "touch": True}
    no = {"touch red": False, "touch green": True, "touch": True}
    res = checks.exp11_against_control([yes] * 4, [no] * 4)
    assert res["touch red"]["pass"] and not res["touch green"]["pass"]
    assert not res["touch"]["pass"]  # 'touch' alone names no object: the control passes too


def test_both_readings_of_fig_5_39_and_the_control_are_appended(tmp_path):
    (tmp_path / "experiments.md").write_text("# e\n")
    names = list(checks.READINGS["exp11_sentences"])
    ours = _sweep("exp11_sentences", [[("x", 1, 0, 1)]] * 2,
                  readings={names[0]: "no", names[1]: None},
                  sentences={"touch red": True, "touch green": True, "touch": True})
    ctrl = _sweep("exp11_sentences", [[("x", 1, 0, 1)]] * 2,
                  sentences={"touch red": False, "touch green": True, "touch": True})
    readings_and_control({"exp11_sentences": ours}, {"exp11_sentences": ctrl}, tmp_path)
    text = (tmp_path / "experiments.md").read_text()
    assert f"| {names[0]} | 0/2 |" in text and f"| {names[1]} | 2/2 |" in text
    assert "| touch red | 1.00 | 0.00 | +1.00 | yes |" in text
