"""pschema: a developmental-robotics experiment runner re-implementing PSchema (Sheldon)."""

__version__ = "0.1.0"

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from pschema.analysis import Run, Sweep, open_run, open_sweep

__all__ = ["Run", "Sweep", "__version__", "open_run", "open_sweep"]


def __getattr__(name: str) -> Any:
    """``pschema.open_run`` / ``open_sweep`` (docs/ANALYSIS.md), imported on first use so that
    ``import pschema`` (and the CLI's ``--help``) stays light."""
    if name in ("Run", "Sweep", "open_run", "open_sweep"):
        from pschema import analysis

        return getattr(analysis, name)
    raise AttributeError(f"module 'pschema' has no attribute {name!r}")
