"""``pschema validate``: exit codes and output through the real ``main()`` wrapper."""

from __future__ import annotations

from pathlib import Path

import pytest
import typer
import yaml
from typer.testing import CliRunner

import pschema.cli as cli
from pschema.cli.validate import register

DATA = Path(__file__).parent / "data"


@pytest.fixture(autouse=True)
def _validate_registered(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(DATA)
    names = {c.name for c in cli.app.registered_commands}
    if "validate" not in names:
        register(cli.app)


def run_main(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    with pytest.raises(SystemExit) as info:
        cli.main(list(argv))
        raise SystemExit(0)
    out = capsys.readouterr()
    return int(info.value.code or 0), out.out, out.err


def test_valid_curriculum_prints_ok_with_stage_count_and_hash(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, out, err = run_main(capsys, "validate", "good.yaml")
    assert code == 0, err
    assert out.startswith("ok: tiny_touch (2 stages, hash ")
    assert len(out.strip().rsplit(" ", 1)[1].rstrip(")")) == 8


def test_print_writes_the_resolved_yaml_on_stdout(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run_main(
        capsys, "validate", "base.yaml", "--ablate", "no_stages", "--set", "seed=5", "--print"
    )
    assert code == 0, err
    data = yaml.safe_load(out)
    assert data["seed"] == 5 and len(data["stages"]) == 1
    assert err.startswith("ok: base (1 stage, hash ")


def test_invalid_curriculum_gives_one_error_line_and_exit_2(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, out, err = run_main(capsys, "validate", "bad_mode.yaml")
    assert code == 2
    assert out == ""
    assert err == (
        "Error: bad_mode.yaml:6:11: stages.0.mode: unknown stage mode 'plya'; did you mean 'play'?\n"
    )


def test_bad_override_and_bad_ablation_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_main(capsys, "validate", "base.yaml", "--set", "agent.generalisaton=0")
    assert code == 2
    assert err.startswith("Error: --set agent.generalisaton=0: agent.generalisaton: unknown key")
    code, _, err = run_main(capsys, "validate", "base.yaml", "--ablate", "no_stage")
    assert code == 2
    assert err.startswith("Error: --ablate no_stage: unknown ablation 'no_stage'; did you mean")


def test_missing_file_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_main(capsys, "validate", "nope.yaml")
    assert code == 2
    assert err.startswith("Error: nope.yaml: cannot read:")


def test_help_has_an_example() -> None:
    app = typer.Typer()

    @app.callback()
    def _root() -> None:
        """Root."""

    register(app)
    result = CliRunner().invoke(app, ["validate", "--help"])
    assert result.exit_code == 0
    assert "Example" in result.output and "--ablate" in result.output
