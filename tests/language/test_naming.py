"""Naming and translation from the memory (§6.2.4, pschema.agent.naming): the answers read the
associations Alg. 8 learnt, and words in a second language are learnt by the same code."""

from __future__ import annotations

import pytest

from pschema.agent import Observation, WorldState
from pschema.agent.memory import SchemaMemory
from pschema.agent.naming import (
    CooccurrenceDictionary,
    Question,
    Word,
    answer,
    find_word,
    name,
    translate,
    word_observation,
)

RED = {"colour": "red", "id": 2}
GREEN = {"colour": "green", "id": 3}
BLUE = {"colour": "blue", "id": 1}


def _block(props: dict, x: int, reachable: bool = True) -> Observation:
    return Observation("visual", {**props, "x": float(x), "y": float(-x), "reachable": reachable})


def _hear(mem: SchemaMemory, obj: Observation, text: str, lang: str | None) -> None:
    mem.hear(WorldState([obj, word_observation(Word(text, lang))]))


def _teach(mem: SchemaMemory, lexicon: dict[str, str], lang: str, offset: int) -> None:
    """Each block named at 4 places (the first out of reach), then the word for every block
    heard twice with each block alone, within reach."""
    for k, props in enumerate((RED, GREEN, BLUE)):
        key = props["colour"]
        for i in range(4):
            _hear(mem, _block(props, offset + 10 * k + i, reachable=i > 0), lexicon[key], lang)
    for i in range(2):
        for k, props in enumerate((GREEN, BLUE, RED)):
            _hear(mem, _block(props, offset + 100 + 10 * k + i), lexicon["*"], lang)


EN = {"red": "apple", "green": "pear", "blue": "plum", "*": "fruit"}
CY = {"red": "afal", "green": "gellygen", "blue": "eirinen", "*": "ffrwyth"}


@pytest.fixture()
def memory() -> SchemaMemory:
    mem = SchemaMemory()
    _teach(mem, EN, "en", 0)
    _teach(mem, CY, "cy", 500)
    return mem


def test_a_word_carries_its_language_and_a_plain_word_is_as_before() -> None:
    assert word_observation("touch") == Observation("word", word="touch")
    assert word_observation(Word("afal", "cy")) == Observation("word", word="afal", lang="cy")
    assert Word("afal", "cy") == "afal"  # the stage's word constraint still matches text


def test_the_second_language_is_associated_by_the_same_generalisation(memory) -> None:
    # Alg. 8 unchanged: each name keeps colour and id concrete in both languages (Fig. 5.33)
    for lex, lang in ((EN, "en"), (CY, "cy")):
        for key in ("red", "green", "blue"):
            w = Observation("word", word=lex[key], lang=lang)
            (p, *_) = memory.obs_assoc.patterns_for(w)
            fixed = {k for k, v in p.props if not str(v).startswith("$")}
            assert fixed == {"colour", "id"}, (lang, key, p)


def test_naming_gives_the_blocks_own_word_not_the_word_for_every_block(memory) -> None:
    new_place = _block(GREEN, 900)
    for lang, lex in (("en", EN), ("cy", CY)):
        a = name(memory, [new_place], lang)
        assert a.word == lex["green"] and a.lang == lang
        # the general word is there, weaker: its pattern keeps only the reachability
        scores = dict(a.candidates)
        assert 0 < scores[lex["*"]] < a.score


def test_below_the_threshold_the_robot_does_not_know(memory) -> None:
    unknown = Observation("visual", colour="purple", id=9, x=1.0, y=2.0, reachable=False)
    a = name(memory, [unknown], "cy")
    assert a.word is None and a.text().startswith("don't know")
    assert name(memory, [_block(RED, 901)], "de").word is None  # no word of that language


def test_a_general_word_asked_with_one_block_in_view_names_that_block(memory) -> None:
    fruit = find_word(memory, "fruit", "en")
    assert fruit is not None
    for props, key in ((RED, "red"), (GREEN, "green"), (BLUE, "blue")):
        a = translate(memory, fruit, "cy", [_block(props, 950)])
        assert a.word == CY[key], (key, a)
    # without the context, the same memory has no reason to prefer one block: one answer
    blind = {translate(memory, fruit, "cy", None).word for _ in range(3)}
    assert len(blind) == 1


def test_a_name_translates_through_its_block_among_others(memory) -> None:
    view = [_block(RED, 960), _block(GREEN, 961), _block(BLUE, 962)]
    q = Question("translate", "en", "gellygen", "cy")
    assert answer(memory, q, view).word == "pear"
    # the block is not in view: what the word refers to is not here, so no answer
    assert answer(memory, q, [_block(RED, 963)]).word is None


def test_what_are_you_doing_names_the_executing_schemas_word() -> None:
    from pschema.agent import Action
    from pschema.agent.naming import doing
    from pschema.agent.schema import Schema

    mem = SchemaMemory()
    touching = mem.add(Schema(0, [], Action("press"), ontology=mem.ontology))
    grasping = mem.add(Schema(1, [], Action("grasp"), ontology=mem.ontology))
    for s, words in ((touching, [("touch", "en"), ("cyffwrdd", "cy")]),
                     (grasping, [("grasp", "en"), ("gafael", "cy")])):
        for text, lang in words:
            w = word_observation(Word(text, lang))
            for _ in range(3):
                s.associations[w] = s.associations.get(w, 0) + 1
                mem.schema_assoc_totals[w] = mem.schema_assoc_totals.get(w, 0) + 1
    assert doing(mem, touching, "cy").word == "cyffwrdd"
    assert doing(mem, grasping, "en").word == "grasp"
    assert doing(mem, None, "en").word is None  # doing nothing yet
    # 'touch' translates through the schema being executed
    q = Question("translate", "cy", "touch", "en")
    assert answer(mem, q, [], doing_now=touching).word == "cyffwrdd"


def test_the_cooccurrence_dictionary_pairs_words_heard_together() -> None:
    d = CooccurrenceDictionary(window=0)
    d.add(1, "apple", "en")
    d.add(1, "afal", "cy")
    d.add(5, "pear", "en")
    d.add(9, "gellygen", "cy")
    d.add(10, "gellygen", "cy")
    assert d.translate("apple", "cy") == "afal"
    # never heard near a word of the language: its most frequent word
    assert d.translate("pear", "cy") == "gellygen"
