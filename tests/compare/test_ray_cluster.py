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

import json
import os
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.compare.conftest import Cluster, _free_port, pschema, ray_head

CURRICULUM = "exp01_touch"  # shipped, by name: iCub, 2 stages, ~1 s a job in state mode


@pytest.fixture(scope="module", params=["token", "generated", "disabled"])
def cluster(request: pytest.FixtureRequest) -> Iterator[Cluster]:
    """A Ray head node on 127.0.0.1, its own process, stopped afterwards."""
    with ray_head(request.param) as c:
        yield c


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


def test_a_local_instance_ignores_a_cluster_left_by_ray_start() -> None:
    """Without an address the local instance is started anew (``address="local"``): a bare
    ``ray.init()`` would join whatever cluster ``/tmp/ray/ray_current_cluster`` names (one a
    user's `ray start` left, even stopped) and then refuse ``num_cpus``."""
    from pschema.run import launchers

    seen: dict[str, object] = {}

    class FakeRay:
        @staticmethod
        def init(**kw: object) -> None:
            seen.update(kw)

    launchers._ray_init(FakeRay, None, 2)
    assert seen["address"] == "local" and seen["num_cpus"] == 2


def test_a_local_instance_that_misses_rays_start_timeout_is_started_again() -> None:
    """Ray waits a fixed 30 s for a new raylet; on a loaded machine the first start can miss
    it: the local instance is started again (``LOCAL_RAY_STARTS`` in all); any other error,
    or the last timeout, is raised as Ray raised it."""
    from pschema.run import launchers

    calls: list[str] = []

    def fake(fail: int, message: str) -> object:
        class FakeRay:
            @staticmethod
            def init(**kw: object) -> None:
                calls.append("init")
                if calls.count("init") <= fail:
                    raise Exception(message)

            @staticmethod
            def shutdown() -> None:
                calls.append("shutdown")

        return FakeRay

    timeout = "The current node timed out during startup. This could happen because ..."
    launchers._ray_init(fake(2, timeout), None, 2)
    assert calls == ["init", "shutdown", "init", "shutdown", "init"]
    calls.clear()
    with pytest.raises(Exception, match="timed out during startup"):
        launchers._ray_init(fake(launchers.LOCAL_RAY_STARTS, timeout), None, 2)
    assert calls.count("init") == launchers.LOCAL_RAY_STARTS
    calls.clear()
    with pytest.raises(Exception, match="something else"):
        launchers._ray_init(fake(1, "something else"), None, 2)
    assert calls == ["init"]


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
