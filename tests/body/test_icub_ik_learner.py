"""The iCub's reach IK keeps one learner per body (issue 28, sixth round): every answer is the
one a learner made for the call gives, bit for bit, through a sequence of reaches (the kept
learner's MjData carries the last reach's arm joints into the next)."""

from __future__ import annotations

import numpy as np
import pytest

from pschema.body import icub
from pschema.body.registry import make_embodiment
from pschema.body.scene import BLOCK_HALF
from pschema.body.smc import Learner


def _fresh(body, q0, target):
    q, _ = Learner(body.model, body.params, 0, body.hover, BLOCK_HALF,
                   names=getattr(body, "gaze_names", None)).ik(q0, target)
    return q


@pytest.mark.parametrize("robot", ["icub", "icub_official"])
def test_kept_learner_answers_as_a_learner_per_reach(robot):
    body = make_embodiment(robot, {}, "state", 0)
    ln = icub._learner(body)
    assert icub._learner(body) is ln  # kept
    rng = np.random.default_rng(28)
    lo, hi = ln.arm_lo, ln.arm_hi
    for _ in range(60):
        q0 = rng.uniform(lo, hi)
        # targets near the hand of another random pose (reachable) and far ones (IK gives up)
        near = ln.hand_at(rng.uniform(lo, hi)) + rng.normal(scale=0.02, size=3)
        far = ln.shoulder + rng.normal(scale=1.0, size=3)
        for target in (near, far):
            got = icub.ik(body, q0, target)
            assert got.tobytes() == _fresh(body, q0, target).tobytes()
    # a new model for the body (another scene built): a new learner
    other = make_embodiment(robot, {}, "state", 1)
    body.model = other.model
    assert icub._learner(body) is not ln
