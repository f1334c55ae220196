"""Shared fixtures of the runner tests: our iCub's body and a caregiver over it."""

from __future__ import annotations

import numpy as np
import pytest

from pschema.body.registry import make_embodiment
from pschema.curriculum.models import Stage
from pschema.run.caregiver import Caregiver


@pytest.fixture(scope="module")
def icub():
    body = make_embodiment("icub", {"depth": True}, "state", 0)
    yield body
    body.close()


@pytest.fixture
def care():
    """``care(body, seed=0)``: a caregiver of an empty stage over ``body``, its own generator."""
    def make(body, seed: int = 0) -> Caregiver:
        return Caregiver(body, Stage.model_validate({"name": "s"}), np.random.default_rng(seed), set())
    return make
