"""The language experiments (Exp. 8-11, §5.9-5.12) run from their curricula on several seeds,
each outcome checked against the thesis's statement and against the ``no_words`` control
(the same curriculum, the robot hears nothing): an effect seen without the words is not theirs.

Also: renaming the words (another language) changes no action, and the names of two other
colours (orange, purple) taught on two objects steer the robot to each of them.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
import yaml

from pschema.curriculum import resolved_yaml
from pschema.report import language as lang
from pschema.run.api import execute, prepare, prepare_yaml

SEEDS = range(5)
Runs = dict[str, dict[int, lang.RunData]]


@pytest.fixture(scope="module")
def sweep(tmp_path_factory: pytest.TempPathFactory) -> Callable[[str], Runs]:
    cache: dict[str, Runs] = {}

    def get(key: str) -> Runs:
        if key not in cache:
            work = tmp_path_factory.mktemp(key)
            cache[key] = lang.run_curricula([key], list(SEEDS), work, executor="serial")[key]
        return cache[key]

    return get


def test_exp11_touch_red_touches_red_with_grasping_in_the_repertoire(sweep: Callable[[str], Runs]) -> None:
    runs = sweep("exp11")
    for seed in SEEDS:
        heard = lang.exp11_heard(runs["base"][seed])
        ctl = lang.exp11_heard(runs[lang.CONTROL][seed])
        for u in ("touch red", "touch green"):
            h = heard[u]
            colour = u.split()[1]
            other = "green" if colour == "red" else "red"
            # §5.12.1: the touch instantiation of the named colour is executed, not grasping
            assert lang.exp11_outcome(u, h), (seed, u, h)
            assert h.touch[colour] > h.touch[other], (seed, u)
            assert h.touch[colour] > max(h.grasp.values()), (seed, u)
            # the words made the difference: without them the margin is smaller
            c = ctl[u]
            assert h.touch[colour] - h.touch[other] > c.touch[colour] - c.touch[other], (seed, u)
        # 'touch' alone: red or green is touched; equal excitation of the two (Fig. 5.38)
        t = heard["touch"]
        assert lang.exp11_outcome("touch", t), seed
        # 'red' alone: a red instantiation is the most excited of the red/green ones (Fig. 5.39)
        r = heard["red"]
        assert max(r.touch["red"], r.grasp["red"]) > max(r.touch["green"], r.grasp["green"])
    # the sentence effect is the words': without them 'touch red' is not always a red touch
    assert sum(lang.exp11_outcome("touch red", lang.exp11_heard(r)["touch red"])
               for r in runs[lang.CONTROL].values()) < len(SEEDS)


def test_exp10_names_keep_colour_and_near_far_keep_reachability(sweep: Callable[[str], Runs]) -> None:
    runs = sweep("exp10")
    for seed in SEEDS:
        assert lang.exp10_checks(runs["base"][seed]) == dict.fromkeys(
            ("red", "green", "near", "far"), True), seed
        assert runs[lang.CONTROL][seed].memory.obs_assoc.generalised == []


def test_exp09_action_word_outweighs_this_and_is(sweep: Callable[[str], Runs]) -> None:
    runs = sweep("exp09")
    differs = matches = 0
    for seed in SEEDS:
        sents = lang.exp09_sentences(runs["base"][seed])
        acts = {m["step"]: m for m in runs[lang.CONTROL][seed].topic("/agent/action")}
        for sent in lang.SENTENCES:
            verb = sent.split()[-1]
            d = sents[sent]
            assert d[verb] > d["this"] > 0 and d[verb] > d["is"], (seed, sent)
            matches += d["kind"] == lang.KIND[verb]
            differs += acts[d["step"]]["schema_kind"] != lang.KIND[verb]
    # the sentence's act follows on every seed (a verb heard while acting excites its schema,
    # not what it was heard with: docs/ALGORITHMS.md "Associations"); without them it does not
    assert matches == 3 * len(SEEDS)
    assert differs >= len(SEEDS)


@pytest.mark.reproduction
def test_exp08_touch_on_boredom_brings_touching_back(sweep: Callable[[str], Runs]) -> None:
    runs = sweep("exp08")
    ok = sum(lang.exp08_ok(lang.exp08_cues(runs["base"][s])) for s in SEEDS)
    ctl = sum(lang.exp08_ok(lang.exp08_cues(runs[lang.CONTROL][s])) for s in SEEDS)
    # seeds where the Adept never touches the block in stage 1 fail (the body issue of #10)
    assert ok >= len(SEEDS) - 2 and ctl == 0


# -- curricula the tests have not seen: other words, other colours ------------------------------
def _rename(doc: dict[str, Any], words: dict[str, str], objects: dict[str, str] | None = None) -> None:
    """Rename words (and optionally objects) everywhere they occur in a resolved curriculum."""
    objects = objects or {}

    def w(x: str) -> str:
        return " ".join(words.get(t, t) for t in x.split())

    if objects:
        doc["robot"]["objects"] = [objects.get(o, o) for o in doc["robot"]["objects"]]
        # the scene's blocks are chosen by robot.params.objects (robot.objects is not passed on)
        doc["robot"].setdefault("params", {})["objects"] = doc["robot"]["objects"]
    for st in doc["stages"]:
        c = st.get("constraints") or {}
        if c.get("words") is not None:
            c["words"] = [words.get(x, x) for x in c["words"]]
        if c.get("objects") is not None:
            c["objects"] = [objects.get(x, x) for x in c["objects"]]
        st["name"] = re.sub(r"'([^']*)'", lambda m: f"'{w(m.group(1))}'", st["name"])
        for rule in st.get("caregiver") or []:
            for key, spec in rule["do"].items():
                if key == "say":
                    spec["words"] = w(spec["words"])
                    if spec.get("noise"):
                        spec["noise"]["words"] = [words.get(x, x) for x in spec["noise"]["words"]]
                elif isinstance(spec, dict) and "object" in spec:
                    spec["object"] = objects.get(spec["object"], spec["object"])
            when = rule["when"]
            if isinstance(when.get("robot_touches"), str):
                when["robot_touches"] = objects.get(when["robot_touches"], when["robot_touches"])


def _actions(run_dir: Path) -> list[tuple[str, Any]]:
    from pschema.log import read_log

    return [(m["action"]["name"], m["action"].get("params")) for m in
            (e.json() for e in read_log(run_dir / "log.mcap").entries if e.topic == "/agent/action")]


@pytest.mark.parametrize("key", ["exp11", "exp09"])
def test_renaming_the_words_changes_no_action(key: str, tmp_path: Path) -> None:
    words = {"touch": "tocar", "red": "rojo", "green": "verde", "this": "esto", "is": "es",
             "grasp": "agarrar", "drop": "soltar"}
    job = prepare(lang.CURRICULA[key], perception="state", seed=3)
    doc = yaml.safe_load(resolved_yaml(job.curriculum))
    _rename(doc, words)
    other = prepare_yaml(yaml.safe_dump(doc, sort_keys=False), perception="state", seed=3)
    a = execute(job, tmp_path / "a").run_dir
    b = execute(other, tmp_path / "b").run_dir
    assert _actions(a) == _actions(b)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_orange_and_purple_names_steer_to_their_objects(seed: int, tmp_path: Path) -> None:
    """Exp. 10-11 written by a user with other colours and other words."""
    job = prepare(lang.CURRICULA["exp11"], perception="state", seed=seed)
    doc = yaml.safe_load(resolved_yaml(job.curriculum))
    _rename(doc, {"red": "orange", "green": "purple", "touch": "poke"},
            {"red": "orange", "green": "purple"})
    run = execute(prepare_yaml(yaml.safe_dump(doc, sort_keys=False), perception="state",
                               seed=seed), tmp_path)
    data = lang.load_run(run.run_dir, seed, "base")
    ids = {"orange": 4, "purple": 5}
    for colour in ("orange", "purple"):
        acts = [m for m in data.topic("/agent/action") if m["stage"] == f"hearing 'poke {colour}'"]
        assert acts[0]["schema_kind"] == "touching"
        assert lang._touched(data, acts[0]["step"]) == {ids[colour]}, colour
    # the two colour words are associated with different objects (Alg. 8, Fig. 5.33-5.34)
    pats = lang.exp10_patterns(data)
    assert {p.get("colour") for p in pats["orange"]} == {"orange"}
    assert {p.get("colour") for p in pats["purple"]} == {"purple"}
