"""Exp. 14 (§6.2.4) run from its curriculum: naming and translation through experience, the
second language learnt by the unchanged association code, and the words arbitrary tokens."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from pschema.agent.persist import memory_to_json
from pschema.curriculum import load_curriculum, resolved_yaml
from pschema.log import read_log
from pschema.report import checks
from pschema.report import translation as tr
from pschema.run.api import execute, prepare_yaml

SEEDS = [0, 1]
ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[int, list[tr.Trial]]:
    return tr.run_translation(SEEDS, tmp_path_factory.mktemp("exp14"), executor="serial")


def _run(config_yaml: str, out: Path) -> Path:
    return Path(execute(prepare_yaml(config_yaml, perception="state"), out).run_dir)


def test_the_robot_names_and_translates_through_what_is_in_view(runs) -> None:
    fig = tr.figures(runs)
    assert fig["seeds"] == len(SEEDS)
    assert fig["naming"] == {"cy": 1.0, "en": 1.0}
    assert fig["translation"]["embodied"] == 1.0
    ctx = fig["contextual"]
    assert ctx["embodied"] == 1.0
    # neither a dictionary from the words alone nor the memory without the context can tell
    # which block 'fruit' means now
    assert ctx["cooccurrence"] < 0.5 and ctx["no_context"] < 0.5
    counts = {k: sum(t.kind == k for t in runs[0]) for k in ("naming", "translation", "contextual")}
    assert counts == {"naming": 12, "translation": 12, "contextual": 12}


@pytest.fixture(scope="module")
def one_and_two(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """exp14 as written, and with the cy words unsaid (everything else the same), seed 0."""
    tmp = tmp_path_factory.mktemp("one_two")
    text = resolved_yaml(load_curriculum(tr.CURRICULUM))
    cfg = yaml.safe_load(text)
    for s in cfg["stages"]:
        if s.get("lang") == "cy":
            s["caregiver"] = [r for r in s["caregiver"] if "say" not in r["do"]]
    return _run(yaml.safe_dump(cfg, sort_keys=False), tmp / "one"), _run(text, tmp / "two")


def test_the_exp14_check_passes_and_fails_without_the_second_language(one_and_two) -> None:
    one, two = one_and_two
    assert checks.outcome(checks.CHECKS["exp14_translation"], checks.Run(two)) is None
    # without the cy words the robot cannot answer in cy, and the check says so
    why = checks.outcome(checks.CHECKS["exp14_translation"], checks.Run(one))
    assert why is not None and "wrong answers" in why


def test_the_second_language_leaves_the_first_languages_associations_as_they_were(
    one_and_two,
) -> None:
    """Alg. 8 unchanged: the one-language run (the cy words unsaid, everything else the same)
    has the same schemas and the same associations of every en word as the two-language run."""
    one = memory_to_json(checks.Run(one_and_two[0]).memory)
    two = memory_to_json(checks.Run(one_and_two[1]).memory)

    def shared(mem: dict) -> dict:
        oa = mem["obs_assoc"]

        def en(o: dict) -> bool:
            return o["props"].get("lang") != "cy"
        return {
            "schemas": mem["schemas"],
            "together": [e for e in oa["together"] if en(e["second"])],
            "seen": [e for e in oa["seen"] if en(e["obs"])],
            "generalised": [e for e in oa["generalised"] if en(e["second"])],
        }

    assert any(e["obs"]["props"].get("lang") == "cy" for e in two["obs_assoc"]["seen"])
    assert not any(e["obs"]["props"].get("lang") == "cy" for e in one["obs_assoc"]["seen"])
    assert shared(one) == shared(two)
    assert len(shared(two)["generalised"]) >= 4  # the en names and 'fruit' generalised


def test_other_words_give_the_same_figures(tmp_path: Path, runs) -> None:
    other = {"en": {"red": "tomato", "green": "lime", "blue": "sloe", "*": "thing"},
             "cy": {"red": "tomato_cy", "green": "leim", "blue": "eirin", "*": "peth"}}
    again = tr.run_translation([0], tmp_path, lexicon=other, executor="serial")
    assert tr.figures(again) == tr.figures({0: runs[0]})
    assert {t.expected for t in again[0]} <= {w for lex in other.values() for w in lex.values()}


def test_a_log_without_questions_has_no_answer_channel(tmp_path: Path) -> None:
    """The answer topic is registered when first written: older curricula log as before."""
    cur = load_curriculum(ROOT / "curricula" / "experiments" / "exp10_nouns_adjectives.yaml")
    text = resolved_yaml(cur)
    assert "lang" not in text and "ask" not in text  # serialised (and hashed) as before
    log = read_log(_run(text, tmp_path) / "log.mcap")
    assert "/agent/answer" not in log.channels


def test_a_malformed_question_is_one_line_with_its_place(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "id: bad\nrobot: {scene: icub, objects: [red]}\nstages:\n  - name: s\n"
        "    caregiver:\n      - when: {stage_start: true}\n"
        "        do: {ask: {question: translate, lang: cy}}\n")
    r = subprocess.run([sys.executable, "-m", "pschema", "validate", str(bad)],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert f"{bad}:7:" in r.stderr and "'word' is given exactly when" in r.stderr
    bad.write_text(bad.read_text().replace("{question: translate, lang: cy}",
                                           "{question: name, object: purple}"))
    r = subprocess.run([sys.executable, "-m", "pschema", "validate", str(bad)],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "unknown object 'purple'" in r.stderr, r.stderr
