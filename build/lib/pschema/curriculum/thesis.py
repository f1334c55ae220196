"""The thesis's quantitative results (chapter 5), shipped as package data."""

from __future__ import annotations

from functools import cache
from importlib import resources
from typing import Any

import yaml

__all__ = ["THESIS_TABLES", "load_thesis_results", "thesis_row"]

#: The tables a curriculum's ``thesis.table`` may name.
THESIS_TABLES: tuple[str, ...] = ("table_5_1", "table_5_2", "table_5_3", "table_5_4")


@cache
def _load() -> dict[str, Any]:
    text = resources.files("pschema").joinpath("data/thesis_results.yaml").read_text("utf-8")
    data = yaml.safe_load(text)
    assert isinstance(data, dict)
    return data


def load_thesis_results() -> dict[str, Any]:
    """Tables 5.1-5.4 and the qualitative results, as transcribed from the thesis.

    Returns a fresh copy each call: ``{"table_5_4": {"caption": ..., "rows": [...]}, ...}``.
    """
    import copy

    return copy.deepcopy(_load())


def thesis_row(table: str, stage: str) -> dict[str, Any] | None:
    """The row of ``table`` whose ``stage`` is ``stage`` (Tables 5.3/5.4), or ``None``."""
    for row in _load().get(table, {}).get("rows", []):
        if row.get("stage") == stage:
            return dict(row)
    return None
