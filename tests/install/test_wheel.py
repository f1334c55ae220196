"""The installed path (issue: pschema as an installed tool): build the wheel, install it into a
fresh virtual environment, and from an empty folder outside the checkout run ``pschema init``,
``pschema run`` on its result and on a shipped curriculum by name.

Kept fast and offline: the new venv gets the wheel with ``--no-deps`` and sees the project
venv's site-packages (the dependencies) through a ``.pth`` line, which adds that directory
to ``sys.path`` without running its ``.pth`` files, so the checkout's editable install stays
out and ``import pschema`` is the wheel's (asserted).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.installed


def _sh(*cmd: str | Path, cwd: Path, env: dict[str, str], timeout: float = 300
        ) -> subprocess.CompletedProcess[str]:
    p = subprocess.run([str(c) for c in cmd], cwd=cwd, env=env, capture_output=True, text=True,
                       timeout=timeout)
    assert p.returncode == 0, f"{cmd}: exit {p.returncode}\n{p.stdout}\n{p.stderr}"
    return p


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, str]]:
    """``(bin dir of a fresh venv with the wheel installed, its environment)``."""
    tmp = tmp_path_factory.mktemp("installed")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["PYTHONNOUSERSITE"] = "1"
    # the source as an sdist would hold it (symlinks kept: pschema/scenes -> ../scenes)
    src = tmp / "src"
    src.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(ROOT / name, src / name)
    for name in ("pschema", "scenes", "curricula"):
        shutil.copytree(ROOT / name, src / name, symlinks=True,
                        ignore=shutil.ignore_patterns("__pycache__"))
    dist = tmp / "dist"
    _sh(sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", dist, src, cwd=tmp, env=env)
    (wheel,) = dist.glob("pschema-*.whl")
    venv = tmp / "venv"
    _sh(sys.executable, "-m", "venv", "--without-pip", venv, cwd=tmp, env=env)
    py = venv / "bin" / "python"
    site = Path(_sh(py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])",
                    cwd=tmp, env=env).stdout.strip())
    (site / "_pschema_test_deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    _sh(sys.executable, "-m", "pip", "--python", py, "install", "--no-deps", "--no-index", "-q",
        wheel, cwd=tmp, env=env)
    env["PATH"] = f"{venv / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    return venv / "bin", env


def test_the_wheel_ships_the_scenes_and_curricula(tmp_path: Path,
                                                  installed: tuple[Path, dict[str, str]]) -> None:
    bin_, env = installed
    out = _sh(bin_ / "python", "-c", "import pschema; print(pschema.__file__)",
              cwd=tmp_path, env=env).stdout
    assert Path(out.strip()).is_relative_to(bin_.parent), out  # not the checkout
    (wheel,) = (bin_.parents[1] / "dist").glob("*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for rel in ("scenes", "curricula"):
        shipped = {p.relative_to(ROOT / rel).as_posix() for p in (ROOT / rel).rglob("*")
                   if p.is_file()}
        assert {f"pschema/{rel}/{s}" for s in shipped} <= names


def test_init_and_run_from_an_empty_folder(tmp_path: Path,
                                           installed: tuple[Path, dict[str, str]]) -> None:
    bin_, env = installed
    work = tmp_path / "work"
    work.mkdir()
    pschema = bin_ / "pschema"
    _sh(pschema, "init", "mine", "--robot", "icub", cwd=work, env=env)
    _sh(pschema, "run", "mine/curriculum.yaml", "--out", "runs", "--quiet", cwd=work, env=env)
    _sh(pschema, "run", "exp01_touch_adept", "--perception", "state", "--out", "runs", "--quiet",
        cwd=work, env=env)
    summaries = {p.parents[1].name: json.loads(p.read_text())
                 for p in (work / "runs").glob("*/*/summary.json")}
    assert set(summaries) == {"my_icub_touch", "exp01_touch_adept"}
    for s in summaries.values():
        assert s["status"] == "COMPLETED"
        assert s["stages"][-1]["end_reason"] == "condition"  # touching generalised
    listed = _sh(pschema, "list", "curricula", cwd=work, env=env).stdout.split()
    assert "experiments/exp01_touch" in listed
    ok = _sh(pschema, "validate", "pschema:icub_stacking", "--ablate", "no_stages",
             cwd=work, env=env).stdout
    # the four sensorimotor (babble) stages stay; the rest collapse into one
    assert ok.startswith("ok: icub_stacking (5 stages,")
