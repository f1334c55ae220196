"""The curriculum loader: every bad input gives one exact ``file:line:col: path:`` error."""

from __future__ import annotations

from pathlib import Path

import pytest

from pschema.curriculum import (
    Curriculum,
    config_hash,
    load_curriculum,
    load_thesis_results,
    resolved_yaml,
)
from pschema.curriculum.models import Mode, Region, SchemaKind, Timing
from pschema.errors import EXIT_USAGE, CurriculumError

DATA = Path(__file__).parent / "data"
REPO = Path(__file__).resolve().parents[2]
SCENES = {"icub", "adept"}


@pytest.fixture(autouse=True)
def _in_data_dir(monkeypatch: pytest.MonkeyPatch) -> None:
    # Error messages name files relative to the working directory.
    monkeypatch.chdir(DATA)


def error_of(name: str, **kw: object) -> str:
    with pytest.raises(CurriculumError) as info:
        load_curriculum(Path(name), known_scenes=SCENES, **kw)  # type: ignore[arg-type]
    assert info.value.exit_code == EXIT_USAGE
    message = str(info.value)
    assert "\n" not in message
    return message


# --------------------------------------------------------------------------- good files


def test_good_curriculum_loads_with_include_rules_and_enums() -> None:
    cur = load_curriculum(Path("good.yaml"), known_scenes=SCENES)
    assert isinstance(cur, Curriculum)
    assert [s.name for s in cur.stages] == ["initial learning", "learning to touch"]
    first, touch = cur.stages
    assert first.end.all_actions_tried and first.end.max_steps == 40  # include + override
    assert touch.mode is Mode.play
    place = touch.caregiver[0]
    assert place.when.kind == "stage_start"
    assert place.do.kind == "place" and place.do.place is not None
    assert place.do.place.region is Region.reachable
    assert place.do.place.timing is Timing.between
    after = touch.caregiver[1].when.after_action
    assert after is not None and after.schema_kind is SchemaKind.touching and after.new_schema
    assert touch.caregiver[1].times == 2
    say = touch.caregiver[2].do.say
    assert say is not None and say.tokens == ["this", "is", "touch"]
    assert touch.end.condition is not None and touch.end.condition.kind == "generalised_schema"
    assert touch.thesis_row is not None and touch.thesis_row.actions == 57


def test_include_is_relative_to_the_including_file_and_its_keys_override() -> None:
    cur = load_curriculum(Path("base.yaml"))
    warm = cur.stages[0]
    assert warm.name == "warm up"  # overrides the fragment's "initial learning"
    assert warm.end.max_steps == 30 and warm.end.all_actions_tried  # merged, not replaced
    assert [s.value for s in warm.constraints.senses or ()] == ["vision", "proprioception"]


def test_shipped_stage_fragment_and_ablations_load() -> None:
    cur = load_curriculum(Path("good.yaml"))
    for name in (
        "no_generalisation",
        "no_stages",
        "noisy_language",
        "drop_preconditions",
        "constrained_working_memory",
    ):
        load_curriculum(Path("good.yaml"), ablations=[name])
    assert (
        load_curriculum(Path("good.yaml"), ablations=["no_generalisation"]).agent.generalisation
        is False
    )
    wm = load_curriculum(Path("good.yaml"), ablations=["constrained_working_memory"]).agent
    assert (wm.working_memory, wm.working_memory_growth) == (3, 2)
    assert cur.agent.working_memory is None


# --------------------------------------------------------------------------- bad files


def test_yaml_syntax_error_gives_line_and_column() -> None:
    assert error_of("bad_syntax.yaml").startswith(
        "bad_syntax.yaml:5:7: syntax: expected ',' or ']'"
    )


def test_unknown_key_suggests_the_closest() -> None:
    assert error_of("bad_unknown_key.yaml") == (
        "bad_unknown_key.yaml:7:7: stages.0.end.max_step: unknown key 'max_step'; "
        "did you mean 'max_steps'?"
    )


def test_wrong_type_points_at_the_value() -> None:
    assert error_of("bad_type.yaml").startswith(
        "bad_type.yaml:2:7: seed: Input should be a valid integer"
    )


def test_unknown_scene_suggests_the_closest() -> None:
    assert error_of("bad_scene.yaml") == (
        "bad_scene.yaml:3:10: robot.scene: unknown scene 'icubb'; did you mean 'icub'?"
    )


def test_unknown_scene_is_not_checked_without_a_scene_list() -> None:
    assert load_curriculum(Path("bad_scene.yaml")).robot.scene == "icubb"


def test_unknown_stage_mode_suggests_the_closest() -> None:
    assert error_of("bad_mode.yaml") == (
        "bad_mode.yaml:6:11: stages.0.mode: unknown stage mode 'plya'; did you mean 'play'?"
    )


def test_unknown_trigger_suggests_the_closest() -> None:
    assert error_of("bad_trigger.yaml") == (
        "bad_trigger.yaml:8:16: stages.0.caregiver.0.when.after_acton: "
        "unknown trigger 'after_acton'; did you mean 'after_action'?"
    )


def test_unknown_response_suggests_the_closest() -> None:
    assert error_of("bad_response.yaml") == (
        "bad_response.yaml:10:11: stages.0.caregiver.0.do.plcae: "
        "unknown response 'plcae'; did you mean 'place'?"
    )


def test_rule_naming_an_object_not_in_the_robot_objects() -> None:
    assert error_of("bad_object.yaml") == (
        "bad_object.yaml:9:30: stages.0.caregiver.0.do.place.object: "
        "unknown object 'bleu' (not in robot.objects); did you mean 'blue'?"
    )


def test_goal_naming_an_unknown_observation_type() -> None:
    assert error_of("bad_goal.yaml") == (
        "bad_goal.yaml:9:17: stages.0.goals.0.0.type: "
        "unknown observation type 'holdign'; did you mean 'holding'?"
    )


def test_duplicate_key_reports_the_second_occurrence() -> None:
    assert error_of("bad_duplicate.yaml") == (
        "bad_duplicate.yaml:5:1: robot: duplicate key 'robot' (first at line 2)"
    )


def test_yaml_boolean_where_a_word_is_expected_asks_to_quote_it() -> None:
    assert error_of("bad_word.yaml").startswith(
        "bad_word.yaml:7:15: stages.0.constraints.words.0: "
        "YAML reads yes as a boolean where a word is expected; quote it: 'yes'"
    )


def test_error_inside_an_included_fragment_names_the_fragment_line() -> None:
    assert error_of("bad_include.yaml").startswith(
        "bad_fragment.yaml:4:14: stages.0.end.max_steps: Input should be a valid integer"
    )


def test_missing_include_suggests_a_file(tmp_path: Path) -> None:
    (tmp_path / "fragment.yaml").write_text((DATA / "fragment.yaml").read_text())
    (tmp_path / "c.yaml").write_text(
        "id: c\nrobot: {scene: icub}\nstages:\n  - include: fragmnt.yaml\n"
    )
    with pytest.raises(CurriculumError) as info:
        load_curriculum(tmp_path / "c.yaml")
    assert str(info.value).endswith(
        ":4:14: stages.0.include: no such file 'fragmnt.yaml'; did you mean 'fragment.yaml'?"
    )


def test_missing_required_key_points_at_its_parent(tmp_path: Path) -> None:
    (tmp_path / "c.yaml").write_text("id: c\nrobot:\n  objects: [blue]\nstages: [{name: a}]\n")
    with pytest.raises(CurriculumError) as info:
        load_curriculum(tmp_path / "c.yaml")
    assert str(info.value).endswith("c.yaml:2:1: robot.scene: missing required key 'scene'")


def test_goal_stage_without_goals_is_rejected(tmp_path: Path) -> None:
    (tmp_path / "c.yaml").write_text(
        "id: c\nrobot: {scene: icub}\nstages:\n  - name: a\n    mode: goal\n"
    )
    with pytest.raises(CurriculumError, match=r"c.yaml:5:11: stages.0.mode: a goal stage needs"):
        load_curriculum(tmp_path / "c.yaml")


# --------------------------------------------------------------------------- ablations


def test_ablation_merges_a_delta_and_targets_stages_by_name() -> None:
    cur = load_curriculum(Path("base.yaml"), ablations=["shorter_touch.yaml"])
    assert cur.agent.generalisation is False
    assert cur.stage("learning to touch").end.max_steps == 50
    assert cur.stage("learning to touch").end.saturation is not None  # merged, not replaced
    assert cur.stage("warm up").end.max_steps == 30


def test_ablation_with_an_unknown_key_names_the_ablation_file() -> None:
    assert error_of("base.yaml", ablations=["bad_ablation_key.yaml"]) == (
        "bad_ablation_key.yaml:3:3: agent.generalisaton: unknown key 'generalisaton'; "
        "did you mean 'generalisation'?"
    )


def test_ablation_targeting_an_unknown_stage_suggests_the_closest() -> None:
    assert error_of("base.yaml", ablations=["bad_ablation_stage.yaml"]) == (
        "bad_ablation_stage.yaml:2:3: stages.learning to tuch: unknown stage "
        "'learning to tuch'; did you mean 'learning to touch'?"
    )


def test_unknown_ablation_name_suggests_a_shipped_one() -> None:
    message = error_of("base.yaml", ablations=["no_generalization"])
    assert message.startswith(
        "--ablate no_generalization: unknown ablation 'no_generalization'; "
        "did you mean 'no_generalisation'?"
    )


def test_ablation_dir_is_where_names_are_looked_up() -> None:
    cur = load_curriculum(Path("base.yaml"), ablations=["shorter_touch"], ablation_dir=DATA)
    assert cur.stage("learning to touch").end.max_steps == 50


def test_no_stages_collapses_into_one_stage_with_the_union() -> None:
    cur = load_curriculum(Path("base.yaml"), ablations=["no_stages"])
    (only,) = cur.stages
    assert only.name == "warm up + learning to touch"
    assert only.constraints.objects == ["blue"]
    assert only.constraints.senses is None  # "learning to touch" has every sense
    assert len(only.caregiver) == 2
    assert only.end.max_steps == 230 and only.thesis_row is None


def test_noisy_language_sets_noise_on_every_say_rule() -> None:
    cur = load_curriculum(Path("base.yaml"), ablations=["noisy_language"])
    say = cur.stage("learning to touch").caregiver[1].do.say
    assert say is not None and say.noise is not None
    assert say.noise.probability == 0.5 and say.noise.words == ["this", "is"]


# --------------------------------------------------------------------------- --set


def test_set_indexes_lists_by_position_and_by_stage_name() -> None:
    cur = load_curriculum(
        Path("base.yaml"),
        overrides=["stages.1.end.max_steps=20", "stages.warm up.end.max_steps=7", "seed=4"],
    )
    assert cur.stages[1].end.max_steps == 20
    assert cur.stages[0].end.max_steps == 7
    assert cur.seed == 4


def test_set_value_is_parsed_as_yaml() -> None:
    cur = load_curriculum(
        Path("base.yaml"),
        overrides=["agent.generalisation=false", "robot.objects=[blue, red, 'no']"],
    )
    assert cur.agent.generalisation is False
    assert cur.robot.objects == ["blue", "red", "no"]


def test_set_with_an_unknown_key_suggests_the_closest() -> None:
    assert error_of("base.yaml", overrides=["stages.0.end.max_stepz=3"]) == (
        "--set stages.0.end.max_stepz=3: stages.0.end.max_stepz: unknown key 'max_stepz'; "
        "did you mean 'max_steps'?"
    )


def test_set_with_an_unknown_stage_name_suggests_the_closest() -> None:
    assert error_of("base.yaml", overrides=["stages.learning to tuch.end.max_steps=1"]) == (
        "--set stages.learning to tuch.end.max_steps=1: stages.learning to tuch: "
        "unknown stage 'learning to tuch'; did you mean 'learning to touch'?"
    )


def test_set_without_equals_is_an_error() -> None:
    assert error_of("base.yaml", overrides=["seed"]) == "--set seed: expected dotted.key=value"


# --------------------------------------------------------------------------- resolved config


def test_resolved_yaml_round_trips_through_load(tmp_path: Path) -> None:
    cur = load_curriculum(
        Path("good.yaml"), ablations=["no_stages", "noisy_language"], overrides=["seed=9"]
    )
    out = tmp_path / "resolved.yaml"
    out.write_text(resolved_yaml(cur))
    again = load_curriculum(out)
    assert again == cur
    assert config_hash(again) == config_hash(cur)
    assert resolved_yaml(again) == resolved_yaml(cur)


def test_resolved_yaml_quotes_words_yaml_would_read_as_booleans(tmp_path: Path) -> None:
    cur = load_curriculum(Path("base.yaml"), overrides=["stages.1.constraints.words=['no', touch]"])
    out = tmp_path / "r.yaml"
    out.write_text(resolved_yaml(cur))
    assert load_curriculum(out).stages[1].constraints.words == ["no", "touch"]


def test_config_hash_is_stable_and_changes_with_the_config() -> None:
    a = config_hash(load_curriculum(Path("good.yaml")))
    assert a == config_hash(load_curriculum(Path("good.yaml")))
    assert len(a) == 64 and int(a, 16) >= 0
    assert a != config_hash(load_curriculum(Path("good.yaml"), overrides=["seed=1"]))


def test_thesis_results_are_shipped() -> None:
    tables = load_thesis_results()
    assert tables["table_5_4"]["rows"][-1]["stage"] == "stacking objects"
    assert tables["table_5_3"]["rows"][0]["schemas"] == 111
    assert (REPO / "pschema" / "data" / "thesis_results.yaml").is_file()


RULE_BASE = "id: x\nrobot: {scene: icub, objects: [blue]}\nstages:\n  - name: a\n    caregiver:\n"


@pytest.mark.parametrize(
    ("rule", "expected"),
    [
        (
            "      - when: {every: 2, step: 3}\n        do: {remove: {object: blue}}\n",
            "c.yaml:6:15: stages.0.caregiver.0.when: a trigger needs exactly one key, got 2",
        ),
        (
            "      - when: {every: 2}\n        do: {move: {object: blue, at: {weightd: {a: 1}}}}\n",
            "c.yaml:7:40: stages.0.caregiver.0.do.move.at.weightd: unknown key 'weightd'; "
            "did you mean 'weighted'?",
        ),
        (
            "      - when: {every: 2}\n        do: {move: {object: blue, timing: durin}}\n",
            "c.yaml:7:43: stages.0.caregiver.0.do.move.timing: unknown timing 'durin'; "
            "did you mean 'during'?",
        ),
        (
            "      - when: {robot_touches: red}\n        do: {remove: {object: blue}}\n",
            "c.yaml:6:31: stages.0.caregiver.0.when.robot_touches: unknown object 'red'",
        ),
    ],
)
def test_rule_errors_point_at_the_offending_node(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, rule: str, expected: str
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("c.yaml").write_text(RULE_BASE + rule)
    with pytest.raises(CurriculumError) as info:
        load_curriculum(Path("c.yaml"))
    assert str(info.value).startswith(expected)


def test_the_documented_example_is_valid(tmp_path: Path) -> None:
    doc = (REPO / "docs" / "CURRICULUM.md").read_text()
    example = doc.split("## A small annotated example", 1)[1].split("```yaml\n", 1)[1]
    (tmp_path / "stages").mkdir()
    (tmp_path / "stages" / "initial_learning.yaml").write_text(
        (REPO / "curricula" / "stages" / "initial_learning.yaml").read_text()
    )
    (tmp_path / "example.yaml").write_text(example.split("```", 1)[0])
    cur = load_curriculum(tmp_path / "example.yaml", known_scenes=SCENES)
    assert [s.name for s in cur.stages] == ["initial learning", "learning to touch"]
    assert cur.stages[0].end.max_steps == 300
