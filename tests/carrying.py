"""The carry the stacking tests probe a body with (§5.13: "when the robot holds the first
object over the second we say 'drop'"): blue grasped at its place, red put at its own, the
reach to red's gaze cell made holding blue."""

from __future__ import annotations

from typing import Any

from pschema.agent.observation import Action


def carry_blue_to_red(body: Any, lb: Any, lr: Any) -> None:
    """From a reset body: blue at ``lb`` grasped, red at ``lr``, a reach to ``lr``'s cell."""
    body.reset(0)
    body.place("blue", lb)
    body.execute(Action.of("reach", x=lb.label[0], y=lb.label[1]))
    body.execute(Action.of("grasp"))
    assert body.held() == "blue"
    body.place("red", lr)
    body.execute(Action.of("reach", x=lr.label[0], y=lr.label[1]))
