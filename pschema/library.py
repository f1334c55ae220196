"""The shipped library: scenes, curricula, stage fragments and ablations, found from any folder.

A wheel carries them inside the package (``pschema/scenes``, ``pschema/curricula``); in a
checkout those two are symlinks to the top-level ``scenes/`` and ``curricula/`` (or, where
symlinks are not checked out, the directories next to the package are used). Names given with
the ``pschema:`` prefix always mean the shipped library (``include: pschema:stages/icub_touch.yaml``,
``pschema run pschema:icub_stacking``); plain relative names are looked up next to the user's
file first, then in the library (docs/CURRICULUM.md, "Includes and the shipped library").

Extra scene folders (a user's variant of ``icub/scene.xml``) are searched before the shipped
ones when listed in ``$PSCHEMA_SCENES`` (``os.pathsep``-separated directories holding
``<name>/scene.xml``).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Literal

from pschema.errors import CurriculumError, UnknownNameError, suggest

PREFIX = "pschema:"
SCENES_ENV = "PSCHEMA_SCENES"
Kind = Literal["scenes", "curricula"]
_SUFFIXES = (".yaml", ".yml")
#: Sub-folders of the curricula library that hold pieces, not whole curricula.
_PIECES = ("stages", "ablations")


def root(kind: Kind) -> Path:
    """The shipped ``scenes`` or ``curricula`` directory."""
    pkg = Path(__file__).resolve().parent
    inside = pkg / kind  # a wheel, or a checkout's symlink
    return inside if inside.is_dir() else pkg.parent / kind


def is_shipped_ref(ref: str) -> bool:
    return ref.startswith(PREFIX)


def strip_prefix(ref: str) -> str:
    return ref[len(PREFIX):] if ref.startswith(PREFIX) else ref


def display(path: Path) -> str:
    """``pschema:stages/x.yaml`` for a shipped curricula file, else the path as given."""
    lib = root("curricula").resolve()
    try:
        return PREFIX + path.resolve().relative_to(lib).as_posix()
    except ValueError:
        return str(path)


# --------------------------------------------------------------------------- listings


def _names(folder: Path) -> list[str]:
    return sorted(p.relative_to(folder).with_suffix("").as_posix()
                  for p in folder.rglob("*") if p.suffix in _SUFFIXES and p.is_file())


def curricula() -> list[str]:
    """Whole curricula, by name: ``icub_stacking``, ``experiments/exp01_touch``, ..."""
    return [n for n in _names(root("curricula")) if n.split("/")[0] not in _PIECES]


def stages() -> list[str]:
    """Stage fragments to ``include:``: ``stages/icub_touch``, ..."""
    return [f"stages/{n}" for n in _names(root("curricula") / "stages")]


def ablations() -> list[str]:
    """Ablation names for ``--ablate``: ``no_generalisation``, ..."""
    return _names(root("curricula") / "ablations")


def scene_dirs() -> list[Path]:
    """Where scenes are looked up, in order: ``$PSCHEMA_SCENES`` entries, then the shipped."""
    extra = [Path(p) for p in os.environ.get(SCENES_ENV, "").split(os.pathsep) if p]
    for d in extra:
        if not d.is_dir():  # a typo there would silently fall back on the shipped scenes
            from pschema.errors import UsageError

            raise UsageError(f"${SCENES_ENV}: {d} is not a folder (it lists folders of "
                             f"scenes, separated by '{os.pathsep}')")
    return [*extra, root("scenes")]


def scenes() -> list[str]:
    """Scene names with a ``<name>/scene.xml`` in any scene directory."""
    found = {p.parent.name for d in scene_dirs() if d.is_dir() for p in d.glob("*/scene.xml")}
    return sorted(found)


def scene_file(name: str) -> Path:
    """The ``scene.xml`` of scene ``name``: the first scene directory that has one."""
    for d in scene_dirs():
        p = d / name / "scene.xml"
        if p.is_file():
            return p
    raise UnknownNameError("scene", name, scenes())


# --------------------------------------------------------------------------- look-ups


def shipped_file(ref: str) -> Path | None:
    """A file of the curricula library (``stages/icub_touch.yaml``, suffix optional), or None."""
    rel = strip_prefix(ref)
    base = root("curricula")
    candidates = [rel] if rel.endswith(_SUFFIXES) else [rel + s for s in _SUFFIXES]
    for c in candidates:
        p = base / c
        if p.is_file() and base.resolve() in p.resolve().parents:
            return p.resolve()
    return None


def names_curriculum(arg: str | Path) -> bool:
    """Whether ``arg`` is not a file here but names a shipped curriculum."""
    if not is_shipped_ref(str(arg)) and Path(arg).exists():
        return False
    try:
        find_curriculum(arg)
    except CurriculumError:
        return is_shipped_ref(str(arg))  # pschema:typo is still meant as a curriculum
    return True


def find_curriculum(arg: str | Path) -> Path:
    """A curriculum given as a file, or by name from the shipped library.

    Order: an existing path (the user's own file wins); ``pschema:NAME`` (always the library);
    a name without ``.yaml`` (``icub_stacking``, ``experiments/exp01_touch``, or a unique stem
    such as ``exp01_touch``). A missing ``x.yaml`` is a missing file, never a shipped one.

    Raises:
        CurriculumError: neither a file nor a shipped curriculum (exit 2).
    """
    text = str(arg)
    shipped_ref = is_shipped_ref(text)
    if not shipped_ref and Path(text).exists():
        return Path(text)
    bare = not text.endswith(_SUFFIXES)
    hit = shipped_file(text) if shipped_ref or bare else None
    if hit is None and bare and not shipped_ref and "/" not in text:
        matches = [n for n in curricula() if n.rsplit("/", 1)[-1] == text]
        if len(matches) == 1:
            hit = shipped_file(matches[0])
    if hit is not None:
        return hit
    names = curricula()
    stem = Path(strip_prefix(text)).stem
    close = [f"{PREFIX}{n}" for n in names if n.rsplit("/", 1)[-1] == stem]
    near = f"; did you mean {close[0]!r}?" if close else suggest(
        strip_prefix(text), names + [n.rsplit("/", 1)[-1] for n in names])
    if shipped_ref:
        what = "no shipped curriculum of that name"
    elif bare:
        what = "no such file, nor a shipped curriculum of that name"
    else:
        what = "no such file"
    raise CurriculumError(f"{text}: cannot read: {what}{near} (see: pschema list curricula)")
