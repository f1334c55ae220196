"""``pschema validate``: check a curriculum (with ablations and overrides) before running it."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer


def validate(
    file: Annotated[Path | None, typer.Argument(help="The curriculum YAML file.",
                                                show_default=False)] = None,
    ablate: Annotated[
        list[str] | None,
        typer.Option(
            "--ablate",
            metavar="NAME",
            help="Apply curricula/ablations/NAME.yaml (or a path); repeatable, in order.",
        ),
    ] = None,
    set_: Annotated[
        list[str] | None,
        typer.Option(
            "--set",
            metavar="KEY=VALUE",
            help="Override a dotted key, e.g. agent.generalisation=false or "
            "'stages.learning to touch.end.max_steps=50'; repeatable.",
        ),
    ] = None,
    print_: Annotated[
        bool, typer.Option("--print", help="Print the fully resolved curriculum YAML on stdout.")
    ] = False,
    scenes: Annotated[
        list[Path] | None,
        typer.Option("--scenes", metavar="DIR",
                     help="Also look for scenes (<name>/scene.xml + robot.yaml) here; repeatable."),
    ] = None,
) -> None:
    """Validate a curriculum: includes, ablations and overrides applied, references checked,
    and everything checked against the scene (parameters, colours, locations, actions).

    Prints ``ok: <id> (N stages, hash <8 hex>)``; an invalid file gives one
    ``Error: file:line:col: path: message`` line on stderr and exit code 2.

    Example:

        pschema validate curricula/icub_stacking.yaml --ablate no_generalisation --print
    """
    from pschema.body.spec import use_scene_dirs
    from pschema.curriculum.loader import (
        config_hash,
        load_curriculum,
        resolved_yaml,
    )
    from pschema.run.api import known_scenes
    from pschema.run.scenecheck import scene_problems

    use_scene_dirs(scenes)
    if file is None:
        from pschema.errors import UsageError

        raise UsageError("give a curriculum FILE; see pschema validate --help")
    cur = load_curriculum(
        file, ablations=ablate or (), overrides=set_ or (), known_scenes=known_scenes(),
        checks=scene_problems,
    )
    if print_:
        typer.echo(resolved_yaml(cur), nl=False)
    n = len(cur.stages)
    typer.echo(
        f"ok: {cur.id} ({n} stage{'s' if n != 1 else ''}, hash {config_hash(cur)[:8]})",
        err=print_,  # keep stdout pure YAML when printing it
    )


def register(app: typer.Typer) -> None:
    """Add the ``validate`` command to the ``pschema`` app."""
    app.command("validate")(validate)
