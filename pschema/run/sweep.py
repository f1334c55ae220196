"""Sweeps: a base curriculum, its ablation variants, several seeds — validated, then run.

:func:`plan_sweep` resolves and validates **every** job before anything runs (Hydra habit:
validate the whole sweep before launching any job); a typo in the third ablation fails the
sweep before the first run starts. Each job carries the resolved curriculum as text, so
editing the YAML mid-sweep cannot change later jobs. :func:`run_sweep` creates
``<out>/<base-id>/<UTC-ts>/`` with ``sweep.yaml`` and one run directory per job inside;
``sweep.yaml`` is rewritten as each job ends, and on Ctrl-C closed as ``INTERRUPTED`` with every
job's real state (COMPLETED, FAILED, INTERRUPTED, or CANCELLED for one never started).
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from pschema.curriculum import resolved_yaml
from pschema.run.launchers import (
    JobOutcome,
    JobSpec,
    Progress,
    SweepInterrupted,
    check_executor,
    run_jobs,
)

BASE = "base"


@dataclass(frozen=True)
class Variant:
    """The base curriculum (no ablation) or the base with one ablation."""

    name: str
    ablations: tuple[str, ...] = ()


@dataclass
class SweepPlan:
    base: Path
    curriculum_id: str
    variants: list[Variant]
    seeds: list[int]
    perception: str
    overrides: list[str]
    specs: list[JobSpec] = field(default_factory=list)


@dataclass
class SweepResult:
    sweep_dir: Path
    plan: SweepPlan
    outcomes: list[JobOutcome]

    @property
    def failed(self) -> list[JobOutcome]:
        return [o for o in self.outcomes if o.status != "COMPLETED"]


def variant_name(ablation: str) -> str:
    """``curricula/ablations/no_stages.yaml``, ``pschema:no_stages`` or ``no_stages`` ->
    ``no_stages``."""
    p = Path(ablation.removeprefix("pschema:"))
    return p.stem if p.suffix in (".yaml", ".yml") else p.name


def plan_sweep(
    base: Path,
    *,
    ablations: Sequence[str] = (),
    seeds: int = 1,
    perception: str | None = None,
    overrides: Sequence[str] = (),
    first_seed: int = 0,
) -> SweepPlan:
    """Resolve and validate all jobs; raise a UsageError (exit 2) before any runs."""
    from pschema.errors import UsageError
    from pschema.run.api import prepare

    if seeds < 1:
        raise UsageError(f"--seeds must be at least 1, not {seeds}")
    if perception is not None and perception not in ("rendered", "state"):
        raise UsageError(f"--perception must be 'rendered' or 'state', not {perception!r}")
    variants = [Variant(BASE)]
    for a in ablations:
        v = Variant(variant_name(a), (a,))
        if any(v.name == o.name for o in variants):
            raise UsageError(f"ablation {v.name!r} given twice")
        variants.append(v)
    seed_list = list(range(first_seed, first_seed + seeds))
    specs: list[JobSpec] = []
    cid, percept = "", perception or ""
    from pschema.run import launchers

    # within shared runs (make tables), a job planned once is not resolved again
    memo = launchers._SHARED.plans if launchers._SHARED is not None else None
    for v in variants:
        for s in seed_list:
            mkey = (str(base), v.ablations, tuple(overrides), s, perception)
            if memo is not None and mkey in memo:
                cid, percept, text, percept_job = memo[mkey]
            else:
                job = prepare(base, ablations=v.ablations, overrides=overrides, seed=s,
                              perception=perception)
                cid, percept = job.curriculum.id, job.perception
                if any(getattr(st, "interactive", False) for st in job.curriculum.stages):
                    # a person at a terminal cannot attend a sweep's jobs: refuse before any
                    # output
                    raise UsageError(f"{base}: a stage has an interactive caregiver (a person "
                                     "at the terminal): run it with 'pschema run', not in a "
                                     "sweep")
                text, percept_job = resolved_yaml(job.curriculum), job.perception
                if memo is not None:
                    memo[mkey] = (cid, percept, text, percept_job)
            specs.append(JobSpec(
                key=f"{v.name}/seed-{s}", variant=v.name, config_yaml=text, source=str(base),
                seed=s, perception=percept_job, out_dir="",
            ))
    return SweepPlan(Path(base), cid, variants, seed_list, percept, list(overrides), specs)


def make_sweep_dir(out: Path, curriculum_id: str) -> Path:
    """``<out>/<id>/<UTC-ts>/``, created exclusively (a suffix if the second is taken)."""
    from pschema.run.rundir import make_unique_dir, utc_stamp

    return make_unique_dir(Path(out) / curriculum_id, utc_stamp())


def run_sweep(
    plan: SweepPlan,
    out: Path = Path("runs"),
    *,
    executor: str = "serial",
    jobs: int | None = None,
    ray_address: str | None = None,
    progress: Progress | None = None,
) -> SweepResult:
    """Run a validated plan into a new sweep directory; failed jobs do not stop the others."""
    check_executor(executor, ray_address)  # an unreachable Ray cluster: exit 2, no directory
    sweep_dir = make_sweep_dir(out, plan.curriculum_id).resolve()
    specs = [
        JobSpec(s.key, s.variant, s.config_yaml, s.source, s.seed, s.perception,
                str(sweep_dir / f"{s.variant}.seed-{s.seed}"))
        for s in plan.specs
    ]
    plan.specs = specs
    for spec in specs:  # each job's resolved curriculum, so --resume runs exactly the same jobs
        Path(spec.out_dir).mkdir()
        (Path(spec.out_dir) / JOB_FILE).write_text(spec.config_yaml)
    write_sweep_yaml(sweep_dir, plan, None, executor=executor)
    return _run_specs(sweep_dir, plan, specs, executor, jobs, ray_address, progress)


#: a job's resolved curriculum in its folder of the sweep directory
JOB_FILE = "job.resolved.yaml"


def _run_specs(
    sweep_dir: Path, plan: SweepPlan, specs: list[JobSpec], executor: str, jobs: int | None,
    ray_address: str | None, progress: Progress | None,
    done_before: Sequence[JobOutcome] = (),
) -> SweepResult:
    finished: list[JobOutcome] = list(done_before)

    def each(o: JobOutcome, done: int, total: int) -> None:
        # sweep.yaml follows the sweep: rewritten as each job ends
        finished.append(o)
        write_sweep_yaml(sweep_dir, plan, finished, executor=executor, status="RUNNING")
        if progress is not None:
            progress(o, done, total)

    def in_order(outcomes: Sequence[JobOutcome]) -> list[JobOutcome]:
        by_key = {o.key: o for o in (*done_before, *outcomes)}
        return [by_key[s.key] for s in plan.specs if s.key in by_key]

    try:
        outcomes = in_order(run_jobs(specs, executor, jobs=jobs, ray_address=ray_address,
                                     progress=each))
    except SweepInterrupted as stop:
        stop.outcomes = in_order(stop.outcomes)
        write_sweep_yaml(sweep_dir, plan, stop.outcomes, executor=executor,
                         status="INTERRUPTED")
        stop.sweep_dir = sweep_dir  # type: ignore[attr-defined]
        raise
    except BaseException:
        write_sweep_yaml(sweep_dir, plan, finished, executor=executor, status="FAILED")
        raise
    write_sweep_yaml(sweep_dir, plan, outcomes, executor=executor)
    return SweepResult(sweep_dir, plan, outcomes)


def resume_sweep(
    sweep_dir: Path,
    *,
    executor: str = "serial",
    jobs: int | None = None,
    ray_address: str | None = None,
    progress: Progress | None = None,
) -> SweepResult:
    """``pschema compare --resume SWEEP_DIR``: run the jobs of a sweep that did not complete
    (a crashed or interrupted run is continued, ``pschema run --resume``; a job never started
    runs now), with the resolved curricula the sweep started with.

    Raises:
        UsageError: (exit 2) not a sweep directory, or one made before jobs were saved.
    """
    from pschema.errors import UsageError
    from pschema.run.launchers import _completed

    sweep_dir = Path(sweep_dir).resolve()
    try:
        doc = yaml.safe_load((sweep_dir / "sweep.yaml").read_text())
    except (OSError, yaml.YAMLError):
        raise UsageError(f"--resume {sweep_dir}: not a sweep directory (no readable "
                         "sweep.yaml)") from None
    check_executor(executor, ray_address)
    plan = SweepPlan(Path(doc["base"]), str(doc["curriculum"]),
                     [Variant(v["name"], tuple(v["ablations"])) for v in doc["variants"]],
                     list(doc["seeds"]), str(doc["perception"]), list(doc["overrides"]))
    done: list[JobOutcome] = []
    todo: list[JobSpec] = []
    for j in doc["jobs"]:
        out = sweep_dir / j["out_dir"]
        job_file = out / JOB_FILE
        if not job_file.is_file():
            raise UsageError(f"--resume {sweep_dir}: {job_file} is missing (a sweep made by "
                             "an older pschema cannot be resumed)")
        spec = JobSpec(j["key"], j["variant"], job_file.read_text(), str(plan.base),
                       int(j["seed"]), plan.perception, str(out))
        plan.specs.append(spec)
        finished = _completed(spec, out, "")
        if finished is not None:
            done.append(finished)
        else:
            todo.append(spec)
    print(f"resume: {len(done)} job(s) completed before, {len(todo)} to run", file=sys.stderr)
    return _run_specs(sweep_dir, plan, todo, executor, jobs, ray_address, progress, done)


def write_sweep_yaml(
    sweep_dir: Path, plan: SweepPlan, outcomes: Sequence[JobOutcome] | None, *, executor: str,
    status: str | None = None,
) -> None:
    """``sweep.yaml``: the plan and each job's state (PENDING until it ends); ``status`` is
    RUNNING, COMPLETED, PARTIAL (a job failed), INTERRUPTED or FAILED (the sweep itself)."""
    by_key = {o.key: o for o in outcomes or ()}
    jobs: list[dict[str, Any]] = []
    for s in plan.specs:
        o = by_key.get(s.key)
        entry: dict[str, Any] = {"key": s.key, "variant": s.variant, "seed": s.seed,
                                 "out_dir": _rel(s.out_dir, sweep_dir)}
        if o is None:
            entry["status"] = "PENDING"
        else:
            entry.update(status=o.status, run_dir=_rel(o.run_dir, sweep_dir) if o.run_dir else None,
                         seconds=o.seconds)
            if o.error:
                entry["error"] = o.error
        jobs.append(entry)
    doc = {
        "curriculum": plan.curriculum_id,
        "base": str(plan.base),
        "perception": plan.perception,
        "executor": executor,
        "overrides": plan.overrides,
        "variants": [{"name": v.name, "ablations": list(v.ablations)} for v in plan.variants],
        "seeds": plan.seeds,
        "status": status or ("RUNNING" if outcomes is None else (
            "COMPLETED" if all(o.status == "COMPLETED" for o in outcomes) else "PARTIAL")),
        "jobs": jobs,
    }
    tmp = sweep_dir / "sweep.yaml.tmp"
    tmp.write_text(yaml.safe_dump(doc, sort_keys=False))
    tmp.replace(sweep_dir / "sweep.yaml")


def _rel(path: str, root: Path) -> str:
    try:
        return str(Path(path).resolve().relative_to(root))
    except ValueError:
        return str(path)
