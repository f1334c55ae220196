"""YAML parsed into a tree that remembers where every key and value came from.

A :class:`Node` wraps each value with its :class:`Src` (file, 1-based line and column) so a
pydantic error location, after includes, ablations and ``--set`` overrides have been merged
in, still points at the file and line that wrote the offending value.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from yaml.nodes import MappingNode, ScalarNode, SequenceNode

from pschema.curriculum.models import yaml_bool_message
from pschema.errors import CurriculumError

Key = str | int
Path_ = tuple[Key, ...]


@dataclass(frozen=True)
class Src:
    """Where a value was written: a file (or ``--set k=v``) and a 1-based line and column."""

    file: str
    line: int = 0  # 0: no line (a command-line override)
    col: int = 0

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}" if self.line else self.file


@dataclass
class Node:
    """A YAML value with its source; mappings also keep the source of each key."""

    value: Any  # dict[Key, Node] | list[Node] | a scalar
    src: Src
    key_src: dict[Key, Src] = field(default_factory=dict)
    raw: str | None = None  # a scalar's text as written (``no`` for False)

    @property
    def is_map(self) -> bool:
        return isinstance(self.value, dict)

    @property
    def is_list(self) -> bool:
        return isinstance(self.value, list)


def dotted(path: Path_) -> str:
    """``("stages", 1, "end")`` -> ``"stages.1.end"``; the root is ``(top level)``."""
    return ".".join(str(p) for p in path) if path else "(top level)"


def fail(src: Src, path: Path_, message: str) -> CurriculumError:
    """The one-line ``file:line:col: dotted.path: message`` error."""
    return CurriculumError(f"{src}: {dotted(path)}: {message}")


def display_path(path: Path) -> str:
    """A path as the user would type it: relative to the working directory when inside it,
    ``pschema:stages/x.yaml`` for a shipped file elsewhere (an installed package)."""
    from pschema.library import display

    try:
        rel = os.path.relpath(path)
    except ValueError:  # another drive (Windows)
        return display(path)
    return display(path) if rel.startswith("..") else rel


_scalars = yaml.SafeLoader("")  # only its scalar constructor is used


def _src(name: str, mark: Any) -> Src:
    return Src(name, mark.line + 1, mark.column + 1)


#: the largest YAML document read (a curriculum or a robot spec is a few KiB)
MAX_YAML_BYTES = 1 << 20
#: the most values a document may expand to (aliases included): an alias bomb ("billion
#: laughs") is a few lines that expand to billions of values
MAX_YAML_VALUES = 100_000
#: the deepest nesting (a recursive alias ``&a [*a]`` nests without end)
MAX_YAML_DEPTH = 64


def parse_yaml(text: str, name: str, *, line0: int = 0, col0: int = 0) -> Node | None:
    """Parse ``text`` into a :class:`Node` tree; ``None`` for an empty document.

    Raises:
        CurriculumError: a syntax error, a duplicate key, a key that is not a string, or a
            document too large (:data:`MAX_YAML_BYTES`), expanding to too many values
            (:data:`MAX_YAML_VALUES`) or nested too deeply (:data:`MAX_YAML_DEPTH`).
    """
    if len(text) > MAX_YAML_BYTES:
        raise CurriculumError(f"{Src(name, 1, 1)}: (top level): the document is "
                              f"{len(text):,} characters, more than the {MAX_YAML_BYTES:,} a "
                              "curriculum or robot spec may have")
    if _CLoader is not None:
        # libyaml's parser: the same node tree (tags, values, marks, shared alias nodes;
        # tests/curriculum/test_yaml_c_parser.py compares both over every shipped YAML file);
        # a document it refuses, or whose tree is refused, is parsed again by the pure-Python
        # parser, so that every error is worded as it always was (its marks quote the text)
        try:
            return _parse(text, name, _CLoader)
        except Exception:  # noqa: BLE001, S110 -- the pure parser raises it, in its words
            pass
    return _parse(text, name, yaml.SafeLoader)


#: libyaml's parser, when PyYAML was built with it (issue 28: each job of a sweep parses its
#: resolved curriculum, ~20 KiB, and the pure-Python composer was ~5% of a short run's CPU)
_CLoader: Any = getattr(yaml, "CSafeLoader", None)


def _parse(text: str, name: str, loader: Any) -> Node | None:
    try:
        root = yaml.compose(text, Loader=loader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = _src(name, mark) if mark else Src(name, 1, 1)
        problem = exc.problem or "invalid YAML"
        if exc.context and exc.context_mark and exc.problem_mark:
            problem = f"{problem} ({exc.context} at line {exc.context_mark.line + 1})"
        raise CurriculumError(f"{where}: syntax: {problem}") from None
    except yaml.YAMLError as exc:
        raise CurriculumError(f"{Src(name, 1, 1)}: syntax: {exc}") from None
    if root is None:
        return None
    _check_expansion(root, name)
    return _build(root, name, (), [MAX_YAML_VALUES])


def _check_expansion(root: Any, name: str) -> None:
    """Refuse an alias bomb before expanding it: the values each node stands for are counted
    once per distinct node (aliases share their node), so this takes time linear in the text."""
    sizes: dict[int, int] = {}

    def size(node: Any, depth: int, path: Path_) -> int:
        got = sizes.get(id(node))
        if got is not None:
            if got < 0:  # still being counted: the node contains itself
                raise fail(_src(name, node.start_mark), path[:4] + ("...",),
                           "an alias inside itself (endless nesting): refused")
            return got
        if depth > MAX_YAML_DEPTH:
            raise fail(_src(name, node.start_mark), path[:4] + ("...",),
                       f"nested more than {MAX_YAML_DEPTH} levels deep: refused")
        sizes[id(node)] = -1
        n = 1
        if isinstance(node, SequenceNode):
            n += sum(size(c, depth + 1, (*path, i)) for i, c in enumerate(node.value))
        elif isinstance(node, MappingNode):
            n += sum(size(k, depth + 1, path) + size(v, depth + 1, (*path, str(k.value)))
                     for k, v in node.value)
        sizes[id(node)] = n
        if n > MAX_YAML_VALUES:
            raise fail(_src(name, node.start_mark), path, f"expands to {n:,} values, more than "
                       f"{MAX_YAML_VALUES:,} (aliases repeating aliases?): refused")
        return n

    size(root, 0, ())


def _build(node: Any, name: str, path: Path_, budget: list[int]) -> Node:
    src = _src(name, node.start_mark)
    budget[0] -= 1
    if budget[0] < 0:
        raise fail(src, path, f"the document expands to more than {MAX_YAML_VALUES:,} values "
                   "(aliases repeating aliases?): refused")
    if len(path) > MAX_YAML_DEPTH:
        raise fail(src, path[:4] + ("...",), f"nested more than {MAX_YAML_DEPTH} levels deep "
                   "(an alias inside itself?): refused")
    if isinstance(node, ScalarNode):
        return Node(_scalars.construct_object(node, deep=True), src, raw=node.value)
    if isinstance(node, SequenceNode):
        return Node([_build(n, name, (*path, i), budget) for i, n in enumerate(node.value)],
                    src)
    if isinstance(node, MappingNode):
        out = Node({}, src)
        for knode, vnode in node.value:
            ksrc = _src(name, knode.start_mark)
            if not isinstance(knode, ScalarNode):
                raise fail(ksrc, path, "a mapping key must be a plain word")
            key = _scalars.construct_object(knode)
            if isinstance(key, bool):
                raise fail(ksrc, (*path, knode.value), yaml_bool_message(knode.value))
            if key == "<<":
                raise fail(ksrc, (*path, "<<"), "YAML merge keys are not supported; use include")
            if not isinstance(key, str | int):
                raise fail(ksrc, path, f"a mapping key must be a word, not {knode.value!r}")
            if key in out.value:
                first = out.key_src[key]
                raise fail(
                    ksrc, (*path, key), f"duplicate key {key!r} (first at line {first.line})"
                )
            out.key_src[key] = ksrc
            out.value[key] = _build(vnode, name, (*path, key), budget)
        return out
    raise fail(src, path, f"unsupported YAML node {type(node).__name__}")  # pragma: no cover


def read_yaml(path: Path, *, cited_at: Src | None = None, cited_path: Path_ = ()) -> Node:
    """Read and parse a file; an unreadable or empty file is an error at ``cited_at``."""
    name = display_path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        reason = exc.strerror or str(exc)
        if path.is_dir():
            reason = "is a directory, not a YAML file"
        if cited_at is not None:
            raise fail(cited_at, cited_path, f"cannot read {name}: {reason}") from None
        raise CurriculumError(f"{name}: cannot read: {reason}") from None
    except UnicodeDecodeError as exc:
        raw = path.read_bytes()[: exc.start]
        line = raw.count(b"\n") + 1
        col = exc.start - (raw.rfind(b"\n") + 1) + 1
        raise CurriculumError(
            f"{Src(name, line, col)}: not UTF-8 (byte 0x{exc.object[exc.start]:02x}); "
            "save the file as UTF-8"
        ) from None
    node = parse_yaml(text, name)
    if node is None:
        raise CurriculumError(f"{Src(name, 1, 1)}: (top level): the file is empty")
    if not node.is_map:
        raise fail(node.src, (), "expected a mapping of keys")
    return node


def to_plain(node: Node) -> Any:
    """The plain Python value (dicts, lists, scalars) for pydantic."""
    if node.is_map:
        return {k: to_plain(v) for k, v in node.value.items()}
    if node.is_list:
        return [to_plain(v) for v in node.value]
    return node.value


def locate(
    root: Node, loc: tuple[Any, ...], *, missing: bool = False
) -> tuple[Node | None, Src, Path_]:
    """Follow a pydantic ``loc`` through the tree.

    Elements that are not keys of the data (union tags such as ``weighted-location``) are
    skipped. Returns the node reached (``None`` for a ``missing`` last element), the source
    to report (for a missing key, the source of its mapping's key) and the data path followed.
    """
    node, src = root, root.src
    path: Path_ = ()
    key_src: Src | None = None
    for i, elem in enumerate(loc):
        if node.is_map and elem in node.value:
            key_src = node.key_src[elem]
            node = node.value[elem]
            src, path = node.src, (*path, elem)
        elif node.is_list and isinstance(elem, int) and 0 <= elem < len(node.value):
            key_src = None
            node = node.value[elem]
            src, path = node.src, (*path, elem)
        elif missing and i == len(loc) - 1 and node.is_map and isinstance(elem, str):
            # An absent key (a missing required field): point at the mapping's own key.
            return None, key_src or src, (*path, elem)
    return node, src, path


def copy_tree(node: Node) -> Node:
    """A deep copy (merges never alias the trees they read)."""
    if node.is_map:
        return Node({k: copy_tree(v) for k, v in node.value.items()}, node.src, dict(node.key_src))
    if node.is_list:
        return Node([copy_tree(v) for v in node.value], node.src)
    return Node(node.value, node.src, raw=node.raw)


def overlay(base: Node, top: Node) -> Node:
    """Mappings merged key by key (``top`` wins); lists and scalars replaced by ``top``."""
    if not (base.is_map and top.is_map):
        return copy_tree(top)
    out = copy_tree(base)
    out.src = top.src
    for k, v in top.value.items():
        out.key_src[k] = top.key_src[k]
        out.value[k] = overlay(out.value[k], v) if k in out.value else copy_tree(v)
    return out
