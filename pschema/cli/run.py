"""``pschema run``: one developmental run of a curriculum into a run directory."""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Annotated

import typer

HELP = """Run a developmental curriculum (LCAS stages) on a simulated robot.

Creates runs/<curriculum-id>/<UTC-timestamp>-<hash8>/ with config.resolved.yaml, manifest.json, memory.json, summary.json and log.mcap, and prints a per-stage table next to the thesis values. Ctrl-C keeps what was recorded (exit 130).

Example:

    pschema run curricula/icub_stacking.yaml --perception state --seed 1

Watch it in Foxglove while it runs (open ws://127.0.0.1:8765), at real-time speed:

    pschema run exp01_touch --live --realtime

Be the caregiver yourself (a prompt between the robot's steps; docs/LIVE.md):

    pschema run curricula/stages/... --caregiver interactive --perception state

Continue a run that crashed or was interrupted, in its own directory (its seed and options; the run is re-executed from its start, each message checked against the recorded log, and goes on):

    pschema run --resume runs/icub_stacking/20260101T120000Z-1a2b3c4d
"""


def _stdin_is_dev_null() -> bool:
    """stdin is /dev/null (``< /dev/null``, a detached job): every prompt would read an end of
    file at once, so a teaching session would end before it began."""
    import stat

    try:
        here, null = os.fstat(0), os.stat(os.devnull)
    except OSError:
        return False
    return stat.S_ISCHR(here.st_mode) and (here.st_rdev, here.st_ino) == (null.st_rdev,
                                                                         null.st_ino)


def register(app: typer.Typer) -> None:
    @app.command("run", help=HELP)
    def run_cmd(
        file: Annotated[Path | None, typer.Argument(help="Curriculum YAML file.",
                                                    show_default=False)] = None,
        seed: Annotated[int | None, typer.Option(help="Seed (default: the curriculum's).")] = None,
        set_: Annotated[list[str], typer.Option("--set", help="Override: dotted.key=value.")] = [],  # noqa: B006
        ablate: Annotated[list[str], typer.Option(help="Ablation name or file (repeatable).")] = [],  # noqa: B006
        perception: Annotated[str | None, typer.Option(help="rendered | state")] = None,
        from_memory: Annotated[Path | None, typer.Option(help="Start from a saved memory.json.")] = None,
        out: Annotated[Path, typer.Option(help="Root of the run directories.")] = Path("runs"),
        print_config: Annotated[bool, typer.Option(help="Print the resolved curriculum and exit.")] = False,
        record_images: Annotated[bool, typer.Option(help="Also log camera frames (JPEG).")] = False,
        quiet: Annotated[bool, typer.Option(help="No progress bars.")] = False,
        fmt: Annotated[str, typer.Option(
            "--format", help="table (a plain text table when piped) | json | csv")] = "table",
        live: Annotated[bool, typer.Option(
            help="Serve the run's topics to Foxglove over WebSocket while it runs.")] = False,
        host: Annotated[str, typer.Option(help="--live: interface to bind.")] = "127.0.0.1",
        port: Annotated[int | None, typer.Option(
            help="--live: port (0: any free one)  [default: 8765]", show_default=False)] = None,
        realtime: Annotated[float | None, typer.Option(
            metavar="[FACTOR]",
            help="Pace the run: simulated time at FACTOR x wall-clock time (alone: 1, real time).")] = None,
        wait: Annotated[bool, typer.Option(
            help="--live: start stepping once a client has subscribed.")] = False,
        caregiver: Annotated[str | None, typer.Option(
            help="interactive: you are the caregiver of every stage (a prompt between steps).",
        )] = None,
        scenes: Annotated[list[Path], typer.Option(
            "--scenes", metavar="DIR", help="Also look for scenes (<name>/scene.xml + robot.yaml) here.")] = [],  # noqa: B006
        resume: Annotated[Path | None, typer.Option(
            "--resume", metavar="RUN_DIR",
            help="Continue a crashed or interrupted run in its directory (no FILE).")] = None,
    ) -> None:
        from pschema.body.spec import use_scene_dirs

        use_scene_dirs(scenes)
        if resume is not None:
            given = [n for n, on in (
                ("FILE", file is not None), ("--seed", seed is not None), ("--set", set_),
                ("--ablate", ablate), ("--perception", perception is not None),
                ("--from-memory", from_memory is not None), ("--record-images", record_images),
                ("--print-config", print_config), ("--live", live),
                ("--realtime", realtime is not None), ("--caregiver", caregiver is not None),
                ("--out", out != Path("runs"))) if on]
            if given:
                from pschema.errors import UsageError

                raise UsageError(f"--resume continues a run with its own curriculum and "
                                 f"options: drop {', '.join(given)}")
            if fmt not in FORMATS:
                from pschema.errors import UnknownNameError

                raise UnknownNameError("format", fmt, FORMATS)
            from pschema.run.api import execute as _execute
            from pschema.run.api import prepare_resume

            job, res = prepare_resume(resume)
            show = not quiet and not os.environ.get("CI") and sys.stderr.isatty()

            def run_resumed(job, out, progress=None, on_record=None):  # type: ignore[no-untyped-def]
                return _execute(job, out, progress=progress, on_record=on_record, resume=res)

            _print_summary(_run_with_progress(job, resume.parent, show, run_resumed), fmt)
            return
        if file is None:
            from pschema.errors import UsageError

            raise UsageError("give a curriculum FILE (or --resume RUN_DIR); see pschema run --help")
        from pschema.curriculum import resolved_yaml
        from pschema.errors import UsageError
        from pschema.run.api import execute, prepare
        from pschema.run.rundir import check_out_root

        if perception is not None and perception not in ("rendered", "state"):
            raise UsageError(f"--perception must be 'rendered' or 'state', not {perception!r}")
        if fmt not in FORMATS:
            from pschema.errors import UnknownNameError

            raise UnknownNameError("format", fmt, FORMATS)
        if not print_config:
            check_out_root(out)
        if caregiver is not None and caregiver != "interactive":
            from pschema.errors import UnknownNameError

            raise UnknownNameError("caregiver", caregiver, ("interactive",))
        if wait and not live:
            raise UsageError("--wait is for --live (it waits for a Foxglove client)")
        if port is not None and not live:
            raise UsageError("--port is for --live (the port of its Foxglove WebSocket server)")
        if port is not None and not 0 <= port <= 65535:
            raise UsageError(f"--port must be between 0 and 65535, not {port}")
        if realtime is not None and realtime <= 0:
            raise UsageError(f"--realtime must be more than 0, not {realtime}")
        job = prepare(file, ablations=ablate, overrides=set_, seed=seed, perception=perception,
                      from_memory=from_memory, record_images=record_images)
        if caregiver == "interactive":
            from pschema.live.session import make_interactive

            job.curriculum = make_interactive(job.curriculum)
        if print_config:
            typer.echo(resolved_yaml(job.curriculum), nl=False)
            return
        interactive = any(getattr(s, "interactive", False) for s in job.curriculum.stages)
        if interactive and _stdin_is_dev_null():
            raise UsageError("an interactive caregiver reads your commands from the terminal, "
                             "but stdin is /dev/null; run it in a terminal, or pipe the "
                             "commands in (docs/LIVE.md)")
        try:
            if interactive or live or realtime is not None:
                from pschema.live.session import run_live

                result = run_live(job, out, live=live, host=host,
                                  port=8765 if port is None else port,
                                  realtime=realtime, wait=wait, interactive=interactive,
                                  quiet=quiet)
            else:
                show = not quiet and not os.environ.get("CI") and sys.stderr.isatty()
                result = _run_with_progress(job, out, show, execute)
        except KeyboardInterrupt as exc:
            # Ctrl-C: the table of what was done (stages so far), then exit 130
            stopped = getattr(exc, "run_result", None)
            if stopped is not None:
                _print_summary(stopped, fmt)
            raise
        _print_summary(result, fmt)


def _run_with_progress(job, out, show, execute):  # type: ignore[no-untyped-def]
    """A plain run (a progress bar on a terminal); on Ctrl-C the KeyboardInterrupt carries
    the stopped run's result (``run_result``) for the table."""
    run_dirs: list[Path] = []

    def attach(recorder) -> None:  # type: ignore[no-untyped-def]
        run_dirs.append(Path(recorder.path).parent)

    try:
        return _execute_with_progress(job, out, show, execute, attach)
    except KeyboardInterrupt as exc:
        from pschema.live.session import stopped_result

        if run_dirs:
            exc.run_result = stopped_result(run_dirs[0])  # type: ignore[attr-defined]
        raise


def _execute_with_progress(job, out, show, execute, attach):  # type: ignore[no-untyped-def]
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    if not show:
        return execute(job, out, on_record=attach)
    console = Console(stderr=True)
    with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                  TimeElapsedColumn(), console=console, transient=False) as prog:
        tasks: dict[str, int] = {}

        def progress(stage: str, step: int, budget: int) -> None:
            if stage not in tasks:
                for t in tasks.values():
                    prog.update(t, total=prog.tasks[t].completed)  # type: ignore[index]
                tasks[stage] = prog.add_task(stage, total=budget)
            prog.update(tasks[stage], completed=step)

        result = execute(job, out, progress=progress, on_record=attach)
        for t in tasks.values():
            prog.update(t, total=prog.tasks[t].completed)  # type: ignore[index]
        return result


COLUMNS = ("stage", "schemas", "generalised", "actions", "placements", "steps", "ended by")
FORMATS = ("table", "json", "csv")


def _cells(r: dict) -> list[str]:  # type: ignore[type-arg]
    t = r.get("thesis")

    def cell(key: str) -> str:
        ours = r[key]
        if t and key in t:
            mark = "" if t[key] == ours else " *"
            return f"{ours} ({t[key]}){mark}"
        return str(ours)

    return [r["stage"], cell("schemas"), cell("generalised"), cell("actions"),
            cell("placements"), str(r["steps"]), r["end_reason"]]


def _print_summary(result, fmt: str = "table") -> None:  # type: ignore[no-untyped-def]
    """The per-stage table: rich on a terminal; plain aligned text when piped (never cut to
    80 columns); or json / csv for programs."""
    title = f"{result.run_dir}  ({result.status}, {result.seconds:.1f} s)"
    if fmt == "json":
        import json

        sys.stdout.write(json.dumps({"run_dir": str(result.run_dir), "status": result.status,
                                     "seconds": round(result.seconds, 3),
                                     "stages": result.rows}, indent=2) + "\n")
        return
    if fmt == "csv":
        import csv

        w = csv.writer(sys.stdout, lineterminator="\n")
        w.writerow(["stage", "schemas", "generalised", "actions", "placements", "steps",
                    "end_reason", "thesis_schemas", "thesis_generalised", "thesis_actions",
                    "thesis_placements"])
        for r in result.rows:
            t = r.get("thesis") or {}
            w.writerow([r["stage"], r["schemas"], r["generalised"], r["actions"],
                        r["placements"], r["steps"], r["end_reason"],
                        *(t.get(k, "") for k in ("schemas", "generalised", "actions",
                                                 "placements"))])
        return
    note = ("(thesis value in brackets; * marks a difference, see docs/REPRODUCTION.md)"
            if any(r.get("thesis") for r in result.rows) else "")
    rows = [_cells(r) for r in result.rows]
    if not sys.stdout.isatty():
        widths = [max([len(c)] + [len(row[i]) for row in rows]) for i, c in enumerate(COLUMNS)]

        def line(cells: list[str]) -> str:
            return "  ".join(c.ljust(w) if i in (0, 6) else c.rjust(w)
                             for i, (c, w) in enumerate(zip(cells, widths, strict=True))).rstrip()

        out = [title, line(list(COLUMNS)), line(["-" * w for w in widths])]
        out += [line(row) for row in rows]
        if note:
            out.append(note)
        sys.stdout.write("\n".join(out) + "\n")
        return
    from rich.console import Console
    from rich.table import Table

    table = Table(title=title)
    for col in COLUMNS:
        table.add_column(col, justify="left" if col in ("stage", "ended by") else "right")
    for row in rows:
        table.add_row(*row)
    Console().print(table)
    if note:
        Console().print(note)
