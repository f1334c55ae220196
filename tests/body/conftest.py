"""Shared fixtures: build each real MuJoCo scene once per module."""

from __future__ import annotations

import pytest

from pschema.body.registry import make_embodiment


@pytest.fixture(scope="module")
def adept_state():
    return make_embodiment("adept", {}, "state", 0)


@pytest.fixture(scope="module")
def adept_rendered():
    return make_embodiment("adept", {}, "rendered", 0)
