"""Exp. 15 (§6.2.5, issue 26): recognising others' acts in held-out contexts through a classifier
trained on frames the schema memory tagged, against chance and the memory alone.

Runs ``curricula/experiments/exp15_classifier.yaml`` with rendered perception on each seed and
scores every act of its ``held-out contexts`` stage (other places, other objects, what the hand
does to the block not sensed). An act is *recognised* when the interpretation's action kind and
bound objects equal the reference's: what the same memory makes of the same act when it does
sense the hand's touch / grasp (its start and end conditions known, as in training).

- ``heldout_accuracy``: the memory interpreting what the classifier recognised (§6.2.5);
- ``memory_only``: the memory interpreting what it sensed alone (§3.8);
- ``chance``: one in the number of classes (guessing the kind, the object given for free).

Writes ``classifier.md`` and ``classifier.json``, and from the same runs' first
:data:`CI_SEEDS` seeds ``classifier_ci.*``, which CI byte-checks (``--ci``: only those, running
only those seeds). Byte-deterministic: no timings or paths.

Usage: ``python -m pschema.report.classifier [--out results] [--seeds 20] [--ci] [--jobs N]``
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
CURRICULUM = ROOT / "curricula" / "experiments" / "exp15_classifier.yaml"
HELD_OUT = "held-out contexts"
IMITATION = "doing what it saw"
CI_SEEDS = 3


def acts(run_dir: Path) -> tuple[list[dict[str, Any]], list[str], bool]:
    """(the held-out acts' interpretations, the classifier's classes, whether the robot held
    the block it saw grasped in the imitation stage) of one run."""
    summary = json.loads((run_dir / "summary.json").read_text())
    obs = [o for o in summary["observations"] if o.get("felt") is False
           and o.get("place") is not None]
    clf = json.loads((run_dir / "classifier.json").read_text()) \
        if (run_dir / "classifier.json").is_file() else {"classes": []}
    from pschema.log import read_log

    held = any(m.json()["stage"] == IMITATION and m.json()["event"] == "achieved"
               for m in read_log(run_dir / "log.mcap", topics=["/agent/plan"]).entries)
    return obs, list(clf["classes"]), held


def score(o: dict[str, Any]) -> tuple[bool, bool]:
    """(classifier + memory recognised it, the memory alone recognised it)."""
    ref = (o.get("reference"), o.get("reference_objects"))
    with_clf = o.get("interpreted_as") is not None and \
        (o["interpreted_as"], o.get("bound_objects")) == ref
    alone = o.get("memory_only") is not None and \
        (o["memory_only"], o.get("memory_only_objects")) == ref
    return with_clf, alone


def plan(seeds: Sequence[int], work: Path) -> list[Any]:
    """The jobs of :func:`run` (rendered perception)."""
    from pschema.run.launchers import JobSpec
    from pschema.run.sweep import plan_sweep

    sweep = plan_sweep(CURRICULUM, seeds=len(seeds), first_seed=min(seeds), perception="rendered")
    return [JobSpec(s.key, s.variant, s.config_yaml, s.source, s.seed, s.perception,
                    str(work / str(s.seed))) for s in sweep.specs if s.seed in seeds]


def run(seeds: Sequence[int], work: Path, executor: str = "process",
        jobs: int | None = None) -> dict[int, Path]:
    from pschema.run.launchers import run_jobs

    specs = plan(seeds, work)
    outs = run_jobs(specs, executor, jobs=jobs)
    failed = [o for o in outs if o.status != "COMPLETED"]
    if failed:
        raise RuntimeError("; ".join(f"{o.key}: {o.error}" for o in failed))
    return {o.seed: Path(str(o.run_dir)) for o in outs}


def figures(by_seed: dict[int, list[dict[str, Any]]], classes: Sequence[str]) -> dict[str, Any]:
    n = sum(len(v) for v in by_seed.values())
    hit = sum(score(o)[0] for v in by_seed.values() for o in v)
    alone = sum(score(o)[1] for v in by_seed.values() for o in v)
    return {
        "seeds": len(by_seed),
        "classes": sorted(classes),
        "heldout_accuracy": round(hit / n, 4) if n else 0.0,
        "chance": round(1 / len(classes), 4) if classes else 0.0,
        "memory_only": round(alone / n, 4) if n else 0.0,
    }


def _per_seed(v: list[dict[str, Any]]) -> tuple[float, float]:
    s = [score(o) for o in v]
    return (sum(a for a, _ in s) / len(s), sum(b for _, b in s) / len(s)) if s else (0.0, 0.0)


def markdown(by_seed: dict[int, list[dict[str, Any]]], fig: dict[str, Any],
             imitated: dict[int, bool]) -> str:
    import numpy as np

    per = {s: _per_seed(v) for s, v in sorted(by_seed.items())}
    a = np.array([p[0] for p in per.values()])
    b = np.array([p[1] for p in per.values()])
    kinds: dict[tuple[str, str], list[int]] = {}
    for v in by_seed.values():
        for o in v:
            k = kinds.setdefault((o["act"], str(o.get("reference"))), [0, 0, 0])
            with_clf, mem = score(o)
            k[0] += 1
            k[1] += int(with_clf)
            k[2] += int(mem)
    every = [o for v in by_seed.values() for o in v]
    kind_only = sum(o.get("memory_only") == o.get("reference") for o in every) / max(1, len(every))
    lines = [
        "# Exp. 15: recognising others' acts through a classifier (§6.2.5)",
        "",
        "`curricula/experiments/exp15_classifier.yaml`, rendered perception, seeds "
        f"0-{fig['seeds'] - 1} (`python -m pschema.report.classifier`; docs/OBSERVING.md).",
        "An iCub memory developed as in Exp. 13 watches the caregiver's visible arm touch and "
        "grasp red and blue blocks at new places (8 acts, each interpreted by its own schemas; "
        "its eye's frames tagged with the interpreting schema train a scikit-learn logistic "
        "regression on palm-centred masks). Held out: 6 acts at places not used before, on "
        "green and on orange (never seen), where the robot does not sense what the hand does to "
        "the block: only its eye sees the act. An act is recognised when the interpretation's "
        "action kind and bound objects equal what the same memory makes of the same act when "
        "it does sense it.",
        "",
        "| measure | value |",
        "|---|---|",
        f"| classes (action kinds of the interpreting schemas) | {', '.join(fig['classes'])} |",
        f"| held-out acts | {sum(len(v) for v in by_seed.values())} over {fig['seeds']} seeds |",
        f"| **held-out accuracy** (memory + classifier) | {fig['heldout_accuracy']:.3f} "
        f"(per seed {a.mean():.3f} ± {a.std():.3f}) |",
        f"| memory only | {fig['memory_only']:.3f} (per seed {b.mean():.3f} ± {b.std():.3f}) |",
        f"| memory only, by action kind alone (any object or none) | {kind_only:.3f} |",
        f"| chance (1 / classes) | {fig['chance']:.3f} |",
        f"| seeds whose held-out accuracy is above chance and memory-only | "
        f"{int(sum((x > fig['chance']) and (x > y) for x, y in zip(a, b, strict=True)))} of "
        f"{fig['seeds']} |",
        f"| imitation stage: the robot then held the block it saw grasped | "
        f"{sum(imitated.values())} of {len(imitated)} seeds |",
        "",
        "| act | reference | acts | recognised (memory + classifier) | recognised (memory only) |",
        "|---|---|---|---|---|",
    ]
    for (act, ref), (n, hits, alone) in sorted(kinds.items()):
        lines.append(f"| {act} | {ref} | {n} | {hits} | {alone} |")
    lines += [
        "",
        "Why the memory alone fails: without the touch it cannot tell a touch from the hand "
        "merely being there (it explains it, at best, as a reach to that place binding no "
        "object), and a grasp changes nothing it sees. The classifier supplies what was not "
        "sensed — its schema's non-visual start and end conditions, bound to the block under "
        "the hand — and the memory then explains the act with its own generalised schema.",
        "",
    ]
    return "\n".join(lines)


def write_classifier(out: Path, seeds: Sequence[int], *, ci: bool = False,
                     executor: str = "process", jobs: int | None = None) -> dict[str, Any]:
    """Write ``classifier.md``/``.json`` (``classifier_ci.*`` with ``ci``) into ``out``."""
    with tempfile.TemporaryDirectory(prefix="pschema-exp15-") as tmp:
        dirs = run(list(seeds), Path(tmp), executor, jobs)
        got = {s: acts(d) for s, d in sorted(dirs.items())}
    out.mkdir(parents=True, exist_ok=True)
    fig = _write(got, out, "classifier_ci" if ci else "classifier")
    if not ci and set(range(CI_SEEDS)) <= set(got):  # the CI subset, from the same runs
        _write({s: got[s] for s in range(CI_SEEDS)}, out, "classifier_ci")
    return fig


def _write(got: dict[int, tuple[list[dict[str, Any]], list[str], bool]], out: Path,
           name: str) -> dict[str, Any]:
    by_seed = {s: [o for o in g[0] if o.get("stage") != IMITATION] for s, g in got.items()}
    classes = sorted({c for g in got.values() for c in g[1]})
    imitated = {s: g[2] for s, g in got.items()}
    fig = figures(by_seed, classes)
    (out / f"{name}.json").write_text(json.dumps(fig, indent=2) + "\n")
    (out / f"{name}.md").write_text(markdown(by_seed, fig, imitated))
    return fig


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pschema.report.classifier", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=ROOT / "results")
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--ci", action="store_true", help=f"the CI subset ({CI_SEEDS} seeds)")
    ap.add_argument("--executor", default="process", choices=("serial", "process", "ray"))
    ap.add_argument("--jobs", type=int, default=None)
    a = ap.parse_args(argv)
    seeds = range(CI_SEEDS if a.ci else a.seeds)
    fig = write_classifier(a.out, seeds, ci=a.ci, executor=a.executor, jobs=a.jobs)
    print(json.dumps(fig), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
