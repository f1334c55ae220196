"""The iCub's code hooks (thesis §4.2; the robot itself is data: ``scenes/icub/robot.yaml``
over :class:`pschema.body.gaze.GazeEmbodiment`).

Its gaze coordinates are learnt by the sensorimotor controller of :mod:`pschema.body.smc`
(``perception.gaze.learner: pschema.body.smc:learn``); the one piece of it the body needs while
acting is the arm's inverse kinematics by correction on error, for the raised reach that carries
a block (``actions.reach.ik``, §4.2.3).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pschema.body.scene import BLOCK_HALF
from pschema.body.smc import Learner


def ik(body: Any, q0: np.ndarray, target: np.ndarray) -> np.ndarray:
    """The arm configuration placing the hand at ``target``, from ``q0`` (the SMC's
    Gauss-Newton correction on error, :meth:`pschema.body.smc.Learner.ik`)."""
    q, _ = Learner(body.model, body.params, 0, body.hover, BLOCK_HALF,
                   names=getattr(body, "gaze_names", None)).ik(q0, target)
    return q
