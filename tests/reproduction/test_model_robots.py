"""Robots from model packages through the iCub's progression (issue 23; docs/BODY.md "Robots
from model packages"): the official iCub (icub-models URDF, babbling its real arm from
scratch) learns touching, pointing and grasping in the thesis figures' forms and forms a stack;
the Jaco (dm-control) learns touching and stacks, every play stage ended by saturation. A few seeds each, state perception, as the tables are
measured; the 20-seed figures are in docs/BODY.md. Slow (about a minute a seed on two cores)."""

from __future__ import annotations

from pathlib import Path

import pytest

from pschema.report import checks
from pschema.run.api import execute, prepare

ROOT = Path(__file__).resolve().parents[2]
SEEDS = (0, 1, 2, 3, 4)

pytestmark = pytest.mark.reproduction


@pytest.fixture(scope="module")
def official_runs(tmp_path_factory) -> list[checks.Run]:
    out = tmp_path_factory.mktemp("official")
    return [checks.Run(execute(prepare(ROOT / "curricula/icub_official_stacking.yaml", seed=s,
                                       perception="state"), out).run_dir) for s in SEEDS]


@pytest.mark.parametrize("form", ["touching (Fig. 5.3/5.7)", "pointing (Fig. 5.10)",
                                  "grasping (Fig. 5.14)"])
def test_the_official_icub_generalises_touching_pointing_and_grasping(official_runs, form) -> None:
    check = checks.FORMS["icub_stacking"][form]
    misses = {r.summary["seed"]: why for r in official_runs
              if (why := checks.outcome(check, r)) is not None}
    # the bar is 18 of 20 seeds: on these five, at most one miss
    assert len(misses) <= 1, misses


BABBLE_STAGES = ("eye saccades", "head movements", "reaching, elbow constrained", "reaching, elbow released")


def test_the_official_icubs_babble_stages_end_by_saturation(official_runs) -> None:
    # LCAS §2.2: each sensorimotor stage ends when little novel input is found, not at its
    # budget (before arm_babble: around_seen the arm stages ran to it on 6 and 4 of 20 seeds;
    # before the budgets were set by their rule, docs/BODY.md "Babble budgets", seed 2's eye
    # and first arm stages ran to theirs, 3000 and 4500: they saturate at 3344 and 4537)
    budget = {r.summary["seed"]: [s for s in BABBLE_STAGES if r.stage_rows()[s]["end_reason"] != "saturation"]
              for r in official_runs}
    assert not any(budget.values()), budget


def test_the_official_icub_forms_a_stack(official_runs) -> None:
    stacked = [r.summary["seed"] for r in official_runs
               if any(s.action_name == "release" and any(o.type == "stacked" for o in s.predicted())
                      for s in r.memory.schemas)]
    assert stacked, "no seed learnt a stacking schema (release -> stacked, Fig. 5.44)"


def _jaco_runs(tmp_path, curriculum: str) -> list[checks.Run]:
    return [checks.Run(execute(prepare(ROOT / "curricula" / curriculum, seed=s,
                                       perception="state"), tmp_path).run_dir) for s in SEEDS]


def _stage_ends(run: checks.Run) -> dict[str, str]:
    return {r["stage"]: r["end_reason"] for r in run.summary["stages"] if r["stage"] != "initial learning"}


def test_the_jaco_generalises_touching_in_a_touch_stage_that_ends_by_saturation(tmp_path) -> None:
    runs = _jaco_runs(tmp_path, "jaco_touch.yaml")
    missing = [r.summary["seed"] for r in runs if not checks.touching_schemas(r.memory)]
    assert len(missing) <= 1, missing
    # LCAS §2.2: the stage ends when learning in it saturates, not on the schema it is measured
    # by nor at its budget (a safety cap; docs/BODY.md "jaco")
    ends = {r.summary["seed"]: _stage_ends(r) for r in runs}
    assert all(e == {"learning to touch": "saturation"} for e in ends.values()), ends


def test_the_jaco_touches_and_stacks_with_every_stage_ended_by_saturation(tmp_path) -> None:
    runs = _jaco_runs(tmp_path, "jaco_stacking.yaml")
    stacked = [r.summary["seed"] for r in runs
               if any(s.action_name == "release" and any(o.type == "stacked" for o in s.predicted())
                      for s in r.memory.schemas)]
    touching = [r.summary["seed"] for r in runs if checks.touching_schemas(r.memory)]
    # the bars are 18 (touching) and 15 (a stack) of 20 seeds: on these five, at most one miss
    assert len(touching) >= len(SEEDS) - 1, touching
    assert len(stacked) >= len(SEEDS) - 1, stacked
    ends = {r.summary["seed"]: set(_stage_ends(r).values()) for r in runs}
    assert all(e == {"saturation"} for e in ends.values()), ends
