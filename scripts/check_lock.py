"""Checks requirements.lock against pyproject.toml (docs: README "Locked dependencies").

* every dependency pyproject.toml names (runtime, every extra, the build system) is pinned in the
  lock, at a version its range admits;
* ``--installed``: the running interpreter has exactly the locked versions installed.

Exit 0 when all hold, 1 with one line per problem otherwise. Run by ``make install`` / ``make
lock`` and by ``tests/install/test_lock.py``.
"""

from __future__ import annotations

import argparse
import re
import sys
import tomllib
from importlib import metadata
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
_PIN = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)(?:\[[^\]]*\])?==([^\s;\\]+)")


def canonical(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def pins(lock: Path) -> dict[str, str]:
    """``{canonical name: version}`` of every ``name==version`` line of the lock."""
    out: dict[str, str] = {}
    for line in lock.read_text().splitlines():
        m = _PIN.match(line)
        if m:
            out[canonical(m.group(1))] = m.group(2)
    return out


def requirements(pyproject: Path) -> list[str]:
    """Every requirement string pyproject.toml names: runtime, all extras, build-system."""
    data = tomllib.loads(pyproject.read_text())
    reqs = list(data["project"].get("dependencies", []))
    for extra in data["project"].get("optional-dependencies", {}).values():
        reqs += extra
    reqs += data.get("build-system", {}).get("requires", [])
    return reqs


def problems(lock: Path, pyproject: Path, installed: bool = False) -> list[str]:
    try:
        from packaging.requirements import Requirement
        from packaging.version import Version
    except ImportError:  # an interpreter without packaging (make lock's): pip's own copy
        from pip._vendor.packaging.requirements import Requirement  # type: ignore[no-redef]
        from pip._vendor.packaging.version import Version  # type: ignore[no-redef]

    pinned = pins(lock)
    out = []
    for text in requirements(pyproject):
        req = Requirement(text)
        if req.marker is not None and not req.marker.evaluate({"python_version": "3.11",
                                                               "python_full_version": "3.11.0"}):
            continue
        name = canonical(req.name)
        if name not in pinned:
            out.append(f"{text!r} (pyproject.toml) is not in {lock.name}: run `make lock`")
        elif not req.specifier.contains(Version(pinned[name]), prereleases=True):
            out.append(f"{lock.name} pins {name}=={pinned[name]}, outside pyproject.toml's "
                       f"{text!r}: run `make lock`")
    if installed:
        for name, version in sorted(pinned.items()):
            try:
                have = metadata.version(name)
            except metadata.PackageNotFoundError:
                out.append(f"{name}=={version} is locked but not installed")
                continue
            if Version(have) != Version(version):
                out.append(f"{name} {have} is installed, {lock.name} pins {version}")
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lock", type=Path, default=ROOT / "requirements.lock")
    ap.add_argument("--pyproject", type=Path, default=ROOT / "pyproject.toml")
    ap.add_argument("--installed", action="store_true",
                    help="also check the installed versions equal the lock's")
    args = ap.parse_args(argv)
    found = problems(args.lock, args.pyproject, args.installed)
    for line in found:
        print(f"lock: {line}", file=sys.stderr)
    if not found:
        print(f"lock: {len(pins(args.lock))} pinned packages agree with pyproject.toml"
              + (" and are installed" if args.installed else ""))
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
