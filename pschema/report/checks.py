"""The thesis's statements as checks over finished runs (chapter 5).

Each ``check_<curriculum>`` looks at one run of ``curricula/experiments/<curriculum>.yaml`` and
raises ``AssertionError`` (with the reason) unless the run shows what the thesis reports for
that experiment; ``FORMS`` check the generalised schemas of the progressions against the
thesis's figures (Fig. 5.3/5.7, 5.10, 5.14, 5.44). The tests run them on a few seeds,
``make tables`` on 20 and reports how many pass (:mod:`pschema.report.tables`).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

from pschema.agent.memory import SchemaMemory
from pschema.agent.persist import load_memory
from pschema.log import read_log

#: ids of the iCub's blocks (colour -> id) as the body reports them
BLUE, RED, GREEN = 1, 2, 3


class Run:
    """A finished run (its directory): summary, final memory and log, read lazily."""

    def __init__(self, run_dir: Path | str) -> None:
        self.dir = Path(run_dir)
        self.summary: dict[str, Any] = json.loads((self.dir / "summary.json").read_text())
        self._memory: SchemaMemory | None = None
        self._log: list[tuple[str, dict[str, Any]]] | None = None

    @property
    def config(self) -> dict[str, Any]:
        """The resolved curriculum the run was made from."""
        import yaml

        data = yaml.safe_load((self.dir / "config.resolved.yaml").read_text())
        return data if isinstance(data, dict) else {}

    @property
    def memory(self) -> SchemaMemory:
        if self._memory is None:
            self._memory = load_memory(self.dir / "memory.json")
        return self._memory

    def messages(self, topic: str) -> list[dict[str, Any]]:
        if self._log is None:
            self._log = [(e.topic, e.json()) for e in read_log(self.dir / "log.mcap").entries]
        return [d for t, d in self._log if t == topic]

    def stage_rows(self) -> dict[str, dict[str, Any]]:
        return {r["stage"]: r for r in self.summary["stages"]}

    def plans(self) -> list[dict[str, Any]]:
        return self.messages("/agent/plan")

    def world_after(self, step: int) -> list[dict[str, Any]]:
        for m in self.messages("/world/state"):
            if m["step"] == step and m["phase"] == "after":
                return m["observations"]
        raise AssertionError(f"no after-state for step {step}")


# -- helpers over schemas ------------------------------------------------------------------
def _pre(schema: Any) -> list[Any]:
    return list(schema.pre)


def _post(schema: Any) -> list[Any]:
    return list(schema.predicted())


def touching_schemas(mem: SchemaMemory) -> list[Any]:
    """Generalised schemas with a target action whose predictions include a touch."""
    return [s for s in mem.generalised() if s.action_name == "target"
            and any(o.type == "touch" for o in _post(s))]


def pointing_schemas(mem: SchemaMemory, generalised: bool) -> list[Any]:
    """Schemas about an object that is moved to another place (fetched) without a touch."""
    out = []
    for s in (mem.generalised() if generalised else mem.specific()):
        post = _post(s)
        if any(o.type == "touch" for o in post):
            continue
        objs = [o for o in _pre(s) if o.type == "visual" and o.get("id") not in ("hand", "finger")]
        if objs and any(o.type == "visual" and o.get("id") == objs[0].get("id") and o not in objs
                        for o in post):
            out.append(s)
    return out


def grasping_schemas(mem: SchemaMemory) -> list[Any]:
    return [s for s in mem.generalised() if s.action_name == "grasp"
            and any(o.type == "holding" for o in _post(s))]


def goal_events(run: Run, stage: str) -> list[str]:
    return [p["event"] for p in run.plans() if p["stage"] == stage]


def touched_after(run: Run, step: int) -> set[Any]:
    return {o["props"].get("id") for o in run.world_after(step) if o["type"] == "touch"}


def word_ratio(mem: SchemaMemory, schema: Any, word: str) -> float:
    """The co-occurrence ratio of a word with a schema (its excitation weight, §3.4.1)."""
    for w, n in schema.associations.items():
        if w.get("word") == word:
            return n / mem.schema_assoc_totals[w]
    return 0.0


def steps_hearing(run: Run, stage: str, words: set[str]) -> list[int]:
    return [m["step"] for m in run.messages("/agent/excitation")
            if m["stage"] == stage and set(m["words"]) == words]


def action_at(run: Run, step: int) -> dict[str, Any]:
    for m in run.messages("/agent/action"):
        if m["step"] == step:
            return m
    raise AssertionError(f"no action at step {step}")


# -- behaviour checks, one function per curriculum -------------------------------------------
def check_exp01_touch(run: Run) -> None:
    # Fig. 5.3 (iCub): reachable obj $a at $x,$y -> target hand at $x,$y -> touching obj $a
    (s,) = touching_schemas(run.memory)
    (obj,) = [o for o in _pre(s) if o.type == "visual"]
    assert str(obj.get("id")).startswith("$") and str(obj.get("x")).startswith("$")
    assert obj.get("reachable") is True
    assert run.stage_rows()["learning to touch"]["end_reason"] == "condition"


def _added(run: Run, stage: str, metric: str) -> int:
    rows = run.summary["stages"]
    i = [r["stage"] for r in rows].index(stage)
    return rows[i][metric] - (rows[i - 1][metric] if i else 0)


def check_exp01_touch_adept(run: Run) -> None:
    # Fig. 5.3 (Adept) after two or three placements. Table 5.3's 113 is the 111 joint
    # configurations of the grid (scene design) + 2: checked as what the stage adds
    assert len(touching_schemas(run.memory)) == 1
    assert _added(run, "learning to touch", "generalised") == 1
    assert _added(run, "learning to touch", "schemas") == 2


def check_exp02_point(run: Run) -> None:
    # §5.3.1: one specific pointing schema (a counter-example to touching) per far field
    # offered, and no generalised pointing schema (Table 5.3: 135 schemas, 1 generalised)
    mem = run.memory
    (touch,) = touching_schemas(mem)
    fields = {p["detail"]["location"] for p in run.messages("/caregiver/event")
              if p["stage"] == "learning to point" and p["response"] in ("place", "move")}
    counter = [s for s in pointing_schemas(mem, generalised=False)
               if s.kind == "counter_example" and s.parent == touch.id]
    # Table 5.3's 22 (and 135 = 113 + 22) is the number of far fields the scene has: checked
    # as one counter-example per far field offered, whatever their number
    assert len(counter) == len(fields) > 0
    assert pointing_schemas(mem, generalised=True) == []
    assert _added(run, "learning to point", "schemas") == len(fields)


def check_exp02_point_icub(run: Run) -> None:
    # Fig. 5.10: a generalised pointing schema with 'unreachable obj $a at $x,$y' that predicts
    # the object reachable at the one place the caregiver fetched it to
    (s,) = pointing_schemas(run.memory, generalised=True)
    (obj,) = [o for o in _pre(s) if o.type == "visual"]
    assert obj.get("reachable") is False
    arrived = [o for o in _post(s) if o.type == "visual" and o.get("reachable") is True]
    assert arrived and not str(arrived[0].get("x")).startswith("$")


def check_exp04_grasp(run: Run) -> None:
    # Fig. 5.14: touching $a at $x,$y + grasp -> holding $a, at any location; grasping came
    # after the touching schema's excitation had dropped (Fig. 5.11-5.12)
    (s,) = grasping_schemas(run.memory)
    pre = _pre(s)
    assert any(o.type == "touch" for o in pre)
    (obj,) = [o for o in pre if o.type == "visual"]
    assert str(obj.get("x")).startswith("$") and str(obj.get("y")).startswith("$")
    acts = [m for m in run.messages("/agent/action") if m["stage"] == "learning to grasp"]
    first_grasp = next(i for i, m in enumerate(acts) if m["schema_kind"] == "grasping")
    assert first_grasp >= 2 and all(m["schema_kind"] == "touching" for m in acts[:first_grasp])


def check_exp05_target_states(run: Run) -> None:
    # §5.6.3 (Fig. 5.18): pointing then touching; §5.6.5 (Fig. 5.20): touching then grasping
    mem = run.memory
    for stage, first, second in (("pointing target", pointing_schemas(mem, True), touching_schemas(mem)),
                                 ("grasping target", touching_schemas(mem), grasping_schemas(mem))):
        plans = [p for p in run.plans() if p["stage"] == stage]
        assert [p["event"] for p in plans] == ["plan", "achieved"], stage
        ids = [st["schema"] for st in plans[0]["plan"]["steps"]]
        assert ids == [first[0].id, second[0].id], stage
        # achieved by the second action, noticed in that step (no extra idle step)
        assert run.stage_rows()[stage]["steps"] == 2, stage
        assert plans[1]["step"] == max(m["step"] for m in run.messages("/agent/action")
                                       if m["stage"] == stage)


def check_exp05_target_states_adept(run: Run) -> None:
    # Fig. 5.17: a specific pointing schema chained with the generalised touching schema
    plans = [p for p in run.plans() if p["stage"] == "pointing target"]
    assert [p["event"] for p in plans] == ["plan", "achieved"]
    first, second = (run.memory.get(st["schema"]) for st in plans[0]["plan"]["steps"])
    assert first.kind == "counter_example" and not first.generalised
    assert second.generalised and second in touching_schemas(run.memory)


def check_exp06_unreliable(run: Run) -> None:
    # Fig. 5.23: pointing, touching, grasping chained to reach 'holding'; the object arrives
    # elsewhere than predicted, and touching is instantiated at the real place (Fig. 5.25)
    stage = "holding a distant object"
    plans = [p for p in run.plans() if p["stage"] == stage]
    assert plans[0]["event"] == "plan" and plans[-1]["event"] == "achieved"
    assert len(plans[0]["plan"]["steps"]) == 3
    predicted = plans[0]["plan"]["steps"][1]["binding"]
    acts = [m for m in run.messages("/agent/action") if m["stage"] == stage]
    assert [m["schema_kind"] for m in acts] == ["pointing", "touching", "grasping"]
    real = acts[1]["binding"]
    assert (real["$x"], real["$y"]) != (predicted["$x"], predicted["$y"])


def check_exp07_interference(run: Run) -> None:
    # §5.8.1: the object moved during the reach; the plan is recalculated and still achieved
    stage = "holding despite interference"
    assert goal_events(run, stage) == ["plan", "replan", "achieved"]
    moved = [m for m in run.messages("/caregiver/event")
             if m["stage"] == stage and m["response"] == "interfere" and "location" in m["detail"]]
    assert len(moved) == 1
    acts = [m for m in run.messages("/agent/action") if m["stage"] == stage]
    assert acts[-1]["schema_kind"] == "grasping"
    first, again = acts[0]["binding"], acts[-2]["binding"]
    assert (again["$x"], again["$y"]) != (first["$x"], first["$y"])  # reached again, elsewhere


def check_exp08_verbs(run: Run) -> None:
    # §5.9.1: 'touch' is associated with the generalised touching schema, and hearing it again
    # once the robot is bored (peaks b and d) makes that schema the most excited, a peak
    mem = run.memory
    (touch,) = touching_schemas(mem)
    assert word_ratio(mem, touch, "touch") == 1.0
    for stage in ("learning the verb touch", "the verb at a new place"):
        (cue,) = [m for m in run.messages("/caregiver/event") if m["stage"] == stage
                  and m["trigger"] == "turned_away"]
        exc = {m["step"]: m for m in run.messages("/agent/excitation")}
        heard = exc[cue["step"] + 1]
        assert heard["words"] == ["touch"], stage
        assert heard["selected"]["schema_id"] == touch.id, stage
        assert heard["selected"]["excitation"] > exc[cue["step"]]["selected"]["excitation"]


def check_exp09_noisy_verbs(run: Run) -> None:
    # §5.10.1: the action word weighs more for its schema than 'this' and 'is' (Fig. 5.31)
    mem = run.memory
    (touch,) = touching_schemas(mem)
    (grasp,) = grasping_schemas(mem)
    for s, word in ((touch, "touch"), (grasp, "grasp")):
        assert word_ratio(mem, s, word) > word_ratio(mem, s, "this") > 0
        assert word_ratio(mem, s, word) > word_ratio(mem, s, "is")
    assert word_ratio(mem, grasp, "touch") == 0.0
    # Fig. 5.31: each sentence heard selects its action's schema, and its action word
    # contributes more to that schema's excitation than 'this' and 'is'
    kinds = {"touch": "touching", "grasp": "grasping", "drop": "releasing"}
    for verb, kind in kinds.items():
        (m,) = [m for m in run.messages("/agent/excitation")
                if m["stage"] == "hearing the sentences" and set(m["words"]) == {"this", "is", verb}]
        assert action_at(run, m["step"])["schema_kind"] == kind, verb
        c = m["selected"]["contributions"]
        assert c[f"word(word={verb})"] > c["word(word=this)"] == c["word(word=is)"] > 0, verb


#: experiments whose check cannot fail for a reason the thesis is about: the curriculum puts
#: the tested outcome there (results/experiments.md labels them demonstrations). Exp. 10:
#: the naming stages show each object on both sides of the reach, so Alg. 8 must lift the
#: place and keep the colour; Exp. 13: the useful chain it predicts was made by the
#: curriculum's own goal stage.
DEMONSTRATIONS = {"exp10_nouns_adjectives", "exp13_others"}


def check_exp10_nouns_adjectives(run: Run) -> None:
    # Fig. 5.33-5.36: generalised observation associations keep colour and id for names and
    # only reachability for near/far
    found = {str(w.get("word")): p for p, w in run.memory.obs_assoc.generalised}
    for word, colour, oid in (("red", "red", RED), ("green", "green", GREEN)):
        p = found[word]
        assert (p.get("colour"), p.get("id")) == (colour, oid)
        assert str(p.get("x")).startswith("$") and str(p.get("y")).startswith("$")
    for word, reach in (("near", True), ("far", False)):
        p = found[word]
        assert p.get("reachable") is reach
        assert all(str(p.get(k)).startswith("$") for k in ("colour", "id", "x", "y"))


def check_exp11_sentences(run: Run) -> None:
    # §5.12.1 with grasping in the repertoire: 'touch red' makes the robot touch the red
    # object, 'touch green' the green one, 'touch' either
    for words, oids in (("touch red", {RED}), ("touch green", {GREEN}),
                        ("touch", {RED, GREEN})):
        acts = [m for m in run.messages("/agent/action") if m["stage"] == f"hearing '{words}'"]
        assert acts[0]["schema_kind"] == "touching", words
        touched = touched_after(run, acts[0]["step"])
        assert len(touched) == 1 and touched <= oids, words


def sentence_acts(run: Run, red: int = RED, green: int = GREEN) -> dict[str, bool]:
    """Exp. 11 per sentence: did the first act on hearing it touch (only) a named object?
    (``red``/``green``: the ids of the blocks the words name.)"""
    out = {}
    for words, oids in (("touch red", {red}), ("touch green", {green}),
                        ("touch", {red, green})):
        acts = [m for m in run.messages("/agent/action") if m["stage"] == f"hearing '{words}'"]
        ok = bool(acts) and acts[0]["schema_kind"] == "touching"
        if ok:
            touched = touched_after(run, acts[0]["step"])
            ok = len(touched) == 1 and touched <= oids
        out[words] = ok
    return out


#: Exp. 11 against its no-words control: a sentence's words matter when the share of seeds
#: acting on the named object beats the control's (same draws, no word heard) by this much
EXP11_MARGIN = 0.25


def exp11_against_control(with_words: list[dict[str, bool]],
                          without: list[dict[str, bool]]) -> dict[str, dict[str, float | bool]]:
    """Per sentence: pass rate with words, without (no_words), and whether the difference
    reaches :data:`EXP11_MARGIN` ('touch' alone names no object: its control passes too)."""
    out: dict[str, dict[str, float | bool]] = {}
    for words in ("touch red", "touch green", "touch"):
        w = sum(r[words] for r in with_words) / max(1, len(with_words))
        c = sum(r[words] for r in without) / max(1, len(without))
        out[words] = {"words": w, "no_words": c, "margin": w - c,
                      "pass": w - c >= EXP11_MARGIN}
    return out


def fig_5_39_grasp(run: Run) -> None:
    # Fig. 5.39, the thesis's reading: hearing 'red' alone selects the red *grasp* instance
    # ("due to grasping having been encountered much less frequently than touching")
    (grasp,) = grasping_schemas(run.memory)
    (m,) = [m for m in run.messages("/agent/excitation") if m["stage"] == "hearing 'red'"][:1]
    sel = m["selected"]
    assert sel is not None and sel["schema_id"] == grasp.id, "red: grasping not selected"
    assert sel["binding"].get("$a") == RED, "red: not the red object"


def fig_5_39_red_object(run: Run) -> None:
    # Fig. 5.39, ours (activation counts per instantiation): 'red' directs the first act to
    # the red object, touching or grasping
    acts = [m for m in run.messages("/agent/action") if m["stage"] == "hearing 'red'"]
    assert acts, "no act on hearing 'red'"
    assert touched_after(run, acts[0]["step"]) == {RED}, "red: the red object not touched"


#: both readings of Fig. 5.39, reported for Exp. 11 (the default check is ours)
READINGS: dict[str, dict[str, Callable[[Run], None]]] = {
    "exp11_sentences": {"Fig. 5.39, thesis: 'red' selects grasping red": fig_5_39_grasp,
                        "Fig. 5.39, ours: 'red' acts on the red object": fig_5_39_red_object},
}


def check_exp12_stacking(run: Run) -> None:
    # Fig. 5.44: after 'drop' over the second object, a releasing schema predicting 'stacked'
    stacks = [s for s in run.memory.schemas if s.action_name == "release"
              and any(o.type == "stacked" for o in _post(s))]
    assert len(stacks) == 1
    assert any(o.type == "holding" for o in _pre(stacks[0]))
    row = run.stage_rows()["stacking objects"]
    assert row["end_reason"] == "condition"
    heard = steps_hearing(run, "stacking objects", {"drop"})
    assert heard and action_at(run, heard[0])["action"]["name"] == "release"


def check_exp13_others(run: Run) -> None:
    # Fig. 5.46: the other agent's touch is explained by the generalised touching schema;
    # Fig. 5.47: the useful chain touch -> grasp is predicted as its goal
    (obs,) = run.summary["observations"]
    (touch,) = touching_schemas(run.memory)
    (grasp,) = grasping_schemas(run.memory)
    best = obs["explanations"][0]
    assert best["schema"] == touch.id and best["binding"]["$a"] == RED
    assert [touch.id, grasp.id] in obs["predicted_chains"]


def check_exp14_translation(run: Run) -> None:
    """§6.2.4: every block named in both languages; names and the word for every block
    translated through what is in view"""
    from pschema.report.translation import trials

    asked = trials(run.dir)
    kinds = {t.kind for t in asked}
    assert kinds == {"naming", "translation", "contextual"}, kinds
    wrong = [(t.kind, t.lang, t.asked, t.answers["embodied"]) for t in asked
             if not t.ok("embodied")]
    assert not wrong, f"wrong answers: {wrong[:3]}"


def check_exp15_classifier(run: Run) -> None:
    """§3.8/§6.2.5: each watched act explained by the robot's own schema, bound to the block
    acted on; an unfelt grasp recognised through the classifier and imitated"""
    obs = run.summary["observations"]
    watched = [o for o in obs if o["stage"] == "watching the caregiver"]
    assert len(watched) == 8
    for o in watched:
        assert o["interpreted_as"] == {"touch": "reach", "grasp": "grasp"}[o["act"]], o
        assert o["bound_objects"] == [o["object"]] and o["source"] == "memory", o
    (seen,) = [o for o in obs if o["stage"] == "doing what it saw"]
    assert seen["source"] == "classifier" and seen["interpreted_as"] == "grasp", seen
    assert any(p["stage"] == "doing what it saw" and p["event"] == "achieved"
               for p in run.messages("/agent/plan"))


CHECKS: dict[str, Callable[[Run], None]] = {
    name.removeprefix("check_"): f for name, f in globals().items() if name.startswith("check_")
}


def _var(v: Any) -> bool:
    return isinstance(v, str) and v.startswith("$")


def _objects(obs: Any, self_ids: tuple[str, ...] = ("hand", "finger", "other_hand")) -> list[Any]:
    return [o for o in obs if o.type == "visual" and o.get("id") not in self_ids]


def form_touch_icub(run: Run) -> None:
    # Fig. 5.3/5.7: reachable obj $a at $x,$y -> Target: hand at $x,$y -> touching obj $a
    (s,) = touching_schemas(run.memory)
    (obj,) = _objects(_pre(s))
    assert obj.get("reachable") is True, f"touching schema without reachable=True: {obj}"
    assert all(_var(obj.get(k)) for k in ("id", "x", "y")), f"concrete touching schema: {obj}"
    (hand,) = s.action.target
    assert (hand.get("x"), hand.get("y")) == (obj.get("x"), obj.get("y")), "target not $x,$y"
    assert any(o.type == "touch" and o.get("id") == obj.get("id") for o in _post(s))


def form_point_icub(run: Run) -> None:
    # Fig. 5.10: unreachable obj $a at $x,$y -> Target: hand at $x,$y -> reachable obj $a at a
    # concrete place (where the caregiver brings it)
    (s,) = pointing_schemas(run.memory, generalised=True)
    (obj,) = _objects(_pre(s))
    assert obj.get("reachable") is False and all(_var(obj.get(k)) for k in ("id", "x", "y")), obj
    (arrived,) = [o for o in _objects(_post(s)) if o.get("reachable") is True]
    assert arrived.get("id") == obj.get("id"), arrived
    assert not _var(arrived.get("x")) and not _var(arrived.get("y")), f"arrival lifted: {arrived}"


def form_grasp_icub(run: Run) -> None:
    # Fig. 5.14: obj $a at $x,$y + touching obj $a -> grasp -> holding obj $a, hand at $x,$y
    (s,) = grasping_schemas(run.memory)
    (obj,) = _objects(_pre(s))
    assert all(_var(obj.get(k)) for k in ("id", "x", "y")), f"concrete grasping schema: {obj}"
    assert any(o.type == "touch" and o.get("id") == obj.get("id") for o in _pre(s))
    post = _post(s)
    assert any(o.type == "holding" and o.get("id") == obj.get("id") for o in post)
    assert any(o.get("id") == "hand" and (o.get("x"), o.get("y")) == (obj.get("x"), obj.get("y"))
               for o in post), "the hand is not at $x,$y"


def form_stack_icub(run: Run) -> None:
    # Fig. 5.44: holding the first object over the second, release -> stacked
    stacks = [s for s in run.memory.schemas if s.action_name == "release"
              and any(o.type == "stacked" for o in _post(s))]
    assert len(stacks) == 1, f"{len(stacks)} stacking schemas"
    assert any(o.type == "holding" for o in _pre(stacks[0]))


def form_touch_adept(run: Run) -> None:
    # Fig. 5.3 (Adept): object $a in field $x -> Target: finger in field $x -> touching
    (s,) = touching_schemas(run.memory)
    (obj,) = _objects(_pre(s))
    assert _var(obj.get("id")) and _var(obj.get("field")), f"concrete touching schema: {obj}"
    (finger,) = s.action.target
    assert finger.get("field") == obj.get("field")
    assert any(o.type == "touch" for o in _post(s))


#: the forms of the generalised schemas each progression must learn, by curriculum id
FORMS: dict[str, dict[str, Callable[[Run], None]]] = {
    "icub_stacking": {"touching (Fig. 5.3/5.7)": form_touch_icub,
                      "pointing (Fig. 5.10)": form_point_icub,
                      "grasping (Fig. 5.14)": form_grasp_icub,
                      "stacking (Fig. 5.44)": form_stack_icub},
    "adept_progression": {"touching (Fig. 5.3)": form_touch_adept},
}


def outcome(check: Callable[[Run], None], run: Run) -> str | None:
    """None if ``check`` passes on ``run``, else the reason it fails (one line)."""
    try:
        check(run)
    except AssertionError as e:
        return ((str(e).splitlines() or [""])[0] or _failed_assert(e))[:200]
    except (ValueError, KeyError, StopIteration, IndexError) as e:
        # a destructuring such as ``(s,) = touching_schemas(...)`` found none or several
        return f"{type(e).__name__}: {str(e)[:160]}"
    return None


def _failed_assert(e: AssertionError) -> str:
    """A bare ``assert`` says nothing: name the check's line that failed, as written."""
    import linecache
    import traceback

    here = Path(__file__).name
    for frame in reversed(traceback.extract_tb(e.__traceback__)):
        if Path(frame.filename).name == here and frame.lineno is not None:
            line = linecache.getline(frame.filename, frame.lineno).strip()
            return f"{here}:{frame.lineno}: {line}"
    return "assertion failed"
