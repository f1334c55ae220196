"""Load finished runs for comparison: run directories, sweep directories or bare MCAP logs.

A run directory is read from its ``summary.json`` (and ``manifest.json``); a ``.mcap`` file
from its ``/curriculum/stage`` end messages and metadata; a sweep directory (``sweep.yaml``)
stands for all its jobs, with their variant names. Every problem is a one-line UsageError.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from pschema.errors import UsageError
from pschema.run.launchers import JobOutcome


@dataclass
class RunRecord:
    """One run's per-stage summary, whatever it was read from."""

    curriculum: str
    variant: str
    seed: int
    status: str
    rows: list[dict[str, Any]] = field(default_factory=list)
    source: str = ""  # the run directory or log it came from
    config_hash: str = ""
    error: str | None = None


def records_from_outcomes(curriculum: str, outcomes: Sequence[JobOutcome]) -> list[RunRecord]:
    return [
        RunRecord(curriculum, o.variant, o.seed, o.status, list(o.rows), o.run_dir or o.key,
                  error=o.error)
        for o in outcomes
    ]


def load_runs(paths: Sequence[Path]) -> list[RunRecord]:
    """Read every path; the runs must all be of one curriculum."""
    records: list[RunRecord] = []
    for p in paths:
        p = Path(p)
        if not p.exists():
            raise UsageError(f"{p}: no such run directory or log")
        if p.is_dir() and (p / "sweep.yaml").exists():
            records += _load_sweep(p)
        elif p.is_dir():
            records.append(_load_run_dir(p))
        elif p.suffix in (".mcap", ".partial"):
            records.append(_load_log(p))
        else:
            raise UsageError(f"{p}: not a run directory, sweep directory or .mcap log")
    ids = sorted({r.curriculum for r in records})
    if len(ids) > 1:
        raise UsageError(
            "cannot compare runs of different curricula: " + ", ".join(ids)
            + " (compare runs of one curriculum; ablations are variants of it)"
        )
    _name_variants(records)
    return records


def _load_run_dir(d: Path, variant: str = "") -> RunRecord:
    summary = d / "summary.json"
    if not summary.exists():
        from pschema.run.rundir import read_manifest

        man0 = read_manifest(d)
        if man0 is not None and man0["status"] == "CRASHED":
            raise UsageError(f"{d}: the run CRASHED (process {man0.get('pid')} on "
                             f"{man0.get('host')} is gone): continue it with 'pschema run "
                             f"--resume {d}', or replay {d} to read what it recorded")
        if (d / "log.mcap").exists():
            raise UsageError(f"{d}: no summary.json; give {d / 'log.mcap'} to read the log "
                             "instead")
        raise UsageError(f"{d}: no summary.json (not a pschema run directory, or a run still "
                         "going)")
    try:
        s = json.loads(summary.read_text())
    except (OSError, ValueError) as exc:
        raise UsageError(f"{summary}: unreadable summary: {exc}") from None
    man: dict[str, Any] = {}
    if (d / "manifest.json").exists():
        try:
            man = json.loads((d / "manifest.json").read_text())
        except (OSError, ValueError):
            man = {}
    try:
        return RunRecord(
            curriculum=str(s["curriculum"]), variant=variant, seed=int(s.get("seed", 0)),
            status=str(s.get("status", man.get("status", "UNKNOWN"))),
            rows=list(s.get("stages", [])), source=str(d),
            # the seed is part of the config hash: group seeds by the hash without it
            config_hash=str(man.get("variant_hash") or man.get("config_hash", "")),
            error=man.get("failure"),
        )
    except (KeyError, TypeError, ValueError) as exc:
        raise UsageError(f"{summary}: not a pschema summary ({exc})") from None


def _load_log(path: Path, variant: str = "") -> RunRecord:
    from pschema.log.reader import read_log
    from pschema.run.events import StageMsg

    log = read_log(path, topics=["/curriculum/stage"])
    rows = [m.summary.model_dump() for m in log.messages("/curriculum/stage", StageMsg)
            if m.event == "end" and m.summary is not None]
    meta = log.metadata
    status = (log.status or {}).get("status", "truncated" if log.truncated else "unknown")
    return RunRecord(
        curriculum=meta.get("curriculum", "?"), variant=variant,
        seed=int(meta.get("seed", "0") or 0),
        status="COMPLETED" if status == "complete" else status.upper(), rows=rows,
        source=str(path), config_hash=meta.get("variant_hash") or meta.get("config_hash", ""),
    )


def _load_sweep(d: Path) -> list[RunRecord]:
    try:
        doc = yaml.safe_load((d / "sweep.yaml").read_text())
        jobs = list(doc["jobs"])
    except (OSError, yaml.YAMLError, KeyError, TypeError) as exc:
        raise UsageError(f"{d / 'sweep.yaml'}: unreadable sweep file: {exc}") from None
    out = []
    for j in jobs:
        run_dir = j.get("run_dir")
        if run_dir and (d / run_dir / "summary.json").exists():
            out.append(_load_run_dir(d / run_dir, str(j["variant"])))
            if j.get("error"):
                out[-1].error = str(j["error"])
        else:
            out.append(RunRecord(str(doc.get("curriculum", "?")), str(j["variant"]),
                                 int(j.get("seed", 0)), str(j.get("status", "FAILED")),
                                 source=str(d / (run_dir or j.get("out_dir", ""))),
                                 error=j.get("error") or "no summary"))
    return out


def _name_variants(records: list[RunRecord]) -> None:
    """Runs given one by one: same config -> 'base'; otherwise name them by config hash."""
    loose = [r for r in records if not r.variant]
    hashes = list(dict.fromkeys(r.config_hash for r in loose))
    for r in loose:
        r.variant = "base" if len(hashes) == 1 else f"config-{r.config_hash[:8] or '?'}"
