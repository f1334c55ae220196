"""``pschema init``: write a small, commented, working curriculum into a folder of one's own."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

HELP = """Write a small working curriculum (with comments) to start from.

Writes DIR/curriculum.yaml (DIR is created if needed): initial learning taken from the shipped library (include: pschema:stages/...) and a learning-to-touch stage written out in full. It is ready for `pschema run`; an existing file is kept unless --force.

Examples:

    pschema init my_experiment --robot adept

    pschema run my_experiment/curriculum.yaml --perception state
"""

FILE_NAME = "curriculum.yaml"


def templates() -> list[str]:
    """The robots ``init`` has a template for."""
    from importlib.resources import files

    folder = files("pschema") / "data" / "init"
    return sorted(p.name.removesuffix(".yaml") for p in folder.iterdir()
                  if p.name.endswith(".yaml"))


def template(robot: str) -> str:
    """The text of the curriculum ``init`` writes for ``robot``."""
    from importlib.resources import files

    from pschema.errors import UnknownNameError

    if robot not in templates():
        raise UnknownNameError("robot", robot, templates())
    return (files("pschema") / "data" / "init" / f"{robot}.yaml").read_text(encoding="utf-8")


def write_curriculum(directory: Path, robot: str = "icub", force: bool = False) -> Path:
    """Write ``directory/curriculum.yaml`` for ``robot``; checked by loading it back.

    Raises:
        UsageError: the file exists (without ``force``) or cannot be written.
    """
    from pschema.curriculum import load_curriculum
    from pschema.errors import UsageError
    from pschema.run.rundir import check_out_root

    text = template(robot)
    target = directory / FILE_NAME
    if directory.exists() and not directory.is_dir():
        raise UsageError(f"{directory}: is a file, not a folder (init writes "
                         f"{target}); give a new or existing folder")
    check_out_root(directory, "DIR") if directory.is_dir() else None
    if str(directory.absolute()).startswith(("/proc/", "/sys/", "/dev/")):
        raise UsageError(f"DIR {directory}: is under /{directory.absolute().parts[1]} (not a "
                         "folder on disk)")
    if target.exists() and not target.is_file():
        raise UsageError(f"{target}: exists and is not a regular file")
    existing = directory
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent  # init creates the missing folders: check the first one
    if not existing.is_dir():
        raise UsageError(f"{directory}: {existing} is a file, not a folder")
    if existing != directory:
        check_out_root(existing, "DIR")
    try:
        directory.mkdir(parents=True, exist_ok=True)
        with target.open("w" if force else "x", encoding="utf-8") as fh:
            fh.write(text)
    except FileExistsError:
        raise UsageError(f"{target}: already exists (--force overwrites it)") from None
    except OSError as exc:
        raise UsageError(f"{target}: cannot write: {exc.strerror or exc}") from None
    load_curriculum(target)  # what init writes always validates
    return target


def register(app: typer.Typer) -> None:
    @app.command("init", help=HELP)
    def init_cmd(
        directory: Annotated[Path, typer.Argument(
            help="Folder to write curriculum.yaml into (created if needed).")] = Path("."),
        robot: Annotated[str, typer.Option(help="icub | adept")] = "icub",
        force: Annotated[bool, typer.Option(help="Overwrite an existing curriculum.yaml.")] = False,
    ) -> None:
        target = write_curriculum(directory, robot, force)
        typer.echo(f"wrote {target} ({robot}); next: pschema run {target}")
