"""Scene parameters: strict validation of ``robot.params`` over a scene's defaults (unknown keys
suggest). The defaults and their meanings are declared in each scene's ``robot.yaml``
(``params:``, docs/ROBOTS.md)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from pschema.errors import UsageError, suggest


def resolve(scene: str, defaults: Mapping[str, Any], given: Mapping[str, Any] | None) -> dict[str, Any]:
    """Merge ``given`` over ``defaults``; unknown keys raise UsageError naming the closest."""
    out = {k: (list(v) if isinstance(v, list) else dict(v) if isinstance(v, dict) else v) for k, v in defaults.items()}
    for k, v in (given or {}).items():
        if k not in defaults:
            raise UsageError(f"unknown {scene} scene parameter {k!r}{suggest(k, defaults)}")
        d = defaults[k]
        if isinstance(d, bool):
            ok = isinstance(v, bool)
        elif isinstance(d, (int, float)):
            ok = isinstance(v, (int, float)) and not isinstance(v, bool)
        elif isinstance(d, list):
            ok = isinstance(v, (list, tuple))
        elif isinstance(d, dict):
            ok = isinstance(v, Mapping)
        else:
            ok = True
        if not ok:
            raise UsageError(
                f"{scene} scene parameter {k!r} must be {type(d).__name__}, not {v!r}"
            )
        out[k] = list(v) if isinstance(v, tuple) else v
    return out
