"""Runs and sweeps as pandas DataFrames, for notebooks (docs/ANALYSIS.md).

:func:`open_run` takes a run directory or its ``log.mcap``; :func:`open_sweep` a sweep
directory (``sweep.yaml``). Nothing is read until a table is asked for, and then only the log
topics that table needs (the MCAP is indexed by topic); each table is built once and kept.
The tables are the log's data, the same the CLI shows: :attr:`Run.steps` is the timeline of
``pschema replay LOG``, :meth:`Run.schemas_at` the memory of ``pschema replay LOG --at STEP``,
:attr:`Run.stages` the per-stage table ``pschema run`` prints.

Column types are pandas' nullable ones: ``Int64`` (an integer or ``<NA>``), ``Float64``,
``string``, ``boolean``; lists (words heard, schemas created) are Python lists in ``object``
columns, ready for :meth:`pandas.DataFrame.explode`.

Example::

    import pschema
    run = pschema.open_run("runs/exp01_touch/20260101T000000Z-1a2b3c4d")
    run.steps[run.steps.schema_kind == "touching"].excitation.describe()
"""

from __future__ import annotations

import json
from collections.abc import Iterator, Sequence
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pschema.errors import LogError

if TYPE_CHECKING:
    import pandas as pd

    from pschema.log.reader import LogData

__all__ = ["Run", "Sweep", "open_run", "open_sweep"]

#: Column -> dtype of each table (docs/ANALYSIS.md describes every column).
STEP_COLUMNS = {
    "step": "Int64", "stage": "string", "sim_time": "Float64", "action": "string",
    "reason": "string", "schema_id": "Int64", "schema_kind": "string",
    "excitation": "Float64", "created": "object", "caregiver": "object", "words": "object",
    "maps": "object",
}
SCHEMA_COLUMNS = {
    "id": "Int64", "kind": "string", "parent": "Int64", "created_step": "Int64",
    "pre": "string", "action": "string", "post": "string", "trials": "Int64",
    "executions": "Int64", "successes": "Int64", "words": "object", "schema": "object",
}
SCHEMA_EVENT_COLUMNS = {
    "step": "Int64", "stage": "string", "kind": "string", "schema_id": "Int64",
    "detail": "object",
}
EXCITATION_COLUMNS = {
    "step": "Int64", "stage": "string", "schema_id": "Int64", "binding": "object",
    "excitation": "Float64", "raw": "Float64", "distance": "Int64", "selected": "boolean",
    "contributions": "object",
}
WORD_COLUMNS = {"step": "Int64", "stage": "string", "word": "string"}
CAREGIVER_COLUMNS = {
    "step": "Int64", "stage": "string", "rule": "Int64", "trigger": "string",
    "response": "string", "object": "string", "location": "string", "words": "object",
    "detail": "object",
}
STAGE_COLUMNS = {
    "index": "Int64", "stage": "string", "schemas": "Int64", "generalised": "Int64",
    "actions": "Int64", "placements": "Int64", "steps": "Int64", "end_reason": "string",
    "thesis_schemas": "Int64", "thesis_generalised": "Int64", "thesis_actions": "Int64",
    "thesis_placements": "Int64",
}
MAP_COLUMNS = {
    "step": "Int64", "stage": "string", "map": "string", "kind": "string",
    "sensor": "object", "motor": "object", "fields": "Int64",
}
RUN_COLUMNS = {
    "key": "string", "variant": "string", "seed": "Int64", "status": "string",
    "run_dir": "string", "seconds": "Float64", "error": "string",
}


def _frame(rows: Sequence[dict[str, Any]], columns: dict[str, str]) -> pd.DataFrame:
    import pandas as pd

    df = pd.DataFrame(list(rows), columns=list(columns))
    return df.astype(columns)


def open_run(path: str | Path) -> Run:
    """A run (its directory or ``log.mcap``; a ``log.mcap.partial`` too) to analyse.

    Raises:
        LogError: no such run or log, or not a pschema log (on first access of a table).
    """
    return Run(path)


def open_sweep(path: str | Path) -> Sweep:
    """A sweep directory (the one holding ``sweep.yaml``) to analyse.

    Raises:
        LogError: no such directory, or no readable ``sweep.yaml`` in it.
    """
    return Sweep(path)


class Run:
    """One run: its log's data as DataFrames, each read on first use."""

    def __init__(self, path: str | Path) -> None:
        from pschema.log.reader import resolve_log_path

        p = Path(path)
        self.log_path = resolve_log_path(p)
        #: the run directory (the log's folder)
        self.run_dir = self.log_path.parent
        self._logs: dict[tuple[str, ...], LogData] = {}

    def __repr__(self) -> str:
        return f"pschema.open_run({str(self.log_path)!r})"

    def _log(self, *topics: str) -> LogData:
        from pschema.log.reader import read_log

        key = tuple(sorted(topics))
        log = self._logs.get(key)
        if log is None:
            log = self._logs[key] = read_log(self.log_path, topics=key or None)
        return log

    # -- what the run is ---------------------------------------------------------------------
    @cached_property
    def metadata(self) -> dict[str, str]:
        """The ``pschema.run`` metadata record: seed, curriculum, config hash, versions ..."""
        return dict(self._log("/curriculum/stage").metadata)

    @cached_property
    def status(self) -> str:
        """``complete``, ``interrupted``, ``failed``, or ``truncated`` (a log cut by a crash)."""
        log = self._log("/curriculum/stage")
        if log.status is None:
            return "truncated" if log.truncated else "unknown"
        return str(log.status.get("status", "unknown"))

    @property
    def curriculum(self) -> str:
        return self.metadata.get("curriculum", "")

    @property
    def seed(self) -> int:
        return int(self.metadata.get("seed", "0") or 0)

    # -- tables ------------------------------------------------------------------------------
    @cached_property
    def steps(self) -> pd.DataFrame:
        """One row per recorded step: the timeline of ``pschema replay LOG``.

        Columns: ``step``, ``stage``, ``sim_time`` (s), ``action`` (as text,
        ``reach(x=-16.0, y=-72.0)``), ``reason`` (untried, excitation, bored, goal, babble),
        ``schema_id`` (the selected schema; NA for an untried action), ``schema_kind``
        (touching, pointing, grasping, releasing, other), ``excitation`` (the selected
        instance's), ``created`` (schemas created: ``#12``, ``#13g`` generalised, ``#14c``
        counter-example), ``caregiver`` (the caregiver's responses), ``words`` (heard before
        the decision), ``maps`` (sensorimotor map changes in a babble stage).
        """
        from pschema.log.timeline import TIMELINE_TOPICS, timeline

        rows = [r.to_json() for r in timeline(self._log(*TIMELINE_TOPICS))]
        return _frame(rows, STEP_COLUMNS)

    def schemas_at(self, step: int) -> pd.DataFrame:
        """The schema memory after ``step`` (that of ``pschema replay LOG --at STEP``)."""
        from pschema.log.memory import memory_at

        log = self._log("/agent/schemas", "/agent/action", "/agent/excitation", "/world/state")
        return _schema_frame(memory_at(log, step).values())

    @cached_property
    def schemas(self) -> pd.DataFrame:
        """The schema memory at the end of the run, one row per schema, by id.

        Columns: ``id``, ``kind`` (specific, generalised, ...), ``parent`` (the schema it was
        generalised from), ``created_step``, ``pre`` / ``action`` / ``post`` (as text, as
        ``replay --at`` prints them), ``trials``, ``executions``, ``successes``, ``words``
        (the words associated with it, with their counts: ``{"touch": 2}``) and ``schema``
        (the full JSON, a dict).
        """
        from pschema.log.memory import step_range

        log = self._log("/agent/schemas", "/agent/action", "/agent/excitation", "/world/state")
        rng = step_range(log)
        if rng is None:
            return _schema_frame([])
        return self.schemas_at(rng[1])

    @cached_property
    def schema_events(self) -> pd.DataFrame:
        """Every ``/agent/schemas`` event: ``step``, ``stage``, ``kind`` (created, updated,
        generalised, counter_example, association, snapshot), ``schema_id``, ``detail``."""
        from pschema.messages import SchemaEventMsg

        log = self._log("/agent/schemas")
        rows = [{"step": m.step, "stage": m.stage, "kind": m.kind, "schema_id": m.schema_id,
                 "detail": m.detail}
                for m in log.messages("/agent/schemas", SchemaEventMsg)]
        return _frame(rows, SCHEMA_EVENT_COLUMNS)

    @cached_property
    def excitation(self) -> pd.DataFrame:
        """One row per candidate schema instance per step (``/agent/excitation``).

        Columns: ``step``, ``stage``, ``schema_id``, ``binding`` (variable -> value),
        ``excitation`` (after habituation and novelty, §3.6), ``raw``, ``distance``,
        ``selected`` (the instance the robot chose), ``contributions`` (world observation ->
        its share, when logged). A step logs at most the run's ``excitation_log_limit``
        candidates (the most excited ones).
        """
        log = self._log("/agent/excitation")
        rows = []
        for e in log.entries:
            m = json.loads(e.data)
            sel = m.get("selected")
            key = None if sel is None else (sel["schema_id"], _key(sel.get("binding")))
            for c in m.get("candidates", []):
                rows.append({
                    "step": m["step"], "stage": m["stage"], "schema_id": c["schema_id"],
                    "binding": c.get("binding") or {}, "excitation": c["excitation"],
                    "raw": c["raw"], "distance": c["distance"],
                    "selected": key == (c["schema_id"], _key(c.get("binding"))),
                    "contributions": c.get("contributions"),
                })
        return _frame(rows, EXCITATION_COLUMNS)

    @cached_property
    def words(self) -> pd.DataFrame:
        """One row per word heard before a decision: ``step``, ``stage``, ``word``."""
        rows = [{"step": r.step, "stage": r.stage, "word": w}
                for r in self.steps.itertuples() for w in r.words]
        return _frame(rows, WORD_COLUMNS)

    @cached_property
    def caregiver(self) -> pd.DataFrame:
        """One row per caregiver act (``/caregiver/event``), scripted or a person's.

        Columns: ``step``, ``stage``, ``rule`` (the stage's rule number; -2 a person),
        ``trigger`` (what made the rule fire), ``response`` (``say red block``, ``place``,
        ...), ``object`` and ``location`` (placements), ``words`` (words said), ``detail``.
        """
        from pschema.messages import CaregiverMsg

        log = self._log("/caregiver/event")
        rows = []
        for m in log.messages("/caregiver/event", CaregiverMsg):
            d = m.detail
            rows.append({"step": m.step, "stage": m.stage, "rule": m.rule,
                         "trigger": m.trigger, "response": m.response,
                         "object": d.get("object"), "location": d.get("location"),
                         "words": list(d.get("words") or []), "detail": d})
        return _frame(rows, CAREGIVER_COLUMNS)

    @cached_property
    def stages(self) -> pd.DataFrame:
        """The per-stage table ``pschema run`` prints (cumulative totals at each stage end).

        Columns: ``index``, ``stage``, ``schemas`` (without the generalised ones, as the
        thesis's Tables 5.3/5.4 count them; :attr:`schemas` lists both), ``generalised``,
        ``actions``, ``placements``, ``steps`` (the stage's own), ``end_reason``, and the
        thesis values ``thesis_schemas``, ... (NA where the thesis gives none).
        """
        from pschema.messages import StageMsg

        log = self._log("/curriculum/stage")
        rows = []
        for m in log.messages("/curriculum/stage", StageMsg):
            if m.event != "end" or m.summary is None:
                continue
            rows.append({"index": m.index, **_stage_row(m.summary.model_dump())})
        return _frame(rows, STAGE_COLUMNS)

    @cached_property
    def maps(self) -> pd.DataFrame:
        """Sensorimotor map changes in babble stages (``/smc/map``): ``step``, ``stage``,
        ``map`` (eye, head, arm, vision), ``kind`` (field, corrected, link), ``sensor``,
        ``motor``, ``fields`` (the map's size after the change)."""
        from pschema.messages import MapMsg

        log = self._log("/smc/map")
        rows = [m.model_dump() for m in log.messages("/smc/map", MapMsg)]
        return _frame(rows, MAP_COLUMNS)


def _key(binding: dict[str, Any] | None) -> tuple[tuple[str, str], ...]:
    return tuple(sorted((k, repr(v)) for k, v in (binding or {}).items()))


def _stage_row(r: dict[str, Any]) -> dict[str, Any]:
    t = r.get("thesis") or {}
    return {
        "stage": r["stage"], "schemas": r["schemas"], "generalised": r["generalised"],
        "actions": r["actions"], "placements": r["placements"], "steps": r.get("steps", 0),
        "end_reason": r.get("end_reason", ""),
        **{f"thesis_{k}": t.get(k) for k in ("schemas", "generalised", "actions",
                                               "placements")},
    }


def _schema_frame(schemas: Any) -> pd.DataFrame:
    from pschema.log.memory import action_text, obs_text, post_lines

    rows = []
    for s in schemas:
        rows.append({
            "id": s["id"], "kind": s.get("kind", ""), "parent": s.get("parent"),
            "created_step": s.get("created_step"),
            "pre": ", ".join(obs_text(o) for o in s.get("pre", [])),
            "action": action_text(s.get("action", {})),
            "post": "; ".join(post_lines(s)),
            "trials": s.get("trials", 0), "executions": s.get("executions", 0),
            "successes": s.get("successes", 0),
            "words": {_word(a["obs"]): int(a.get("count", 1))
                      for a in s.get("associations") or []},
            "schema": s,
        })
    return _frame(rows, SCHEMA_COLUMNS)


def _word(obs: dict[str, Any]) -> str:
    """An association's observation as its word (as ``replay --at`` names it)."""
    from pschema.log.memory import obs_text

    return str((obs.get("props") or {}).get("word", obs_text(obs)))


class Sweep:
    """A sweep: its jobs (variants x seeds) and their stage tables as DataFrames."""

    def __init__(self, path: str | Path) -> None:
        import yaml

        self.path = Path(path)
        f = self.path / "sweep.yaml"
        if not f.is_file():
            raise LogError(f"{self.path}: not a sweep directory (no sweep.yaml)")
        try:
            self.doc: dict[str, Any] = yaml.safe_load(f.read_text())
            self._jobs: list[dict[str, Any]] = list(self.doc["jobs"])
        except (OSError, yaml.YAMLError, KeyError, TypeError) as exc:
            raise LogError(f"{f}: unreadable sweep file: {exc}") from None

    def __repr__(self) -> str:
        return f"pschema.open_sweep({str(self.path)!r})"

    @property
    def curriculum(self) -> str:
        return str(self.doc.get("curriculum", ""))

    @cached_property
    def runs(self) -> pd.DataFrame:
        """One row per job: ``key``, ``variant``, ``seed``, ``status`` (COMPLETED, FAILED,
        INTERRUPTED, CANCELLED, PENDING), ``run_dir`` (absolute; NA if none), ``seconds``,
        ``error``."""
        rows = []
        for j in self._jobs:
            d = j.get("run_dir")
            rows.append({"key": j.get("key"), "variant": j.get("variant"), "seed": j.get("seed"),
                         "status": j.get("status"),
                         "run_dir": str(self.path / d) if d else None,
                         "seconds": j.get("seconds"), "error": j.get("error")})
        return _frame(rows, RUN_COLUMNS)

    @cached_property
    def stages(self) -> pd.DataFrame:
        """Every finished job's stage table (from its ``summary.json``), with ``variant`` and
        ``seed`` first: ``sweep.stages.groupby(["variant", "stage"]).schemas.describe()``."""
        rows = []
        for j in self._jobs:
            d = j.get("run_dir")
            summary = self.path / d / "summary.json" if d else None
            if summary is None or not summary.is_file():
                continue
            doc = json.loads(summary.read_text())
            for i, r in enumerate(doc.get("stages", [])):
                rows.append({"variant": j.get("variant"), "seed": j.get("seed"),
                             "index": i, **_stage_row(r)})
        return _frame(rows, {"variant": "string", "seed": "Int64", **STAGE_COLUMNS})

    def run(self, variant: str = "base", seed: int | None = None) -> Run:
        """The run of one job (``seed`` None: the variant's only or first job)."""
        for j in self._jobs:
            if j.get("variant") == variant and (seed is None or j.get("seed") == seed):
                if not j.get("run_dir"):
                    raise LogError(f"{self.path}: job {j.get('key')} has no run directory "
                                   f"({j.get('status')})")
                return Run(self.path / j["run_dir"])
        have = sorted({f"{j.get('variant')}/{j.get('seed')}" for j in self._jobs})
        raise LogError(f"{self.path}: no job {variant}/{seed}; the sweep has {', '.join(have)}")

    def __iter__(self) -> Iterator[Run]:
        """Every job that has a run directory, in the sweep's order."""
        for j in self._jobs:
            if j.get("run_dir"):
                yield Run(self.path / j["run_dir"])

    def __len__(self) -> int:
        return len(self._jobs)
