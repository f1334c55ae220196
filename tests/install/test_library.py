"""The shipped library found by name from any folder (issue: pschema as an installed tool):
curricula by name, includes next to the user's file then in the library, ablations, scenes,
``pschema list`` and ``pschema init``."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

import pschema.cli as cli
from pschema import library
from pschema.body.registry import make_embodiment
from pschema.curriculum import load_curriculum
from pschema.errors import CurriculumError
from pschema.run.api import execute, prepare

ROOT = Path(__file__).resolve().parents[2]


def run_main(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    with pytest.raises(SystemExit) as info:
        cli.main(list(argv))
        raise SystemExit(0)
    out = capsys.readouterr()
    return int(info.value.code or 0), out.out, out.err


@pytest.fixture()
def elsewhere(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A working directory outside the checkout, as a user's own folder."""
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_the_library_is_the_checkouts_curricula_and_scenes() -> None:
    assert library.root("curricula").resolve() == (ROOT / "curricula").resolve()
    assert library.root("scenes").resolve() == (ROOT / "scenes").resolve()
    want = sorted(p.stem for p in (ROOT / "curricula" / "ablations").glob("*.yaml"))
    assert library.ablations() == want
    assert "experiments/exp01_touch" in library.curricula()
    assert not [n for n in library.curricula() if n.startswith(("stages/", "ablations/"))]


@pytest.mark.parametrize("name", ["icub_stacking", "pschema:icub_stacking", "exp01_touch",
                                  "experiments/exp01_touch",
                                  "pschema:experiments/exp01_touch.yaml"])
def test_a_shipped_curriculum_loads_by_name_from_any_folder(elsewhere: Path, name: str) -> None:
    cur = load_curriculum(Path(name))
    expected = Path(name.removeprefix("pschema:")).stem
    assert cur.id == expected.removesuffix(".yaml")


def test_a_users_file_of_the_same_name_wins(elsewhere: Path) -> None:
    (elsewhere / "icub_stacking.yaml").write_text(
        "id: mine\nrobot: {scene: icub}\nstages: [{name: a, end: {max_steps: 3}}]\n")
    assert load_curriculum(Path("icub_stacking.yaml")).id == "mine"
    assert load_curriculum(Path("pschema:icub_stacking")).id == "icub_stacking"


def test_an_unknown_name_is_one_line_exit_2_with_a_suggestion(
    elsewhere: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, _, err = run_main(capsys, "validate", "exp01_tuch")
    assert code == 2
    assert err.count("\n") == 1
    assert err.startswith("Error: exp01_tuch: cannot read:")
    assert "did you mean 'exp01_touch'" in err


def test_a_missing_yaml_file_is_never_replaced_by_a_shipped_one(elsewhere: Path) -> None:
    for typo in ("exp01_touch.yaml", "mine/exp01_touch.yaml"):
        with pytest.raises(CurriculumError) as info:
            load_curriculum(Path(typo))
        assert str(info.value).startswith(f"{typo}: cannot read: no such file; did you mean "
                                          "'pschema:experiments/exp01_touch'?")
    assert load_curriculum(Path("pschema:experiments/exp01_touch")).id == "exp01_touch"


def _user(tmp: Path, include: str) -> Path:
    p = tmp / "mine.yaml"
    p.write_text(f"id: mine\nrobot: {{scene: icub, objects: [blue, red]}}\n"
                 f"stages:\n  - include: {include}\n    end: {{max_steps: 7}}\n")
    return p


def test_an_include_not_next_to_the_file_comes_from_the_library(elsewhere: Path) -> None:
    shipped = load_curriculum(ROOT / "curricula" / "experiments" / "exp01_touch.yaml").stages[1]
    stage = load_curriculum(_user(elsewhere, "stages/icub_touch.yaml")).stages[0]
    assert stage.name == shipped.name == "learning to touch"
    assert stage.caregiver == shipped.caregiver
    assert stage.end.max_steps == 7  # the user's keys still override the fragment's


def test_an_include_next_to_the_file_wins_unless_prefixed(elsewhere: Path) -> None:
    (elsewhere / "stages").mkdir()
    (elsewhere / "stages" / "icub_touch.yaml").write_text("name: my touch\nmode: play\n")
    assert load_curriculum(_user(elsewhere, "stages/icub_touch.yaml")).stages[0].name == "my touch"
    prefixed = load_curriculum(_user(elsewhere, "pschema:stages/icub_touch.yaml")).stages[0]
    assert prefixed.name == "learning to touch"


def test_a_missing_shipped_fragment_names_the_closest(elsewhere: Path) -> None:
    with pytest.raises(CurriculumError) as info:
        load_curriculum(_user(elsewhere, "pschema:stages/icub_tuch.yaml"))
    msg = str(info.value)
    assert msg.startswith("mine.yaml:4:14: stages.0.include: no shipped fragment")
    assert "did you mean 'pschema:stages/icub_touch.yaml'" in msg


def test_errors_in_a_shipped_fragment_cite_it_by_library_name(elsewhere: Path) -> None:
    with pytest.raises(CurriculumError) as info:
        load_curriculum(_user(elsewhere, "pschema:stages/icub_touch.yaml"),
                        overrides=["stages.0.constraints.objects=[purple]"])
    assert "unknown object 'purple'" in str(info.value)
    with pytest.raises(CurriculumError) as info:
        load_curriculum(_user(elsewhere, "stages/initial_learning.yaml"),
                        overrides=["stages.0.mode=sleep"])
    assert str(info.value).startswith("--set stages.0.mode=sleep")


@pytest.mark.parametrize("ablation", ["no_generalisation", "pschema:no_generalisation",
                                      "pschema:ablations/no_generalisation.yaml"])
def test_ablations_by_name_for_a_users_curriculum(elsewhere: Path, ablation: str) -> None:
    path = _user(elsewhere, "stages/icub_touch.yaml")
    assert load_curriculum(path).agent.generalisation is True
    assert load_curriculum(path, ablations=[ablation]).agent.generalisation is False


def test_user_scene_folders_come_before_the_shipped(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    mine = tmp_path / "myscenes"
    shutil.copytree(ROOT / "scenes", mine)
    xml = mine / "icub" / "scene.xml"
    text = xml.read_text()
    assert 'size="6 6 0.1"' in text
    xml.write_text(text.replace('size="6 6 0.1"', 'size="4 5 0.1"'))
    monkeypatch.setenv(library.SCENES_ENV, str(mine))
    assert library.scene_file("icub") == xml
    body = make_embodiment("icub", {}, "state", 0)
    assert list(body.model.geom("floor").size[:2]) == [4.0, 5.0]
    monkeypatch.delenv(library.SCENES_ENV)
    assert list(make_embodiment("icub", {}, "state", 0).model.geom("floor").size[:2]) == [6, 6]


def test_list_shows_what_is_shipped(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_main(capsys, "list", "ablations")
    assert code == 0
    assert [line.split()[0] for line in out.splitlines()] == library.ablations()
    code, out, _ = run_main(capsys, "list", "stages")
    names = [line.split()[0] for line in out.splitlines()]
    assert "pschema:stages/icub_touch.yaml" in names
    for n in names:  # every listed name is includable as shown
        assert library.shipped_file(n) is not None
    code, out, _ = run_main(capsys, "list", "curricula")
    for line in out.splitlines():
        assert load_curriculum(Path(line.split()[0])).description == line.split(None, 1)[1]
    code, _, err = run_main(capsys, "list", "robots")
    assert code == 2 and "unknown kind 'robots'" in err


@pytest.mark.parametrize("robot", ["icub", "adept", "planar3"])
def test_init_writes_a_curriculum_that_runs_and_learns_to_touch(
    elsewhere: Path, robot: str, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, err = run_main(capsys, "init", "exp", "--robot", robot)
    assert code == 0, err
    path = elsewhere / "exp" / "curriculum.yaml"
    assert f"wrote {Path('exp') / 'curriculum.yaml'}" in out
    text = path.read_text()
    assert text.startswith("#") and "pschema:stages/" in text
    assert load_curriculum(path).robot.scene == robot
    # As written (rendered perception); seeds 0-9 end by the condition for both robots in
    # both perception modes (checked by hand: 10/10 each).
    for seed in range(3):
        res = execute(prepare(path, seed=seed), elsewhere / "runs")
        assert res.status == "COMPLETED"
        touch = res.rows[-1]
        assert (touch["stage"], touch["end_reason"]) == ("learning to touch", "condition")
        assert touch["generalised"] >= 1


def test_init_keeps_an_existing_file(elsewhere: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (elsewhere / "curriculum.yaml").write_text("mine\n")
    code, _, err = run_main(capsys, "init")
    assert code == 2 and "already exists" in err and err.count("\n") == 1
    assert (elsewhere / "curriculum.yaml").read_text() == "mine\n"
    assert run_main(capsys, "init", "--force", "--robot", "adept")[0] == 0
    assert load_curriculum(elsewhere / "curriculum.yaml").robot.scene == "adept"
    code, _, err = run_main(capsys, "init", "x", "--robot", "pr2")
    assert code == 2 and "unknown robot 'pr2'" in err
