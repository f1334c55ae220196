"""Persistence, determinism, binding properties and bad input (issue: schema memory)."""

import json
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pschema.agent import Action, Observation, WorldState
from pschema.agent.matching import bind_all
from pschema.agent.memory import SchemaMemory
from pschema.agent.persist import (
    FORMAT,
    load_memory,
    memory_from_json,
    memory_to_json,
    save_memory,
)
from pschema.agent.schema import Schema
from pschema.errors import MemoryFileError, ObservationError, PschemaError, SchemaError

from .test_language import _teach_sentences, developed_icub
from .toyworld import ToyAdept, new_agent, play_step


def _developed():
    agent, here, touch_g, grasp_g = developed_icub()
    _teach_sentences(agent.memory, touch_g, grasp_g, here)
    return agent.memory


def test_save_load_round_trips_exactly(tmp_path: Path):
    m = _developed()
    p = tmp_path / "memory.json"
    save_memory(m, p)
    m2 = load_memory(p)
    assert memory_to_json(m2) == memory_to_json(m)
    # and the loaded memory behaves the same
    w = WorldState(list(m.schemas[-1].pre))
    a = [(c.schema_id, c.binding, c.excitation) for c in m.excite(w).candidates]
    b = [(c.schema_id, c.binding, c.excitation) for c in m2.excite(w).candidates]
    assert a == b


def test_same_experience_gives_identical_memories():
    def run() -> dict:
        toy = ToyAdept(fields=[4, 9, 12, 30, 87], far={87}, fetch_to=[9])
        agent = new_agent()
        for _ in range(5):
            play_step(agent, toy)
        for oid, f in [(1, 4), (2, 12), (3, 87), (1, 30)]:
            toy.objects = {oid: f}
            for _ in range(3):
                play_step(agent, toy)
        return memory_to_json(agent.memory)

    assert json.dumps(run(), sort_keys=True) == json.dumps(run(), sort_keys=True)


def test_corrupt_memory_file_names_file_and_position(tmp_path: Path):
    p = tmp_path / "bad.json"
    p.write_text('{"format": "pschema.memory", "version": 1,\n "schemas": [')
    with pytest.raises(MemoryFileError, match=r"bad\.json:2:\d+: invalid JSON"):
        load_memory(p)


def test_newer_memory_version_is_refused_with_upgrade_hint(tmp_path: Path):
    p = tmp_path / "new.json"
    p.write_text(json.dumps({"format": FORMAT, "version": 99}))
    with pytest.raises(MemoryFileError, match="version 99 is newer.*upgrade pschema"):
        load_memory(p)


def test_malformed_memory_content_is_a_clear_error():
    data = memory_to_json(_developed())
    del data["schemas"][0]["pre"]
    with pytest.raises(MemoryFileError, match=r"^x.json: schemas\[0\].pre: missing$"):
        memory_from_json(data, "x.json")
    with pytest.raises(MemoryFileError, match="not a pschema memory"):
        memory_from_json([1, 2], "y.json")


def test_unreadable_memory_file(tmp_path: Path):
    with pytest.raises(MemoryFileError, match="cannot read memory file"):
        load_memory(tmp_path / "missing.json")


def test_non_scalar_property_is_refused():
    with pytest.raises(ObservationError, match="property 'pos' must be a bool, int, float or str"):
        Observation("visual", pos=[1, 2])
    assert issubclass(ObservationError, PschemaError)


def test_unbound_post_condition_variable_is_refused():
    m = SchemaMemory()
    with pytest.raises(SchemaError, match=r"uses variable\(s\) \$z that no pre-condition or target"):
        Schema(0, [Observation("visual", id="$a")], Action.of("grasp"),
               [Observation("holding", id="$z")], ontology=m.ontology)


# -- property-based: matching and binding ---------------------------------------------------
values = st.sampled_from([1, 2, 3, "red", "green"])
obs_st = st.builds(
    lambda t, a, b: Observation(t, id=a, x=b), st.sampled_from(["visual", "touch"]), values, values
)


@st.composite
def pattern_and_state(draw):
    state = draw(st.sets(obs_st, min_size=1, max_size=6))
    k = draw(st.integers(1, min(3, len(state))))
    chosen = draw(st.permutations(sorted(state, key=Observation.sort_key)))[:k]
    pats = []
    for o in chosen:
        props = dict(o.props)
        for name in list(props):
            if draw(st.booleans()):
                props[name] = draw(st.sampled_from(["$a", "$b", "$c"]))
        pats.append(Observation(o.type, props))
    return pats, frozenset(state)


@settings(max_examples=200, deadline=None)
@given(pattern_and_state())
def test_every_binding_puts_the_preconditions_inside_the_state(ps):
    pats, state = ps
    for b in bind_all(pats, state):
        assert {p.bind(b) for p in pats} <= state


@settings(max_examples=100, deadline=None)
@given(pattern_and_state())
def test_binding_never_mutates_the_stored_schema(ps):
    pats, state = ps
    m = SchemaMemory()
    s = Schema(0, pats, Action.of("grasp"), pats, ontology=m.ontology)
    before = json.dumps(s.to_json(), sort_keys=True, default=str)
    insts = s.instances(state)
    for i in insts:
        assert i.pre <= state
    assert json.dumps(s.to_json(), sort_keys=True, default=str) == before


def test_two_objects_give_two_instantiations_of_one_generalised_schema():
    m = SchemaMemory()
    pat = Observation("visual", colour="$c", id="$a", x="$x", y="$y")
    s = Schema(0, [pat], Action.of("grasp"), [Observation("holding", id="$a")], ontology=m.ontology)
    state = frozenset({Observation("visual", colour="red", id=1, x=1.0, y=2.0),
                       Observation("visual", colour="green", id=3, x=4.0, y=5.0)})
    insts = s.instances(state)
    assert sorted(str(i.post[0]) for i in insts) == ["holding(id=1)", "holding(id=3)"]


def test_loading_shares_equal_observations_and_keeps_their_value_types():
    """A memory file repeats observations in many schemas: loading makes one object per
    distinct observation (issue 28), but ``id=1``, ``id=1.0`` and ``id=True`` stay apart, and
    the loaded memory is the one saved."""
    m = SchemaMemory()
    for v in (1, 1.0, True, 1):
        m.new_schema([Observation("visual", id=v, field=3)], Action.of("move", j=len(m)),
                     [Observation("visual", id=v, field=4)])
    data = memory_to_json(m)
    loaded = memory_from_json(json.loads(json.dumps(data)))
    assert memory_to_json(loaded) == data
    pre = [s.pre[0] for s in loaded.schemas]
    assert [type(o.get("id")) for o in pre] == [int, float, bool, int]
    assert pre[0] is pre[3] and pre[0] is not pre[1] and pre[0] is not pre[2]
    assert loaded.schemas[0].predicted()[0] is loaded.schemas[3].predicted()[0]
    # ...and they are the memory's own objects (its interner's): nothing to share again
    for s in loaded.schemas:
        held = [*s.pre, *s.associations, *(o for sl in s.slots.values() for o in sl.counts)]
        assert all(loaded.observations(o) is o for o in held)


def test_loading_keeps_the_sign_of_a_zero():
    """0.0 == -0.0 (and they hash alike), but each observation loads as it was saved."""
    m = SchemaMemory()
    for v in (0.0, -0.0, 0.0):
        m.new_schema([Observation("visual", x=v, field=3)], Action.of("move", j=len(m)),
                     [Observation("visual", x=v, field=4)])
    data = memory_to_json(m)
    loaded = memory_from_json(json.loads(json.dumps(data)))
    assert memory_to_json(loaded) == data
    assert [repr(s.pre[0].get("x")) for s in loaded.schemas] == ["0.0", "-0.0", "0.0"]
    assert [repr(s.predicted()[0].get("x")) for s in loaded.schemas] == ["0.0", "-0.0", "0.0"]


def _count_validations(monkeypatch) -> list[str]:
    """The files ``load_memory`` validates in full (each call's source), from now on."""
    import pschema.agent.persist as persist

    calls: list[str] = []
    real = persist.validate_memory_json

    def counted(d, source):
        calls.append(source)
        return real(d, source)

    monkeypatch.setattr(persist, "validate_memory_json", counted)
    return calls


def test_a_file_this_code_wrote_loads_without_validation_and_an_edit_is_validated(
    tmp_path: Path, monkeypatch
):
    """A saved memory carries a checksum of its text: read back unchanged, it is trusted (the
    pydantic validation is skipped) and gives the same memory; any edit breaks the checksum,
    and the file is validated in full (the same clear error as before)."""
    import pschema.agent.persist as persist

    m = _developed()
    p = tmp_path / "memory.json"
    save_memory(m, p)
    text = p.read_text()
    data = json.loads(text)
    assert persist.written_by_pschema(text, data)
    calls = _count_validations(monkeypatch)
    trusted = load_memory(p)
    assert calls == [] and memory_to_json(trusted) == memory_to_json(m)
    # the same file edited by hand (a value changed, the checksum kept): validated, and wrong
    edited = text.replace('"upsilon": ', '"upsilon": -', 1)
    assert not persist.written_by_pschema(edited, json.loads(edited))
    p.write_text(edited)
    with pytest.raises(MemoryFileError, match=r"memory\.json: upsilon: input should be greater"):
        load_memory(p)
    assert calls == [str(p)]
    # an edit that keeps the file valid is validated too, and loads
    p.write_text(text.replace('"step": ', '"step":  ', 1))
    assert memory_to_json(load_memory(p)) == memory_to_json(m)
    assert len(calls) == 2
    # a file without a checksum (an older pschema's) is validated
    del data["checksum"]
    p.write_text(json.dumps(data, indent=1))
    assert memory_to_json(load_memory(p)) == memory_to_json(m)
    assert len(calls) == 3


def test_a_file_another_release_wrote_is_validated_even_with_a_good_checksum(
    tmp_path: Path, monkeypatch
):
    """The checksum proves a file unchanged, not that this release's model fits it: a file of
    the same format version written by another pschema release (another ``writer``), with a
    checksum that holds, is validated in full; this release's own files name it as writer."""
    import pschema.agent.persist as persist

    m = _developed()
    p = tmp_path / "memory.json"
    save_memory(m, p)
    own = p.read_text()
    assert json.loads(own)["writer"] == persist.WRITER
    assert persist.WRITER.startswith("pschema ")
    # the same memory as another release writes it: its checksum is good, its writer another
    monkeypatch.setattr(persist, "WRITER", "pschema 0.0.9 (0123456789abcdef)")
    other = persist.memory_text(persist.memory_to_json(m))
    monkeypatch.undo()
    data = json.loads(other)
    assert data["writer"] == "pschema 0.0.9 (0123456789abcdef)"
    m_ = persist._CHECKSUM_AT.match(other)
    assert m_ is not None and data["checksum"] == m_.group(1)
    assert persist._digest(other[: m_.start(1)] + "0" * 64 + other[m_.end(1):]) == m_.group(1)
    assert not persist.written_by_pschema(other, data)
    assert persist.written_by_pschema(own, json.loads(own))
    calls = _count_validations(monkeypatch)
    real_writer = persist.WRITER
    p.write_text(other)
    assert memory_to_json(load_memory(p)) == memory_to_json(m)
    assert calls == [str(p)]
    # ...and one whose content breaks this release's model is refused (its checksum holds)
    bad = dict(persist.memory_to_json(m), upsilon=-1)
    monkeypatch.setattr(persist, "WRITER", "pschema 0.0.9 (0123456789abcdef)")
    p.write_text(persist.memory_text(bad))
    monkeypatch.setattr(persist, "WRITER", real_writer)
    with pytest.raises(MemoryFileError, match=r"upsilon: input should be greater"):
        load_memory(p)
    # a file with a good checksum and no writer (this format before the field existed) too
    p.write_text(_without_writer(persist.memory_to_json(m)))
    old = p.read_text()
    m_ = persist._CHECKSUM_AT.match(old)
    assert m_ is not None
    assert persist._digest(old[: m_.start(1)] + "0" * 64 + old[m_.end(1):]) == m_.group(1)
    assert not persist.written_by_pschema(old, json.loads(old))
    assert memory_to_json(load_memory(p)) == memory_to_json(m)
    assert len(calls) == 3


def _without_writer(data: dict) -> str:
    """The text an earlier pschema wrote: the checksum (sha256 of the text with the digest
    as zeros) and no writer."""
    import hashlib

    head = {"format": data["format"], "version": data["version"], "checksum": "0" * 64}
    text = json.dumps({**head, **{k: v for k, v in data.items() if k not in head}}, indent=1)
    text += "\n"
    return text.replace("0" * 64, hashlib.sha256(text.encode()).hexdigest(), 1)
