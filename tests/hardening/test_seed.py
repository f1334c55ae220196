"""The seed that runs is the seed recorded everywhere: ``config.resolved.yaml``,
``--print-config``, the manifest, the log and the run directory's hash; seeds of one variant
still group together in ``compare``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from pschema.cli import main
from pschema.log import read_log

GOOD = """id: tiny
robot: {scene: icub, perception: state, objects: [blue]}
stages:
  - name: babble
    end: {all_actions_tried: true, max_steps: 5}
"""


def _main(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    capsys.readouterr()
    try:
        main(list(argv))
        code = 0
    except SystemExit as exc:
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    return code, out, err


def test_the_seed_given_is_the_seed_recorded(tmp_path: Path, monkeypatch, capsys) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "good.yaml").write_text(GOOD)
    code, out, _ = _main(capsys, "run", "good.yaml", "--seed", "7", "--print-config")
    assert code == 0 and yaml.safe_load(out)["seed"] == 7
    runs = {}
    for seed in ("7", "8"):
        code, out, err = _main(capsys, "run", "good.yaml", "--seed", seed, "--format", "json")
        assert code == 0, err
        runs[seed] = Path(json.loads(out)["run_dir"])
    for seed, d in runs.items():
        assert yaml.safe_load((d / "config.resolved.yaml").read_text())["seed"] == int(seed)
        manifest = json.loads((d / "manifest.json").read_text())
        assert manifest["seed"] == int(seed)
        assert d.name.endswith(manifest["config_hash"][:8])
        assert read_log(d / "log.mcap").metadata["seed"] == seed
    m7, m8 = (json.loads((runs[s] / "manifest.json").read_text()) for s in ("7", "8"))
    assert m7["config_hash"] != m8["config_hash"]  # the seed is part of the config
    assert m7["variant_hash"] == m8["variant_hash"]  # ...but not of the variant
    code, out, _ = _main(capsys, "compare", str(runs["7"]), str(runs["8"]), "--format", "json")
    rows = json.loads(out)
    assert code == 0 and {r["variant"] for r in rows} == {"base"} and rows[0]["n"] == 2
