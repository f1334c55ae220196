"""``pschema scene check``: what a robot (``scene.xml`` + ``robot.yaml``) offers, and what looks wrong."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

scene_app = typer.Typer(help="Robots and their scenes (docs/ROBOTS.md).", no_args_is_help=True)


@scene_app.command("check", no_args_is_help=True)
def check(
    scene: Annotated[str, typer.Argument(help="A scene folder (scenes/planar3) or a scene name.",
                                         show_default=False)],
    out: Annotated[Path, typer.Option("--out", help="Where the camera PNGs are written.")] = Path("scene_check"),
    scenes: Annotated[list[Path] | None, typer.Option(
        "--scenes", metavar="DIR", help="Also look for scenes here; repeatable.")] = None,
    no_render: Annotated[bool, typer.Option("--no-render", help="Skip rendering (no GL needed).")] = False,
    full: Annotated[bool, typer.Option("--full", help="List every action and placement spot.")] = False,
) -> None:
    """Validate a robot spec, compile its MJCF, list its actions, fields or gaze cells and
    placement spots, render each camera to PNG and warn about what looks wrong.

    Exit 0: all good; 1: warnings (listed); 2: the spec or the MJCF is invalid
    (``file:line:col: path: problem``).

    Example:

        pschema scene check scenes/planar3 --out /tmp/planar3
    """
    from pschema.body.spec import use_scene_dirs
    from pschema.run.scenecheck import check_robot

    use_scene_dirs(scenes)
    if not no_render:
        from pschema.run.rundir import check_out_root

        check_out_root(out, "--out")  # before anything is compiled or rendered
    r = check_robot(scene, out, render=not no_render)
    echo = typer.echo
    echo(f"robot {r.scene}: {r.folder}")
    echo(f"  spec: {r.spec} (valid); MJCF compiled; implementation: {r.implementation}")
    names = list(dict.fromkeys(a.split("(")[0] for a in r.actions))
    echo(f"  actions: {len(r.actions)} ({', '.join(names)})")
    for a in r.actions if full else r.actions[:3] + (["..."] if len(r.actions) > 4 else []) + r.actions[-1:]:
        echo(f"    {a}")
    echo(f"  perception: {r.perception}")
    for kind, spots in (("reachable", r.reachable), ("unreachable", r.unreachable)):
        echo(f"  {kind} spots: {len(spots)}")
        for s in spots if full else spots[:3]:
            echo(f"    {s}")
    for img in r.images:
        echo(f"  wrote {img}")
    for n in r.notes:
        echo(f"  note: {n}")
    for w in r.warnings:
        echo(f"  warning: {w}")
    echo(f"{'ok' if not r.warnings else f'{len(r.warnings)} warning(s)'}: {r.scene}")
    if r.warnings:
        raise typer.Exit(1)


def register(app: typer.Typer) -> None:
    """Add ``pschema scene ...`` to the ``pschema`` app."""
    app.add_typer(scene_app, name="scene")
