"""``pschema caregiver export``: a person's recorded session as a scripted curriculum."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

app = typer.Typer(help="A person as the caregiver: export a recorded session (docs/LIVE.md).",
                  no_args_is_help=True)


@app.command("export", no_args_is_help=True)
def export(
    log_path: Annotated[Path, typer.Argument(metavar="LOG", help="The session's log.mcap.")],
    output: Annotated[Path, typer.Option("-o", "--output", help="Curriculum YAML to write.")],
    force: Annotated[bool, typer.Option(help="Overwrite OUTPUT if it exists.")] = False,
) -> None:
    """Turn a session (pschema run --caregiver interactive) into a scripted curriculum that
    reproduces it: each of the person's acts becomes a rule at the step it happened.

    Example:

        pschema caregiver export runs/teach/<run>/log.mcap -o session.yaml
    """
    from pschema.errors import TruncatedLogError
    from pschema.live.export import export_session
    from pschema.log.reader import read_log
    from pschema.run.api import known_scenes
    from pschema.run.rundir import check_out_file

    check_out_file(output, "-o", force=force, example="session.yaml")
    log = read_log(log_path)
    if log.truncated:
        # the stage under way when the run stopped would be silently missing from the export
        raise TruncatedLogError(f"{log.path}: truncated log (the run stopped before finishing "
                                "it): cannot export a whole session from it")
    text = export_session(log)
    # validated by the normal loader before anything is written
    from pschema.curriculum import load_curriculum

    tmp = output.with_name(f".{output.stem}.partial{output.suffix or '.yaml'}")
    tmp.write_text(text)
    try:
        load_curriculum(tmp, known_scenes=known_scenes())
    except BaseException:
        tmp.unlink()
        raise
    tmp.replace(output)
    typer.echo(f"wrote {output}")


def register(root: typer.Typer) -> None:
    root.add_typer(app, name="caregiver")
