"""One curriculum per thesis experiment (ch. 5), each run end to end with state perception.

Every ``curricula/experiments/exp*.yaml`` except Exp. 3's scenarios (``exp03_*``, tested with
their own curricula) must validate, run to COMPLETED, and show the behaviour the thesis
reports for it (the checks in :mod:`pschema.report.checks`, drawn from the thesis text and
figures) — on several seeds, since the caregiver draws its places: a result that holds only for
seed 0 is an anecdote. ``make tables`` runs them on 20 seeds.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from pschema.report.checks import CHECKS, Run, outcome
from pschema.run.api import execute, prepare

REPO = Path(__file__).resolve().parents[2]
EXP_DIR = REPO / "curricula" / "experiments"
#: the experiment curricula tested here (Exp. 3's scenarios have their own tests)
FILES = sorted(p for p in EXP_DIR.glob("exp*.yaml") if not p.name.startswith("exp03"))
NAMES = [p.stem for p in FILES]
#: curricula that take more than a couple of seconds (Adept: 111 configurations, 22 far fields)
SLOW = {"exp02_point", "exp05_target_states_adept", "exp08_verbs"}
#: seeds per curriculum in the test suite (fast ones); the slow ones run on seed 0 and 1
SEEDS = range(5)


@pytest.fixture(scope="session")
def runs(tmp_path_factory: pytest.TempPathFactory) -> Callable[[str, int], Run]:
    cache: dict[tuple[str, int], Run] = {}

    def get(name: str, seed: int) -> Run:
        if (name, seed) not in cache:
            job = prepare(EXP_DIR / f"{name}.yaml", perception="state", seed=seed)
            res = execute(job, tmp_path_factory.mktemp(f"{name}-{seed}"))
            assert res.status == "COMPLETED"
            cache[name, seed] = Run(res.run_dir)
        return cache[name, seed]

    return get


#: experiments that miss the thesis, each with its cause (also shown in results/experiments.md
#: and docs/REPRODUCTION.md): a strict xfail, so the test fails the day they pass
MISSES = {
    # docs/REPRODUCTION.md: the far places and the arrival share a gaze coordinate
    "exp02_point_icub": "seed 3: both far places and the arrival place share x = -24, so the "
                        "arrival's x is lifted (a coincidence the data cannot tell from a "
                        "relation on the 8-degree gaze grid)",
}


def _params() -> list[Any]:
    out = []
    for n in NAMES:
        marks = [pytest.mark.reproduction] if n in SLOW else []
        if n in MISSES:
            marks.append(pytest.mark.xfail(strict=True, reason=MISSES[n]))
        out.append(pytest.param(n, marks=marks, id=n))
    return out


def test_every_experiment_has_a_check() -> None:
    assert FILES, "no experiment curricula found"
    assert sorted(CHECKS) == NAMES


@pytest.mark.parametrize("name", _params())
def test_experiment_runs_and_shows_the_thesis_behaviour_on_several_seeds(
    name: str, runs: Callable[[str, int], Run]
) -> None:
    seeds = range(2) if name in SLOW else SEEDS
    job = prepare(EXP_DIR / f"{name}.yaml", perception="state")
    misses = {}
    for seed in seeds:
        run = runs(name, seed)
        manifest = json.loads((run.dir / "manifest.json").read_text())
        assert manifest["status"] == "COMPLETED" and manifest["seed"] == seed
        assert [r["stage"] for r in run.summary["stages"]] == [
            s.name for s in job.curriculum.stages]
        why = outcome(CHECKS[name], run)
        if why is not None:
            misses[seed] = why
    assert misses == {}  # no floor: every seed tested shows the behaviour
