"""The comparison table: per stage and variant, mean ± sd over seeds, next to the thesis.

Built from :class:`~pschema.report.runs.RunRecord` values (fresh sweep outcomes or loaded
runs); rendered as a rich table, Markdown, CSV or JSON. Failed runs are left out of the means
and listed as rows of their own.
"""

from __future__ import annotations

import csv
import io
import json
import statistics
from collections.abc import Sequence
from dataclasses import dataclass, field

from pschema.report.runs import RunRecord

METRICS: tuple[str, ...] = ("schemas", "generalised", "actions", "placements")
FORMATS: tuple[str, ...] = ("table", "markdown", "csv", "json")


@dataclass
class Stat:
    values: list[int]

    @property
    def mean(self) -> float:
        return statistics.fmean(self.values) if self.values else float("nan")

    @property
    def sd(self) -> float:
        return statistics.stdev(self.values) if len(self.values) > 1 else 0.0

    def text(self) -> str:
        if not self.values:
            return "-"
        if len(self.values) == 1:
            return str(self.values[0])
        # one decimal for every mean and sd, so a column reads alike ("26.0 ± 7.0" beside
        # "136.7 ± 6.7", not "26 ± 7"), as results/ writes them
        return f"{self.mean:.1f} ± {self.sd:.1f}"


@dataclass
class CompareRow:
    variant: str
    stage: str
    n: int
    stats: dict[str, Stat]
    thesis: dict[str, int] = field(default_factory=dict)
    status: str = "COMPLETED"
    note: str = ""


def aggregate(records: Sequence[RunRecord]) -> list[CompareRow]:
    """Rows per (variant, stage) in first-seen order; one row per failed run after them."""
    variants = list(dict.fromkeys(r.variant for r in records))
    out: list[CompareRow] = []
    for v in variants:
        ok = [r for r in records if r.variant == v and r.status == "COMPLETED"]
        stages = list(dict.fromkeys(row["stage"] for r in ok for row in r.rows))
        for st in stages:
            got = [row for r in ok for row in r.rows if row["stage"] == st]
            thesis = next((dict(row["thesis"]) for row in got if row.get("thesis")), {})
            if not _is_base(v):
                thesis = {}  # the thesis's values belong to the unablated curriculum
            out.append(CompareRow(
                v, st, len(got), {m: Stat([int(row[m]) for row in got]) for m in METRICS},
                thesis,
            ))
    for r in records:
        if r.status != "COMPLETED":
            out.append(CompareRow(r.variant, f"seed {r.seed}", 0, {m: Stat([]) for m in METRICS},
                                  status=r.status, note=(r.error or "") + f" ({r.source})"))
    return out


def _is_base(variant: str) -> bool:
    return variant == "base" or variant.startswith("config-")


def _thesis_text(row: CompareRow, metric: str) -> str:
    return str(row.thesis[metric]) if metric in row.thesis else ""


def _columns() -> list[str]:
    cols = ["variant", "stage", "n"]
    for m in METRICS:
        cols += [m, f"thesis {m}"]
    return cols + ["status"]


def _cells(row: CompareRow) -> list[str]:
    cells = [row.variant, row.stage, str(row.n)]
    for m in METRICS:
        cells += [row.stats[m].text(), _thesis_text(row, m)]
    status = row.status if not row.note else f"{row.status}: {row.note}"
    return cells + [status]


def render(rows: Sequence[CompareRow], fmt: str, *, title: str = "") -> str:
    """The table as text in ``fmt`` (table | markdown | csv | json)."""
    if fmt == "json":
        return json.dumps([
            {"variant": r.variant, "stage": r.stage, "n": r.n, "status": r.status,
             "note": r.note, "thesis": r.thesis,
             **{m: {"mean": None if not r.stats[m].values else r.stats[m].mean,
                    "sd": r.stats[m].sd, "values": r.stats[m].values} for m in METRICS}}
            for r in rows
        ], indent=2) + "\n"
    if fmt == "csv":
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(_columns())
        for r in rows:
            w.writerow(_cells(r))
        return buf.getvalue()
    if fmt == "markdown":
        cols = _columns()
        lines = ["| " + " | ".join(cols) + " |", "|" + "|".join("---" for _ in cols) + "|"]
        lines += ["| " + " | ".join(c.replace("|", "\\|") for c in _cells(r)) + " |"
                  for r in rows]
        return "\n".join(lines) + "\n"
    return _rich(rows, title)


def _rich(rows: Sequence[CompareRow], title: str) -> str:
    from rich.console import Console
    from rich.table import Table

    t = Table(title=title or None)
    for c in ("variant", "stage", "n", *METRICS, "status"):
        t.add_column(c, justify="left" if c in ("variant", "stage", "status") else "right")

    def cell(r: CompareRow, m: str) -> str:
        s = r.stats[m].text()
        if m in r.thesis:
            same = len(r.stats[m].values) > 0 and all(x == r.thesis[m] for x in r.stats[m].values)
            s += f" ({r.thesis[m]})" + ("" if same else " *")
        return s

    for r in rows:
        status = r.status if not r.note else f"{r.status}: {r.note}"
        t.add_row(r.variant, r.stage, str(r.n), *(cell(r, m) for m in METRICS), status)
    buf = io.StringIO()
    Console(file=buf, width=160, force_terminal=False, color_system=None).print(t)
    if any(r.thesis for r in rows):
        buf.write("(thesis value in brackets; * marks a difference)\n")
    return buf.getvalue()
