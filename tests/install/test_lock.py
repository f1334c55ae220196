"""The committed lock covers pyproject.toml (issue: locked dependencies, README "Locked
dependencies"): every dependency named there is pinned at a version its range admits, and a
dependency added without `make lock` is caught."""

from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("check_lock", ROOT / "scripts" / "check_lock.py")
assert _spec and _spec.loader
check_lock = importlib.util.module_from_spec(_spec)
sys.modules["check_lock"] = check_lock
_spec.loader.exec_module(check_lock)

LOCK = ROOT / "requirements.lock"
PYPROJECT = ROOT / "pyproject.toml"


def test_every_dependency_of_pyproject_is_in_the_lock() -> None:
    assert check_lock.problems(LOCK, PYPROJECT) == []
    pinned = check_lock.pins(LOCK)
    for name in ("mujoco-core", "numpy", "opencv-python-headless", "ray", "foxglove-sdk",
                 "pytest", "setuptools", "pip"):
        assert name in pinned, name
    every_line_hashed = [line for line in LOCK.read_text().splitlines()
                         if check_lock._PIN.match(line) and not line.rstrip().endswith("\\")]
    assert every_line_hashed == []  # each pin is followed by its --hash lines


def test_a_dependency_added_without_relocking_is_reported(tmp_path: Path) -> None:
    text = PYPROJECT.read_text().replace('    "typer>=0.12",\n',
                                         '    "typer>=0.12",\n    "left-pad-never>=1",\n')
    assert "left-pad-never" in text
    (tmp_path / "pyproject.toml").write_text(text)
    found = check_lock.problems(LOCK, tmp_path / "pyproject.toml")
    assert len(found) == 1 and "'left-pad-never>=1'" in found[0] and "make lock" in found[0]


def test_a_range_the_lock_no_longer_satisfies_is_reported(tmp_path: Path) -> None:
    text = PYPROJECT.read_text().replace('"numpy>=1.26"', '"numpy>=99"')
    (tmp_path / "pyproject.toml").write_text(text)
    found = check_lock.problems(LOCK, tmp_path / "pyproject.toml")
    assert len(found) == 1 and "numpy==" in found[0] and "outside" in found[0]


@pytest.mark.skipif(os.environ.get("PSCHEMA_UNLOCKED") == "1",
                    reason="make test-latest runs the newest versions on purpose")
def test_the_environment_running_the_tests_is_the_locked_one() -> None:
    """`make install` installs exactly the lock; a drifted venv is reported by name."""
    assert check_lock.problems(LOCK, PYPROJECT, installed=True) == []
