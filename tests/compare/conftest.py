"""What the tests against a Ray head started apart share (docs/SCALING.md): the ``ray`` of
this environment, a driver environment with a ``$HOME`` of the head's, ``python -m pschema``
run against it, and the head itself — ``ray start --head --block`` on 127.0.0.1 as its own
process, stopped by ending that process (and its group), never with ``ray stop``, which would
stop every Ray instance on the machine."""

from __future__ import annotations

import contextlib
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
RAY = Path(sys.executable).with_name("ray")
#: the ports ``ray start`` would otherwise take at fixed numbers (two heads must not clash)
_PORT_FLAGS = ("--ray-client-server-port", "--dashboard-agent-listen-port",
               "--dashboard-agent-grpc-port", "--metrics-export-port",
               "--runtime-env-agent-port", "--node-manager-port", "--object-manager-port")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _env(home: Path | None = None, disabled: bool = False) -> dict[str, str]:
    drop = ("RAY_ADDRESS", "RAY_AUTH_MODE", "RAY_AUTH_TOKEN", "RAY_AUTH_TOKEN_PATH")
    env = {k: v for k, v in os.environ.items() if k not in drop}
    env.update(PYTHONPATH=str(ROOT), RAY_USAGE_STATS_ENABLED="0")
    if home is not None:
        env["HOME"] = str(home)
    if disabled:
        env["RAY_AUTH_MODE"] = "disabled"
    return env


def pschema(*args: str, cwd: Path, home: Path | None = None,
            disabled: bool = False) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "pschema", *args], cwd=cwd,
                          env=_env(home, disabled), capture_output=True, text=True, timeout=600)


@dataclass
class Cluster:
    address: str
    home: Path  # the $HOME of the head, with or without ~/.ray/auth_token
    log: Path
    disabled: bool = False  # RAY_AUTH_MODE=disabled for the head and the driver


@contextlib.contextmanager
def ray_head(auth: str = "token", prefix: str = "pr") -> Iterator[Cluster]:
    """A Ray head on 127.0.0.1, its own process, with ``auth``: ``token`` (``~/.ray/auth_token``
    written first), ``generated`` (made by ``ray get-auth-token --generate``) or ``disabled``
    (``RAY_AUTH_MODE=disabled``); stopped on the way out."""
    if not RAY.exists():
        pytest.fail(f"no {RAY}: `make install` installs Ray (the [ray] extra)")
    temp = tempfile.mkdtemp(prefix=prefix, dir="/tmp")  # short: Ray's unix socket paths
    home = Path(temp) / "home"
    (home / ".ray").mkdir(parents=True)
    if auth == "token":
        (home / ".ray" / "auth_token").write_text(secrets.token_hex(32))
    elif auth == "generated":
        made = subprocess.run([str(RAY), "get-auth-token", "--generate"], env=_env(home),
                              capture_output=True, text=True, timeout=120)
        assert made.returncode == 0, made.stderr
        assert (home / ".ray" / "auth_token").read_text().strip(), "no token written"
    env = _env(home, disabled=auth == "disabled")
    # Without this Ray replaces 127.0.0.1 by the machine's network address (ray 2.x).
    env["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"
    temps = [temp]
    proc: subprocess.Popen | None = None
    try:
        for attempt in range(1, HEAD_STARTS + 1):
            # a new raylet has 30 s to register with its GCS; on a loaded machine it can miss
            # that ("timed out during startup"): start again, as the runner's local start does
            # (pschema.run.launchers.LOCAL_RAY_STARTS)
            run_dir = temps[-1]
            port = _free_port()
            ports = [a for flag in _PORT_FLAGS for a in (flag, str(_free_port()))]
            log = Path(run_dir) / "ray-start.log"
            with log.open("w") as fh:
                proc = subprocess.Popen(
                    [str(RAY), "start", "--head", "--node-ip-address", "127.0.0.1", "--port",
                     str(port), "--num-cpus", "2", "--include-dashboard=false",
                     "--disable-usage-stats", "--temp-dir", run_dir, "--block", *ports],
                    stdout=fh, stderr=subprocess.STDOUT, env=env, start_new_session=True)
            deadline = time.monotonic() + 180
            while "Ray runtime started" not in log.read_text():
                if proc.poll() is not None or time.monotonic() > deadline:
                    break
                time.sleep(0.5)
            else:
                break
            text = log.read_text()
            _stop(proc)
            proc = None
            if "timed out during startup" not in text or attempt == HEAD_STARTS:
                pytest.fail(f"ray start did not come up (attempt {attempt}):\n{text}")
            temps.append(tempfile.mkdtemp(prefix=prefix, dir="/tmp"))
        yield Cluster(f"127.0.0.1:{port}", home, log, auth == "disabled")
    finally:
        if proc is not None:
            _stop(proc)
        for t in temps:
            shutil.rmtree(t, ignore_errors=True)


#: how many times :func:`ray_head` starts a head whose raylet timed out registering
HEAD_STARTS = 3


def _stop(proc: subprocess.Popen) -> None:
    proc.terminate()  # ray start --block stops the processes it started
    with contextlib.suppress(subprocess.TimeoutExpired):
        proc.wait(timeout=90)
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(proc.pid, signal.SIGKILL)  # anything of its group still alive
    proc.wait(timeout=30)
