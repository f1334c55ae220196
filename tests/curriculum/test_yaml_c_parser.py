"""libyaml's parser gives the node tree the pure-Python one gives (issue 28: the curricula are
parsed with libyaml when PyYAML has it, ``pschema.curriculum.source.parse_yaml``)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import yaml

from pschema.curriculum import source
from pschema.curriculum.loader import load_curriculum, resolved_yaml
from pschema.errors import CurriculumError

ROOT = Path(__file__).resolve().parents[2]
FILES = sorted(p for d in ("curricula", "pschema/curricula", "pschema/scenes", "scenes",
                           "tests/curriculum/data")
               for p in (ROOT / d).rglob("*.y*ml"))

pytestmark = pytest.mark.skipif(source._CLoader is None, reason="PyYAML without libyaml")


def _tree(node: Any, seen: dict[int, int]) -> Any:
    """A node as plain data: kind, tag, value, where it starts and ends; an alias (a node met
    before) as the number of the node it repeats."""
    if id(node) in seen:
        return ("alias", seen[id(node)])
    seen[id(node)] = len(seen)
    marks = (node.start_mark.line, node.start_mark.column, node.end_mark.line,
             node.end_mark.column)
    if isinstance(node, yaml.ScalarNode):
        return ("scalar", node.tag, node.value, marks)
    if isinstance(node, yaml.SequenceNode):
        return ("seq", node.tag, [_tree(n, seen) for n in node.value], marks)
    return ("map", node.tag, [(_tree(k, seen), _tree(v, seen)) for k, v in node.value], marks)


def _both(text: str) -> tuple[Any, Any]:
    c = yaml.compose(text, Loader=yaml.CSafeLoader)
    py = yaml.compose(text, Loader=yaml.SafeLoader)
    return (None if c is None else _tree(c, {})), (None if py is None else _tree(py, {}))


def test_there_are_files_to_compare():
    assert len(FILES) > 50


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_shipped_yaml_file_composes_to_the_same_tree(path):
    text = path.read_text(encoding="utf-8")
    try:
        yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError:  # a test's broken document: worded by the pure parser (below)
        with pytest.raises(CurriculumError) as got:
            source.parse_yaml(text, "x.yaml")
        saved, source._CLoader = source._CLoader, None
        try:
            with pytest.raises(CurriculumError) as pure:
                source.parse_yaml(text, "x.yaml")
        finally:
            source._CLoader = saved
        assert str(got.value) == str(pure.value)
        return
    c, py = _both(text)
    assert c == py


@pytest.mark.parametrize("name", ["icub_stacking", "adept_progression",
                                  "experiments/exp11_sentences", "ablations/thesis_literal"])
def test_a_resolved_curriculum_composes_to_the_same_tree(name):
    path = ROOT / "curricula" / f"{name}.yaml"
    if name.startswith("ablations/"):  # an ablation resolved onto the iCub progression
        cur = load_curriculum(ROOT / "curricula/icub_stacking.yaml", ablations=[path.stem])
    else:
        cur = load_curriculum(path)
    c, py = _both(resolved_yaml(cur))
    assert c == py


@pytest.mark.parametrize("text", [
    "a: [1, 2\n", "a: 1\n b: 2\n", "a: &x [*x]\n", "'unclosed\n", "a:\n\t- 1\n", "- a\nb: 1\n",
    "a: !!python/object:os.system x\n",
])
def test_a_broken_document_is_refused_in_the_same_words(text):
    def err() -> str:
        try:
            root = source.parse_yaml(text, "x.yaml")
        except Exception as exc:  # noqa: BLE001 -- whatever it raises, the same both ways
            return f"{type(exc).__name__}: {exc}"
        return f"accepted: {root}"

    with_c = err()
    saved, source._CLoader = source._CLoader, None
    try:
        pure = err()
    finally:
        source._CLoader = saved
    assert with_c == pure
