"""The platform-agnostic embodiment interface the runner and caregiver use (docs/ARCHITECTURE.md §5)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol, Union, runtime_checkable

from pschema.agent.observation import Action, Ontology, WorldState

Label = Union[int, tuple[float, float]]


@dataclass(frozen=True)
class Location:
    """A placement spot on the table.

    Attributes:
        name: stable name, e.g. ``"near-17"`` or ``"far-3"``.
        xyz: world coordinates of the object's centre when placed there.
        label: what perception reports there: an Adept field id or an iCub gaze ``(x, y)``.
        reachable: whether the robot can touch an object placed there.
    """

    name: str
    xyz: tuple[float, float, float]
    label: Label
    reachable: bool


@runtime_checkable
class Embodiment(Protocol):
    """A robot in a scene: primitive actions, perception and the caregiver's world API."""

    name: str
    ontology: Ontology

    @property
    def sim_time(self) -> float: ...

    def actions(self) -> list[Action]: ...

    def execute(self, action: Action, during: Callable[[float], None] | None = None) -> None: ...

    def perceive(self) -> WorldState: ...

    def object_names(self) -> list[str]: ...

    def present_objects(self) -> list[str]: ...

    def place(self, name: str, location: Location) -> None: ...

    def place_problem(self, name: str, location: Location) -> str | None: ...

    def felt_at(self, name: str, location: Location) -> bool: ...

    def remove(self, name: str) -> None: ...

    def locations(self, region: str) -> list[Location]: ...

    def location_of(self, name: str) -> Location | None: ...

    def pointed_at(self) -> str | None: ...

    def held(self) -> str | None: ...

    def other_agent_touch(self, name: str) -> None: ...

    def reset(self, seed: int) -> None: ...
