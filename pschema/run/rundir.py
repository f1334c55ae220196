"""Run directories: exclusive creation, manifest with provenance, summary and memory files.

``runs/<curriculum-id>/<UTC-timestamp>-<confighash8>/`` is made with an exclusive ``mkdir``
(never reused; a suffix is added if two runs start in the same second). The manifest says
RUNNING while the run goes and COMPLETED / FAILED / INTERRUPTED at the end, with the reason,
the seed, argv, git commit and dirty flag, package versions and start/stop times
(docs/ARCHITECTURE.md §8).

A process killed outright (SIGKILL, OOM killer, a lost machine) cannot rewrite its manifest; it
is recognised afterwards by :func:`manifest_status`: the manifest records the host, the pid and
that process's start time, and a heartbeat rewritten every few seconds while the run goes. A
RUNNING manifest whose process is gone (same host) or whose heartbeat is stale (another host)
is CRASHED, never RUNNING.
"""

from __future__ import annotations

import datetime as _dt
import functools
import json
import os
import socket
import subprocess
import sys
import time
from importlib import metadata
from pathlib import Path
from typing import Any

PACKAGES = ("pschema", "mujoco-core", "mujoco", "numpy", "mcap", "pydantic", "opencv-python-headless")


def utc_now() -> str:
    return _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%dT%H:%M:%SZ")


def make_unique_dir(parent: Path, base: str) -> Path:
    """``parent/base`` (or ``base-1``, ``base-2`` …): created with an exclusive mkdir."""
    parent.mkdir(parents=True, exist_ok=True)
    for i in range(1000):
        path = parent / (base if i == 0 else f"{base}-{i}")
        try:
            path.mkdir()
        except FileExistsError:
            continue
        return path
    raise RuntimeError(f"could not create a new directory under {parent}")


def utc_stamp() -> str:
    return _dt.datetime.now(_dt.UTC).strftime("%Y%m%dT%H%M%SZ")


#: virtual file systems: nothing a run writes belongs there
_VIRTUAL = ("/proc", "/sys", "/dev")


def _virtual(path: Path) -> str | None:
    real = Path(os.path.realpath(Path(path).absolute()))
    for root in _VIRTUAL:
        if real == Path(root) or Path(root) in real.parents:
            return root
    return None


def _not_writable(folder: Path) -> str | None:
    """Why nothing can be written in ``folder`` (None: it can). Tried, not guessed from the
    mode bits (root ignores them; a read-only mount does not): an unnamed temporary file
    (``O_TMPFILE`` where the file system has it), so nothing is left behind."""
    import tempfile

    try:
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        return exc.strerror or str(exc)
    return None


def check_out_root(root: Path, option: str = "--out") -> None:
    """The root of run/sweep directories: a folder, or a new one in a folder that exists
    (a typo in a path should not silently create a tree of folders), where files can be
    written; checked before any work, nothing is created.

    Raises:
        UsageError: (exit 2) one line saying what is wrong with the path.
    """
    from pschema.errors import UsageError

    root = Path(root)
    virtual = _virtual(root)
    if virtual is not None:
        raise UsageError(f"{option} {root}: is under {virtual} (not a folder on disk); give "
                         "a folder such as runs")
    if root.exists() and not root.is_dir():
        kind = "a file" if root.is_file() else "not a regular file"
        raise UsageError(f"{option} {root}: is {kind}, not a folder")
    folder = root
    if not root.exists():
        if root.is_symlink():
            raise UsageError(f"{option} {root}: is a broken symbolic link")
        folder = root.absolute().parent
        if not folder.is_dir():
            raise UsageError(
                f"{option} {root}: folder {root.parent} does not exist; create it "
                "first (only the last folder of the path is created)"
            )
    why = _not_writable(folder)
    if why is not None:
        raise UsageError(f"{option} {root}: folder {folder} is not writable ({why})")


def check_out_file(path: Path, option: str, *, force: bool, example: str = "out.yaml") -> None:
    """A named file a command writes (``-o FILE``): one rule for every command — a regular
    file or a new name in a writable folder that exists, and an existing file only replaced
    with ``--force``. Checked before any work; nothing is created.

    Raises:
        UsageError: (exit 2) one line saying what is wrong with the path.
    """
    from pschema.errors import UsageError

    path = Path(path)
    virtual = _virtual(path)
    if virtual is not None:
        raise UsageError(f"{option} {path}: is under {virtual} (not a file on disk)")
    if path.is_dir():
        raise UsageError(f"{option} {path}: is a folder; give a file name such as "
                         f"{path / example}")
    if path.exists() or path.is_symlink():
        if not path.is_file():
            raise UsageError(f"{option} {path}: exists and is not a regular file")
        if not force:
            raise UsageError(f"{option} {path}: exists; give --force to overwrite it")
    folder = path.absolute().parent
    if not folder.is_dir():
        kind = "is not a folder" if folder.exists() else "does not exist; create it first"
        raise UsageError(f"{option} {path}: folder {path.parent} {kind}")
    why = _not_writable(folder)
    if why is not None:
        raise UsageError(f"{option} {path}: folder {path.parent} is not writable ({why})")


def make_run_dir(root: Path, curriculum_id: str, config_hash: str) -> Path:
    """Create a new, never-used run directory (exclusive mkdir)."""
    return make_unique_dir(root / curriculum_id, f"{utc_stamp()}-{config_hash[:8]}")


def git_info(cwd: Path | None = None) -> dict[str, Any]:
    here = cwd or Path(__file__).resolve().parents[2]
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True, timeout=5
        ).stdout.strip()
        dirty = bool(subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"], cwd=here,
            capture_output=True, text=True, timeout=5,
        ).stdout.strip())
    except (OSError, subprocess.SubprocessError):
        return {"commit": None, "dirty": None}
    return {"commit": commit or None, "dirty": dirty if commit else None}


def versions() -> dict[str, str]:
    """The versions of Python and :data:`PACKAGES` this process runs (each run's manifest and
    log metadata)."""
    return dict(_versions())


@functools.cache
def _versions() -> tuple[tuple[str, str], ...]:
    # once per process: a sweep's worker asked twice per job, and each package's metadata is
    # a file parsed by the email package (~9 ms a call, issue 28); what is installed does not
    # change under a running process's imports
    out = {"python": sys.version.split()[0]}
    for p in PACKAGES:
        try:
            out[p] = metadata.version(p)
        except metadata.PackageNotFoundError:
            continue
    return tuple(out.items())


#: seconds between heartbeats of a running run's manifest ($PSCHEMA_HEARTBEAT_SECONDS)
HEARTBEAT_SECONDS = 5.0
#: a RUNNING manifest of another host whose heartbeat is older than this is CRASHED
STALE_SECONDS = 120.0


def process_start(pid: int) -> str | None:
    """The start time of process ``pid`` (clock ticks since boot, ``/proc``), None if unknown:
    with the pid it names one process, not a later one that reused the number."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    # the command name (field 2) may hold spaces and parentheses: split after the last ')'
    fields = stat[stat.rfind(")") + 2:].split()
    return fields[19] if len(fields) > 19 else None


def _alive(pid: int, start: str | None) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass  # exists, owned by someone else
    if start is not None:
        now = process_start(pid)
        if now is not None and now != start:
            return False  # the pid was reused by another process
    return True


def manifest_status(data: dict[str, Any], now: float | None = None) -> str:
    """The status a manifest stands for: its own, except that a RUNNING run whose process died
    is ``CRASHED`` (same host: the pid with its start time is gone; another host: no heartbeat
    for :data:`STALE_SECONDS`)."""
    status = str(data.get("status", "UNKNOWN"))
    if status != "RUNNING":
        return status
    host = data.get("host")
    pid = data.get("pid")
    if (host is None or host == socket.gethostname()) and isinstance(pid, int):
        return "RUNNING" if _alive(pid, data.get("pid_start")) else "CRASHED"
    beat = data.get("heartbeat_unix")
    if isinstance(beat, (int, float)) and (now or time.time()) - beat > STALE_SECONDS:
        return "CRASHED"
    return "RUNNING"


def read_manifest(run_dir: Path) -> dict[str, Any] | None:
    """A run directory's manifest with ``status`` as :func:`manifest_status` sees it (the
    recorded one kept as ``recorded_status``); None if there is none or it is unreadable."""
    try:
        data = json.loads((Path(run_dir) / "manifest.json").read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict):
        return None
    data["recorded_status"] = data.get("status")
    data["status"] = manifest_status(data)
    return data


class Manifest:
    """``manifest.json``: written at start (RUNNING), its heartbeat rewritten every
    :data:`HEARTBEAT_SECONDS` while the run goes (:meth:`heartbeat`), rewritten at the end."""

    def __init__(self, run_dir: Path, **fields: Any) -> None:
        self.path = run_dir / "manifest.json"
        pid = os.getpid()
        self.data: dict[str, Any] = {
            "status": "RUNNING",
            "started": utc_now(),
            "stopped": None,
            "argv": list(sys.argv),
            "git": git_info(),
            "versions": versions(),
            "pid": pid,
            "pid_start": process_start(pid),
            "host": socket.gethostname(),
            "heartbeat": utc_now(),
            "heartbeat_unix": round(time.time(), 3),
            **fields,
        }
        self._beat = time.monotonic()
        self.write()

    def heartbeat(self, **progress: Any) -> None:
        """Say the run is alive (at most every :data:`HEARTBEAT_SECONDS`), with its progress."""
        every = float(os.environ.get("PSCHEMA_HEARTBEAT_SECONDS", HEARTBEAT_SECONDS))
        if time.monotonic() - self._beat < every:
            return
        self._beat = time.monotonic()
        self.data.update(heartbeat=utc_now(), heartbeat_unix=round(time.time(), 3), **progress)
        self.write()

    def write(self) -> None:
        tmp = self.path.with_suffix(".json.tmp")
        tmp.write_text(json.dumps(self.data, indent=2, default=str) + "\n")
        tmp.replace(self.path)

    def finish(self, status: str, failure: str | None = None, **extra: Any) -> None:
        self.data.update(status=status, stopped=utc_now(), failure=failure, **extra)
        self.write()


def write_json(path: Path, data: Any) -> None:
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(data, indent=2, default=str) + "\n")
    tmp.replace(path)
