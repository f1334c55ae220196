"""``pschema replay``: look back at a recorded run (docs/LOG_FORMAT.md)."""

from __future__ import annotations

import sys
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from pschema.errors import PschemaError, TruncatedLogError, UsageError

if TYPE_CHECKING:
    from pschema.log.reader import LogData
    from pschema.log.timeline import StepRange, StepRow


class Format(StrEnum):
    table = "table"
    json = "json"
    ndjson = "ndjson"


class Plot(StrEnum):
    excitation = "excitation"
    words = "words"
    maps = "maps"


def _console() -> Any:
    from rich.console import Console

    out = sys.stdout
    # piped: wide enough that rows stay on one line (rich assumes 80 columns otherwise)
    return Console(file=out, width=None if out.isatty() else 200, highlight=False)


def _fmt_exc(v: float | None) -> str:
    return "" if v is None else f"{v:.3f}"


_TIMELINE_COLUMNS = (
    ("step", ">"),
    ("stage", "<"),
    ("action", "<"),
    ("schema", "<"),
    ("excitation", ">"),
    ("created", "<"),
    ("caregiver", "<"),
    ("words", "<"),
)
_MAX_CELL = 48


def _clip(text: str) -> str:
    return text if len(text) <= _MAX_CELL else text[: _MAX_CELL - 1] + "…"


def _timeline_cells(r: StepRow) -> list[str]:
    schema = f"#{r.schema_id}" if r.schema_id is not None else f"({r.reason})"
    if r.schema_id is not None and r.schema_kind and r.schema_kind != "other":
        schema += f" {r.schema_kind}"
    return [
        str(r.step),
        r.stage,
        r.action,
        schema,
        _fmt_exc(r.excitation),
        " ".join([*r.created, *r.maps]),
        "; ".join(r.caregiver),
        " ".join(r.words),
    ]


def _timeline_lines(rows: list[StepRow]) -> list[str]:
    """The timeline as aligned text columns with a rule between stages.

    Formatted directly rather than with a rich Table: rich measures every cell and takes
    seconds on a 10,000-step run (the target is the whole replay in <= 5 s).
    """
    cells = [[_clip(c) for c in _timeline_cells(r)] for r in rows]
    heads = [name for name, _ in _TIMELINE_COLUMNS]
    widths = [len(h) for h in heads]
    for row in cells:
        for i, c in enumerate(row):
            if len(c) > widths[i]:
                widths[i] = len(c)

    def line(row: list[str]) -> str:
        parts = [
            c.rjust(w) if just == ">" else c.ljust(w)
            for c, w, (_, just) in zip(row, widths, _TIMELINE_COLUMNS, strict=True)
        ]
        return "   ".join(parts).rstrip()

    rule = "─" * (sum(widths) + 3 * (len(widths) - 1))
    out = [line(heads), rule]
    stage = None
    for r, row in zip(rows, cells, strict=True):
        if stage is not None and r.stage != stage:
            out.append(rule)
        stage = r.stage
        out.append(line(row))
    return out


def _schema_table(s: dict[str, Any]) -> Any:
    from rich import box
    from rich.table import Table

    from pschema.log.memory import action_text, obs_text, post_lines, words_text

    title = f"#{s['id']} {s.get('kind', '')}"
    if s.get("parent") is not None:
        title += f" (from #{s['parent']})"
    caption = (
        f"trials {s.get('trials', 0)} · executions {s.get('executions', 0)} · "
        f"successes {s.get('successes', 0)}"
    )
    if s.get("conditions"):
        caption += " · conditions " + ", ".join(
            f"{k} {op} {v}" for k, (op, v) in s["conditions"].items()
        )
    if words_text(s):
        caption += " · " + words_text(s)
    t = Table(title=title, caption=caption, box=box.SQUARE, title_justify="left")
    t.add_column("Pre-conditions")
    t.add_column("Action")
    t.add_column("Post-conditions")
    t.add_row(
        "\n".join(obs_text(o) for o in s.get("pre", [])) or "-",
        action_text(s.get("action", {})),
        "\n".join(post_lines(s)) or "-",
    )
    return t


def _echo_json(doc: Any) -> None:
    from pschema.log.timeline import dumps

    typer.echo(dumps(doc))


def _echo_ndjson(docs: Any) -> None:
    import json

    write = sys.stdout.write
    for d in docs:
        write(json.dumps(d, ensure_ascii=False, separators=(",", ":")) + "\n")


def _show_topics(log: LogData, fmt: Format) -> None:
    from pschema.log.timeline import dump

    topics = dump(log, None)["topics"] if fmt is not Format.table else None
    if fmt is Format.json:
        _echo_json(topics)
        return
    if fmt is Format.ndjson:
        assert topics is not None
        _echo_ndjson({"topic": k, **v} for k, v in topics.items())
        return
    from rich import box
    from rich.table import Table

    t = Table(box=box.SIMPLE_HEAD, show_edge=False, pad_edge=False)
    for c in ("topic", "schema", "encoding", "messages"):
        t.add_column(c, justify="right" if c == "messages" else "left")
    counts = log.counts()
    for topic, ch in sorted(log.channels.items()):
        enc = f"{ch.schema_encoding}/{ch.message_encoding}"
        t.add_row(topic, ch.schema_name, enc, str(counts.get(topic, 0)))
    _console().print(t)


def _show_memory(log: LogData, step: int, fmt: Format) -> None:
    from pschema.log.memory import memory_at

    memory = memory_at(log, step)
    if fmt is Format.json:
        _echo_json({"step": step, "schemas": list(memory.values())})
        return
    if fmt is Format.ndjson:
        _echo_ndjson(memory.values())
        return
    console = _console()
    for s in memory.values():
        console.print(_schema_table(s))
    print(schema_count_line(memory, step), file=sys.stderr)


def schema_count_line(memory: dict[int, Any], step: int) -> str:
    """``N schemas after step S``, and how that N is the run table's schemas + generalised
    (the table counts them apart, as the thesis's Tables 5.3/5.4 do)."""
    gen = sum(1 for s in memory.values() if s.get("kind") == "generalised")
    line = f"{len(memory)} schemas after step {step}"
    if gen:
        line += (f" ({gen} generalised; the run's table counts them apart: schemas "
                 f"{len(memory) - gen}, generalised {gen})")
    return line


def _steps_in(log: LogData, rng: StepRange | None) -> set[int] | None:
    if rng is None:
        return None
    from pschema.log.timeline import timeline

    return {r.step for r in timeline(log, rng)}


def replay(
    log_path: Annotated[
        Path,
        typer.Argument(
            metavar="LOG", help="A run's log.mcap (or its run directory).", show_default=False
        ),
    ],
    at: Annotated[
        int | None,
        typer.Option("--at", metavar="STEP", help="Print the schema memory as it was after STEP."),
    ] = None,
    topics: Annotated[
        bool, typer.Option("--topics", help="List topics with schema names and message counts.")
    ] = False,
    from_: Annotated[
        str | None,
        typer.Option("--from", metavar="STEP|SECs", help="First step (or sim time, e.g. 12.5s)."),
    ] = None,
    to: Annotated[
        str | None,
        typer.Option("--to", metavar="STEP|SECs", help="Last step (or sim time, e.g. 30s)."),
    ] = None,
    fmt: Annotated[
        Format,
        typer.Option("--format", help="table (for people), json or ndjson (messages, for piping)."),
    ] = Format.table,
    plot: Annotated[
        Plot | None,
        typer.Option("--plot", help="Draw Fig. 5.30 (excitation), Fig. 5.31 (words) or the sensorimotor maps (maps: fields in sensor and motor space, linked; map growth) to -o."),
    ] = None,
    output: Annotated[
        Path | None, typer.Option("-o", "--output", metavar="FILE.png", help="Plot file.")
    ] = None,
    verify: Annotated[
        bool,
        typer.Option(
            "--verify", help="Re-run the attached curriculum with the recorded seed and compare."
        ),
    ] = False,
    force: Annotated[bool, typer.Option("--force", help="-o: overwrite an existing file.")] = False,
) -> None:
    """Replay a run's log: a per-step timeline, the schema memory at a step, plots, or a reproduction check.

    The timeline shows per step: stage, action, selected schema, its excitation, schemas created (g = generalised, c = counter-example), caregiver acts and words heard.

    --verify re-runs with the options the run was recorded with (perception, --record-images, --from-memory) or says why it cannot.

    Exit codes: 0 ok, 1 --verify found a difference, 2 not a pschema log or a step beyond the end, 3 truncated log (what could be read is shown; it cannot be verified).

    Example:

        pschema replay runs/icub/log.mcap --at 120

        pschema replay runs/icub/log.mcap --from 100 --to 150 --format ndjson | jq .topic
    """
    from pschema.log.reader import read_log
    from pschema.log.timeline import TIMELINE_TOPICS, Bound, StepRange

    modes = [
        n
        for n, on in (
            ("--at", at is not None),
            ("--topics", topics),
            ("--plot", plot is not None),
            ("--verify", verify),
        )
        if on
    ]
    if len(modes) > 1:
        raise UsageError(f"use only one of {', '.join(modes)}")
    if plot is not None and output is None:
        raise UsageError("--plot needs -o FILE.png")
    if output is not None and plot is None:
        raise UsageError("-o is only used with --plot")
    if force and output is None:
        raise UsageError("--force is only used with -o (it overwrites an existing plot file)")
    if output is not None:
        check_plot_path(output, force)
    if at is not None and at < 0:
        raise UsageError(f"--at {at}: a step is 0 or more (0: before the first step)")
    rng = None
    if from_ is not None or to is not None:
        rng = StepRange(
            Bound.parse(from_, "--from") if from_ is not None else None,
            Bound.parse(to, "--to") if to is not None else None,
        )
        for b, opt in ((rng.lo, "--from"), (rng.hi, "--to")):
            if b is not None and b.value < 0:
                raise UsageError(f"{opt} {from_ if opt == '--from' else to}: must be 0 or more")
        lo, hi = rng.lo, rng.hi
        if lo is not None and hi is not None and lo.seconds == hi.seconds and lo.value > hi.value:
            raise UsageError(f"--from {from_} is after --to {to}: give --from <= --to")

    wanted: tuple[str, ...] | None = None
    if at is not None:
        wanted = ("/agent/schemas", "/agent/action", "/agent/excitation", "/world/state")
    elif plot is Plot.maps:
        wanted = ("/smc/map", "/curriculum/stage")
    elif plot is not None:
        wanted = ("/agent/excitation", "/agent/action", "/curriculum/stage")
    elif not (topics or verify) and fmt is Format.table:
        # the stage ends give the run's steps; the answers are listed after the timeline
        wanted = (*TIMELINE_TOPICS, "/curriculum/stage", "/agent/answer")
    log = read_log(log_path, topics=wanted)

    if topics:
        _show_topics(log, fmt)
    elif at is not None:
        _show_memory(log, at, fmt)
    elif plot is not None:
        from pschema.log.plots import plot_excitation, plot_maps, plot_words

        assert output is not None
        draw = {Plot.excitation: plot_excitation, Plot.words: plot_words,
                Plot.maps: plot_maps}[plot]
        n = draw(log, output, _steps_in(log, rng))
        what = "map event" if plot is Plot.maps else "step"
        print(f"wrote {output} ({n} {what}{'' if n == 1 else 's'})", file=sys.stderr)
    elif verify:
        from pschema.log.verify import verify as run_verify

        diff, n = run_verify(log)
        if diff is not None:
            raise PschemaError(f"not reproduced: first difference at {diff}")
        status = (log.status or {}).get("status", "complete")
        early = "" if status == "complete" else (
            f" (the recorded run was {status}: compared with the re-run's first {n})")
        typer.echo(f"reproduced: {n} messages identical{early}")
    elif fmt is Format.json:
        from pschema.log.timeline import dump

        _echo_json(dump(log, rng))
    elif fmt is Format.ndjson:
        from pschema.log.timeline import entry_json, iter_entries

        epoch = log.epoch_ns
        _echo_ndjson(entry_json(e, d, epoch) for e, d in iter_entries(log, rng))
    else:
        from pschema.log.timeline import timeline, timeline_footer

        rows = timeline(log, rng)
        sys.stdout.write("\n".join(_timeline_lines(rows)) + "\n")
        answers = _answer_lines(log, rng)
        if answers:
            sys.stdout.write("\n".join(answers) + "\n")
        print(timeline_footer(log, rows, rng is not None), file=sys.stderr)

    if log.truncated:
        raise TruncatedLogError(truncated_line(log))


def truncated_line(log: Any) -> str:
    """What a truncated log is and what to do about it (one line)."""
    from pschema.run.rundir import read_manifest

    man = read_manifest(Path(log.path).parent) if Path(log.path).name.startswith("log.mcap") \
        else None
    if man is None:
        return (f"{log.path}: truncated log (the run stopped mid-chunk): recovered "
                f"{log.recovered} messages; the rest is lost")
    status = man["status"]
    why = {"CRASHED": f"the run CRASHED: process {man.get('pid')} on {man.get('host')} is gone",
           "RUNNING": "the run is still going"}.get(status, f"the run is {status}")
    hint = ""
    if status == "CRASHED":
        hint = f"; continue it with: pschema run --resume {Path(log.path).parent}"
    return (f"{log.path}: truncated log ({why}): recovered {log.recovered} messages up to "
            f"step {_last_step(log)}{hint}")


def _last_step(log: Any) -> int:
    import json as _json

    for e in reversed(log.entries):
        try:
            step = _json.loads(e.data).get("step")
        except ValueError:
            continue
        if isinstance(step, int):
            return step
    return 0


def _answer_lines(log: Any, rng: Any) -> list[str]:
    """The robot's answers to questions (``/agent/answer``, §6.2.4), one line each."""
    from pschema.log.timeline import iter_entries

    out = []
    for e, m in iter_entries(log, rng):
        if e.topic != "/agent/answer":
            continue
        said = m.get("answer") or "don't know"
        lang = f" [{m['answer_lang']}]" if m.get("answer") and m.get("answer_lang") else ""
        out.append(f"  step {m['step']:>5}  {m['stage']}: {m['text']}  robot: {said}{lang} "
                   f"({float(m.get('score') or 0.0):.2f})")
    return ["", "answers (/agent/answer):", *out] if out else []


PLOT_SUFFIXES = (".png", ".pdf", ".svg", ".jpg", ".jpeg")


def check_plot_path(output: Path, force: bool = False) -> None:
    """A plot file name matplotlib can write, in a writable folder that exists; an existing
    file only with ``--force`` (the rule of every command that writes a named file)."""
    from pschema.run.rundir import check_out_file

    if output.is_dir():
        raise UsageError(f"-o {output}: is a folder; give a file name such as {output / 'plot.png'}")
    if output.suffix.lower() not in PLOT_SUFFIXES:
        raise UsageError(
            f"-o {output}: a plot is written as {', '.join(PLOT_SUFFIXES)}, not "
            f"{output.suffix or 'a name without suffix'!r}; e.g. -o {output.with_suffix('.png')}"
        )
    check_out_file(output, "-o", force=force, example="plot.png")


def register(app: typer.Typer) -> None:
    """Add the ``replay`` command to the ``pschema`` app."""
    app.command("replay", no_args_is_help=True)(replay)
