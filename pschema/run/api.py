"""Programmatic entry points: validate a job, run it into a run directory.

Everything that can be wrong with the input (curriculum, ablations, overrides, memory file,
scene) is checked in :func:`prepare`, before any directory is made; :func:`execute` then
creates the run directory and never loses what it recorded (Ctrl-C or an exception still leave
a readable log, the memory and summary so far, and a manifest saying what happened).
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pschema import __version__
from pschema.agent.memory import SchemaMemory
from pschema.agent.persist import load_body, load_memory, load_memory_file, save_memory
from pschema.curriculum import config_hash, load_curriculum, resolved_yaml
from pschema.curriculum.models import Curriculum
from pschema.errors import SIGINT_SEEN, MemoryFileError, PschemaError, UsageError
from pschema.messages import StageMsg, SummaryRow
from pschema.run.checkpoint import Checkpoint
from pschema.run.rundir import Manifest, git_info, make_run_dir, utc_now, versions, write_json


class StepLimit(KeyboardInterrupt):
    """The run reached the ``stop_after_step`` it was given; it is closed as interrupted."""

    def __init__(self, run_dir: Path) -> None:
        super().__init__("step limit")
        self.run_dir = run_dir


class RunFailed(PschemaError):
    """The run stopped on an error; its directory holds what was recorded."""


@dataclass
class Job:
    """A fully resolved, validated run: plain data (picklable for process pools / Ray)."""

    curriculum: Curriculum
    source: str  # path of the curriculum file (for messages)
    seed: int
    perception: str
    from_memory: Path | None = None
    record_images: bool = False
    argv: list[str] = field(default_factory=list)

    @property
    def config_hash(self) -> str:
        return config_hash(self.curriculum)

    @property
    def variant_hash(self) -> str:
        """The hash of the configuration without its seed: equal for the seeds of a variant."""
        return config_hash(self.curriculum.model_copy(update={"seed": 0}))


@dataclass
class RunResult:
    run_dir: Path
    status: str
    rows: list[dict[str, Any]]
    seconds: float
    #: a Ctrl-C came after the last step: the run completed, but the caller should stop
    stop_requested: bool = False


def known_scenes() -> Collection[str]:
    """Scene names, and scene folders given as paths in ``robot.scene`` (docs/ROBOTS.md)."""
    from pschema.body.spec import KnownScenes

    return KnownScenes()


def prepare(
    path: Path,
    *,
    ablations: Sequence[str] = (),
    overrides: Sequence[str] = (),
    seed: int | None = None,
    perception: str | None = None,
    from_memory: Path | None = None,
    record_images: bool = False,
    check_scene: bool = True,
) -> Job:
    """Load and check everything; raise a UsageError (exit 2) before anything runs.

    The curriculum is checked against its scene too (parameters, colours, locations,
    generalisable actions: :mod:`pschema.run.scenecheck`). A ``seed`` given here replaces the
    curriculum's, so ``config.resolved.yaml``, ``--print-config`` and the config hash (and
    with it the run directory's name) all carry the seed that runs; so does a ``perception``
    given here (a state run is not the rendered run's configuration). ``check_scene=False``
    skips the scene checks for a job already validated (a sweep's jobs, by ``plan_sweep``).
    """
    from pschema.run.scenecheck import scene_problems

    if seed is not None and seed < 0:
        raise UsageError(f"--seed must be 0 or more, not {seed}")
    if perception is not None and perception not in ("rendered", "state"):
        raise UsageError(f"--perception must be 'rendered' or 'state', not {perception!r}")
    cur = load_curriculum(
        Path(path), ablations=ablations, overrides=overrides, known_scenes=known_scenes(),
        checks=scene_problems if check_scene else None,
    )
    if seed is not None and seed != cur.seed:
        cur = cur.model_copy(update={"seed": seed})
    if from_memory is not None:
        check_memory_for(Path(from_memory), cur)
    p = perception or str(getattr(cur.robot.perception, "value", cur.robot.perception))
    if p != str(getattr(cur.robot.perception, "value", cur.robot.perception)):
        # the perception that runs is the configuration's: in config.resolved.yaml and the hash
        cur = cur.model_copy(update={"robot": cur.robot.model_copy(
            update={"perception": type(cur.robot.perception)(p)})})  # type: ignore[call-arg]
    return Job(cur, str(path), cur.seed, p, from_memory, record_images)


def check_memory_for(path: Path, cur: Curriculum) -> None:
    """A memory learnt by another robot (another ontology) cannot go on learning here."""
    from pschema.run.scenecheck import scene_of_ontology, scene_ontology

    memory, robot = load_memory_file(path)
    scene = cur.robot.scene
    if robot is not None and robot != scene:
        raise MemoryFileError(
            f"{path}: a memory of the {robot} robot cannot be used with {cur.id!r}, whose "
            f"robot is {scene}"
        )
    mine = scene_ontology(scene, dict(cur.robot.params))
    theirs = memory.ontology.to_json()
    if mine is not None and theirs != mine:
        other = scene_of_ontology(theirs) or "another"
        raise MemoryFileError(
            f"{path}: a memory of the {other} robot's ontology cannot be used with "
            f"{cur.id!r}, whose robot is {scene}"
        )


def prepare_yaml(config_yaml: str, **kw: Any) -> Job:
    """Like :func:`prepare` for a resolved curriculum given as text (``replay --verify``)."""
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "config.resolved.yaml"
        p.write_text(config_yaml)
        return prepare(p, **kw)


def execute(
    job: Job,
    out_root: Path = Path("runs"),
    *,
    progress: Callable[[str, int, int], None] | None = None,
    stop_after_step: int | None = None,
    person: Any = None,
    on_record: Callable[[Any], None] | None = None,
    resume: Resume | None = None,
) -> RunResult:
    """Run ``job`` into a new run directory under ``out_root``.

    ``resume``: continue a crashed or interrupted run in its own directory instead
    (:func:`prepare_resume`): from its last checkpoint (:mod:`pschema.run.checkpoint`: the
    log's messages up to it are copied, the runner is loaded) or, without a usable one, from
    its start with the same seed; every message written after that is checked against the
    recorded ones until they end, and the run goes on.

    ``person``: who acts on the curriculum's interactive stages (a terminal, or a
    :class:`~pschema.run.caregiver.RecordedSession`); ``on_record(recorder)`` is called once the
    log is open, before the first step (the live view attaches its tap there, docs/LIVE.md).

    ``stop_after_step``: stop (as an interrupt would, :class:`StepLimit`) once that many steps
    are done — ``replay --verify`` of a run that was interrupted re-runs only as far."""
    from pschema.body.registry import make_embodiment
    from pschema.log.writer import Recorder
    from pschema.run.checkpoint import Checkpointer, policy_from_env
    from pschema.run.loop import Runner, memory_config

    cur = job.curriculum
    if person is None and any(getattr(s, "interactive", False) for s in cur.stages):
        raise UsageError(f"{job.source}: a stage has an interactive caregiver (a person at the "
                         "terminal): run it with 'pschema run', not in a sweep")
    memory: SchemaMemory | None = None
    ckpt = resume.checkpoint if resume is not None else None
    if ckpt is not None:
        body = ckpt.runner.body  # the checkpointed body (its renderer rebuilt when loaded)
    else:
        body = make_embodiment(cur.robot.scene, dict(cur.robot.params), job.perception,
                               job.seed)
    if job.perception == "rendered":
        probe = getattr(body, "camera_images", None)
        if callable(probe) and ckpt is None:
            probe()  # no headless GL: RenderingUnavailableError now, before any run directory
    if ckpt is not None:
        memory = ckpt.runner.memory
    elif job.from_memory is not None:
        memory = load_memory(job.from_memory)
        developed = load_body(job.from_memory)  # learnt maps: no babbling again
        if developed is not None and callable(getattr(body, "develop_from_json", None)):
            body.develop_from_json(developed)  # type: ignore[attr-defined]
    else:
        memory = SchemaMemory(body.ontology, memory_config(cur))
    interrupt = _Interrupt()
    try:
        run_dir = resume.run_dir if resume is not None else make_run_dir(
            Path(out_root), cur.id, job.config_hash)
    except BaseException:
        interrupt.restore()
        raise
    resolved = resolved_yaml(cur)
    if resume is None:
        (run_dir / "config.resolved.yaml").write_text(resolved)
    manifest = Manifest(
        run_dir, curriculum=cur.id, source=job.source, seed=job.seed, perception=job.perception,
        config_hash=job.config_hash, variant_hash=job.variant_hash,
        from_memory=str(job.from_memory) if job.from_memory else None,
        record_images=job.record_images,
        **(resume.manifest_fields() if resume is not None else {}),
    )
    git = git_info()
    meta = {
        "seed": str(job.seed),
        "curriculum": cur.id,
        "config_hash": job.config_hash,
        "variant_hash": job.variant_hash,
        "perception": job.perception,
        "record_images": str(job.record_images).lower(),
        "from_memory": str(Path(job.from_memory).resolve()) if job.from_memory else "",
        "git_commit": str(git.get("commit")),
        "pschema": __version__,
        "versions": ",".join(f"{k}={v}" for k, v in sorted(versions().items())),
    }
    if resume is not None:
        meta["git_commit"] = resume.metadata.get("git_commit", meta["git_commit"])
        meta["versions"] = resume.metadata.get("versions", meta["versions"])
    recorder = Recorder(run_dir / "log.mcap", metadata=meta,
                        attachments={"config.resolved.yaml": resolved.encode()})
    if resume is not None:
        recorder.taps.append(resume.check)
    stop = interrupt.requested

    def tick(stage: str, step: int, budget: int) -> None:
        # called by the runner when a step is complete: the place to stop on Ctrl-C, and to
        # bound what a crash loses (the step's chunk to the OS, the manifest's heartbeat)
        recorder.end_step()
        manifest.heartbeat(steps=runner.state.step)
        if stop():
            raise KeyboardInterrupt
        if stop_after_step is not None and runner.state.step >= stop_after_step:
            raise StepLimit(run_dir)
        if progress is not None:
            progress(stage, step, budget)

    runner = Runner(cur, body, seed=job.seed, memory=memory, sink=recorder, progress=tick,
                    record_images=job.record_images, person=person)
    beside = Path(job.from_memory).parent / "classifier.json" if job.from_memory else None
    if beside is not None and beside.is_file():  # the act classifier saved with the memory
        from pschema.vision.classifier import load as load_classifier

        runner.classifier = load_classifier(beside)  # type: ignore[attr-defined]
    t0 = time.perf_counter()
    status, failure = "COMPLETED", None
    log_status = "complete"
    if ckpt is not None:  # the checkpointed runner goes on, with this process's sink and hooks
        runner = ckpt.runner
        runner.sink, runner.progress, runner.person = recorder, tick, person
    checkpointer: Checkpointer | None = None
    every_steps, every_seconds = policy_from_env()
    if person is None and (every_steps or every_seconds is not None):
        # a person's acts are not re-done on resume: runs with one are not checkpointed
        checkpointer = Checkpointer(run_dir, recorder, job.config_hash, every_steps=every_steps,
                                    every_seconds=every_seconds)
        checkpointer.runner = runner
        runner.checkpoint = checkpointer
    try:
        if on_record is not None:
            on_record(recorder)
        if stop():
            raise KeyboardInterrupt
        if ckpt is not None:
            assert resume is not None
            resume.copy_to(recorder, ckpt.messages)
            runner.run(resumed=(ckpt.stage_index, ckpt.loop))
        else:
            runner.run()
    except KeyboardInterrupt:
        status, failure, log_status = "INTERRUPTED", interrupt.reason(), "interrupted"
        raise
    except BaseException as exc:
        if _is_interrupt(exc):  # Ctrl-C inside a C call (OpenGL) arrives wrapped by ctypes
            status, failure, log_status = "INTERRUPTED", interrupt.reason(), "interrupted"
            raise KeyboardInterrupt from exc
        status, log_status = "FAILED", "failed"
        failure = f"{type(exc).__name__}: {exc}"
        raise RunFailed(f"run failed: {failure} (see {run_dir}/manifest.json)") from exc
    finally:
        interrupt.finishing = True  # a Ctrl-C now waits: the bookkeeping below must be whole
        seconds = time.perf_counter() - t0
        st = runner.state
        if status != "COMPLETED" and st.stage and (not st.rows or st.rows[-1].stage != st.stage):
            # the stage under way: its row so far, in the summary and (as its end) in the log
            row = SummaryRow(
                stage=st.stage, schemas=runner.memory.counts()["schemas"],
                generalised=runner.memory.counts()["generalised"], actions=st.actions,
                placements=st.placements, steps=getattr(runner, "_stage_step", 0),
                end_reason=status.lower(), thesis=runner.thesis_rows.get(st.stage),
            )
            st.rows.append(row)
            index = next(i for i, sg in enumerate(cur.stages) if sg.name == st.stage)
            with contextlib.suppress(Exception):  # the log must still be closed below
                recorder.write("/curriculum/stage", StageMsg(
                    step=st.step, stage=st.stage, event="end", index=index, summary=row,
                ), body.sim_time)
        rows = [r.model_dump() for r in st.rows]
        try:
            save_memory(runner.memory, run_dir / "memory.json", robot=cur.robot.scene,
                        body=runner.developed_body())
            if getattr(runner, "classifier", None) is not None:  # beside the memory (§6.2.5)
                from pschema.vision.classifier import save as save_classifier

                save_classifier(runner.classifier, run_dir / "classifier.json")  # type: ignore[attr-defined]
            write_json(run_dir / "summary.json", {
                "curriculum": cur.id, "seed": job.seed, "status": status, "stages": rows,
                "actions": st.actions, "steps": st.step,
                "observations": getattr(runner, "observations", []),
                "memory_counts": runner.memory.counts(),
            })
        finally:
            try:
                recorder.close(log_status)  # type: ignore[arg-type]
                extra: dict[str, Any] = {}
                if checkpointer is not None:
                    extra["checkpoints"] = checkpointer.stats()
                    if status == "COMPLETED":
                        checkpointer.remove()
                manifest.finish(status, failure, seconds=round(seconds, 3),
                                actions=st.actions, steps=st.step, **extra)
            finally:
                close = getattr(body, "close", None)
                if callable(close):
                    close()
                interrupt.restore()
                if resume is not None:
                    resume.finished(status)
    return RunResult(run_dir, status, rows, seconds, stop_requested=interrupt.requested())


#: where a resumed run's recorded log is kept until the resumed run has passed it
RESUME_BASE = "log.resume-base.mcap"


class ResumeDiverged(PschemaError):
    """The re-executed run wrote a message other than the one recorded (exit 1)."""


@dataclass
class Resume:
    """What :func:`execute` needs to continue a run: its directory, the recorded messages
    (in write order) the re-execution must reproduce, and the manifest it had."""

    run_dir: Path
    expected: list[tuple[str, int, bytes]]
    metadata: dict[str, str]
    previous: dict[str, Any]
    checked: int = 0
    #: the last checkpoint, when usable (else the run is re-executed from its start)
    checkpoint: Checkpoint | None = None
    #: why a checkpoint there is was not used
    unusable: str | None = None

    def copy_to(self, recorder: Any, n: int) -> None:
        """Begin the new log with the first ``n`` recorded messages (those before the
        checkpoint); the check tap counts them as reproduced."""
        for topic, log_time, data in self.expected[:n]:
            recorder.write_recorded(topic, log_time, data)

    def check(self, topic: str, name: str, schema: bytes, log_time: int, data: bytes) -> None:
        """A recorder tap: the message being written equals the recorded one at its place."""
        i = self.checked
        if i >= len(self.expected):
            return
        want = self.expected[i]
        if want != (topic, log_time, data):
            raise ResumeDiverged(
                f"{self.run_dir}: cannot resume: the re-run differs from the recorded log at "
                f"message {i} ({want[0]} recorded, {topic} now) — the code or its inputs "
                "changed since the run started")
        self.checked += 1
        if self.checked == len(self.expected):
            print(f"resume: {len(self.expected)} recorded messages reproduced; continuing",
                  file=sys.stderr)

    def manifest_fields(self) -> dict[str, Any]:
        prev = self.previous
        history = list(prev.get("resumed", []))
        ck = self.checkpoint
        history.append({"at": utc_now(), "recorded_messages": len(self.expected),
                        "previous_status": prev.get("status"), "previous_pid": prev.get("pid"),
                        "previous_host": prev.get("host"),
                        # where it went on from: a checkpoint's step, or 0 (re-executed)
                        "from_step": ck.step if ck is not None else 0,
                        "from_message": ck.messages if ck is not None else 0,
                        **({"checkpoint_unusable": self.unusable} if self.unusable else {})})
        return {"first_started": prev.get("first_started") or prev.get("started"),
                "resumed": history, "argv": list(prev.get("argv", [])) + ["(resumed)"]}

    def finished(self, status: str) -> None:
        # the recorded log is kept until the new one holds at least as much of the run
        if status == "COMPLETED" or self.checked >= len(self.expected):
            with contextlib.suppress(OSError):
                (self.run_dir / RESUME_BASE).unlink()


def prepare_resume(run_dir: Path) -> tuple[Job, Resume]:
    """Check that ``run_dir`` is a run that can be continued, and what it recorded.

    A run is resumable when its manifest says CRASHED (its process is gone) or INTERRUPTED
    or FAILED; its ``config.resolved.yaml`` and manifest give the job (seed, perception,
    ``--record-images``, ``--from-memory``). It goes on from its last checkpoint
    (``checkpoint.pkl``, :mod:`pschema.run.checkpoint`) when there is a usable one; else from
    the run's start with its seed (every RNG stream is seeded from it), re-executed
    deterministically. Every message written past the checkpoint is checked against what the
    log recorded, then the run goes on.

    Raises:
        UsageError: (exit 2) not a run directory, still running, already completed, an
            interactive run (a person's acts cannot be re-done), or a memory file gone.
    """
    from pschema.log.reader import read_log
    from pschema.log.writer import partial_path
    from pschema.run.rundir import read_manifest

    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise UsageError(f"--resume {run_dir}: no such run directory")
    man = read_manifest(run_dir)
    config = run_dir / "config.resolved.yaml"
    if man is None or not config.is_file():
        raise UsageError(f"--resume {run_dir}: not a run directory (no manifest.json and "
                         "config.resolved.yaml)")
    status = man["status"]
    if status == "RUNNING":
        raise UsageError(f"--resume {run_dir}: the run is still going (process "
                         f"{man.get('pid')} on {man.get('host')})")
    if status == "COMPLETED":
        raise UsageError(f"--resume {run_dir}: the run is already COMPLETED")
    if status not in ("CRASHED", "INTERRUPTED", "FAILED"):
        raise UsageError(f"--resume {run_dir}: cannot resume a run whose manifest says {status}")
    # the longest record of the run: a previous resume's base, the partial or the closed log
    logs = [p for p in (run_dir / RESUME_BASE, partial_path(run_dir / "log.mcap"),
                        run_dir / "log.mcap") if p.is_file()]
    expected: list[tuple[str, int, bytes]] = []
    metadata: dict[str, str] = {}
    best = run_dir / RESUME_BASE
    for p in logs:
        try:
            log = read_log(p)
        except PschemaError:
            continue
        entries = sorted(log.entries, key=lambda e: e.sequence)
        # a run closed early ends with its stage under way's end row: not part of the run
        while entries and entries[-1].topic == "/curriculum/stage" and \
                entries[-1].json().get("summary", {}).get("end_reason") in (
                    "interrupted", "failed"):
            entries.pop()
        if len(entries) > len(expected) or not metadata:
            expected = [(e.topic, e.log_time, e.data) for e in entries]
            metadata = dict(log.metadata)
            best = p
    if not metadata:
        raise UsageError(f"--resume {run_dir}: no readable log.mcap or log.mcap.partial")
    if metadata.get("seed") != str(man.get("seed")):
        raise UsageError(f"--resume {run_dir}: the log's seed {metadata.get('seed')} is not the "
                         f"manifest's {man.get('seed')}")
    from_memory = man.get("from_memory")
    if from_memory and not Path(from_memory).is_file():
        raise UsageError(f"--resume {run_dir}: started --from-memory {from_memory}, which is "
                         "not there any more")
    job = prepare_yaml(config.read_text(), seed=int(man["seed"]),
                       perception=str(man.get("perception") or "rendered"),
                       record_images=bool(man.get("record_images")),
                       from_memory=Path(from_memory) if from_memory else None)
    job.source = str(man.get("source") or config)
    if any(getattr(st, "interactive", False) for st in job.curriculum.stages):
        raise UsageError(f"--resume {run_dir}: a run with an interactive caregiver cannot be "
                         "resumed (the person's acts after the crash were never recorded)")
    checkpoint, unusable = _usable_checkpoint(run_dir, job, len(expected))
    if unusable:
        print(f"resume: not from the checkpoint ({unusable}): re-executing from the start",
              file=sys.stderr)
    # keep the record being reproduced until the resumed run has written at least as much
    base = run_dir / RESUME_BASE
    if best != base:
        os.replace(best, base)
    for p in (partial_path(run_dir / "log.mcap"), run_dir / "log.mcap"):
        with contextlib.suppress(FileNotFoundError):
            p.unlink()
    return job, Resume(run_dir, expected, metadata, man, checkpoint=checkpoint,
                       unusable=unusable)


def _usable_checkpoint(run_dir: Path, job: Job, recorded: int
                       ) -> tuple[Checkpoint | None, str | None]:
    """The run's checkpoint if it can be continued from, else (None, why not)."""
    from pschema.run.checkpoint import CheckpointUnusable, load

    try:
        ck = load(run_dir)
    except CheckpointUnusable as exc:
        return None, str(exc)
    if ck is None:
        return None, None
    if ck.config_hash != job.config_hash:
        return None, "it is of another configuration"
    if ck.messages > recorded:
        return None, f"it counts {ck.messages} messages, the log holds {recorded}"
    return ck, None


def resume_run(run_dir: Path, *, progress: Callable[[str, int, int], None] | None = None
               ) -> RunResult:
    """``pschema run --resume RUN_DIR``: continue a crashed or interrupted run."""
    job, res = prepare_resume(run_dir)
    return execute(job, run_dir.parent, progress=progress, resume=res)


class _Interrupt:
    """SIGINT while a run goes: the first finishes the step under way (so the log, the
    manifest and the summary agree), a second stops at once. Only in the main thread."""

    def __init__(self) -> None:
        # a Ctrl-C already seen while the run was being prepared (it may have been swallowed
        # by a C extension) counts as the first: the run stops after its first step
        self.count = 1 if SIGINT_SEEN else 0
        self.finishing = False
        self._old: Any = None
        if threading.current_thread() is threading.main_thread():
            self._old = signal.signal(signal.SIGINT, self._handle)

    def _handle(self, signum: int, frame: Any) -> None:
        self.count += 1
        if self.count > 1 and not self.finishing:
            raise KeyboardInterrupt

    def requested(self) -> bool:
        return self.count > 0

    def reason(self) -> str:
        if self.count > 1:
            return "interrupted (a second Ctrl-C / SIGINT: stopped mid-step)"
        return "interrupted (Ctrl-C / SIGINT, after the step under way)"

    def restore(self) -> None:
        if self._old is not None:
            signal.signal(signal.SIGINT, self._old)
            self._old = None


def _is_interrupt(exc: BaseException) -> bool:
    seen: BaseException | None = exc
    while seen is not None:
        if isinstance(seen, KeyboardInterrupt) or "KeyboardInterrupt" in str(seen):
            return True
        seen = seen.__cause__ or seen.__context__
    return False


def run_to_dir(
    config_yaml: str,
    *,
    seed: int,
    out: Path,
    perception: str | None = None,
    record_images: bool = False,
    from_memory: Path | None = None,
    stop_after_step: int | None = None,
    quiet: bool = True,
    caregiver_events: list[dict[str, Any]] | None = None,
) -> Path:
    """Run a resolved curriculum (text) with ``seed`` into a run directory under ``out``.

    ``caregiver_events``: the recorded ``/caregiver/event`` messages of a run whose stages
    were interactive: the person's acts are carried out again from them (``replay --verify``).
    """
    from pschema.run.caregiver import RecordedSession

    job = prepare_yaml(config_yaml, seed=seed, perception=perception,
                       record_images=record_images, from_memory=from_memory)
    session = RecordedSession(list(caregiver_events or []))
    try:
        return execute(job, out, stop_after_step=stop_after_step, person=session).run_dir
    except StepLimit as limit:
        return limit.run_dir

