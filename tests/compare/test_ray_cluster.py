"""Sweeps on a Ray cluster started apart, as a user runs one (issue: pschema as an installed
tool): ``ray start --head`` on loopback as its own process, ``pschema compare --executor ray
--ray-address`` against it gives the serial table; an unreachable cluster is one line, exit 2.

Every way ``ray start --head`` comes up per docs/SCALING.md is run, each with its own ``$HOME``
shared by the head and the driver as on one user's machines:

* ``token``: ``~/.ray/auth_token`` exists already (the first local ``ray.init()`` writes one);
  every Ray with token authentication (>= 2.52) turns it on.
* ``generated``: no token yet, so it is made first with ``ray get-auth-token --generate``, as
  Ray documents — since Ray 2.61 ``ray start --head`` refuses to start without one (before
  that it started without authentication).
* ``disabled``: ``RAY_AUTH_MODE=disabled`` for the head and the driver (trusted networks only).

The driver is never given the token by the test: pschema presents ``~/.ray/auth_token`` to the
explicit address itself (:func:`pschema.run.launchers._use_token_if_any`).

The head is stopped by ending the ``ray start --block`` process this test started (and its
process group), never with ``ray stop``, which would stop every Ray instance on the machine.
"""

from __future__ import annotations

import contextlib
import json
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
CURRICULUM = "exp01_touch"  # shipped, by name: iCub, 2 stages, ~1 s a job in state mode
RAY = Path(sys.executable).with_name("ray")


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


@pytest.fixture(scope="module", params=["token", "generated", "disabled"])
def cluster(request: pytest.FixtureRequest) -> Iterator[Cluster]:
    """A Ray head node on 127.0.0.1, its own process, stopped afterwards."""
    if not RAY.exists():
        pytest.fail(f"no {RAY}: `make install` installs Ray (the [ray] extra)")
    temp = tempfile.mkdtemp(prefix="pr", dir="/tmp")  # short: Ray's unix socket paths
    home = Path(temp) / "home"
    (home / ".ray").mkdir(parents=True)
    if request.param == "token":
        (home / ".ray" / "auth_token").write_text(secrets.token_hex(32))
    elif request.param == "generated":
        made = subprocess.run([str(RAY), "get-auth-token", "--generate"], env=_env(home),
                              capture_output=True, text=True, timeout=120)
        assert made.returncode == 0, made.stderr
        assert (home / ".ray" / "auth_token").read_text().strip(), "no token written"
    port = _free_port()
    ports = [a for flag in ("--ray-client-server-port", "--dashboard-agent-listen-port",
                            "--dashboard-agent-grpc-port", "--metrics-export-port",
                            "--runtime-env-agent-port", "--node-manager-port",
                            "--object-manager-port") for a in (flag, str(_free_port()))]
    env = _env(home, disabled=request.param == "disabled")
    # Without this Ray replaces 127.0.0.1 by the machine's network address (ray 2.x).
    env["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"
    log = Path(temp) / "ray-start.log"
    with log.open("w") as fh:
        proc = subprocess.Popen(
            [str(RAY), "start", "--head", "--node-ip-address", "127.0.0.1", "--port", str(port),
             "--num-cpus", "2", "--include-dashboard=false", "--disable-usage-stats",
             "--temp-dir", temp, "--block", *ports],
            stdout=fh, stderr=subprocess.STDOUT, env=env, start_new_session=True)
    try:
        deadline = time.monotonic() + 180
        while "Ray runtime started" not in log.read_text():
            if proc.poll() is not None or time.monotonic() > deadline:
                pytest.fail(f"ray start did not come up (exit {proc.poll()}):\n{log.read_text()}")
            time.sleep(0.5)
        yield Cluster(f"127.0.0.1:{port}", home, log, request.param == "disabled")
    finally:
        proc.terminate()  # ray start --block stops the processes it started
        with contextlib.suppress(subprocess.TimeoutExpired):
            proc.wait(timeout=90)
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(proc.pid, signal.SIGKILL)  # anything of its group still alive
        proc.wait(timeout=30)
        shutil.rmtree(temp, ignore_errors=True)


def _table(out: str) -> list[dict]:
    rows = json.loads(out)
    for r in rows:  # where a job ran does not belong to its result
        r.pop("note", None)
    return rows


SWEEP = ["compare", CURRICULUM, "--ablate", "no_generalisation", "--seeds", "2",
         "--perception", "state", "--format", "json"]


@pytest.fixture(scope="module")
def serial(tmp_path_factory: pytest.TempPathFactory) -> list[dict]:
    tmp = tmp_path_factory.mktemp("serial")
    p = pschema(*SWEEP, "--executor", "serial", "--out", "serial", cwd=tmp)
    assert p.returncode == 0, p.stderr
    return _table(p.stdout)


@pytest.mark.ray_cluster
def test_a_sweep_on_a_separate_ray_cluster_gives_the_serial_table(
    cluster: Cluster, serial: list[dict], tmp_path: Path
) -> None:
    ray = pschema(*SWEEP, "--executor", "ray", "--ray-address", cluster.address, "--out", "ray",
                  cwd=tmp_path, home=cluster.home, disabled=cluster.disabled)
    assert ray.returncode == 0, f"{ray.stderr}\n--- ray start:\n{cluster.log.read_text()}"
    # The head listens on loopback only, so a driver on another address could not join it.
    joined = [line for line in ray.stderr.splitlines() if "Connecting to existing" in line]
    assert all(cluster.address in line for line in joined), joined
    assert _table(ray.stdout) == serial
    assert {r["variant"] for r in _table(ray.stdout)} == {"base", "no_generalisation"}
    assert all(r["n"] == 2 and r["status"] == "COMPLETED" for r in _table(ray.stdout))
    logs = sorted(p.relative_to(tmp_path / "ray") for p in (tmp_path / "ray").rglob("log.mcap"))
    assert len(logs) == 4


def test_an_unreachable_cluster_is_one_line_naming_it(tmp_path: Path) -> None:
    address = f"127.0.0.1:{_free_port()}"  # nothing listens there
    p = pschema("compare", CURRICULUM, "--executor", "ray", "--ray-address", address,
                "--perception", "state", "--out", "runs", cwd=tmp_path)
    assert p.returncode == 2
    assert p.stderr.count("\n") == 1 and p.stderr.startswith("Error: "), p.stderr
    assert f"cannot reach the Ray cluster at {address}" in p.stderr
    assert not (tmp_path / "runs").exists()  # nothing made before the check


def test_a_port_that_is_not_a_ray_head_is_one_line_not_minutes_of_retries(
    tmp_path: Path,
) -> None:
    """E.g. the dashboard's port given for the cluster's: something listens, it is not Ray."""
    import http.server
    import threading

    server = http.server.HTTPServer(("127.0.0.1", 0), http.server.BaseHTTPRequestHandler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        address = f"127.0.0.1:{server.server_address[1]}"
        p = pschema("compare", CURRICULUM, "--executor", "ray", "--ray-address", address,
                    "--perception", "state", "--out", "runs", cwd=tmp_path)
    finally:
        server.shutdown()
        server.server_close()
    assert p.returncode == 2
    assert p.stderr.count("\n") == 1, p.stderr
    assert f"cannot reach the Ray cluster at {address}: something answers there" in p.stderr
    assert not (tmp_path / "runs").exists()


def test_a_local_instance_runs_on_loopback() -> None:
    """Without an address pschema starts Ray on 127.0.0.1, not the machine's interface."""
    import ray  # installed by `make install` (the [ray] extra)

    from pschema.run import launchers

    before = os.environ.get("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER")
    assert not ray.is_initialized()
    with launchers._loopback_only(True):
        launchers._ray_init(ray, None, 1)
    try:
        assert ray.util.get_node_ip_address() == "127.0.0.1"
        assert {n["NodeManagerAddress"] for n in ray.nodes()} == {"127.0.0.1"}
    finally:
        ray.shutdown()
    assert os.environ.get("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER") == before  # left as found


@pytest.mark.ray_cluster
def test_a_driver_without_the_clusters_token_is_told_where_to_put_it(
    cluster: Cluster, tmp_path: Path
) -> None:
    """The driver's own ``$HOME`` has no token: a cluster with authentication refuses it with
    one line naming where the token goes; one started with authentication disabled takes it."""
    stranger = tmp_path / "home"
    (stranger / ".ray").mkdir(parents=True)
    p = pschema("compare", CURRICULUM, "--seeds", "1", "--perception", "state", "--executor",
                "ray", "--ray-address", cluster.address, "--out", "runs", cwd=tmp_path,
                home=stranger, disabled=cluster.disabled)
    if cluster.disabled:
        assert p.returncode == 0, p.stderr
        return
    assert p.returncode == 2, p.stderr
    error = [line for line in p.stderr.splitlines() if not line.startswith("sweep: ")]
    assert len(error) == 1 and error[0].startswith("Error: "), p.stderr
    assert f"cannot join the Ray cluster at {cluster.address}: it uses token authentication" \
        in error[0]
    assert "~/.ray/auth_token" in error[0] and "$RAY_AUTH_TOKEN" in error[0]
    assert not list((tmp_path / "runs").rglob("log.mcap"))  # no job ran
