"""A failed thesis check names why: a bare ``assert`` is reported as the check's line."""

from __future__ import annotations

from pschema.agent.memory import SchemaMemory
from pschema.report import checks


class FakeRun:
    """Just enough of a run for check_exp01_touch_adept: an empty memory, a touch stage row."""

    memory = SchemaMemory()

    def stage_rows(self) -> dict:
        return {"learning to touch": {"schemas": 113, "generalised": 1}}


def test_a_bare_assert_is_reported_as_its_line() -> None:
    why = checks.outcome(checks.check_exp01_touch_adept, FakeRun())  # type: ignore[arg-type]
    assert why is not None
    assert why.startswith("checks.py:")
    assert why.endswith("assert len(touching_schemas(run.memory)) == 1")


def test_an_assert_with_a_message_keeps_it() -> None:
    def check(run: object) -> None:
        raise AssertionError("no after-state for step 3")

    assert checks.outcome(check, FakeRun()) == "no after-state for step 3"  # type: ignore[arg-type]
