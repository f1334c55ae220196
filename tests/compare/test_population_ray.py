"""``pschema generations --executor ray`` against a Ray head started as its own process on
127.0.0.1 gives the table ``--executor serial`` gives (docs/POPULATIONS.md): the learners of a
generation run as Ray tasks, the next generation's jobs read their memories.

The head is started as in ``tests/compare/test_ray_cluster.py`` (with its token in a ``$HOME``
of its own, which the driver shares) and stopped by ending the process this test started."""

from __future__ import annotations

import contextlib
import json
import os
import secrets
import shutil
import signal
import subprocess
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.compare.test_ray_cluster import RAY, _env, _free_port, pschema

GENERATIONS = ["generations", "population_touch", "--generations", "2", "--population", "2",
               "--noise", "0.3", "--format", "json"]


@pytest.fixture(scope="module")
def head() -> Iterator[tuple[str, Path]]:
    """A Ray head on 127.0.0.1 (token authentication), its own process; stopped afterwards."""
    if not RAY.exists():
        pytest.fail(f"no {RAY}: `make install` installs Ray (the [ray] extra)")
    temp = tempfile.mkdtemp(prefix="pg", dir="/tmp")  # short: Ray's unix socket paths
    home = Path(temp) / "home"
    (home / ".ray").mkdir(parents=True)
    (home / ".ray" / "auth_token").write_text(secrets.token_hex(32))
    port = _free_port()
    ports = [a for flag in ("--ray-client-server-port", "--dashboard-agent-listen-port",
                            "--dashboard-agent-grpc-port", "--metrics-export-port",
                            "--runtime-env-agent-port", "--node-manager-port",
                            "--object-manager-port") for a in (flag, str(_free_port()))]
    env = _env(home)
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
        yield f"127.0.0.1:{port}", home
    finally:
        proc.terminate()  # ray start --block stops the processes it started
        with contextlib.suppress(subprocess.TimeoutExpired):
            proc.wait(timeout=90)
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
        shutil.rmtree(temp, ignore_errors=True)


@pytest.mark.ray_cluster
def test_generations_on_a_separate_ray_cluster_give_the_serial_table(
        head: tuple[str, Path], tmp_path: Path) -> None:
    address, home = head
    serial = pschema(*GENERATIONS, "--executor", "serial", "--out", "serial", cwd=tmp_path)
    assert serial.returncode == 0, serial.stderr
    ray = pschema(*GENERATIONS, "--executor", "ray", "--ray-address", address, "--out", "ray",
                  cwd=tmp_path, home=home)
    assert ray.returncode == 0, ray.stderr
    joined = [line for line in ray.stderr.splitlines() if "Connecting to existing" in line]
    assert all(address in line for line in joined), joined
    table = json.loads(ray.stdout)
    assert table == json.loads(serial.stdout)
    assert [r["generation"] for r in table["generations"]] == [0, 1, 2]
    assert len(list((tmp_path / "ray").rglob("memory.json"))) == 6
