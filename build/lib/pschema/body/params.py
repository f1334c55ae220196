"""Scene parameters: defaults (thesis-mirroring) and strict validation (unknown keys suggest)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from pschema.errors import UsageError, suggest

ADEPT_DEFAULTS: dict[str, Any] = {
    "grid_step_deg": 10.0,  # §5.1.1: each joint moves in 10 degree increments
    "j1_limits_deg": [40.0, 140.0],  # shoulder sweep
    "j2_limits_deg": [0.0, 80.0],  # elbow; 0 = straight = the outer limit of the envelope
    "lift_levels_deg": [10.0, 20.0],  # pointing plane: lift for j2 = -1, -2 grid steps (Fig. 4.4b)
    "workspace_min_y": 0.25,  # the finger stays this far in front of the back-plane (m)
    "field_radius_px": 10.0,  # §4.1.2: circular visual fields of 10 px radius
    "object_fields": False,  # also create a visual field where an object is seen outside all fields
    "field_id_max": 999,  # visual field ids are drawn without replacement from 1..max (§5.3.1)
    "image_size": [320, 240],
    "table_size": [1.8, 1.4],  # width (x) and depth (y) in m, starting at the back-plane
    "objects": ["blue", "red", "green"],
    "start_poses": {},  # object -> [x, y] on the table at reset; others start off the table
    "motion_steps": 10,
}

ICUB_DEFAULTS: dict[str, Any] = {
    "gaze_step_deg": 8.0,  # gaze-field grid (reach fields are centred on it)
    "gaze_az_limits_deg": [-40.0, 24.0],
    "gaze_el_limits_deg": [-72.0, -32.0],
    "depth": False,  # §5.3: stereo-disparity reachability flag on objects
    "forget_after": 1.0,  # §3.2.3: short-term memory of unseen objects (sim seconds)
    "image_size": [160, 120],  # per eye
    "table_size": [1.2, 1.3],
    "objects": ["blue", "red", "green"],
    "start_poses": {},
    "babble_samples": 1500,  # SMC arm babbling samples (appendix A.3)
    "smc_seed": 0,  # seed of the SMC babbling: the reach repertoire is the robot's, not the run's
    "motion_steps": 10,
}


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
