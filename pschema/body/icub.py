"""The iCub's code hooks (thesis §4.2; the robot itself is data: ``scenes/icub/robot.yaml``
over :class:`pschema.body.gaze.GazeEmbodiment`).

Its gaze coordinates are learnt by the sensorimotor controller of :mod:`pschema.body.smc`
(``perception.gaze.learner: pschema.body.smc:learn``); the one piece of it the body needs while
acting is the arm's inverse kinematics by correction on error, for the raised reach that carries
a block (``actions.reach.ik``, §4.2.3).
"""

from __future__ import annotations

import contextlib
import weakref
from typing import Any

import numpy as np

from pschema.body.scene import BLOCK_HALF
from pschema.body.smc import Learner

#: the learner each body's reaches solve their IK with, and the model and names it was made
#: for (issue 28: one per body, not one per reach — a learner makes its own MjData)
_LEARNERS: weakref.WeakKeyDictionary[Any, tuple[Any, Any, Learner]] = weakref.WeakKeyDictionary()


def _learner(body: Any) -> Learner:
    """A :class:`Learner` for ``body``'s IK, kept per body: :meth:`Learner.ik` reads only the
    arm's joints, their ranges and the hand, and sets the arm's joints before every forward
    kinematics it asks (``hand_at``), leaving the rest of its MjData as made (the model's
    ``qpos0``), so a kept learner answers as a new one would."""
    names = getattr(body, "gaze_names", None)
    try:
        got = _LEARNERS.get(body)
    except TypeError:  # a body that cannot be weakly referenced or hashed: a learner per call
        got = None
    if got is not None and got[0] is body.model and got[1] is names:
        return got[2]
    ln = Learner(body.model, body.params, 0, body.hover, BLOCK_HALF, names=names)
    with contextlib.suppress(TypeError):
        _LEARNERS[body] = (body.model, names, ln)
    return ln


def ik(body: Any, q0: np.ndarray, target: np.ndarray) -> np.ndarray:
    """The arm configuration placing the hand at ``target``, from ``q0`` (the SMC's
    Gauss-Newton correction on error, :meth:`pschema.body.smc.Learner.ik`)."""
    q, _ = _learner(body).ik(q0, target)
    return q
