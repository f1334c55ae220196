"""Regenerate the golden log and its expected dump after a deliberate format change.

    .venv/bin/python -m tests.golden.regenerate

Writes ``tests/golden/small.mcap`` (the synthetic run of tests/log/synth.py: 6 steps with a
generalisation, camera frames and scene) and ``tests/golden/small.json`` (its
``pschema replay --format json`` dump). Review the diff of small.json before committing.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from pschema.log.reader import read_log
from pschema.log.timeline import dump, dumps
from tests.log.synth import record

HERE = Path(__file__).resolve().parent
GOLDEN_LOG = HERE / "small.mcap"
GOLDEN_DUMP = HERE / "small.json"
STEPS = 6


def write_golden(log: Path) -> Path:
    """Record the golden run's events to ``log``."""
    return record(log, STEPS, images=True)


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        log = write_golden(Path(tmp) / "small.mcap")
        GOLDEN_LOG.write_bytes(log.read_bytes())
    GOLDEN_DUMP.write_text(dumps(dump(read_log(GOLDEN_LOG))) + "\n")
    print(f"wrote {GOLDEN_LOG} and {GOLDEN_DUMP}")


if __name__ == "__main__":
    main()
