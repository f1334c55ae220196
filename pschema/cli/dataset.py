"""``pschema dataset``: schema-tagged frames of observe stages as images + a labels table."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

HELP = """Write the camera frames of another agent's acts, tagged with the robot's own schema that interpreted each act (§3.8, §6.2.5), as PNG images and a CSV labels table.

Frames are recorded in observe stages whose caregiver uses the visible arm (other_agent: {act: ..., object: ...}; docs/OBSERVING.md). DIR/labels.csv has one row per frame: file, log, stage, step, camera, phase (before/after), act (what the caregiver did), object, place, felt, schema_id, action_kind, bound_objects (;-separated), source (memory / classifier / none). DIR/images/ holds the PNGs. Plain Python's csv module reads it.

Examples:

    pschema run curricula/experiments/exp15_classifier.yaml --out runs

    pschema dataset runs/exp15_classifier/*/log.mcap -o dataset

    pschema dataset runs/exp15_classifier/20260101T000000Z-1a2b3c4d -o dataset --tagged-only
"""


def register(app: typer.Typer) -> None:
    @app.command("dataset", help=HELP, no_args_is_help=True)
    def dataset_cmd(
        logs: Annotated[list[Path], typer.Argument(
            help="Logs (log.mcap) or run directories.", show_default=False)],
        out: Annotated[Path, typer.Option("-o", "--out", help="Output directory.")],
        tagged_only: Annotated[bool, typer.Option(
            help="Only frames a schema interpreted (a label).")] = False,
    ) -> None:
        from pschema.log.dataset import write_dataset

        n = write_dataset(logs, out, tagged_only=tagged_only)
        typer.echo(f"{n} frames -> {out / 'labels.csv'}", err=True)
