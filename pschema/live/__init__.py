"""Watching and teaching a run live (docs/LIVE.md).

* :mod:`pschema.live.server` serves the messages the run's log records over the Foxglove
  WebSocket protocol (``pschema run --live``), fed by the recorder's one fan-out point;
* :mod:`pschema.live.console` is the terminal of a person acting as the caregiver
  (``pschema run --caregiver interactive``);
* :mod:`pschema.live.export` turns a recorded session into a scripted curriculum.
"""
