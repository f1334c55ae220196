"""Naming and translation through experience (§6.2.4): the robot answers questions.

The memory only ever *hears* words: a word observation is associated with the observations
perceived with it and the schemas executing when it is heard (§3.2.4, Alg. 8, in
:mod:`pschema.agent.associate`). Naming reads those same associations backwards — nothing here
changes how they are learnt, so a second language needs "no further modification to the
learning framework" (§6.2.4):

* **what is this called (in L)?** — the word of L most strongly associated with the attended
  observations (the object pointed at, or everything in view);
* **what are you doing (in L)?** — the word of L most associated with the schema executing;
* **what is X in L?** — through experience, not a dictionary: the observations and schemas *in
  the current context* (present, or being done) that X is associated with are X's referents
  now, and the answer is the word of L that names them. A general word (heard with every
  block) asked with one block in view names that block in L.

Strength of a word for an observation: the co-occurrence ratio the memory keeps (the share of
the word's hearings in which the observation was there, §3.4.1 — summed over a generalised
pattern, Alg. 8) times the share of the observation's elements the association keeps concrete
(as :func:`pschema.agent.excitation.similarity` weighs a remembered observation): 'red', whose
pattern keeps colour and id, is a stronger name for the red block than 'block', whose pattern
keeps only the type, although both were heard every time that block was (Fig. 5.33-5.36).

Languages: a word observation may carry ``lang`` (``word(word=afal, lang=cy)``); words without
one are in no particular language and answer a question in any.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from pschema.agent.matching import match_one
from pschema.agent.observation import Observation, is_variable

if TYPE_CHECKING:
    from pschema.agent.associate import ObservationAssociations
    from pschema.agent.memory import SchemaMemory
    from pschema.agent.schema import Schema

WORD = "word"
#: how many scored words an answer lists besides the chosen one
CANDIDATES = 5


class Word(str):
    """A word as the caregiver says it: text, and the language it is in (or none).

    A ``str`` so that everything handling words as text (the stage's word constraint, the
    log's ``words``) is unchanged; :func:`word_observation` makes the observation heard.
    """

    lang: str | None

    def __new__(cls, text: str, lang: str | None = None) -> Word:
        w = super().__new__(cls, text)
        w.lang = lang
        return w


def word_observation(w: str) -> Observation:
    """The observation of hearing ``w``: ``word(word=w)``, with ``lang`` when it has one."""
    lang = getattr(w, "lang", None)
    if lang is None:
        return Observation(WORD, word=str(w))
    return Observation(WORD, word=str(w), lang=str(lang))


def lang_of(w: Observation) -> str | None:
    v = w.get("lang")
    return None if v is None else str(v)


def in_lang(w: Observation, lang: str | None) -> bool:
    """Is ``w`` a word of ``lang`` (any word when ``lang`` is None)?"""
    return w.type == WORD and (lang is None or lang_of(w) == lang)


# -- strengths -------------------------------------------------------------------------------
def _concreteness(pattern: Observation) -> float:
    """The share of a pattern's elements (its type and properties) that are not variables."""
    fixed = sum(1 for _, v in pattern.props if not is_variable(v))
    return (1 + fixed) / (1 + len(pattern.props))


def strength(assoc: ObservationAssociations, obs: Observation, word: Observation) -> float:
    """How strongly ``word`` names ``obs``, in [0, 1] (module docstring).

    The best of: the concrete association (``obs`` itself heard with the word: ratio x 1) and
    each generalised association (Alg. 8) whose pattern covers ``obs`` (its summed ratio x the
    pattern's concreteness).
    """
    seen = assoc.seen.get(word, 0)
    if not seen:
        return 0.0
    best = assoc.together.get((obs, word), 0) / seen
    for pattern, w in assoc.generalised:
        if w != word or match_one(pattern, obs, {}) is None:
            continue
        n = sum(c for (o, ww), c in assoc.together.items()
                if ww == word and match_one(pattern, o, {}) is not None)
        best = max(best, min(1.0, n / seen) * _concreteness(pattern))
    return best


def _words_for(assoc: ObservationAssociations, obs: Observation) -> set[Observation]:
    """Every word with a concrete or generalised association to ``obs``."""
    out = set(assoc.by_first.get(obs, ()))
    for pattern, w in assoc.generalised:
        if w not in out and match_one(pattern, obs, {}) is not None:
            out.add(w)
    return out


def word_scores(
    memory: SchemaMemory, attended: Iterable[Observation], lang: str | None,
    schemas: Iterable[Schema] = (),
) -> dict[Observation, float]:
    """Each word of ``lang``'s strength for what is attended: the best over the attended
    observations and schemas (a schema's is its association ratio, as excitation weighs it)."""
    assoc = memory.obs_assoc
    scores: dict[Observation, float] = {}
    for o in attended:
        for w in _words_for(assoc, o):
            if in_lang(w, lang):
                scores[w] = max(scores.get(w, 0.0), strength(assoc, o, w))
    for s in schemas:
        for w, v in schema_word_ratios(memory, s).items():
            if in_lang(w, lang):
                scores[w] = max(scores.get(w, 0.0), v)
    return scores


def schema_word_ratios(memory: SchemaMemory, schema: Schema) -> dict[Observation, float]:
    """The words heard while ``schema`` executed, with their excitation weights (§3.4.1)."""
    totals = memory.schema_assoc_totals
    return {w: n / totals[w] for w, n in schema.associations.items() if totals.get(w)}


# -- answers ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class Question:
    """One question: ``name`` | ``translate`` | ``doing``, answered in ``lang``."""

    kind: str
    lang: str | None = None
    word: str | None = None  # translate: the word asked about
    word_lang: str | None = None  # translate: its language (None: any)
    object: str | None = None  # name: what is pointed at (None: everything attended)
    threshold: float = 0.2

    def text(self) -> str:
        """The question as a person would put it."""
        in_l = f" in {self.lang}" if self.lang else ""
        if self.kind == "translate":
            return f"what is {self.word!r}{in_l}?"
        if self.kind == "doing":
            return f"what are you doing{in_l}?"
        return f"what is {'this' if self.object is None else self.object} called{in_l}?"


@dataclass(frozen=True)
class Answer:
    """The robot's answer: a word (None: "don't know"), its strength and what it went by."""

    word: str | None
    lang: str | None
    score: float
    #: the best-scored words of the asked language (word, score), best first
    candidates: tuple[tuple[str, float], ...] = ()
    #: what the answer went through: observations/schemas in the context X is associated with
    referents: tuple[str, ...] = ()

    @property
    def known(self) -> bool:
        return self.word is not None

    def text(self) -> str:
        if self.word is None:
            best = f" (best {self.candidates[0][0]} {self.candidates[0][1]:.2f})" \
                if self.candidates else ""
            return "don't know" + best
        return f"{self.word} ({self.score:.2f})"

    def to_json(self) -> dict[str, Any]:
        return {"answer": self.word, "answer_lang": self.lang, "score": self.score,
                "candidates": [{"word": w, "score": s} for w, s in self.candidates],
                "referents": list(self.referents)}


def _decide(scores: Mapping[Observation, float], threshold: float,
            referents: Sequence[str] = ()) -> Answer:
    ranked = sorted(scores.items(), key=lambda kv: (-kv[1], kv[0].sort_key()))
    cands = tuple((str(w.get("word")), round(s, 6)) for w, s in ranked[:CANDIDATES])
    if not ranked or ranked[0][1] < threshold or ranked[0][1] <= 0.0:
        return Answer(None, None, round(ranked[0][1], 6) if ranked else 0.0, cands,
                      tuple(referents))
    w, s = ranked[0]
    return Answer(str(w.get("word")), lang_of(w), round(s, 6), cands, tuple(referents))


def name(memory: SchemaMemory, attended: Iterable[Observation], lang: str | None,
         threshold: float = 0.2) -> Answer:
    """What is this called (in ``lang``)? The word most associated with ``attended``."""
    return _decide(word_scores(memory, attended, lang), threshold)


def doing(memory: SchemaMemory, schema: Schema | None, lang: str | None,
          threshold: float = 0.2) -> Answer:
    """What are you doing (in ``lang``)? The word most associated with ``schema``."""
    if schema is None:
        return Answer(None, None, 0.0)
    return _decide(word_scores(memory, (), lang, (schema,)), threshold,
                   (f"schema #{schema.id}",))


def find_word(memory: SchemaMemory, text: str, lang: str | None = None) -> Observation | None:
    """The word observation the memory knows for ``text`` (in ``lang`` when given)."""
    known = set(memory.obs_assoc.seen) | set(memory.schema_assoc_totals)
    hits = sorted((w for w in known if w.type == WORD and str(w.get("word")) == text
                   and (lang is None or lang_of(w) == lang)), key=Observation.sort_key)
    return hits[0] if hits else None


def translate(
    memory: SchemaMemory, word: Observation, lang: str | None,
    context: Iterable[Observation] | None, doing_now: Iterable[Schema] = (),
    threshold: float = 0.2,
) -> Answer:
    """What is ``word`` in ``lang``, through what it is associated with *in this context*.

    ``context``: the observations present now (None: no context — every observation the
    memory ever heard the word with, the no-context baseline); ``doing_now``: the schemas
    being executed (with no context: every schema the word was heard with). The referents are
    the context's observations/schemas ``word`` is associated with; each word of ``lang`` is
    scored by how it names a referent, weighted by how well ``word`` names that referent
    (relative to the best referent), so a perfect path scores what naming would.
    """
    assoc = memory.obs_assoc
    if context is None:
        obs = sorted({o for (o, w) in assoc.together if w == word}, key=Observation.sort_key)
        schemas = [s for s in memory.schemas if word in s.associations]
    else:
        obs = sorted(set(context), key=Observation.sort_key)
        schemas = list(doing_now)
    refs: list[tuple[str, float, dict[Observation, float]]] = []
    for o in obs:
        if word not in _words_for(assoc, o):
            continue
        r = strength(assoc, o, word)
        if r > 0:
            refs.append((_obs_text(o), r, word_scores(memory, (o,), lang)))
    for s in schemas:
        r = schema_word_ratios(memory, s).get(word, 0.0)
        if r > 0:
            refs.append((f"schema #{s.id}", r, word_scores(memory, (), lang, (s,))))
    if not refs:
        return Answer(None, None, 0.0)
    top = max(r for _, r, _ in refs)
    scores: dict[Observation, float] = {}
    for _, r, named in refs:
        for w, v in named.items():
            if w != word:
                scores[w] = max(scores.get(w, 0.0), v * r / top)
    best = [t for t, r, _ in refs if r == top]
    return _decide(scores, threshold, best[:CANDIDATES])


def _obs_text(o: Observation) -> str:
    return o.type + "(" + ", ".join(f"{k}={v}" for k, v in o.props) + ")"


def answer(
    memory: SchemaMemory, q: Question, present: Sequence[Observation],
    attended: Sequence[Observation] | None = None, doing_now: Schema | None = None,
) -> Answer:
    """Answer ``q`` from the memory: ``present`` is what is in view (no words, no own body),
    ``attended`` what the caregiver points at (None: ``present``), ``doing_now`` the schema
    being executed (or last executed)."""
    if q.kind == "doing":
        return doing(memory, doing_now, q.lang, q.threshold)
    if q.kind == "translate":
        w = find_word(memory, str(q.word), q.word_lang)
        if w is None:
            return Answer(None, None, 0.0)
        return translate(memory, w, q.lang, present,
                         () if doing_now is None else (doing_now,), q.threshold)
    return name(memory, present if attended is None else attended, q.lang, q.threshold)


@dataclass
class CooccurrenceDictionary:
    """A translation baseline without a body: word pairs heard close together in the utterance
    stream (within ``window`` steps), as a dictionary from text alone would be built.

    With no parallel sentences it has little to go on; a word never heard near any word of
    the asked language gets that language's most frequent word.
    """

    window: int = 1
    heard: list[tuple[int, str, str | None]] = field(default_factory=list)  # step, word, lang

    def add(self, step: int, word: str, lang: str | None) -> None:
        self.heard.append((step, word, lang))

    def translate(self, word: str, lang: str | None) -> str | None:
        pair: dict[str, int] = {}
        freq: dict[str, int] = {}
        for _, w, lg in self.heard:
            if (lang is None or lg == lang) and w != word:
                freq[w] = freq.get(w, 0) + 1
        at = [s for s, w, _ in self.heard if w == word]
        for s, w, lg in self.heard:
            if w == word or (lang is not None and lg != lang):
                continue
            n = sum(1 for t in at if abs(t - s) <= self.window)
            if n:
                pair[w] = pair.get(w, 0) + n
        table = pair or freq
        if not table:
            return None
        return min(table, key=lambda w: (-table[w], w))
