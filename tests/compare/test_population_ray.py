"""``pschema generations --executor ray`` against a Ray head started as its own process on
127.0.0.1 gives the table ``--executor serial`` gives (docs/POPULATIONS.md): the learners of a
generation run as Ray tasks, the next generation's jobs read their memories.

The head is started as in ``tests/compare/test_ray_cluster.py`` (with its token in a ``$HOME``
of its own, which the driver shares) and stopped by ending the process this test started."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.compare.conftest import pschema, ray_head

GENERATIONS = ["generations", "population_touch", "--generations", "2", "--population", "2",
               "--noise", "0.3", "--format", "json"]


@pytest.fixture(scope="module")
def head() -> Iterator[tuple[str, Path]]:
    """A Ray head on 127.0.0.1 (token authentication), its own process; stopped afterwards."""
    with ray_head("token", prefix="pg") as c:
        yield c.address, c.home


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
