"""Sensorimotor-development figures (docs/REPRODUCTION.md "Babbling and vision mapping").

* ``fig_adept_babbling``: the Adept's schema count over steps in ``adept_progression`` (motor
  babbling with vision constrained, then vision mapped onto the babbled schemas, then touching
  and pointing), mean ± sd over seeds — the 2011 paper's Fig. 3 (appendix A.1): a plateau,
  level through the vision lift, growth once objects come.
* ``fig_release_timing``: the elbow-constraint release study of the ``release_elbow_*``
  ablations (curricula/ablations/, also runnable with ``pschema compare``): reach-map coverage
  and reach accuracy over arm babbles for each release time, mean ± sd over babbling seeds.

Deterministic: no timestamps; the same seeds give the same files.
``python -m pschema.report.smc --out results --seeds 20`` (also run by ``make tables``).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[2]
RELEASE_VARIANTS = ("none", "early", "intermediate", "late")
ARM_BUDGET = 2000  # arm babbles in every release variant
EVERY = 50  # the release study's sampling interval (babbles)


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _ms(values: Iterable[float]) -> str:
    v = np.asarray(list(values), float)
    return f"{v.mean():.1f} ± {v.std(ddof=1) if len(v) > 1 else 0.0:.1f}"


# --------------------------------------------------------------------------- Adept (Fig. 3)


def adept_counts(
    seed: int, curriculum: Path | None = None
) -> tuple[list[int], list[int], dict[str, int]]:
    """Schemas (not generalised) after each step of one ``adept_progression`` run, those of
    them with the finger's field mapped (``/smc/map`` vision links), and the step each stage
    starts at."""
    from pschema.run.api import execute, prepare

    path = curriculum or ROOT / "curricula/adept_progression.yaml"
    with tempfile.TemporaryDirectory() as d:
        res = execute(prepare(path, seed=seed, perception="state"), Path(d))
        return counts_of(res.run_dir, res.rows)


def counts_of(run_dir: Path, rows: Sequence[dict[str, Any]]
              ) -> tuple[list[int], list[int], dict[str, int]]:
    """:func:`adept_counts` from a finished run's directory and its summary rows."""
    from pschema.log import read_log

    log = read_log(Path(run_dir) / "log.mcap")
    created = [0] * (sum(int(r["steps"]) for r in rows) + 1)
    mapped = [0] * len(created)
    starts: dict[str, int] = {}
    for e in log.entries:
        if e.topic == "/smc/map" and e.json()["map"] == "vision":
            mapped[int(e.json()["step"])] += 1
        if e.topic == "/curriculum/stage" and e.json()["event"] == "start":
            starts[e.json()["stage"]] = int(e.json()["step"])
        if e.topic == "/agent/schemas" and e.json()["kind"] in ("created", "counter_example"):
            created[int(e.json()["step"])] += 1
    return [int(c) for c in np.cumsum(created)], [int(c) for c in np.cumsum(mapped)], starts


def plan_adept(seeds: Sequence[int], work: Path) -> list[Any]:
    """The ``adept_progression`` runs of :func:`adept_figure` as sweep jobs (state perception:
    the same jobs as Table 5.3's, so ``make tables`` runs them once)."""
    from pschema.run.launchers import JobSpec
    from pschema.run.sweep import plan_sweep

    plan = plan_sweep(ROOT / "curricula/adept_progression.yaml", seeds=max(seeds) + 1,
                      perception="state")
    return [JobSpec(f"adept/seed-{s.seed}", "adept", s.config_yaml, s.source, s.seed,
                    s.perception, str(work)) for s in plan.specs if s.seed in seeds]


def adept_runs(seeds: Sequence[int], *, executor: str = "serial", jobs: int | None = None
               ) -> dict[int, tuple[list[int], list[int], dict[str, int]]]:
    """:func:`adept_counts` of every seed, the runs made by the sweep executors."""
    from pschema.run.launchers import run_jobs

    with tempfile.TemporaryDirectory(prefix="pschema-smc-") as d:
        outs = run_jobs(plan_adept(seeds, Path(d)), executor, jobs=jobs)
        failed = [o for o in outs if o.status != "COMPLETED" or o.run_dir is None]
        if failed:
            raise RuntimeError("; ".join(f"{o.key}: {o.error}" for o in failed))
        return {o.seed: counts_of(Path(str(o.run_dir)), o.rows) for o in outs}


def adept_figure(out: Path, seeds: Sequence[int], *, executor: str = "serial",
                 jobs: int | None = None) -> str:
    full = adept_runs(seeds, executor=executor, jobs=jobs)
    runs = {s: (c, st) for s, (c, _, st) in full.items()}
    n = max(len(c) for c, _ in runs.values())

    def band(series: list[list[int]]) -> tuple[np.ndarray, np.ndarray]:
        m = np.array([c + [c[-1]] * (n - len(c)) for c in series], float)
        return m.mean(0), m.std(0, ddof=1) if len(series) > 1 else np.zeros(n)

    starts0 = runs[seeds[0]][1]
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 3.6))
    x = np.arange(n)
    for series, colour, label in (
        ([c for c, _, _ in full.values()], "tab:blue", f"schemas (mean of {len(seeds)} seeds)"),
        ([mp for _, mp, _ in full.values()], "tab:orange", "of them with the finger's field mapped"),
    ):
        mean, sd = band(series)
        ax.plot(x, mean, color=colour, label=label)
        ax.fill_between(x, mean - sd, mean + sd, color=colour, alpha=0.25)
    marks = {"initial learning": "vision lifted (initial learning)"}
    for name, st in sorted(starts0.items(), key=lambda kv: kv[1]):
        ax.axvline(st, color="0.6", linewidth=0.8, linestyle="--")
        if name != "learning to point":  # two steps after touching: one label for both
            ax.text(st + 2, 4, marks.get(name, name if name != "learning to touch" else
                                          "objects: touch, point"),
                    rotation=90, fontsize="x-small", va="bottom")
    ax.set_xlabel("step")
    ax.set_ylabel("schemas")
    ax.set_title("Adept: motor babbling (vision constrained), vision mapping, objects",
                 fontsize="small")
    ax.legend(fontsize="small", loc="center right")
    fig.tight_layout()
    fig.savefig(out / "fig_adept_babbling.png", dpi=100)
    plt.close(fig)
    # the numbers behind it, per stage end (cumulative), over seeds
    rows = []
    names = [k for k, _ in sorted(starts0.items(), key=lambda kv: kv[1])]
    for i, name in enumerate(names):
        vals = []
        for c, starts in runs.values():
            end = starts[names[i + 1]] if i + 1 < len(names) else len(c) - 1
            vals.append(c[end])
        rows.append(f"| {name} | {_ms(vals)} | {min(vals)}-{max(vals)} |")
    plateau = [c[st["initial learning"]] for c, st in runs.values()]
    mapped = [c[st["learning to touch"]] for c, st in runs.values()]
    text = (
        "# The Adept's babbling and vision mapping (2011 paper, Fig. 3)\n\n"
        f"Seeds {seeds[0]}-{seeds[-1]} ({len(seeds)} runs) of `curricula/adept_progression.yaml`,"
        " state perception. Schemas (not generalised) at the end of each stage:\n\n"
        "| stage | schemas (mean ± sd) | range |\n|---|---|---|\n" + "\n".join(rows) + "\n\n"
        f"- Plateau at the vision lift: {_ms(plateau)} schemas; after vision mapping: "
        f"{_ms(mapped)} (level in {sum(a == b for a, b in zip(plateau, mapped, strict=True))}"
        f"/{len(seeds)} seeds: the finger's field is added to the babbled schemas).\n"
        "- The count rises again only once objects are introduced (touching, pointing).\n\n"
        "![schemas over steps](fig_adept_babbling.png)\n"
    )
    (out / "fig_adept_babbling.md").write_text(text)
    return text


# --------------------------------------------------------------------------- release timing


def release_after(variant: str) -> int:
    """The arm babbles before the elbow is released, from the variant's ablation file."""
    data = yaml.safe_load((ROOT / f"curricula/ablations/release_elbow_{variant}.yaml").read_text())
    st = data["stages"]["reaching, elbow constrained"]
    joints = (st.get("constraints") or {}).get("joints")
    if joints is not None and "elbow" in joints:
        return 0
    return int(st["end"]["max_steps"])


def release_curves(seed: int, release: int, body: Any) -> tuple[np.ndarray, np.ndarray]:
    """Coverage (fraction of the reference reaches whose gaze cell has a babbled configuration)
    and reach error (mm: the best babbled hand position in the cell, from the reference reach's
    hand, over the covered ones) every ``EVERY`` arm babbles, for one babbling seed."""
    from pschema.body.scene import BLOCK_HALF
    from pschema.body.smc import ArmStage, Learner

    p = body.params
    ln = Learner(body.model, p, seed, body.hover, BLOCK_HALF)
    ln.table = body.table
    eye = ln.learn_saccades("eye", 900, (45.0, 38.0))
    rest = np.array(Learner.HEAD_REST_DEG)
    targets = {r.gaze: np.asarray(r.hand) for r in body.smc.reaches}  # the precomputed repertoire
    best = {g: np.inf for g in targets}
    arm = ArmStage(ln, eye, rest)
    cov, err = [], []
    for i in range(ARM_BUDGET):
        arm.constrain(i < release)
        arm.last = None
        arm.step()
        if arm.last is not None and arm.last[2] in targets:
            _, h, cell = arm.last
            best[cell] = min(best[cell], float(np.linalg.norm(h - targets[cell])))
        if (i + 1) % EVERY == 0:
            covered = [v for v in best.values() if np.isfinite(v)]
            cov.append(len(covered) / len(targets))
            err.append(1000 * float(np.mean(covered)) if covered else np.nan)
    return np.array(cov), np.array(err)


_BODY: Any = None


def _release_job(job: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """:func:`release_curves` in a pool worker (one iCub body per worker)."""
    global _BODY
    if _BODY is None:
        from pschema.body.registry import make_embodiment

        _BODY = make_embodiment("icub", {}, "state", 0)
    return release_curves(job[0], job[1], _BODY)


def release_figure(out: Path, seeds: Sequence[int], *, jobs: int | None = None) -> str:
    from pschema.body.registry import make_embodiment

    steps = np.arange(EVERY, ARM_BUDGET + 1, EVERY)
    results: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    todo = [(s, release_after(v)) for v in RELEASE_VARIANTS for s in seeds]
    if jobs is not None and jobs > 1:
        # each (seed, release) is independent and deterministic: spread over processes
        import multiprocessing as mp
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=jobs, mp_context=mp.get_context("spawn")) as pool:
            got = list(pool.map(_release_job, todo, chunksize=max(1, len(todo) // (4 * jobs))))
    else:
        body = make_embodiment("icub", {}, "state", 0)
        got = [release_curves(s, k, body) for s, k in todo]
    for i, v in enumerate(RELEASE_VARIANTS):
        curves = got[i * len(seeds):(i + 1) * len(seeds)]
        results[v] = (np.array([c for c, _ in curves]), np.array([e for _, e in curves]))
    plt = _pyplot()
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.8))
    for v, (cov, err) in results.items():
        k = release_after(v)
        label = f"{v} (release after {k})"
        for ax, m in ((a, 100 * cov), (b, err)):
            mean = np.nanmean(m, 0)
            sd = np.nanstd(m, 0, ddof=1) if len(seeds) > 1 else np.zeros_like(mean)
            line = ax.plot(steps, mean, label=label)[0]
            ax.fill_between(steps, mean - sd, mean + sd, color=line.get_color(), alpha=0.2)
    a.set_xlabel("arm babbles")
    a.set_ylabel("reach-map coverage (% of reaches)")
    b.set_xlabel("arm babbles")
    b.set_ylabel("reach error (mm, covered reaches)")
    a.legend(fontsize="small")
    a.set_title("coverage", fontsize="small")
    b.set_title("accuracy before correction", fontsize="small")
    fig.suptitle(f"Elbow-constraint release timing, {len(seeds)} babbling seeds (mean ± sd)",
                 fontsize="small")
    fig.tight_layout()
    fig.savefig(out / "fig_release_timing.png", dpi=100)
    plt.close(fig)
    at = [250, 500, 1000, 2000]
    head = "| variant | release after | " + " | ".join(
        f"coverage % @{s} | error mm @{s}" for s in at) + " |\n"
    head += "|---|---|" + "---|---|" * len(at) + "\n"
    lines = []
    for v, (cov, err) in results.items():
        cells = []
        for s in at:
            j = s // EVERY - 1
            cells += [_ms(100 * cov[:, j]), _ms(err[:, j])]
        lines.append(f"| {v} | {release_after(v)} | " + " | ".join(cells) + " |")
    text = (
        "# Elbow-constraint release timing (appendix A.3)\n\n"
        f"Babbling seeds {seeds[0]}-{seeds[-1]} ({len(seeds)}); eye map of 900 babbles, then "
        f"{ARM_BUDGET} arm babbles with the elbow held bent until the release of each "
        "`curricula/ablations/release_elbow_*.yaml` variant. Coverage: share of the iCub's "
        "reaches whose gaze cell has a babbled arm configuration; error: the best babbled hand "
        "position in the cell from the reach's hand position (before correction on error).\n\n"
        + head + "\n".join(lines) + "\n\n![release timing](fig_release_timing.png)\n"
    )
    (out / "fig_release_timing.md").write_text(text)
    return text


def write_smc(out: Path, seeds: Iterable[int], *, executor: str = "serial",
              jobs: int | None = None) -> None:
    """Both figures and their tables into ``out``; the Adept's runs on ``executor``, the
    release study over ``jobs`` processes (default: one per CPU unless serial)."""
    s = list(seeds)
    out.mkdir(parents=True, exist_ok=True)
    adept_figure(out, s, executor=executor, jobs=jobs)
    import os

    n = 1 if executor == "serial" else (jobs or os.cpu_count() or 1)
    release_figure(out, s, jobs=n)


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pschema.report.smc", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=ROOT / "results")
    ap.add_argument("--seeds", type=int, default=20)
    a = ap.parse_args(argv)
    write_smc(a.out, range(a.seeds))
    print(f"wrote {a.out}/fig_adept_babbling.* and fig_release_timing.*", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
