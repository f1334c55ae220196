"""A real SIGINT to a recording process still leaves a finished, readable log."""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap
from pathlib import Path

from pschema.log.reader import read_log
from tests.spawn import sigint_default

ROOT = Path(__file__).resolve().parents[2]

CHILD = textwrap.dedent(
    """
    import sys, time
    from pathlib import Path
    from pschema.log.writer import Recorder
    from tests.log.synth import METADATA, events

    with Recorder(Path(sys.argv[1]), metadata=METADATA) as rec:
        for i in range(10**6):
            for topic, msg, t in events(2):
                rec.write(topic, msg, t + 10 * i)
            if i == 5:
                print("recording", flush=True)
            time.sleep(0.001)
    """
)


def test_sigint_mid_recording_finishes_and_renames_the_log(tmp_path: Path) -> None:
    log = tmp_path / "log.mcap"
    proc = subprocess.Popen(
        [sys.executable, "-c", CHILD, str(log)],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=sigint_default,
    )
    try:
        assert proc.stdout is not None
        assert proc.stdout.readline().strip() == "recording"
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode != 0  # the KeyboardInterrupt still ends the process
    assert log.exists() and not (tmp_path / "log.mcap.partial").exists()
    data = read_log(log)
    assert not data.truncated
    assert data.status is not None and data.status["status"] == "interrupted"
    assert int(data.status["messages"]) == len(data.entries) > 0
