"""``pschema compare``: ablation sweeps over seeds, or a table from runs already made."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

HELP = """Compare variants of a curriculum (the base and each ablation) over seeds.

With a curriculum file: validates every variant x seed job before starting any, runs them (serially, on a process pool or on a Ray cluster) into <out>/<id>/<UTC-ts>/ (sweep.yaml and one run directory per job) and prints, per stage and variant, schemas, generalised schemas, actions and object placements as mean ± sd over seeds, with the thesis value where known.

With run directories, sweep directories or .mcap logs: builds the same table from them without re-running.

Exit codes: 0 ok, 2 invalid input, 3 some job failed (the others completed).

Examples:

    pschema compare curricula/adept_progression.yaml --ablate no_generalisation --seeds 3 --perception state --executor process

    pschema compare runs/adept_progression/20260101T000000Z --format csv
"""


def register(app: typer.Typer) -> None:
    @app.command("compare", help=HELP, no_args_is_help=True)
    def compare_cmd(
        inputs: Annotated[list[Path] | None, typer.Argument(
            help="A curriculum YAML, or run directories / sweep directories / .mcap logs.",
            show_default=False)] = None,
        ablate: Annotated[list[str], typer.Option(
            help="Ablation name or file; each is its own variant (repeatable).")] = [],  # noqa: B006
        seeds: Annotated[int, typer.Option(help="Seeds 0..N-1 per variant.")] = 1,
        set_: Annotated[list[str], typer.Option(
            "--set", help="Override for every variant: dotted.key=value.")] = [],  # noqa: B006
        executor: Annotated[str, typer.Option(help="serial | process | ray")] = "serial",
        jobs: Annotated[int | None, typer.Option(help="Parallel jobs (default: CPU count).")] = None,
        ray_address: Annotated[str | None, typer.Option(
            help="Ray cluster address (default: $RAY_ADDRESS, else a local instance).")] = None,
        perception: Annotated[str | None, typer.Option(help="rendered | state")] = None,
        fmt: Annotated[str, typer.Option(
            "--format", help="table | markdown | csv | json")] = "table",
        out: Annotated[Path, typer.Option(help="Root of the sweep directories.")] = Path("runs"),
        resume: Annotated[Path | None, typer.Option(
            "--resume", metavar="SWEEP_DIR",
            help="Run only the jobs of a sweep that did not complete (no curriculum).")] = None,
    ) -> None:
        from pschema.errors import EXIT_PARTIAL, UnknownNameError, UsageError
        from pschema.report.compare import FORMATS, aggregate, render
        from pschema.run.launchers import EXECUTORS

        if fmt not in FORMATS:
            raise UnknownNameError("format", fmt, FORMATS)
        if executor not in EXECUTORS:
            raise UnknownNameError("executor", executor, EXECUTORS)
        if jobs is not None and jobs < 1:
            raise UsageError(f"--jobs must be at least 1, not {jobs}")
        if resume is not None:
            given = [n for n, on in (("inputs", inputs), ("--ablate", ablate),
                                     ("--seeds", seeds != 1), ("--set", set_),
                                     ("--perception", perception is not None),
                                     ("--out", out != Path("runs"))) if on]
            if given:
                raise UsageError("--resume runs a sweep's own jobs: drop " + ", ".join(given))
            records, title, failed = _resume(resume, executor, jobs, ray_address)
            sys.stdout.write(render(aggregate(records), fmt, title=title))
            sys.stdout.flush()
            if failed:
                print(f"{failed} job(s) failed; see the table", file=sys.stderr)
                raise typer.Exit(EXIT_PARTIAL)
            return
        if not inputs:
            raise UsageError("give a curriculum file, run directories or logs (or --resume "
                             "SWEEP_DIR); see pschema compare --help")
        from pschema.library import names_curriculum

        curricula = [p for p in inputs if (p.suffix in (".yaml", ".yml") and not p.is_dir())
                     or names_curriculum(p)]
        if curricula:
            from pschema.run.rundir import check_out_root

            check_out_root(out)
            if len(inputs) != 1:
                raise UsageError("give one curriculum file, or only run directories / logs "
                                 f"(got {len(curricula)} YAML file(s) among {len(inputs)} "
                                 "inputs)")
            records, title, failed = _sweep(inputs[0], ablate, seeds, set_, perception,
                                            executor, jobs, ray_address, out)
        else:
            sweep_only = [n for n, v in (("--ablate", ablate), ("--set", set_)) if v]
            if sweep_only or seeds != 1:
                raise UsageError(f"{(sweep_only or ['--seeds'])[0]} needs a curriculum file; "
                                 "runs given as directories or logs are only tabulated")
            from pschema.report.runs import load_runs

            records = load_runs(inputs)
            title = f"{records[0].curriculum}: {len(records)} run(s)" if records else ""
            failed = sum(r.status != "COMPLETED" for r in records)
        sys.stdout.write(render(aggregate(records), fmt, title=title))
        sys.stdout.flush()
        if failed:
            print(f"{failed} job(s) failed; see the table", file=sys.stderr)
            raise typer.Exit(EXIT_PARTIAL)


def _progress(o, done: int, total: int) -> None:  # type: ignore[no-untyped-def]
    extra = f": {o.error}" if o.error else ""
    print(f"[{done}/{total}] {o.key} {o.status} {o.seconds:.1f} s{extra}", file=sys.stderr)


def _resume(sweep_dir: Path, executor: str, jobs: int | None,  # type: ignore[no-untyped-def]
            ray_address: str | None):
    from pschema.report.runs import records_from_outcomes
    from pschema.run.sweep import resume_sweep

    res = resume_sweep(sweep_dir, executor=executor, jobs=jobs, ray_address=ray_address,
                       progress=_progress)
    print(f"sweep directory: {res.sweep_dir}", file=sys.stderr)
    records = records_from_outcomes(res.plan.curriculum_id, res.outcomes)
    return records, f"{res.plan.curriculum_id} ({res.sweep_dir})", len(res.failed)


def _sweep(  # type: ignore[no-untyped-def]
    base: Path, ablate: list[str], seeds: int, overrides: list[str], perception: str | None,
    executor: str, jobs: int | None, ray_address: str | None, out: Path,
):
    from pschema.report.runs import records_from_outcomes
    from pschema.run.launchers import JobOutcome, check_executor
    from pschema.run.sweep import plan_sweep, run_sweep

    plan = plan_sweep(base, ablations=ablate, seeds=seeds, perception=perception,
                      overrides=overrides)
    check_executor(executor, ray_address)  # before any output: the error is the only line
    print(f"sweep: {len(plan.specs)} job(s) ({len(plan.variants)} variant(s) x "
          f"{len(plan.seeds)} seed(s)), executor {executor}", file=sys.stderr)

    def progress(o: JobOutcome, done: int, total: int) -> None:
        extra = f": {o.error}" if o.error else ""
        print(f"[{done}/{total}] {o.key} {o.status} {o.seconds:.1f} s{extra}", file=sys.stderr)

    from pschema.run.launchers import SweepInterrupted

    try:
        res = run_sweep(plan, out, executor=executor, jobs=jobs, ray_address=ray_address,
                        progress=progress)
    except SweepInterrupted as stop:
        # what finished is kept and shown; the sweep directory says what each job did
        sweep_dir = getattr(stop, "sweep_dir", None)
        counts: dict[str, int] = {}
        for o in stop.outcomes:
            counts[o.status] = counts.get(o.status, 0) + 1
        states = ", ".join(f"{n} {st.lower()}" for st, n in sorted(counts.items()))
        print(f"sweep interrupted ({states}); the finished jobs: pschema compare {sweep_dir}",
              file=sys.stderr)
        raise KeyboardInterrupt from None
    print(f"sweep directory: {res.sweep_dir}", file=sys.stderr)
    records = records_from_outcomes(plan.curriculum_id, res.outcomes)
    return records, f"{plan.curriculum_id} ({res.sweep_dir})", len(res.failed)
