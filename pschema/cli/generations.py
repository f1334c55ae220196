"""``pschema generations``: robots teaching robots over generations (docs/POPULATIONS.md)."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated

import typer

HELP = """Teach a population over generations: generation 0 by the curriculum's script, each learner of generation g+1 by a robot drawn from generation g (its memory as `caregiver: {robot: ...}`), which says its own words for what it sees the learner do and what it shows, mis-naming with probability --noise.

Each learner is one job on the sweep executors (serial, a process pool, a Ray cluster); a generation waits for the one before it. Runs go into <out>/<curriculum-id>/generations-<UTC-ts>/g<G>/l<I>/ (state perception). Prints, per generation: agreement of the learners' word->referent mappings with generation 0's and within the generation, vocabulary, the learners with the touching schema, and the share of Exp. 11-style commands obeyed in their own words.

Exit codes: 0 ok, 1 a learner's job failed (its successors have no teacher), 2 invalid input.

Examples:

    pschema generations curricula/population_touch.yaml --generations 5 --population 4 --noise 0.1

    pschema generations population_touch --generations 2 --population 2 --noise 0 --executor ray --ray-address 127.0.0.1:6390 --format json
"""


def register(app: typer.Typer) -> None:
    @app.command("generations", help=HELP, no_args_is_help=True)
    def generations_cmd(
        curriculum: Annotated[Path, typer.Argument(
            help="A curriculum YAML (or a shipped curriculum's name).", show_default=False)],
        generations: Annotated[int, typer.Option(
            help="Robot-taught generations after generation 0.")] = 5,
        population: Annotated[int, typer.Option(help="Learners per generation.")] = 4,
        noise: Annotated[float, typer.Option(
            help="Chance a robot teacher mis-names (says another word it knows).")] = 0.0,
        seed: Annotated[int, typer.Option(
            help="First seed: learner i of generation g has seed SEED + g*POPULATION + i.")] = 0,
        executor: Annotated[str, typer.Option(help="serial | process | ray")] = "serial",
        jobs: Annotated[int | None, typer.Option(help="Parallel jobs (default: CPU count).")] = None,
        ray_address: Annotated[str | None, typer.Option(
            help="Ray cluster address (default: $RAY_ADDRESS, else a local instance).")] = None,
        fmt: Annotated[str, typer.Option("--format", help="markdown | json")] = "markdown",
        out: Annotated[Path, typer.Option(help="Root of the run directories.")] = Path("runs"),
    ) -> None:
        from pschema import library
        from pschema.errors import PschemaError, UnknownNameError, UsageError
        from pschema.report import population as report
        from pschema.run.launchers import EXECUTORS, check_executor
        from pschema.run.population import run_generations
        from pschema.run.rundir import make_unique_dir, utc_stamp

        if executor not in EXECUTORS:
            raise UnknownNameError("executor", executor, EXECUTORS)
        if fmt not in ("markdown", "json"):
            raise UnknownNameError("format", fmt, ("markdown", "json"))
        if jobs is not None and jobs < 1:
            raise UsageError(f"--jobs must be at least 1, not {jobs}")
        path = library.find_curriculum(curriculum)
        check_executor(executor, ray_address)
        import yaml

        cid = str(yaml.safe_load(path.read_text()).get("id", path.stem))
        where = make_unique_dir(out / cid, f"generations-{utc_stamp()}")
        print(f"generations: {generations + 1} x {population} learner(s), noise {noise:g}, "
              f"executor {executor}, into {where}", file=sys.stderr)

        def progress(o, done: int, total: int) -> None:  # type: ignore[no-untyped-def]
            extra = f": {o.error}" if o.error else ""
            print(f"[{done}/{total}] {o.key} {o.status} {o.seconds:.1f} s{extra}",
                  file=sys.stderr)

        try:
            pop = run_generations(path, generations=generations, population=population,
                                  noise=noise, out=where, executor=executor, jobs=jobs,
                                  ray_address=ray_address, first_seed=seed, progress=progress)
        except RuntimeError as exc:
            raise PschemaError(f"a learner failed: {exc}") from None
        gens = report.population_facts(pop)
        ref = report.reference(gens[0])
        rows = report.generation_rows(gens, ref)
        if fmt == "json":
            sys.stdout.write(json.dumps({"curriculum": pop.curriculum, "noise": noise,
                                         "reference": ref, "generations": rows}, indent=2) + "\n")
        else:
            sys.stdout.write("reference (generation 0): " + ", ".join(
                f"'{w}' -> {r}" for w, r in ref.items()) + "\n\n" + report.table(rows))
        sys.stdout.flush()
