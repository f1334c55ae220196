"""Every YAML block in docs/*.md is YAML, and every one that is a robot spec, a curriculum or
an ablation validates with the loader pschema uses (a block that is only a fragment of one, a
few keys to show a section, is neither and is only parsed)."""

from __future__ import annotations

import re
import shutil
from pathlib import Path
from typing import Any

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
FENCE = re.compile(r"^```yaml[^\n]*\n(.*?)^```", re.S | re.M)


def _blocks() -> list[tuple[str, str]]:
    out = []
    for md in sorted(DOCS.glob("*.md")):
        text = md.read_text()
        for m in FENCE.finditer(text):
            line = text.count("\n", 0, m.start()) + 2
            out.append((f"{md.name}:{line}", m.group(1)))
    return out


BLOCKS = _blocks()


def kind(doc: Any) -> str:
    """What a block claims to be, from its top-level keys."""
    if not isinstance(doc, dict):
        return "fragment"
    if isinstance(doc.get("stages"), list):
        return "curriculum"
    if isinstance(doc.get("stages"), dict) or set(doc) <= {"agent", "collapse_stages"}:
        return "ablation"
    if "actions" in doc and "name" in doc:
        return "robot"
    if {"actions", "perception", "body"} & set(doc) and set(doc) <= ROBOT_KEYS:
        return "robot sections"
    return "fragment"


ROBOT_KEYS = {"name", "description", "params", "actions", "perception", "body", "table",
              "hook", "objects", "start_poses", "motion_steps"}


def _merge(base: Any, delta: Any) -> Any:
    if isinstance(base, dict) and isinstance(delta, dict):
        return {**base, **{k: _merge(base.get(k), v) for k, v in delta.items()}}
    return delta


def test_the_docs_have_robot_curriculum_and_ablation_blocks() -> None:
    kinds = [kind(yaml.safe_load(b)) for _, b in BLOCKS]
    for k in ("robot", "robot sections", "curriculum", "ablation"):
        assert k in kinds, k


@pytest.mark.parametrize(("where", "block"), BLOCKS, ids=[w for w, _ in BLOCKS])
def test_doc_yaml_block_validates(where: str, block: str, tmp_path: Path,
                                  monkeypatch: pytest.MonkeyPatch) -> None:
    doc = yaml.safe_load(block)  # every block is YAML at all
    k = kind(doc)
    if k in ("robot", "robot sections"):
        from pschema.body.spec import load_robot_spec

        f = tmp_path / "robot.yaml"
        if k == "robot sections":  # sections of a spec: in place of the shipped robot's
            shipped = "icub" if "gaze" in (doc.get("perception") or {}) else "planar3"
            base = yaml.safe_load((ROOT / "scenes" / shipped / "robot.yaml").read_text())
            f.write_text(yaml.safe_dump(_merge(base, doc), sort_keys=False))
        else:
            f.write_text(block)
        spec = load_robot_spec(f)
        assert spec.name == (doc.get("name") or base["name"])
    elif k == "curriculum":
        from pschema.curriculum import load_curriculum

        # a scene named by path (./myarm) is a copy of planar3 next to the curriculum
        scene = str((doc.get("robot") or {}).get("scene", ""))
        if scene.startswith("./"):
            shutil.copytree(ROOT / "scenes" / "common", tmp_path / "common")
            shutil.copytree(ROOT / "scenes" / "planar3", tmp_path / scene[2:])
            monkeypatch.chdir(tmp_path)
        f = tmp_path / "curriculum.yaml"
        f.write_text(block)
        cur = load_curriculum(f)
        assert cur.id == doc["id"]
    elif k == "ablation":
        from pschema.run.api import prepare

        f = tmp_path / "ablation.yaml"
        f.write_text(block)
        job = prepare(Path("exp01_touch"), ablations=[str(f)], perception="state")
        assert job.curriculum.id


def test_a_broken_spec_block_would_fail(tmp_path: Path) -> None:
    """The check bites: the old ROBOTS.md line (an unquoted comma in a flow mapping) is an
    error naming the key it made."""
    from pschema.body.spec import load_robot_spec
    from pschema.errors import CurriculumError

    robot = next(b for _, b in BLOCKS if kind(yaml.safe_load(b)) == "robot"
                 and "table_size" in b and "image_size" in b)
    bad = robot.replace('doc: "table width and depth (m)"', "doc: table width and depth, m")
    assert bad != robot
    f = tmp_path / "robot.yaml"
    f.write_text(bad)
    with pytest.raises(CurriculumError, match=r"robot\.yaml:\d+:\d+: params\.table_size"):
        load_robot_spec(f)
