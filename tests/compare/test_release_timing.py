"""The constraint-release timing study (pschema.report.smc) and its ablation set."""

from __future__ import annotations

from pathlib import Path

import pytest

from pschema.report.smc import RELEASE_VARIANTS, adept_counts, release_after
from pschema.run.api import prepare

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("variant", RELEASE_VARIANTS)
def test_each_release_variant_is_an_ablation_of_the_icub_progression(variant):
    cur = prepare(ROOT / "curricula/icub_stacking.yaml", ablations=[f"release_elbow_{variant}"],
                  perception="state").curriculum
    held = cur.stage("reaching, elbow constrained")
    released = cur.stage("reaching, elbow released")
    elbow_free = "elbow" in {str(getattr(j, "value", j)) for j in held.constraints.joints or ()}
    # the study releases the elbow where the curriculum variant does, on the same budget
    assert release_after(variant) == (0 if elbow_free else held.end.max_steps)
    assert held.end.saturation is None and released.end.saturation is None
    assert held.end.max_steps + released.end.max_steps == 2000


def test_adept_schema_count_is_level_while_vision_is_mapped_then_grows_with_objects():
    counts, mapped, starts = adept_counts(1)
    lift, objects = starts["initial learning"], starts["learning to touch"]
    assert counts[lift] == counts[objects] > 0  # the plateau holds through the vision lift
    assert mapped[lift] == 0 and mapped[objects] == counts[objects]  # every schema mapped
    assert counts[-1] > counts[objects]
