"""Generations of robots teaching robots, as sweeps of jobs (docs/POPULATIONS.md).

Appendix A.1's further work: "a larger population of robots and how social meanings might
adapt due to slight changes in the teaching process from one robot to another, following a
similar methodology to Steels". Generation 0 is ``population`` learners taught by the
curriculum's scripted caregiver; each learner of generation g+1 is taught by a robot drawn from
generation g: the curriculum again, with ``caregiver: {robot: <that learner's memory.json>,
noise: p}`` (:mod:`pschema.run.robot_caregiver`). Every learner is one job
(:class:`~pschema.run.launchers.JobSpec`) on the sweep executors (serial, process pool, Ray); a
generation's jobs run together and the next generation waits for them — its inputs are their
memories.

Seeds and teachers are a pure function of (first seed, generation, learner): learner i of
generation g has seed ``first_seed + g * population + i`` and its teacher is drawn with
``numpy.random.default_rng([first_seed, g, i, 25])``, so every noise level sees the same
seeds and the same teacher choices (noise is the only difference), and the same call gives
the same learners on every executor. Noise applies to robot teachers only: generation 0 is
the reference, taught by the script.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from pschema.run.launchers import JobOutcome, JobSpec, run_jobs


@dataclass(frozen=True)
class Learner:
    """One learner of a population: where it stands and who taught it."""

    generation: int
    index: int
    seed: int
    teacher: int | None  # index of its teacher in the generation before (None: the script)
    run_dir: str


@dataclass
class Population:
    """Every learner's run, by generation (``learners[g][i]``)."""

    curriculum: str
    noise: float
    learners: list[list[Learner]] = field(default_factory=list)


def teacher_index(first_seed: int, generation: int, index: int, population: int) -> int:
    """Which learner of ``generation - 1`` teaches learner ``index`` of ``generation``."""
    rng = np.random.default_rng([first_seed, generation, index, 25])
    return int(rng.integers(population))


def _with_teacher(config_yaml: str, memory: Path, noise: float) -> str:
    cfg = yaml.safe_load(config_yaml)
    cfg["caregiver"] = {"robot": str(memory), "noise": float(noise)}
    return yaml.safe_dump(cfg, sort_keys=False, allow_unicode=True)


def run_generations(
    curriculum: Path | str,
    *,
    generations: int,
    population: int,
    noise: float,
    out: Path,
    executor: str = "serial",
    jobs: int | None = None,
    ray_address: str | None = None,
    first_seed: int = 0,
    base: Population | None = None,
    progress: Callable[[JobOutcome, int, int], None] | None = None,
) -> Population:
    """Run generation 0 (the script) and ``generations`` robot-taught generations after it.

    ``base``: a population whose generation 0 is reused (the noise levels of
    ``results/population.*`` share one script-taught generation). Raises RuntimeError if a
    learner's job did not complete (its successors would have no teacher).
    """
    from pschema.errors import UsageError
    from pschema.run.sweep import plan_sweep

    if generations < 0 or population < 1:
        raise UsageError("--generations must be 0 or more and --population 1 or more")
    if not 0.0 <= noise <= 1.0:
        raise UsageError(f"--noise is a probability in [0, 1], not {noise}")
    out = Path(out).resolve()  # a worker's working directory is not the driver's (Ray)
    n = (generations + 1) * population
    plan = plan_sweep(Path(curriculum), seeds=n, first_seed=first_seed, perception="state")
    by_seed = {s.seed: s for s in plan.specs}
    pop = Population(plan.curriculum_id, noise)
    for g in range(generations + 1):
        if g == 0 and base is not None and base.learners:
            pop.learners.append(list(base.learners[0]))
            continue
        specs, members = [], []
        for i in range(population):
            seed = first_seed + g * population + i
            s = by_seed[seed]
            text, teacher = s.config_yaml, None
            if g > 0:
                teacher = teacher_index(first_seed, g, i, population)
                memory = Path(pop.learners[g - 1][teacher].run_dir) / "memory.json"
                text = _with_teacher(text, memory.resolve(), noise)
            where = out / f"g{g}" / f"l{i}"
            specs.append(JobSpec(f"g{g}/l{i}", f"g{g}", text, s.source, seed, "state",
                                 str(where)))
            members.append((i, seed, teacher))
        outs = run_jobs(specs, executor, jobs=jobs, ray_address=ray_address, progress=progress)
        failed = [o for o in outs if o.status != "COMPLETED"]
        if failed:
            raise RuntimeError("; ".join(f"{o.key}: {o.error}" for o in failed))
        pop.learners.append([Learner(g, i, seed, t, str(o.run_dir))
                             for (i, seed, t), o in zip(members, outs, strict=True)])
    return pop


def learners(pop: Population) -> Sequence[Learner]:
    """Every learner, generation by generation."""
    return [m for gen in pop.learners for m in gen]
