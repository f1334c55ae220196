"""The switches of the non-thesis decisions (docs/ALGORITHMS.md "Switches", issue 22): each
changes what it names, the defaults are ours, ``thesis_literal`` turns every one."""

from pathlib import Path

import pytest

from pschema.agent import Action, Observation, WorldState
from pschema.agent.controller import Agent
from pschema.agent.memory import MemoryConfig, SchemaMemory
from pschema.curriculum import load_curriculum, resolved_yaml
from pschema.curriculum.models import Mechanism
from pschema.run.caregiver import Caregiver, StepInfo

from .test_generalise import icub_memory, touch_at
from .toyworld import hand, iobj

REPO = Path(__file__).resolve().parents[2]


def _touching(m):
    return [g for g in m.generalised() if any(o.type == "touch" for o in g.predicted())]


def test_lift_booleans_makes_reachable_a_variable_of_the_touching_schema():
    spots = [(35.0, -66.0), (10.0, 20.0)]
    for lift, want in ((False, True), (True, "$reachable")):
        agent, here = icub_memory(spots, lift_booleans=lift)
        m = agent.memory
        _, here = touch_at(m, here, iobj(1, 35.0, -66.0, "red", reachable=True), 35.0, -66.0)
        _, here = touch_at(m, here, iobj(3, 10.0, 20.0, "green", reachable=True), 10.0, 20.0)
        (g,) = _touching(m)
        (obj,) = [o for o in g.pre if o.type == "visual"]
        assert obj.get("reachable") == want, lift


def test_held_is_body_off_makes_a_held_block_a_precondition():
    held = Observation("holding", id=1)
    block = iobj(1, 5.0, 5.0)
    world = WorldState([hand(5.0, 5.0), held, block])
    ours = SchemaMemory(config=MemoryConfig())
    literal = SchemaMemory(config=MemoryConfig(held_is_body=False))
    assert block not in world.conditions(ours.ontology)
    assert block in world.conditions(literal.ontology)
    assert literal.ontology.attached_by == {} and ours.ontology.attached_by


def test_self_excites_counts_the_body_in_excitation():
    world = WorldState([hand(1.0, 2.0), iobj(1, 3.0, 4.0)])
    assert hand(1.0, 2.0) not in SchemaMemory()._exciting(world)
    assert hand(1.0, 2.0) in SchemaMemory(config=MemoryConfig(self_excites=True))._exciting(world)


def test_literal_activation_counts_every_execution_of_the_schema():
    spots = [(35.0, -66.0), (10.0, 20.0), (-5.0, 40.0)]
    counts = {}
    for per_instance in (True, False):
        agent, here = icub_memory(spots, activations_per_instance=per_instance)
        m = agent.memory
        _, here = touch_at(m, here, iobj(1, 35.0, -66.0), 35.0, -66.0)
        _, here = touch_at(m, here, iobj(3, 10.0, 20.0), 10.0, 20.0)
        (g,) = _touching(m)
        o = iobj(2, -5.0, 40.0)
        before = WorldState([here, o])
        (inst,) = g.instances(before.conditions(m.ontology))
        after = WorldState([hand(-5.0, 40.0), o, Observation("touch", id=2)])
        m.learn(before, after, inst, Action.of("reach", x=-5.0, y=40.0))
        other = g.instantiate({"$a": 9, "$x": 1.0, "$y": 1.0, "$c": "red"})
        counts[per_instance] = (g.executions_of(inst.binding), g.executions_of(other.binding))
    assert counts[True] == (1, 0)  # ours: per instantiation
    assert counts[False] == (1, 1)  # literal: the schema's executions, for every binding


def test_keep_relations_off_leaves_alg5_replacements(monkeypatch):
    import pschema.agent.generalise as gen

    called = []
    # both Alg. 3 paths: the transcribed one (generalise_direct) and the memoised one
    real, real_fast = gen.keep_relations, gen.keep_relations_fast
    monkeypatch.setattr(gen, "keep_relations", lambda *a: called.append(1) or real(*a))
    monkeypatch.setattr(gen, "keep_relations_fast",
                        lambda *a: called.append(1) or real_fast(*a))
    for keep in (True, False):
        called.clear()
        agent, here = icub_memory([(35.0, -66.0), (10.0, 20.0)], keep_relations=keep)
        m = agent.memory
        _, here = touch_at(m, here, iobj(1, 35.0, -66.0), 35.0, -66.0)
        _, here = touch_at(m, here, iobj(3, 10.0, 20.0), 10.0, 20.0)
        assert _touching(m)
        assert bool(called) == keep


def _tied_memory():
    m = SchemaMemory()
    a, b = Action.of("reach", x=1.0, y=0.0), Action.of("reach", x=2.0, y=0.0)
    m.learn(WorldState(), WorldState([Observation("visual", id="x", field=1)]), None, a)
    m.learn(WorldState(), WorldState([Observation("visual", id="x", field=2)]), None, b)
    # the world excites both schemas equally: one property each in common
    world = WorldState([Observation("visual", id="x", field=3)])
    return m, world


def test_seeded_ties_draw_among_equally_excited_schemas_first_takes_the_lowest_id():
    m, world = _tied_memory()
    assert len(m.excite(world).tied()) == 2
    first = {Agent(m, ties="first", tie_seed=s).decide(world, []).schema_id for s in range(8)}
    assert first == {0}
    seeded = [Agent(m, ties="seeded", tie_seed=s).decide(world, []).schema_id for s in range(8)]
    assert set(seeded) == {0, 1}
    assert seeded == [Agent(m, ties="seeded", tie_seed=s).decide(world, []).schema_id
                      for s in range(8)]  # deterministic per seed
    with pytest.raises(ValueError):
        Agent(m, ties="random")


def test_mechanism_defaults_leave_the_curriculum_unchanged_and_thesis_literal_sets_all():
    path = REPO / "curricula" / "icub_stacking.yaml"
    assert "mechanism" not in resolved_yaml(load_curriculum(path))
    lit = load_curriculum(path, ablations=["thesis_literal"]).mechanism
    defaults = Mechanism()
    for name in Mechanism.model_fields:
        assert getattr(lit, name) != getattr(defaults, name), name
    assert "mechanism:" in resolved_yaml(load_curriculum(path, ablations=["thesis_literal"]))


def test_an_unknown_switch_value_is_rejected_with_a_suggestion():
    from pydantic import ValidationError

    with pytest.raises(ValidationError, match="did you mean 'first'"):
        Mechanism(ties="firts")


class _Body:
    def held(self):
        return None


def _care():
    from pschema.curriculum.models import Stage

    return Caregiver(_Body(), Stage(name="s"), None, set())  # type: ignore[arg-type]


def test_turned_away_fires_when_the_robot_leaves_a_schema_it_repeated():
    c = _care()
    seen = []
    for sid in (4, 4, 4, 7, 7, 2):
        c._observe(StepInfo(1, schema_id=sid, reason="excitation"))
        seen.append(c._turned)
    assert seen == [False, False, False, True, False, True]
    c = _care()
    for sid in (4, 7):  # 4 ran once: not boredom
        c._observe(StepInfo(1, schema_id=sid, reason="excitation"))
    assert not c._turned


def test_tried_everything_fires_on_the_first_decision_after_the_untried_ones():
    c = _care()
    seen = []
    for reason in ("untried", "untried", "excitation", "excitation", "untried", "bored"):
        c._observe(StepInfo(1, schema_id=1, reason=reason))
        seen.append(c._explored)
    assert seen == [False, False, True, False, False, True]


def test_skip_lets_the_trigger_pass_that_many_times_and_leaves_the_rule_serialised_as_before():
    from pschema.curriculum.models import Rule, Stage

    rule = {"when": {"every": 1}, "do": {"say": {"words": "drop"}}, "times": 1}
    assert "skip" not in Rule.model_validate(rule).model_dump()
    stage = Stage(name="s", caregiver=[{**rule, "skip": 1}])
    c = Caregiver(_Body(), stage, None, set())  # type: ignore[arg-type]
    fired = [bool(c.between(StepInfo(n))) for n in (1, 2, 3)]
    assert fired == [False, True, False]


def test_seeded_bindings_draws_which_object_but_not_between_schemas():
    m, world = _tied_memory()  # two schemas tie: the older one wins
    assert {Agent(m, ties="seeded_bindings", tie_seed=s).decide(world, []).schema_id
            for s in range(8)} == {0}
    spots = [(35.0, -66.0), (10.0, 20.0), (-5.0, 40.0), (20.0, 30.0)]
    agent, here = icub_memory(spots)
    m = agent.memory
    _, here = touch_at(m, here, iobj(1, 35.0, -66.0, "red"), 35.0, -66.0)
    _, here = touch_at(m, here, iobj(3, 10.0, 20.0, "green"), 10.0, 20.0)
    (g,) = _touching(m)
    two = WorldState([here, iobj(2, -5.0, 40.0, "blue"), iobj(4, 20.0, 30.0, "orange")])
    tied = m.excite(two).tied()
    assert {c.schema_id for c in tied} == {g.id} and len(tied) == 2
    objs = {dict(Agent(m, ties="seeded_bindings", tie_seed=s).decide(two, []).instance.binding)["$a"]
            for s in range(8)}
    assert objs == {2, 4}
    firsts = {dict(Agent(m, ties="first").decide(two, []).instance.binding)["$a"] for _ in range(3)}
    assert len(firsts) == 1
