"""Output paths are tried, not guessed: a folder nothing can be written in is refused before
any work, whoever runs the command (root ignores mode bits; a read-only mount does not)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from pschema.errors import UsageError
from pschema.run.rundir import _not_writable, check_out_file, check_out_root


def test_a_folder_that_refuses_writes_is_reported_with_the_reason() -> None:
    # sysfs refuses new files even to root: the check tries, it does not read mode bits
    assert _not_writable(Path("/sys/kernel")) is not None
    assert _not_writable(Path("/tmp")) is None


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into a mode-0555 folder")
def test_a_read_only_folder_is_refused_for_run_dirs_and_files(tmp_path: Path) -> None:
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        with pytest.raises(UsageError, match=r"--out .*ro/runs: folder .*ro is not writable"):
            check_out_root(ro / "runs")
        with pytest.raises(UsageError, match=r"-o .*x.png: folder .*ro is not writable"):
            check_out_file(ro / "x.png", "-o", force=False)
    finally:
        ro.chmod(0o755)


def test_checking_a_new_file_creates_nothing(tmp_path: Path) -> None:
    check_out_file(tmp_path / "new.yaml", "-o", force=False)
    check_out_root(tmp_path / "runs")
    assert list(tmp_path.iterdir()) == []


def test_an_existing_file_is_replaced_only_with_force(tmp_path: Path) -> None:
    f = tmp_path / "x.png"
    f.write_bytes(b"old")
    with pytest.raises(UsageError, match="exists; give --force to overwrite it"):
        check_out_file(f, "-o", force=False)
    check_out_file(f, "-o", force=True)
