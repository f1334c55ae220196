"""Partial views of the large messages: decode only the fields replay needs.

``/agent/excitation`` carries every candidate with its contribution breakdown (kilobytes per
step); validating it in full dominates replay time, so the timeline and plots read these views
(``extra="ignore"``) instead of :class:`pschema.messages.ExcitationMsg`.
"""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field


class _View(BaseModel):
    model_config = ConfigDict(extra="ignore")


class StepView(_View):
    """Any pschema message's step and stage."""

    step: int
    stage: str = ""


class SelectedView(_View):
    schema_id: int
    excitation: float
    contributions: dict[str, float] | None = None


class ExcitationView(_View):
    """``/agent/excitation`` without its candidate list (timeline, word plot)."""

    step: int
    stage: str = ""
    selected: SelectedView | None = None
    words: list[str] = Field(default_factory=list)


class CandidateExcitationView(_View):
    excitation: float


class ExcitationPeakView(ExcitationView):
    """``/agent/excitation`` with only each candidate's excitation (Fig. 5.30)."""

    candidates: list[CandidateExcitationView] = Field(default_factory=list)
