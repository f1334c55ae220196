"""``pschema list``: what the installed pschema ships (scenes, curricula, stages, ablations)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

HELP = """Show the scenes, curricula, stage fragments and ablations pschema ships.

Shipped curricula run by name from any folder (`pschema run icub_stacking`, or `pschema run pschema:experiments/exp01_touch`); stages are included with `include: pschema:stages/NAME.yaml`; ablations are given by name (`--ablate no_generalisation`). A file of one's own with the same relative name takes precedence.

Examples:

    pschema list curricula

    pschema list
"""

KINDS = ("scenes", "curricula", "stages", "ablations")


def entries(kind: str) -> list[tuple[str, str]]:
    """``(name as typed, one-line description)`` for every shipped item of ``kind``."""
    from pschema import library
    from pschema.errors import UnknownNameError

    if kind == "scenes":
        return [(n, _rel(library.scene_file(n))) for n in library.scenes()]
    if kind == "curricula":
        return [(n, _field(library.shipped_file(n), "description")) for n in library.curricula()]
    if kind == "stages":
        return [(f"{library.PREFIX}{n}.yaml", _field(library.shipped_file(n), "name"))
                for n in library.stages()]
    if kind == "ablations":
        return [(n, _comment(library.shipped_file(f"ablations/{n}"))) for n in library.ablations()]
    raise UnknownNameError("kind", kind, KINDS)


def _rel(path: Path) -> str:
    from pschema.library import display

    return display(path) if "pschema:" in display(path) else str(path)


def _load(path: Path | None) -> Any:
    import yaml

    if path is None:
        return None
    try:
        return yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError):
        return None


def _field(path: Path | None, key: str, depth: int = 0) -> str:
    """A top-level value; for a fragment that builds on another, followed into it."""
    doc = _load(path)
    if not isinstance(doc, dict):
        return ""
    if key not in doc and isinstance(doc.get("include"), str) and path and depth < 5:
        return _field(path.parent / doc["include"], key, depth + 1)
    return str(doc.get(key, ""))


def _comment(path: Path | None) -> str:
    """The first sentence of the file's leading comment (ablations describe themselves there),
    whole, however many comment lines it runs over."""
    import re

    if path is None:
        return ""
    lines: list[str] = []
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("#"):
            lines.append(line.lstrip("#").strip())
            continue
        if lines or line.strip():
            break
    text = " ".join(x for x in lines if x)
    # a full stop ends the sentence, not the one of an abbreviation (Exp. 3, Alg. 9, e.g.)
    end = re.search(r"(?<!\bExp)(?<!\bAlg)(?<!\bFig)(?<!\bEq)(?<!\be\.g)(?<!\bi\.e)(?<!\bvs)"
                    r"\.(?=\s|$)", text)
    return text[: end.end()] if end else text


def render(kind: str) -> str:
    rows = entries(kind)
    width = max((len(n) for n, _ in rows), default=0)
    return "".join(f"{n:<{width}}  {d}".rstrip() + "\n" for n, d in rows)


def register(app: typer.Typer) -> None:
    @app.command("list", help=HELP)
    def list_cmd(
        kind: Annotated[str | None, typer.Argument(
            help="scenes | curricula | stages | ablations (default: all)")] = None,
    ) -> None:
        from pschema.errors import UnknownNameError

        if kind is not None and kind not in KINDS:
            raise UnknownNameError("kind", kind, KINDS)
        if kind is not None:
            typer.echo(render(kind), nl=False)
            return
        for i, k in enumerate(KINDS):
            typer.echo(("\n" if i else "") + f"{k}:")
            typer.echo("".join(f"  {line}\n" for line in render(k).splitlines()), nl=False)
