"""Associated observations and words (§3.2.4, §3.7, Exp. 8–11)."""

from pschema.agent import Observation, WorldState

from .test_generalise import GRASP, RELEASE, icub_memory, touch_at
from .toyworld import hand, iobj, word

SPOTS = [(35.0, -66.0), (10.0, 20.0), (-5.0, 40.0), (20.0, 60.0), (18.86, 78.79), (21.35, 75.94)]


def developed_icub(**cfg):
    """Touching and grasping generalised, as after Exp. 1 and 4."""
    agent, here = icub_memory(SPOTS, **cfg)
    m = agent.memory
    _, here = touch_at(m, here, iobj(1, 35.0, -66.0, "red"), 35.0, -66.0)
    _, here = touch_at(m, here, iobj(3, 10.0, 20.0, "green"), 10.0, 20.0)
    for oid, colour, (x, y) in [(1, "red", SPOTS[2]), (3, "green", SPOTS[3])]:
        o = iobj(oid, x, y, colour)
        before = WorldState([hand(x, y), o, Observation("touch", id=oid)])
        m.learn(before, WorldState([hand(x, y), o, Observation("holding", id=oid)]),
                m.find((), GRASP).instantiate(), GRASP)
    touch_g = next(s for s in m.generalised() if s.action_name == "target")
    grasp_g = next(s for s in m.generalised() if s.action == GRASP)
    return agent, here, touch_g, grasp_g


def run_with_words(m, schema, world, after, primitive, words):
    """Execute ``schema`` bound in ``world`` while the caregiver says ``words``."""
    w = WorldState(list(world.observations) + [word(x) for x in words])
    inst = schema.instances(w.conditions(m.ontology))[0]
    return m.learn(w, after, inst, primitive)


def test_exp8_verb_heard_while_touching_raises_the_touching_schema():
    agent, here, touch_g, _ = developed_icub()
    m = agent.memory
    o = iobj(1, 18.86, 78.79, "red")
    world = WorldState([here, o])
    after = WorldState([hand(18.86, 78.79), o, Observation("touch", id=1)])
    run_with_words(m, touch_g, world, after, touch_g.action, ["touch"])
    assert m.schemas[touch_g.id].associations == {word("touch"): 1}
    quiet = WorldState([hand(18.86, 78.79), o])
    spoken = WorldState([hand(18.86, 78.79), o, word("touch")])
    e_quiet = {c.schema_id: c.excitation for c in agent.excite(quiet).candidates}
    e_spoken = {c.schema_id: c.excitation for c in agent.excite(spoken).candidates}
    assert e_spoken[touch_g.id] > e_quiet[touch_g.id]
    others = [e for sid, e in e_spoken.items() if sid != touch_g.id]
    gain = e_spoken[touch_g.id] - e_quiet[touch_g.id]
    assert all(e_spoken[sid] - e_quiet[sid] < gain for sid in e_spoken if sid != touch_g.id)
    assert others


def _teach_sentences(m, touch_g, grasp_g, here, extra_schemas=()):
    o = iobj(1, 18.86, 78.79, "red")
    x, y = 18.86, 78.79
    run_with_words(m, touch_g, WorldState([here, o]),
                   WorldState([hand(x, y), o, Observation("touch", id=1)]),
                   touch_g.action, ["this", "is", "touch"])
    run_with_words(m, grasp_g, WorldState([hand(x, y), o, Observation("touch", id=1)]),
                   WorldState([hand(x, y), o, Observation("holding", id=1)]), GRASP,
                   ["this", "is", "grasp"])
    release = m.find((), RELEASE)
    run_with_words(m, release, WorldState([hand(x, y)]), WorldState([hand(x, y)]), RELEASE,
                   ["this", "is", "drop"])
    for s in extra_schemas:
        run_with_words(m, s, WorldState([hand(x, y)]), WorldState([hand(x, y)]), s.action, ["this"])
    return o


def _word_contributions(agent, schema_id, world):
    ex = agent.excite(world)
    cand = next(c for c in ex.candidates if c.schema_id == schema_id)
    bd = agent.memory.breakdown(cand, world)
    return {o.get("word"): v for o, v in bd.by_world.items() if o.type == "word"}, ex


def test_fig_5_31_the_action_word_contributes_more_than_this_or_is():
    agent, here, touch_g, grasp_g = developed_icub()
    m = agent.memory
    o = _teach_sentences(m, touch_g, grasp_g, here)
    release = m.find((), RELEASE)
    x, y = 18.86, 78.79
    cases = [
        ("touch", touch_g.id, WorldState([hand(0.0, 0.0), o])),
        ("grasp", grasp_g.id, WorldState([hand(x, y), o, Observation("touch", id=1)])),
        ("drop", release.id, WorldState([hand(x, y)])),
    ]
    for verb, sid, base in cases:
        world = WorldState(list(base.observations) + [word("this"), word("is"), word(verb)])
        contrib, ex = _word_contributions(agent, sid, world)
        assert contrib[verb] > contrib["this"] and contrib[verb] > contrib["is"], (verb, contrib)


def test_fig_5_32_this_falls_as_it_is_heard_with_more_actions_grasp_does_not():
    series_this, series_grasp = [], []
    for n_extra in range(0, 4):
        agent, here, touch_g, grasp_g = developed_icub()
        m = agent.memory
        reaches = [s for s in m.schemas if s.action_name == "reach" and not s.pre][:n_extra]
        o = _teach_sentences(m, touch_g, grasp_g, here, reaches)
        x, y = 18.86, 78.79
        world = WorldState([hand(x, y), o, Observation("touch", id=1), word("this"), word("grasp")])
        contrib, _ = _word_contributions(agent, grasp_g.id, world)
        series_this.append(contrib["this"])
        series_grasp.append(contrib["grasp"])
    assert all(a > b for a, b in zip(series_this, series_this[1:], strict=False)), series_this
    assert len(set(round(v, 9) for v in series_grasp)) == 1, series_grasp
    assert series_grasp[0] > series_this[0]


def test_exp10_colour_words_generalise_to_colour_and_id_fig_5_33_5_34():
    agent, here, *_ = developed_icub()
    m = agent.memory
    spots = [(1.0, 70.0, True), (12.0, 60.0, True), (30.0, 90.0, False), (-8.0, 75.0, True)]
    for oid, colour in [(1, "red"), (3, "green")]:
        for x, y, r in spots:
            m.hear(WorldState([here, iobj(oid, x, y, colour, r), word(colour)]))
    (red,) = m.obs_assoc.patterns_for(word("red"))
    (green,) = m.obs_assoc.patterns_for(word("green"))
    assert str(red) == "visual(colour=red, id=1, reachable=$reachable, x=$x, y=$y)"
    assert str(green) == "visual(colour=green, id=3, reachable=$reachable, x=$x, y=$y)"


def test_exp10_near_and_far_generalise_to_reachability_only_fig_5_35_5_36():
    agent, here, *_ = developed_icub()
    m = agent.memory
    objs = [(1, "red"), (3, "green"), (4, "blue")]
    near = [(1.0, 70.0), (12.0, 60.0), (-8.0, 75.0)]
    far = [(30.0, 90.0), (45.0, 95.0), (-30.0, 92.0)]
    for (oid, colour), (x, y) in zip(objs, near, strict=True):
        m.hear(WorldState([here, iobj(oid, x, y, colour, True), word("near")]))
    for (oid, colour), (x, y) in zip(objs, far, strict=True):
        m.hear(WorldState([here, iobj(oid, x, y, colour, False), word("far")]))
    (n,) = m.obs_assoc.patterns_for(word("near"))
    (f,) = m.obs_assoc.patterns_for(word("far"))
    assert str(n) == "visual(colour=$c, id=$a, reachable=True, x=$x, y=$y)"
    assert str(f) == "visual(colour=$c, id=$a, reachable=False, x=$x, y=$y)"


def _grasp_contributions(acting_words_name_observations):
    """'grasp' heard (with 'this is') while touching the red block, after the three sentences:
    its contribution to the touching and to the grasping schema."""
    agent, here, touch_g, grasp_g = developed_icub(
        acting_words_name_observations=acting_words_name_observations)
    m = agent.memory
    o = _teach_sentences(m, touch_g, grasp_g, here)
    x, y = 18.86, 78.79
    world = WorldState([hand(x, y), o, Observation("touch", id=1),
                        word("this"), word("is"), word("grasp")])
    out = {}
    for sid in (touch_g.id, grasp_g.id):
        contrib, _ = _word_contributions(agent, sid, world)
        out[sid] = contrib.get("grasp", 0.0)
    return m, out[touch_g.id], out[grasp_g.id]


def test_a_verb_heard_while_acting_excites_only_its_schema_not_what_it_was_heard_with():
    # Exp. 9's miss (docs/REPRODUCTION_LANGUAGE.md): 'grasp', heard while grasping, was also
    # associated with the touch and the block perceived then, which touching predicts, so on
    # hearing 'this is grasp' while touching it excited touching too (§3.2.4: a verb is
    # associated with the schema; docs/ALGORITHMS.md "Switches", words_while_acting)
    m, to_touch, to_grasp = _grasp_contributions(False)
    assert to_touch == 0.0 and to_grasp > 0.0
    assert not [k for k in m.obs_assoc.together if k[1] == word("grasp")]
    # literal: every word heard is associated with the observations perceived too
    m, to_touch, to_grasp = _grasp_contributions(True)
    assert to_touch > 0.0 and to_grasp > to_touch
    assert (Observation("touch", id=1), word("grasp")) in m.obs_assoc.together


def test_a_word_heard_with_no_act_is_associated_with_what_is_perceived():
    # Exp. 10 (§5.11, Alg. 8): "we simply feed stimuli to the memory" — nouns name
    # observations whatever the switch
    agent, here, *_ = developed_icub()
    m = agent.memory
    m.hear(WorldState([here, iobj(1, 1.0, 70.0, "red"), word("red")]))
    assert m.obs_assoc.together[(iobj(1, 1.0, 70.0, "red"), word("red"))] == 1
