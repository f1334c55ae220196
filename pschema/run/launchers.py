"""Executors for sweeps: run many jobs serially, on a process pool, or on a Ray cluster.

A job is plain data (:class:`JobSpec`: the resolved curriculum as text, a seed, a perception
mode and the directory its run goes into) run by the module-level :func:`run_job`, so it
pickles for a process pool and for Ray without dragging live objects along (parallel sweeps
must not fail on pickling, docs/ARCHITECTURE.md). Each worker builds its own scene and writes
its own log.

A job that fails is returned as a :class:`JobOutcome` with ``status == "FAILED"``; it never
stops the other jobs.

Ctrl-C stops a sweep on every executor the same way: jobs not started are not started
(``CANCELLED``), running jobs finish the step under way and close their run as
``INTERRUPTED``, and :class:`SweepInterrupted` carries every job's real outcome to the caller.
Process-pool workers run in their own process group, so a terminal's Ctrl-C reaches only the
main process, which passes exactly one SIGINT on to each worker. Under Ray the driver keeps
no more tasks in flight than the cluster has CPUs (the rest are never submitted) and tells the
running ones through a small stop actor that each task watches: the task interrupts its own
main thread, as a SIGINT would, and returns its outcome like any other. (Not ``ray.cancel``: a
cancel racing a task's reply aborts the driver inside Ray — "Tried to complete task that was
not pending", ray-project/ray#54798 and its kin, still in Ray 2.61.)
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import sys
import time
import traceback
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import Future
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from pschema.errors import UsageError

EXECUTORS: tuple[str, ...] = ("serial", "process", "ray")

#: times a job is run again after its process-pool worker was killed (SIGKILL, OOM)
MAX_WORKER_RETRIES = 2

Progress = Callable[["JobOutcome", int, int], None]


@dataclass(frozen=True)
class JobSpec:
    """One run of a sweep, as plain data."""

    key: str  # "<variant>/seed-<n>": unique within a sweep
    variant: str
    config_yaml: str  # the resolved curriculum (``config.resolved.yaml`` text)
    source: str  # the base curriculum file, for the manifest
    seed: int
    perception: str
    out_dir: str  # the run directory is created inside it


@dataclass
class JobOutcome:
    """What a job produced: its run directory and summary rows, or why it failed."""

    key: str
    variant: str
    seed: int
    status: str  # COMPLETED | FAILED | INTERRUPTED | CANCELLED (never started)
    run_dir: str | None
    rows: list[dict[str, Any]] = field(default_factory=list)
    seconds: float = 0.0
    error: str | None = None
    worker: str = ""

    def to_json(self) -> dict[str, Any]:
        return asdict(self)


class SweepInterrupted(KeyboardInterrupt):
    """Ctrl-C stopped a sweep; ``outcomes`` (in the order of the specs) say what each job did."""

    def __init__(self, outcomes: list[JobOutcome]) -> None:
        super().__init__("interrupted")
        self.outcomes = outcomes


#: set in a worker (or the serial main process) once a SIGINT stopped a job: start no other
_STOP = False


def _cancelled(spec: JobSpec) -> JobOutcome:
    return JobOutcome(spec.key, spec.variant, spec.seed, "CANCELLED", None,
                      error="not started: the sweep was interrupted")


def run_job(spec: JobSpec, stop: Any = None) -> JobOutcome:
    """Run one job in this process (the function every executor ships to its workers).

    ``stop``: under Ray, the sweep's :class:`_StopFlag` actor; each Ctrl-C it counts reaches
    this job as one SIGINT (:class:`_StopWatch`)."""
    global _STOP
    if stop is None:
        return _run_job(spec)
    watch = _StopWatch(stop)
    try:
        if watch.first():  # the sweep was interrupted before this job started
            _STOP = True
            return _cancelled(spec)
        watch.start()
        res = _run_job(spec)
        watch.close()
        return res
    except KeyboardInterrupt:  # one that landed outside the run's own handling
        watch.close()
        _STOP = True
        return _from_disk(spec, Path(spec.out_dir))


class _StopFlag:
    """The Ray sweep's Ctrl-Cs, counted by the driver, read by its running tasks (made a Ray
    actor by :func:`_ray`)."""

    def __init__(self) -> None:
        self.n = 0

    def stop(self) -> int:
        self.n += 1
        return self.n

    def count(self) -> int:
        return self.n


class _StopWatch:
    """A Ray task's watch on the sweep's :class:`_StopFlag`: each new Ctrl-C it counts is one
    SIGINT to this task's main thread (``_thread.interrupt_main``, as ``ray.cancel`` itself
    does), so the run under way ends as a Ctrl-C ends it (finish the step, close INTERRUPTED;
    a second one stops mid-step)."""

    POLL = 0.5  # seconds between looks at the flag

    def __init__(self, flag: Any) -> None:
        import threading

        self.flag, self.seen = flag, 0
        self.lock, self.done = threading.Lock(), threading.Event()
        self.thread = threading.Thread(target=self._watch, name="pschema-stop", daemon=True)

    def _count(self) -> int | None:
        import ray

        try:
            return int(ray.get(self.flag.count.remote(), timeout=30))
        except Exception:  # the driver is gone (its actor with it): nothing more to hear
            return None

    def first(self) -> bool:
        self.seen = self._count() or 0
        return self.seen > 0

    def start(self) -> None:
        self.thread.start()

    def _watch(self) -> None:
        import _thread

        while not self.done.wait(self.POLL):
            n = self._count()
            if n is None:
                return
            with self.lock:
                while self.seen < n and not self.done.is_set():
                    self.seen += 1
                    _thread.interrupt_main(signal.SIGINT)

    def close(self) -> None:
        """No SIGINT after this returns: one sent just before is raised here, in the caller's
        ``try``."""
        with self.lock:
            self.done.set()
        for _ in range(3):
            time.sleep(0)


def _run_job(spec: JobSpec) -> JobOutcome:
    global _STOP
    from pschema.run.api import RunFailed, execute, prepare_yaml

    if _STOP:
        return _cancelled(spec)
    os.environ.setdefault("MUJOCO_GL", "egl")
    from pschema.errors import SIGINT_SEEN

    worker = f"{os.uname().nodename}:{os.getpid()}"
    t0 = time.perf_counter()
    out = Path(spec.out_dir)
    seen = len(SIGINT_SEEN)
    try:
        # validated with its scene by plan_sweep before any job started
        done = _completed(spec, out, worker)
        if done is not None:  # a resumed sweep: this job finished before
            return done
        resume = _resumable(out, spec)
        if resume is not None:  # its run crashed (a killed worker) or was interrupted
            from pschema.run.api import prepare_resume

            job, state = prepare_resume(resume)
            res = execute(job, out, resume=state)
        else:
            job = prepare_yaml(spec.config_yaml, seed=spec.seed, perception=spec.perception,
                               check_scene=False)
            job.source = spec.source
            res = execute(job, out)
        if res.stop_requested:
            _STOP = True
        return JobOutcome(spec.key, spec.variant, spec.seed, res.status, str(res.run_dir),
                          res.rows, round(res.seconds, 3), worker=worker)
    except KeyboardInterrupt:
        _STOP = True
        return _from_disk(spec, out, round(time.perf_counter() - t0, 3), worker)
    except Exception as exc:  # a failed job is a result, not the end of the sweep
        if len(SIGINT_SEEN) > seen:
            # a Ctrl-C during this job that a C extension turned into another error (pydantic
            # validating the job's curriculum): an interrupt, not a failure
            _STOP = True
            return _from_disk(spec, out, round(time.perf_counter() - t0, 3), worker)
        cause = exc.__cause__ if isinstance(exc, RunFailed) and exc.__cause__ else exc
        msg = f"{type(cause).__name__}: {cause}".splitlines()[0]
        if os.environ.get("PSCHEMA_FULL_ERROR") == "1":
            msg += "\n" + traceback.format_exc()
        return JobOutcome(spec.key, spec.variant, spec.seed, "FAILED", _latest_run_dir(out, spec),
                          _partial_rows(out, spec), round(time.perf_counter() - t0, 3), msg,
                          worker)


def _completed(spec: JobSpec, out: Path, worker: str) -> JobOutcome | None:
    """The outcome of a job whose run in ``out`` already COMPLETED (None if none did)."""
    from pschema.run.rundir import read_manifest

    d = _latest_run_dir(out, spec)
    man = read_manifest(Path(d)) if d is not None else None
    if man is None or man["status"] != "COMPLETED":
        return None
    return JobOutcome(spec.key, spec.variant, spec.seed, "COMPLETED", d, _partial_rows(out, spec),
                      float(man.get("seconds") or 0.0), worker=worker)


def _resumable(out: Path, spec: JobSpec) -> Path | None:
    """The job's last run, if it CRASHED (its worker was killed) or was INTERRUPTED: it is
    continued (``pschema run --resume``) rather than started again."""
    from pschema.run.rundir import read_manifest

    d = _latest_run_dir(out, spec)
    man = read_manifest(Path(d)) if d is not None else None
    if man is not None and man["status"] in ("CRASHED", "INTERRUPTED"):
        return Path(d)  # type: ignore[arg-type]
    return None


def _from_disk(spec: JobSpec, out: Path, seconds: float = 0.0, worker: str = "",
               wait: float = 0.0) -> JobOutcome:
    """An interrupted job's outcome, as its run directory records it (``CANCELLED`` when it
    has none: it never started). ``wait``: seconds to wait for a RUNNING manifest to close."""
    deadline = time.monotonic() + wait
    while True:
        d = _latest_run_dir(out, spec)
        status = "CANCELLED"
        if d is not None:
            from pschema.run.rundir import read_manifest

            man = read_manifest(Path(d))  # a worker killed outright: CRASHED, not RUNNING
            status = str(man["status"]) if man is not None else "RUNNING"
        if status != "RUNNING" or time.monotonic() >= deadline:
            break
        time.sleep(0.1)
    if d is None:
        return _cancelled(spec)
    if status == "RUNNING":  # the worker died before closing its run: say so
        status = "INTERRUPTED"
    error = None if status == "COMPLETED" else (
        "crashed (its process was killed)" if status == "CRASHED"
        else "interrupted (Ctrl-C / SIGINT)")
    return JobOutcome(spec.key, spec.variant, spec.seed, status, d, _partial_rows(out, spec),
                      seconds, error, worker)


def _latest_run_dir(out: Path, spec: JobSpec | None = None) -> str | None:
    """The newest run directory under ``out`` — of ``spec``'s job when given: the same seed and
    perception (the jobs of a sweep may share ``out``: ``make tables`` runs every seed of a
    curriculum into one folder, so a run of another seed is never this job's)."""
    dirs = sorted(p.parent for p in out.glob("*/*/manifest.json"))
    if spec is not None:
        dirs = [d for d in dirs if _run_of(d, spec)]
    return str(dirs[-1]) if dirs else None


def _run_of(run_dir: Path, spec: JobSpec) -> bool:
    try:
        man = json.loads((run_dir / "manifest.json").read_text())
    except (OSError, ValueError):
        return False
    return man.get("seed") == spec.seed and man.get("perception") in (None, spec.perception)


def _partial_rows(out: Path, spec: JobSpec | None = None) -> list[dict[str, Any]]:

    d = _latest_run_dir(out, spec)
    if d is None or not (Path(d) / "summary.json").exists():
        return []
    try:
        return list(json.loads((Path(d) / "summary.json").read_text()).get("stages", []))
    except (OSError, ValueError):
        return []


def run_jobs(
    specs: Sequence[JobSpec],
    executor: str = "serial",
    *,
    jobs: int | None = None,
    ray_address: str | None = None,
    progress: Progress | None = None,
) -> list[JobOutcome]:
    """Run every job with ``executor``; outcomes come back in the order of ``specs``."""
    if executor not in EXECUTORS:
        from pschema.errors import UnknownNameError

        raise UnknownNameError("executor", executor, EXECUTORS)
    n = max(1, jobs or os.cpu_count() or 1)
    if _SHARED is not None and specs:
        return _SHARED.run(specs, executor, n, ray_address, progress)
    return _run_jobs(specs, executor, n, ray_address, progress)


def _run_jobs(specs: Sequence[JobSpec], executor: str, n: int, ray_address: str | None,
              progress: Progress | None) -> list[JobOutcome]:
    if executor == "serial" or not specs:
        return _serial(specs, progress)
    if executor == "process":
        return _process(specs, min(n, len(specs)), progress)
    return _ray(specs, n, ray_address or os.environ.get("RAY_ADDRESS") or None, progress)


# ---------------------------------------------------------------------------- shared runs


def job_identity(spec: JobSpec) -> str:
    """What determines a job's run: its resolved curriculum, its base file (the manifest's
    source), its seed and perception mode. Two jobs with the same identity produce the same log
    (same curriculum + seed => same log content), wherever their run directory is."""
    import hashlib

    text = json.dumps([spec.config_yaml, spec.source, spec.seed, spec.perception])
    return hashlib.sha256(text.encode()).hexdigest()


class SharedRuns:
    """The runs of every sweep started while :func:`shared_runs` is active (``make tables``:
    the same curriculum and seed recur across its report sections): a job whose
    :func:`job_identity` was run before is not run again, its outcome (run directory, rows) is
    the earlier one's under the caller's key and variant. Jobs run into ``root/<identity>/``,
    which outlives the callers' own (often temporary) output folders; a process pool (or the
    local Ray instance) is kept for the whole context rather than started per sweep, so its
    workers' imports are paid once."""

    def __init__(self, root: Path) -> None:
        self.root = root
        self.done: dict[str, JobOutcome] = {}
        #: plan_sweep's resolved jobs, by (curriculum, ablations, overrides, seed, perception)
        self.plans: dict[tuple[Any, ...], tuple[str, str, str, str]] = {}
        self.pool: Any = None
        self.pool_workers = 0
        self.ray_started = False
        self.ran = 0  # jobs run
        self.reused = 0  # jobs answered from an earlier run

    def run(self, specs: Sequence[JobSpec], executor: str, n: int, ray_address: str | None,
            progress: Progress | None) -> list[JobOutcome]:
        from dataclasses import replace

        ids = [job_identity(s) for s in specs]
        todo: dict[str, JobSpec] = {}
        for i, s in zip(ids, specs, strict=True):
            if i not in self.done and i not in todo:
                # its own key (the callers' keys need not be unique across sweeps)
                todo[i] = replace(s, key=i, out_dir=str(self.root / i[:20]))
        count = [0]

        def report(o: JobOutcome) -> None:
            count[0] += 1
            if progress:
                progress(o, count[0], len(specs))

        for i, s in zip(ids, specs, strict=True):
            if i in self.done:
                report(replace(self.done[i], key=s.key, variant=s.variant))
        # every spec of this batch with a job to run, by identity: a job asked twice in one
        # batch is run once and reported once per spec, so the count reaches len(specs)
        asking: dict[str, list[JobSpec]] = {}
        for s, i in zip(specs, ids, strict=True):
            if i in todo:
                asking.setdefault(i, []).append(s)
        if todo:
            fresh = list(todo.values())

            def ran(o: JobOutcome, k: int, total: int) -> None:
                for s in asking[o.key]:
                    report(replace(o, key=s.key, variant=s.variant))

            outs = _run_jobs(fresh, executor, n, ray_address, ran)
            for t, o in zip(fresh, outs, strict=True):
                if o.status == "COMPLETED":  # a failed job is run again if asked again
                    self.done[t.key] = o
            self.ran += len(fresh)
            got = dict(zip(todo, outs, strict=True))
        else:
            got = {}
        self.reused += len(specs) - len(todo)
        return [replace(self.done.get(i) or got[i], key=s.key, variant=s.variant)
                for i, s in zip(ids, specs, strict=True)]

    def close(self) -> None:
        if self.pool is not None:
            self.pool.shutdown(wait=True, cancel_futures=True)
            self.pool = None
        if self.ray_started:
            import ray

            ray.shutdown()
            self.ray_started = False


_SHARED: SharedRuns | None = None


@contextlib.contextmanager
def shared_runs(root: Path) -> Iterator[SharedRuns]:
    """While active, :func:`run_jobs` runs each distinct job once (:class:`SharedRuns`), into
    ``root``, on one process pool / Ray instance kept for the whole context."""
    global _SHARED
    if _SHARED is not None:  # nested: the outer context's runs are shared
        yield _SHARED
        return
    _SHARED = SharedRuns(Path(root))
    try:
        yield _SHARED
    finally:
        shared, _SHARED = _SHARED, None
        shared.close()


def _serial(specs: Sequence[JobSpec], progress: Progress | None) -> list[JobOutcome]:
    global _STOP
    _STOP = False
    out: list[JobOutcome] = []
    try:
        for spec in specs:
            out.append(run_job(spec))
            if progress:
                progress(out[-1], len(out), len(specs))
            if _STOP:  # the job stopped on Ctrl-C (or finished just as it came)
                raise KeyboardInterrupt
    except KeyboardInterrupt:
        done = {o.key for o in out}
        raise SweepInterrupted(out + [_cancelled(s) for s in specs if s.key not in done]) from None
    finally:
        _STOP = False
    return out


def _worker_init() -> None:
    """A process-pool worker: its own process group (a terminal's Ctrl-C goes to the main
    process only, which passes one on), and a SIGINT between jobs just stops new ones."""
    os.setpgrp()

    def stop(signum: int, frame: object) -> None:
        global _STOP
        _STOP = True

    signal.signal(signal.SIGINT, stop)


def _signal_all(pids: Iterable[int]) -> None:
    for pid in pids:
        with contextlib.suppress(OSError):
            os.kill(pid, signal.SIGINT)


def _as_completed(futs: Iterable[Future[JobOutcome]]) -> Iterator[Future[JobOutcome]]:
    """Futures as they finish, waking twice a second: a blocked lock wait would not see a
    SIGINT delivered to another thread of this process (Ctrl-C must stop the sweep)."""
    from concurrent.futures import FIRST_COMPLETED, wait

    pending = set(futs)
    while pending:
        done, pending = wait(pending, timeout=0.5, return_when=FIRST_COMPLETED)
        yield from done


def _process(specs: Sequence[JobSpec], workers: int, progress: Progress | None) -> list[JobOutcome]:
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    # spawn: a fresh interpreter per worker, no inherited MuJoCo / GL state
    ctx = mp.get_context("spawn")
    results: dict[str, JobOutcome] = {}

    def collect(fut: Future[JobOutcome], spec: JobSpec) -> None:
        try:
            res = fut.result()
        except Exception as exc:  # the worker died (e.g. killed): report, go on
            res = JobOutcome(spec.key, spec.variant, spec.seed, "FAILED", None,
                             error=f"worker died: {type(exc).__name__}: {exc}")
        results[spec.key] = res
        if progress:
            progress(res, len(results), len(specs))

    from concurrent.futures.process import BrokenProcessPool

    tries: dict[str, int] = {}
    retry: list[JobSpec] = []

    def collect_or_retry(fut: Future[JobOutcome], spec: JobSpec) -> None:
        # a worker killed outright (SIGKILL, the OOM killer) breaks the whole pool: each job
        # it took down is run again on a new pool, continuing its crashed run (up to
        # MAX_WORKER_RETRIES times); any other worker death is that job's failure
        exc = None if fut.cancelled() else fut.exception()
        if isinstance(exc, BrokenProcessPool) and tries.get(spec.key, 0) < MAX_WORKER_RETRIES:
            tries[spec.key] = tries.get(spec.key, 0) + 1
            retry.append(spec)
            return
        collect(fut, spec)

    def new_pool(n: int) -> ProcessPoolExecutor:
        return ProcessPoolExecutor(max_workers=n, mp_context=ctx, initializer=_worker_init)

    shared = _SHARED
    keep = False  # the shared pool outlives this sweep (SharedRuns)
    if shared is not None:
        if shared.pool is None or shared.pool_workers < workers:
            if shared.pool is not None:
                shared.pool.shutdown(wait=True)
            shared.pool, shared.pool_workers = new_pool(max(workers, shared.pool_workers)), \
                max(workers, shared.pool_workers)
        pool, keep = shared.pool, True
    else:
        pool = new_pool(workers)
    futs: dict[Future[JobOutcome], JobSpec] = {}
    todo = list(specs)
    try:
        while todo:
            futs = {pool.submit(run_job, s): s for s in todo}
            for fut in _as_completed(futs):
                collect_or_retry(fut, futs[fut])
            todo, retry = retry, []
            if todo:
                pool.shutdown(wait=True, cancel_futures=True)
                print(f"a sweep worker died: {len(todo)} job(s) run again "
                      f"({', '.join(s.key for s in todo)})", file=sys.stderr)
                pool, keep = new_pool(min(workers, len(todo))), False
                if shared is not None:  # the broken shared pool is not used again
                    shared.pool = None
    except KeyboardInterrupt:
        for fut in futs:
            fut.cancel()  # queued: never started
        pids = list(getattr(pool, "_processes", {}) or {})
        _signal_all(pids)  # running: finish the step, close the run
        running = [f for f in futs if not f.cancelled() and futs[f].key not in results]
        try:
            for fut in _as_completed(running):
                collect(fut, futs[fut])
        except KeyboardInterrupt:  # a second Ctrl-C: stop the runs mid-step
            _signal_all(pids)
        outcomes = [results.get(s.key) or _from_disk(s, Path(s.out_dir), wait=30.0)
                    for s in specs]
        pool.shutdown(wait=True, cancel_futures=True)
        if shared is not None:
            shared.pool = None
        raise SweepInterrupted(outcomes) from None
    finally:
        if not keep or shared is None or shared.pool is not pool:
            pool.shutdown(wait=True, cancel_futures=True)
    return [results[s.key] for s in specs]


def _ray(
    specs: Sequence[JobSpec], jobs: int, address: str | None, progress: Progress | None
) -> list[JobOutcome]:
    loopback = address is None or _is_loopback((_host_port(address) or ("",))[0])
    try:
        with _loopback_only(loopback):
            import ray
    except ImportError as exc:
        raise UsageError(
            "--executor ray needs Ray: pip install 'pschema[ray]' (or 'ray[default]')"
        ) from exc
    import logging

    started = False
    if not ray.is_initialized():
        # Ray's own log lines stay off the terminal: the sweep reports its jobs itself
        with _loopback_only(loopback):
            _ray_init(ray, address, jobs, logging_level=logging.ERROR, configure_logging=True)
        started = True
        if _SHARED is not None:  # kept for the context's other sweeps, shut down at its end
            _SHARED.ray_started, started = True, False
    results: dict[str, JobOutcome] = {}
    refs: dict[Any, JobSpec] = {}

    def collect(ref: Any) -> None:
        spec = refs.pop(ref)
        try:
            res = ray.get(ref)
        except ray.exceptions.TaskCancelledError:
            res = _from_disk(spec, Path(spec.out_dir), wait=60.0)
        except Exception as exc:  # the task or its worker died
            res = JobOutcome(spec.key, spec.variant, spec.seed, "FAILED", None,
                             error=f"ray task failed: {type(exc).__name__}: "
                                   f"{str(exc).splitlines()[0] if str(exc) else ''}")
        results[spec.key] = res
        if progress:
            progress(res, len(results), len(specs))

    flag: Any = None
    try:
        # Ray's own retry: a task whose worker process died is run again (run_job then
        # continues the run it left CRASHED); exceptions are results, never retried
        remote = ray.remote(num_cpus=1, max_retries=MAX_WORKER_RETRIES,
                            retry_exceptions=False)(run_job)
        flag = ray.remote(num_cpus=0)(_StopFlag).remote()
        todo = list(reversed(specs))

        def submit() -> None:
            # no more in flight than the cluster's CPUs: a job not submitted is one a Ctrl-C
            # never has to take back from Ray
            cpus = max(1, int(ray.cluster_resources().get("CPU", jobs)))
            while todo and len(refs) < cpus:
                s = todo.pop()
                refs[remote.remote(s, flag)] = s

        try:
            submit()
            while refs:
                done, _ = ray.wait(list(refs), num_returns=1)
                for ref in done:
                    collect(ref)
                submit()
        except KeyboardInterrupt:
            stops = 0
            while refs:  # each Ctrl-C the driver sees reaches the running tasks
                try:
                    if stops == 0:
                        stops = ray.get(flag.stop.remote())
                    done, _ = ray.wait(list(refs), num_returns=len(refs), timeout=1.0)
                    for ref in done:
                        collect(ref)
                except KeyboardInterrupt:  # a second Ctrl-C: the runs stop mid-step
                    stops = ray.get(flag.stop.remote())
            outcomes = [results.get(s.key) or _from_disk(s, Path(s.out_dir), wait=30.0)
                        for s in specs]
            raise SweepInterrupted(outcomes) from None
        return [results[s.key] for s in specs]
    finally:
        if flag is not None:
            with contextlib.suppress(Exception):
                ray.kill(flag)
        if started:
            ray.shutdown()


#: Overrides the address the driver advertises to a remote cluster (default: Ray's choice,
#: the interface facing the head node; loopback for a local cluster or instance).
NODE_IP_ENV = "PSCHEMA_RAY_NODE_IP"


def check_executor(executor: str, ray_address: str | None) -> None:
    """Fail early (a one-line UsageError, exit 2) when the Ray cluster cannot be reached.

    Called before a sweep directory is made; a local instance (no address) needs no check.
    """
    address = ray_address or os.environ.get("RAY_ADDRESS") or None
    if executor != "ray" or not address:
        return
    hp = _host_port(address)
    if hp is None:  # "auto", or a form Ray resolves itself: ray.init reports it
        return
    import socket

    try:
        with socket.create_connection(hp, timeout=5) as sock:
            speaks_grpc = _answers_http2(sock) if os.environ.get("RAY_USE_TLS") != "1" else True
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise UsageError(_unreachable(address, reason.lower())) from None
    if not speaks_grpc:  # e.g. the dashboard's port given for the cluster's
        raise UsageError(f"cannot reach the Ray cluster at {address}: something answers there, "
                         "but not a Ray head node (the address is the head's --port, default "
                         "6379, not the dashboard's 8265)")


#: The HTTP/2 client preface and an empty SETTINGS frame (RFC 9113 §3.4, §6.5).
_H2_HELLO = b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n" + bytes([0, 0, 0, 4, 0, 0, 0, 0, 0])


def _answers_http2(sock: Any) -> bool:
    """Whether the peer answers an HTTP/2 preface with a SETTINGS frame, as gRPC servers do
    (Ray's GCS is one); anything else would leave ``ray.init`` retrying for minutes."""
    try:
        sock.sendall(_H2_HELLO)
        head = b""
        while len(head) < 9:
            chunk = sock.recv(9 - len(head))
            if not chunk:
                return False
            head += chunk
    except (TimeoutError, ConnectionError):
        return False
    return head[3] == 4  # frame type SETTINGS


def _unreachable(address: str, reason: str) -> str:
    return (f"cannot reach the Ray cluster at {address}: {reason} (start one with "
            "'ray start --head', or check --ray-address / $RAY_ADDRESS)")


def _host_port(address: str) -> tuple[str, int] | None:
    """``host:port`` (also ``ray://host:port``) as a tuple; None for ``auto`` and the like."""
    text = address.split("://", 1)[-1]
    host, sep, port = text.rpartition(":")
    if not sep or not port.isdigit() or not host:
        return None
    return host.strip("[]"), int(port)


def _is_loopback(host: str) -> bool:
    import ipaddress

    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


#: Ray's switch for single-machine mode; off, Ray keeps 127.0.0.1 instead of replacing it by
#: the machine's network address (it does so for every loopback address otherwise).
_RAY_CLUSTER_ENV = "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"


@contextlib.contextmanager
def _loopback_only(on: bool) -> Iterator[None]:
    """While ``on``: Ray addresses stay on loopback (a local instance, a cluster on 127.0.0.1).

    Sets Ray's single-machine switch in the environment (read when Ray is imported, and by the
    processes a local instance starts) and in Ray's constants if Ray is already imported.
    """
    if not on or os.environ.get(NODE_IP_ENV):
        yield
        return
    import sys

    old_env = os.environ.get(_RAY_CLUSTER_ENV)
    os.environ[_RAY_CLUSTER_ENV] = "0"
    consts = sys.modules.get("ray._private.ray_constants")
    old_const = getattr(consts, "ENABLE_RAY_CLUSTER", None)
    if consts is not None:
        setattr(consts, "ENABLE_RAY_CLUSTER", False)  # noqa: B010
    try:
        yield
    finally:
        if old_env is None:
            os.environ.pop(_RAY_CLUSTER_ENV, None)
        else:
            os.environ[_RAY_CLUSTER_ENV] = old_env
        consts = sys.modules.get("ray._private.ray_constants")
        if consts is not None:
            restored = old_const if old_const is not None else (
                os.environ.get(_RAY_CLUSTER_ENV, "1").lower() not in ("0", "false"))
            setattr(consts, "ENABLE_RAY_CLUSTER", restored)  # noqa: B010


#: starts of a local Ray instance tried before a sweep gives up (Ray's raylet start timeout)
LOCAL_RAY_STARTS = 3


def _ray_init(ray: Any, address: str | None, jobs: int, **quiet: Any) -> None:
    """Start a local Ray instance, or join the cluster at ``address``, on a known node IP.

    A local instance and a cluster on loopback are joined as 127.0.0.1 (Ray would otherwise
    advertise the machine's network interface); for a remote cluster Ray picks the interface
    facing the head node, unless ``$PSCHEMA_RAY_NODE_IP`` says otherwise.
    """
    if not address:
        # "local": a new instance even when `ray start` left a cluster's address in
        # /tmp/ray/ray_current_cluster (a bare ray.init() would join it and refuse num_cpus);
        # $RAY_ADDRESS was already read by the callers (docs/SCALING.md)
        _start_local(ray, jobs, **quiet)
        return
    kw: dict[str, Any] = {}
    hp = _host_port(address)
    if not address.startswith("ray://"):  # Ray Client connections have no driver node
        ip = os.environ.get(NODE_IP_ENV) or ("127.0.0.1" if hp and _is_loopback(hp[0]) else None)
        if ip:
            kw["_node_ip_address"] = ip
    _use_token_if_any()
    try:
        ray.init(address=address, log_to_driver=False, **kw, **quiet)
    except (ConnectionError, TimeoutError, OSError) as exc:
        first = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
        if "token" in first.lower():  # Ray >= 2.52: the head wants a token this driver lacks
            raise UsageError(
                f"cannot join the Ray cluster at {address}: it uses token authentication and "
                "this machine has not its token: copy the head's ~/.ray/auth_token here or set "
                "$RAY_AUTH_TOKEN (a head started with RAY_AUTH_MODE=disabled: set "
                "RAY_AUTH_MODE=disabled here too; docs/SCALING.md)") from None
        raise UsageError(_unreachable(address, first) + "; a cluster with token authentication "
                         "needs its token here: $RAY_AUTH_TOKEN or ~/.ray/auth_token") from None


def _start_local(ray: Any, jobs: int, **quiet: Any) -> None:
    """A new local Ray instance of ``jobs`` CPUs on 127.0.0.1 (or ``$PSCHEMA_RAY_NODE_IP``)."""
    for attempt in range(LOCAL_RAY_STARTS):
        try:
            ray.init(address="local", num_cpus=jobs, include_dashboard=False,
                     log_to_driver=False,
                     _node_ip_address=os.environ.get(NODE_IP_ENV) or "127.0.0.1", **quiet)
            return
        except Exception as exc:
            # Ray waits a fixed 30 s for its raylet to register; on a loaded machine it
            # can miss that: start again (a new session) rather than fail the sweep
            if "timed out during startup" not in str(exc) or attempt + 1 == LOCAL_RAY_STARTS:
                raise
            with contextlib.suppress(Exception):
                ray.shutdown()


def _use_token_if_any() -> None:
    """Present Ray's token (``~/.ray/auth_token``, ``$RAY_AUTH_TOKEN``) to a cluster given by
    address, as ``ray start`` and ``ray.init("auto")`` do; a ``$RAY_AUTH_MODE`` set wins.

    ``ray start --head`` turns token authentication on whenever such a token exists (Ray
    writes one on the first local ``ray.init()``), and Ray does not send it to an explicit
    address by itself.
    """
    if os.environ.get("RAY_AUTH_MODE") is not None:
        return
    try:
        from ray._private.authentication import authentication_token_setup as setup
    except ImportError:  # a Ray without token authentication
        return
    # a private helper of some Ray releases; the locked one (2.61) presents the token itself
    enable = getattr(setup, "maybe_enable_token_auth_if_token_available", None)
    if enable is not None:
        enable(warn_if_disabled=False)
