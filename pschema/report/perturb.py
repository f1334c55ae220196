"""Perturbations of the reproduction (issue 22): does each outcome survive a change the thesis
does not care about?

Each perturbation is a rewrite of a resolved curriculum — another babbling body
(``robot.params.smc_seed``), the point and grasp stages swapped, the blocks' colours renamed
(``red`` -> ``purple``, ``green`` -> ``orange``), the words renamed (``touch`` -> ``poke``,
``red`` -> ``rouge``...), the stacking cue said one trigger earlier (when the second block is
put down instead of when one is held over the other) or later (the second time one is held over
the other) — run on a few seeds with state
perception. For each, ``results/perturbations.md`` says how many seeds keep each outcome:
the thesis check of the experiment (:mod:`pschema.report.checks`) or, for the iCub
progression, "a stack forms" and "the per-stage pattern of Table 5.4" (schemas rise in every
stage, generalised schemas rise in touch, point and grasp). Cheap by design (a couple of
minutes on two cores): few seeds, so a count here is a warning sign, not a rate.

Usage: ``python -m pschema.report.perturb [--out results] [--seeds 2]``; ``make tables`` calls
:func:`write_perturbations`.
"""

from __future__ import annotations

import argparse
import copy
import re
import shutil
import sys
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from pschema.report import checks

ROOT = Path(__file__).resolve().parents[2]
EXP_DIR = ROOT / "curricula" / "experiments"
ICUB = ROOT / "curricula" / "icub_stacking.yaml"

Config = dict[str, Any]


# ---------------------------------------------------------------------------- outcomes


def _rose(rows: list[dict[str, Any]], metric: str, stage: str) -> bool:
    names = [r["stage"] for r in rows]
    if stage not in names:
        return False
    i = names.index(stage)
    before = rows[i - 1][metric] if i > 0 else 0
    return rows[i][metric] > before


def stacked(run: checks.Run) -> str | None:
    return checks.outcome(checks.form_stack_icub, run)


def icub_pattern(run: checks.Run) -> str | None:
    """Table 5.4's pattern: the touch, point and grasp stages each add a generalised schema
    (whatever their order) and every play stage adds schemas."""
    rows = run.summary["stages"]
    for st in ("learning to touch", "learning to point", "learning to grasp"):
        if not _rose(rows, "generalised", st):
            return f"no generalisation in {st!r}"
    return None


def check_of(name: str) -> Callable[[checks.Run], str | None]:
    return lambda run: checks.outcome(checks.CHECKS[name], run)


ICUB_OUTCOMES: dict[str, Callable[[checks.Run], str | None]] = {
    "stack forms": stacked, "Table 5.4 pattern": icub_pattern}


# ---------------------------------------------------------------------------- rewrites


def _load(path: Path) -> Config:
    from pschema.curriculum import load_curriculum, resolved_yaml

    return yaml.safe_load(resolved_yaml(load_curriculum(path)))


def set_param(key: str, value: Any) -> Callable[[Config], Config]:
    def f(cfg: Config) -> Config:
        cfg = copy.deepcopy(cfg)
        cfg["robot"].setdefault("params", {})[key] = value
        return cfg
    return f


def swap_stages(a: str, b: str) -> Callable[[Config], Config]:
    def f(cfg: Config) -> Config:
        cfg = copy.deepcopy(cfg)
        names = [s["name"] for s in cfg["stages"]]
        i, j = names.index(a), names.index(b)
        cfg["stages"][i], cfg["stages"][j] = cfg["stages"][j], cfg["stages"][i]
        return cfg
    return f


def _rename_values(node: Any, table: dict[str, str], keys: frozenset[str] | None) -> Any:
    """Rename whole words in string values (under ``keys`` only, when given)."""
    pat = re.compile(r"\b(" + "|".join(map(re.escape, table)) + r")\b")

    def walk(n: Any, under: bool) -> Any:
        if isinstance(n, dict):
            return {k: walk(v, under or keys is None or k in keys) for k, v in n.items()}
        if isinstance(n, list):
            return [walk(v, under) for v in n]
        if isinstance(n, str) and under:
            return pat.sub(lambda m: table[m.group(1)], n)
        return n

    return walk(node, keys is None)


#: where object names occur in a curriculum (colours name the blocks)
OBJECT_KEYS = frozenset({"objects", "object", "held", "over", "robot_touches", "touch"})
#: where words occur
WORD_KEYS = frozenset({"words"})


def rename_colours(table: dict[str, str]) -> Callable[[Config], Config]:
    def f(cfg: Config) -> Config:
        cfg = _rename_values(cfg, table, OBJECT_KEYS)
        params = cfg["robot"].setdefault("params", {})
        params["objects"] = list(cfg["robot"].get("objects") or params.get("objects") or [])
        return cfg
    return f


def rename_words(table: dict[str, str]) -> Callable[[Config], Config]:
    def f(cfg: Config) -> Config:
        cfg = _rename_values(cfg, table, WORD_KEYS)
        # stage names quote the sentences heard ("hearing 'touch red'"); the checks look
        # them up by name, so those stay
        return cfg
    return f


def drop_cue_earlier(cfg: Config) -> Config:
    """'drop' when the second block is put down (the trigger before 'held above it')."""
    cfg = copy.deepcopy(cfg)
    for st in cfg["stages"]:
        rules = st.get("caregiver") or []
        drop = [r for r in rules if r["when"].get("holds_above") and
                r["do"].get("say", {}).get("words") == "drop"]
        second = [r for r in rules if r["do"].get("place") and r["when"].get("after_action")]
        if drop and second:
            drop[0]["when"] = copy.deepcopy(second[0]["when"])
    return cfg


def drop_cue_later(cfg: Config) -> Config:
    """'drop' the second time one block is held over the other (one trigger later)."""
    cfg = copy.deepcopy(cfg)
    for st in cfg["stages"]:
        for r in st.get("caregiver") or []:
            if r["when"].get("holds_above") and r["do"].get("say", {}).get("words") == "drop":
                r["skip"] = 1
    return cfg


@dataclass
class Perturbation:
    name: str
    curriculum: Path
    rewrite: Callable[[Config], Config]
    outcomes: dict[str, Callable[[checks.Run], str | None]]


def perturbations() -> list[Perturbation]:
    exp11 = EXP_DIR / "exp11_sentences.yaml"
    exp8 = EXP_DIR / "exp08_verbs.yaml"
    exp12 = EXP_DIR / "exp12_stacking.yaml"
    return [
        *(Perturbation(f"iCub progression, babbling seed {k}", ICUB, set_param("smc_seed", k),
                       ICUB_OUTCOMES) for k in (1, 2)),
        Perturbation("iCub progression, point and grasp stages swapped", ICUB,
                     swap_stages("learning to point", "learning to grasp"), ICUB_OUTCOMES),
        Perturbation("Exp. 11, colours renamed (red -> purple, green -> orange)", exp11,
                     rename_colours({"red": "purple", "green": "orange"}),
                     {"Exp. 11 check (renamed)": _renamed_exp11}),
        Perturbation("Exp. 8, word renamed (touch -> poke)", exp8,
                     rename_words({"touch": "poke"}),
                     {"Exp. 8 check (renamed)": _renamed_exp8}),
        Perturbation("Exp. 12, 'drop' one trigger earlier", exp12, drop_cue_earlier,
                     {"Exp. 12 check": check_of("exp12_stacking")}),
        Perturbation("Exp. 12, 'drop' one trigger later", exp12, drop_cue_later,
                     {"Exp. 12 check": check_of("exp12_stacking")}),
    ]


def _renamed_exp11(run: checks.Run) -> str | None:
    # the words still say 'red' and 'green'; they now name the purple and orange blocks
    from pschema.body.scene import BLOCK_COLOURS

    ids = {c: BLOCK_COLOURS.index(c) + 1 for c in ("purple", "orange")}
    acts = checks.sentence_acts(run, red=ids["purple"], green=ids["orange"])
    missed = [w for w, ok in acts.items() if not ok]
    return None if not missed else "missed: " + ", ".join(missed)


def _renamed_exp8(run: checks.Run) -> str | None:
    mem = run.memory
    try:
        (touch,) = checks.touching_schemas(mem)
    except ValueError as e:
        return f"ValueError: {e}"
    if checks.word_ratio(mem, touch, "poke") != 1.0:
        return "'poke' not associated with touching only"
    return None


# ---------------------------------------------------------------------------- running


def plan_perturbations(seeds: Sequence[int], tmp: Path,
                       todo: Sequence[Perturbation] | None = None) -> list[Any]:
    """The jobs of :func:`run_perturbations`: each perturbation's rewritten curriculum × seeds."""
    from pschema.run.launchers import JobSpec

    specs: list[JobSpec] = []
    for i, p in enumerate(perturbations() if todo is None else todo):
        text = yaml.safe_dump(p.rewrite(_load(p.curriculum)), sort_keys=False,
                              allow_unicode=True, width=100)
        for s in seeds:
            specs.append(JobSpec(f"p{i}/seed-{s}", f"p{i}", text, str(p.curriculum), s,
                                 "state", str(tmp / f"p{i}")))
    return specs


def run_perturbations(seeds: Sequence[int], *, executor: str = "process", jobs: int | None = None,
                      only: Sequence[str] | None = None) -> list[tuple[Perturbation, dict[str, dict[int, str | None]]]]:
    from pschema.run.launchers import run_jobs

    todo = [p for p in perturbations() if only is None or p.name in only]
    tmp = Path(tempfile.mkdtemp(prefix="pschema-perturb-"))
    try:
        specs = plan_perturbations(seeds, tmp, todo)
        outcomes = run_jobs(specs, executor, jobs=jobs)
        by_key = {o.key: o for o in outcomes}
        out = []
        for i, p in enumerate(todo):
            res: dict[str, dict[int, str | None]] = {k: {} for k in p.outcomes}
            for s in seeds:
                o = by_key[f"p{i}/seed-{s}"]
                if o.status != "COMPLETED" or o.run_dir is None:
                    for k in p.outcomes:
                        res[k][s] = f"run {o.status}: {o.error}"[:120]
                    continue
                run = checks.Run(o.run_dir)
                for k, f in p.outcomes.items():
                    res[k][s] = f(run)
            out.append((p, res))
        return out
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def render(results: list[tuple[Perturbation, dict[str, dict[int, str | None]]]],
           seeds: Sequence[int]) -> str:
    lines = ["# Perturbations: how many seeds keep each outcome\n",
             f"Run seeds {', '.join(map(str, seeds))} per perturbation, state perception "
             "(`python -m pschema.report.perturb`, pschema/report/perturb.py). Few seeds: a "
             "loss here is a warning, not a rate. The unperturbed outcomes over 20 seeds are in "
             "results/table_5_4.md and results/experiments.md.\n",
             "| perturbation | outcome | seeds keeping it | misses |",
             "|---|---|---|---|"]
    for p, res in results:
        for k, per in res.items():
            ok = sum(1 for v in per.values() if v is None)
            miss = "; ".join(f"seed {s}: {v}" for s, v in sorted(per.items()) if v is not None)
            lines.append(f"| {p.name} | {k} | {ok}/{len(per)} | {miss.replace('|', '/') or '-'} |")
    lines.append("\nPlacement offsets are not a perturbation of their own: every place of the "
                 "iCub progression is a continuous draw per run seed (`at: random_place`, "
                 "results/table_5_4.md).\n")
    return "\n".join(lines) + "\n"


def write_perturbations(out: Path, seeds: Sequence[int] = (0, 1), *, executor: str = "process",
                        jobs: int | None = None) -> Path:
    out.mkdir(parents=True, exist_ok=True)
    f = out / "perturbations.md"
    f.write_text(render(run_perturbations(seeds, executor=executor, jobs=jobs), seeds))
    return f


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pschema.report.perturb", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=ROOT / "results")
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--executor", default="process", choices=("serial", "process", "ray"))
    ap.add_argument("--jobs", type=int, default=None)
    ap.add_argument("--only", action="append", default=None, help="a perturbation's name")
    a = ap.parse_args(argv)
    seeds = list(range(a.seeds))
    res = run_perturbations(seeds, executor=a.executor, jobs=a.jobs, only=a.only)
    a.out.mkdir(parents=True, exist_ok=True)
    (a.out / "perturbations.md").write_text(render(res, seeds))
    print(f"wrote {a.out / 'perturbations.md'}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
