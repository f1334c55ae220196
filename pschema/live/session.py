"""Running a job live: the Foxglove view, pacing and a person at the prompt (docs/LIVE.md)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from pschema.curriculum.models import Curriculum
from pschema.run.api import Job, RunResult, execute


def stopped_result(run_dir: Path) -> RunResult | None:
    """The result of a run that stopped early (Ctrl-C, a person's ``quit``), from what its
    run directory recorded (``summary.json``, ``manifest.json``); None if it has no summary."""
    import json

    try:
        summary = json.loads((run_dir / "summary.json").read_text())
        manifest = json.loads((run_dir / "manifest.json").read_text())
    except (OSError, ValueError):
        return None
    return RunResult(run_dir, str(summary.get("status", manifest.get("status", "INTERRUPTED"))),
                     list(summary.get("stages", [])), float(manifest.get("seconds") or 0.0))


def make_interactive(cur: Curriculum) -> Curriculum:
    """``--caregiver interactive``: every stage gets a person besides its scripted rules."""
    stages = [s.model_copy(update={"interactive": True}) for s in cur.stages]
    return cur.model_copy(update={"stages": stages})


def image_channels(job: Job) -> list[tuple[str, str, bytes]]:
    """(topic, schema name, schema) of the channels ``--record-images`` writes: one
    ``/camera/<name>`` per perception camera of the robot spec (the stereo one too) and
    ``/scene``, known before the first frame so a client hears of them all at once."""
    from pschema.body.spec import spec_of
    from pschema.log.topics import (
        CAMERA_PREFIX,
        COMPRESSED_IMAGE_SCHEMA,
        IMAGE_SCHEMA_NAME,
        SCENE_SCHEMA_NAME,
        SCENE_TOPIC,
        SCENE_UPDATE_SCHEMA,
        foxglove_schema_bytes,
    )

    perc = spec_of(job.curriculum.robot.scene).perception
    cams = [] if perc is None else [perc.camera] + (
        [perc.stereo.camera] if perc.stereo is not None else [])
    image = foxglove_schema_bytes(COMPRESSED_IMAGE_SCHEMA)
    out = [(CAMERA_PREFIX + c, IMAGE_SCHEMA_NAME, image) for c in cams]
    return [*out, (SCENE_TOPIC, SCENE_SCHEMA_NAME, foxglove_schema_bytes(SCENE_UPDATE_SCHEMA))]


def run_live(
    job: Job,
    out: Path,
    *,
    live: bool = False,
    host: str = "127.0.0.1",
    port: int = 8765,
    realtime: float | None = None,
    wait: bool = False,
    interactive: bool = False,
    quiet: bool = False,
    person: Any = None,
) -> RunResult:
    """Run ``job`` with the live view (``live``), pacing (``realtime``) and a person at this
    terminal on its interactive stages; every tap sees exactly what the log records."""
    from rich.console import Console

    from pschema.live.console import RunView, TerminalPerson
    from pschema.live.server import LiveServer, Pacer

    err = Console(stderr=True, highlight=False)
    run_dirs: list[Path] = []
    server = LiveServer(host, port) if live else None
    view = RunView()
    if interactive and person is None:
        person = TerminalPerson(view)
    try:
        if server is not None:
            # every pschema channel is advertised before a client can hear of the server: a
            # client subscribing to a channel advertised a moment earlier may be ignored
            from pschema.log.topics import model_schema_bytes, schema_name
            from pschema.messages import TOPICS

            for topic, model in TOPICS.items():
                server.advertise(topic, schema_name(model), model_schema_bytes(model))
            if job.record_images:
                for topic, name, schema in image_channels(job):
                    server.advertise(topic, name, schema)
            from pschema.live.server import LAYOUT

            print(f"live: serving {server.url} (in Foxglove: Open connection, Foxglove "
                  f"WebSocket; layout: Layouts, Import from file, {LAYOUT})", file=sys.stderr,
                  flush=True)

        def attach(recorder: Any) -> None:
            run_dirs.append(Path(recorder.path).parent)
            if server is not None:
                for _cid, (topic, name, schema) in sorted(recorder.channel_info.items()):
                    server.advertise(topic, name, schema)
                recorder.taps.append(server)
            if realtime is not None:
                recorder.taps.append(Pacer(realtime))
            if interactive:
                recorder.taps.append(view)
            if server is not None and wait:
                print("live: waiting for a client to subscribe ...", file=sys.stderr,
                      flush=True)
                server.wait_for_client()

        def progress(stage: str, step: int, budget: int) -> None:
            if not quiet and not interactive and sys.stderr.isatty():
                err.print(f"\r{stage}: step {step}/{budget}", end="")

        try:
            return execute(job, out, person=person, on_record=attach, progress=progress)
        except KeyboardInterrupt as exc:
            result = stopped_result(run_dirs[0]) if run_dirs else None
            if result is not None and getattr(person, "ended_by", None) in ("quit", "eof"):
                return result  # the person ended the run: its table, exit 0
            if result is not None:
                exc.run_result = result  # type: ignore[attr-defined]  # Ctrl-C: the table, 130
            raise
    finally:
        if server is not None:
            server.close()
