"""``pschema dataset``: the schema-tagged frames of logs as PNG files and a CSV labels table
(§6.2.5; the format is documented in docs/OBSERVING.md and opens with plain Python).

``DIR/labels.csv`` has one row per frame, in log order (logs in the order given)::

    file,log,stage,step,camera,phase,act,object,place,felt,schema_id,action_kind,bound_objects,source

``file`` is the PNG's path relative to ``DIR`` (``images/<log#>-<step>-<k>-<phase>.png``);
``schema_id``/``action_kind`` are empty when the memory found no schema for the act;
``bound_objects`` is ``;``-separated; ``felt`` is ``true``/``false``.
"""

from __future__ import annotations

import base64
import csv
from collections.abc import Sequence
from pathlib import Path

from pschema.errors import UsageError
from pschema.log.reader import read_log
from pschema.messages import FrameMsg

TOPIC = "/observe/frame"
COLUMNS = ["file", "log", "stage", "step", "camera", "phase", "act", "object", "place", "felt",
           "schema_id", "action_kind", "bound_objects", "source"]


def write_dataset(logs: Sequence[Path], out: Path, tagged_only: bool = False) -> int:
    """Write the frames of ``logs`` under ``out``; the number of frames written."""
    if not logs:
        raise UsageError("give at least one log (a log.mcap or a run directory)")
    paths = [Path(p) / "log.mcap" if Path(p).is_dir() else Path(p) for p in logs]
    images = out / "images"
    images.mkdir(parents=True, exist_ok=True)
    rows = []
    for i, path in enumerate(paths):
        log = read_log(path, topics=[TOPIC])
        for k, m in enumerate(log.messages(TOPIC, FrameMsg)):
            if tagged_only and m.schema_id is None:
                continue
            name = f"images/{i:03d}-{m.step:05d}-{k:03d}-{m.phase}.png"
            (out / name).write_bytes(base64.b64decode(m.png))
            rows.append({
                "file": name, "log": str(path), "stage": m.stage, "step": m.step,
                "camera": m.camera, "phase": m.phase, "act": m.act, "object": m.object,
                "place": m.place or "", "felt": "true" if m.felt else "false",
                "schema_id": "" if m.schema_id is None else m.schema_id,
                "action_kind": m.action_kind or "", "bound_objects": ";".join(m.bound_objects),
                "source": m.source,
            })
    with open(out / "labels.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    return len(rows)
