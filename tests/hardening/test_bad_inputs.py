"""A table of bad inputs a new user gives — curricula, options, memory files, logs, paths.

Each is run through the real entry point (``pschema.cli.main``) in a fresh folder and must
give exactly one error line (the one in the table), its exit code (2 unless the table says
otherwise, docs in ``pschema --help``) and create nothing: no run directory, no sweep, no
plot, no stray file.
"""

from __future__ import annotations

import json
import os
import shutil
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest

from pschema.cli import main

ROOT = Path(__file__).resolve().parents[2]
GOLDEN_LOG = ROOT / "tests/golden/small.mcap"

GOOD = """id: tiny
robot: {scene: icub, perception: state, objects: [blue]}
stages:
  - name: babble
    end: {all_actions_tried: true, max_steps: 5}
"""
ADEPT = """id: arm
robot: {scene: adept, perception: state, objects: [blue]}
stages:
  - name: babble
    end: {all_actions_tried: true, max_steps: 5}
"""


def _with(text: str, old: str, new: str) -> str:
    assert old in text
    return text.replace(old, new, 1)


def _rule(do: str, when: str = "{stage_start: true}") -> str:
    return _with(GOOD, "    end:", f"    caregiver:\n      - when: {when}\n        do: {do}\n    end:")


@dataclass(frozen=True)
class Case:
    id: str
    argv: tuple[str, ...]
    first_line: str
    code: int = 2
    files: tuple[tuple[str, str | bytes], ...] = ()
    setup: Callable[[Path, Path], None] | None = None  # (folder, a valid memory.json)
    env: tuple[tuple[str, str], ...] = ()  # environment variables set for the case


def c(id: str, argv: str, first_line: str, code: int = 2, setup=None,
      env: dict[str, str] | None = None, **files: str | bytes) -> Case:
    return Case(id, tuple(argv.split()), first_line, code,
                tuple((k.replace("__", "."), v) for k, v in files.items()), setup,
                tuple((env or {}).items()))


def _memory(edit: Callable[[dict], object]) -> Callable[[Path, Path], None]:
    def setup(folder: Path, valid: Path) -> None:
        data = json.loads(valid.read_text())
        edit(data)
        (folder / "mem.json").write_text(json.dumps(data))
    return setup


def _set(path: str, value: object) -> Callable[[dict], None]:
    def edit(d: dict) -> None:
        *head, last = path.split(".")
        for p in head:
            d = d[int(p)] if isinstance(d, list) else d[p]
        if value is _DEL:
            del d[last]  # type: ignore[arg-type]
        else:
            d[int(last) if isinstance(d, list) else last] = value  # type: ignore[index]
    return edit


_DEL = object()


def _truncated_log(folder: Path, _: Path) -> None:
    data = GOLDEN_LOG.read_bytes()
    (folder / "cut.mcap").write_bytes(data[: len(data) // 2])


def _log_copy(folder: Path, _: Path) -> None:
    shutil.copy(GOLDEN_LOG, folder / "log.mcap")


def _partial_log(folder: Path, _: Path) -> None:
    (folder / "run").mkdir()
    shutil.copy(GOLDEN_LOG, folder / "run" / "log.mcap.partial")


def _log_from_lost_memory(folder: Path, _: Path) -> None:
    """A log whose metadata says it started from a memory file that is gone."""
    from pschema.log.reader import read_log
    from pschema.log.writer import Recorder

    log = read_log(GOLDEN_LOG)
    rec = Recorder(folder / "log.mcap", metadata={**log.metadata,
                                                  "from_memory": "/nowhere/memory.json"},
                   attachments=log.attachments)
    rec.close("complete")


def _plain_mcap(folder: Path, _: Path) -> None:
    from mcap.writer import Writer

    with open(folder / "other.mcap", "wb") as f:
        w = Writer(f)
        w.start()
        try:
            sid = w.register_schema("s", "jsonschema", b"{}")
            ch = w.register_channel("/x", "json", sid)
            w.add_message(ch, 0, b"{}", 0)
        finally:
            w.finish()


def _robot(old: str, new: str) -> Callable[[Path, Path], None]:
    """A user's robot folder ``myarm`` (a copy of planar3) with one edit to its robot.yaml."""
    def setup(folder: Path, _: Path) -> None:
        shutil.copytree(ROOT / "scenes" / "planar3", folder / "myarm")
        shutil.copytree(ROOT / "scenes" / "common", folder / "common")
        spec = folder / "myarm" / "robot.yaml"
        spec.write_text(_with(spec.read_text(), old, new))
    return setup


def _scene_xml(old: str, new: str, common: bool = True) -> Callable[[Path, Path], None]:
    """``myarm`` (a copy of planar3) with one edit to its scene.xml; ``common=False``: the
    ``../common`` folder its scene.xml includes is not there."""
    def setup(folder: Path, _: Path) -> None:
        shutil.copytree(ROOT / "scenes" / "planar3", folder / "myarm")
        if common:
            shutil.copytree(ROOT / "scenes" / "common", folder / "common")
        xml = folder / "myarm" / "scene.xml"
        xml.write_text(_with(xml.read_text(), old, new))
    return setup


def _fifo(name: str) -> Callable[[Path, Path], None]:
    def setup(folder: Path, _: Path) -> None:
        shutil.copy(GOLDEN_LOG, folder / "log.mcap")
        os.mkfifo(folder / name)
    return setup


def _target_folder(folder: Path, _: Path) -> None:
    (folder / "exp" / "curriculum.yaml").mkdir(parents=True)


def _broken_link(folder: Path, _: Path) -> None:
    (folder / "good.yaml").write_text(GOOD)
    (folder / "gone").symlink_to(folder / "nowhere")


def _folder_of_runs(folder: Path, _: Path) -> None:
    for run in ("20260101T000000Z-aaaaaaaa", "20260102T000000Z-bbbbbbbb"):
        (folder / "runs" / "exp" / run).mkdir(parents=True)
        shutil.copy(GOLDEN_LOG, folder / "runs" / "exp" / run / "log.mcap")


def _log_and_file(folder: Path, _: Path) -> None:
    shutil.copy(GOLDEN_LOG, folder / "log.mcap")
    (folder / "x.png").write_bytes(b"old plot")
    (folder / "s.yaml").write_text("old: session\n")


_BOMB = "id: bomb\na: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{b}: &{b} [{', '.join([f'*{a}'] * 9)}]\n" for a, b in zip("abcdefg", "bcdefgh", strict=True))
_DEEP = "id: deep\nx: " + "[" * 70 + "]" * 70 + "\n"
_BIG = "id: big\nx: \"" + "a" * (1 << 20) + "\"\n"
_INTERACTIVE = _with(GOOD, "  - name: babble\n", "  - name: babble\n    caregiver: interactive\n")


CASES = [
    # ---- curricula: shape ------------------------------------------------------------
    c("syntax", "validate bad.yaml", "Error: bad.yaml:3:1: syntax: expected ',' or '}', but got '<stream end>' (while parsing a flow mapping at line 2)",
      bad__yaml="id: tiny\nrobot: {scene: icub\n"),
    c("unknown-key", "validate bad.yaml", "Error: bad.yaml:3:1: stagez: unknown key 'stagez'; did you mean 'stages'?", bad__yaml=_with(GOOD, "stages:", "stagez:")),
    c("wrong-type", "validate bad.yaml", "Error: bad.yaml:5:47: stages.0.end.max_steps: Input should be a valid integer, unable to parse string as an integer", bad__yaml=_with(GOOD, "max_steps: 5", "max_steps: lots")),
    c("zero-steps", "validate bad.yaml", "Error: bad.yaml:5:47: stages.0.end.max_steps: Input should be greater than or equal to 1", bad__yaml=_with(GOOD, "max_steps: 5", "max_steps: 0")),
    c("unknown-scene", "validate bad.yaml", "Error: bad.yaml:2:16: robot.scene: unknown scene 'icb'; did you mean 'icub'?", bad__yaml=_with(GOOD, "scene: icub", "scene: icb")),
    c("unknown-mode", "validate bad.yaml", "Error: bad.yaml:5:11: stages.0.mode: unknown stage mode 'playy'; did you mean 'play'?", bad__yaml=_with(GOOD, "    end:", "    mode: playy\n    end:")),
    c("unknown-trigger", "validate bad.yaml", "Error: bad.yaml:6:16: stages.0.caregiver.0.when.stage_strat: unknown trigger 'stage_strat'; did you mean 'stage_start'?", bad__yaml=_rule("{say: {words: hi}}", "{stage_strat: true}")),
    c("unknown-response", "validate bad.yaml", "Error: bad.yaml:7:14: stages.0.caregiver.0.do.shout: unknown response 'shout'; expected one of: place, move, remove, fetch, say, interfere, request_goal, other_agent, ask", bad__yaml=_rule("{shout: {words: hi}}")),
    c("unknown-object", "validate bad.yaml", "Error: bad.yaml:7:30: stages.0.caregiver.0.do.place.object: unknown object 'purple' (not in robot.objects); expected one of: blue", bad__yaml=_rule("{place: {object: purple}}")),
    c("yaml-bool-word", "validate bad.yaml", "Error: bad.yaml:7:27: stages.0.caregiver.0.do.say.words: YAML reads no as a boolean where a word is expected; quote it: 'no'", bad__yaml=_rule("{say: {words: no}}")),
    c("probability", "validate bad.yaml", "Error: bad.yaml:7:22: stages.0.caregiver.0.probability: Input should be less than or equal to 1", bad__yaml=_with(_rule("{say: {words: hi}}"), "do: {say", "probability: 2\n        do: {say")),
    c("goal-type", "validate bad.yaml", "Error: bad.yaml:6:21: stages.0.goals.0.0.type: unknown observation type 'juggling'; did you mean 'holding'?", bad__yaml=_with(GOOD, "    end:", "    mode: goal\n    goals: [[{type: juggling}]]\n    end:")),
    c("goal-without-goals", "validate bad.yaml", "Error: bad.yaml:5:11: stages.0.mode: a goal stage needs goals, a request_goal caregiver rule or an other_agent act to imitate", bad__yaml=_with(GOOD, "    end:", "    mode: goal\n    end:")),
    c("duplicate-stage", "validate bad.yaml", "Error: bad.yaml:6:11: stages.1.name: duplicate stage name 'babble'", bad__yaml=GOOD + "  - name: babble\n"),
    c("bad-id", "validate bad.yaml", "Error: bad.yaml:1:5: id: String should match pattern '^[a-z0-9_]+$'", bad__yaml=_with(GOOD, "id: tiny", "id: Tiny Run")),
    c("no-stages", "validate bad.yaml", "Error: bad.yaml:3:9: stages: List should have at least 1 item after validation, not 0", bad__yaml="id: tiny\nrobot: {scene: icub}\nstages: []\n"),
    c("missing-robot", "validate bad.yaml", "Error: bad.yaml:1:1: robot: missing required key 'robot'", bad__yaml="id: tiny\nstages: [{name: a}]\n"),
    c("top-level-list", "validate bad.yaml", "Error: bad.yaml:1:1: (top level): expected a mapping of keys", bad__yaml="- a\n- b\n"),
    c("empty-file", "validate bad.yaml", "Error: bad.yaml:1:1: (top level): the file is empty", bad__yaml=""),
    c("not-utf8", "validate bad.yaml", "Error: bad.yaml:2:17: not UTF-8 (byte 0xe9); save the file as UTF-8", bad__yaml=b"id: tiny\ndescription: caf\xe9\n"),
    c("missing-file", "validate nope.yaml", "Error: nope.yaml: cannot read: no such file (see: pschema list curricula)"),
    c("a-directory", "validate sub", "Error: sub: cannot read: is a directory, not a YAML file", sub__keep="x"),
    c("include-missing", "validate bad.yaml", "Error: bad.yaml:4:14: stages.0.include: no such file 'stages/nope.yaml'; did you mean 'stages/icub_touch.yaml'?", bad__yaml=_with(GOOD, "  - name: babble\n", "  - include: stages/nope.yaml\n    name: babble\n")),
    c("unknown-ablation", "validate good.yaml --ablate no_generalisatoin", "Error: --ablate no_generalisatoin: unknown ablation 'no_generalisatoin'; did you mean 'no_generalisation'? (looked in pschema:ablations)", good__yaml=GOOD),
    c("set-no-equals", "validate good.yaml --set seed", "Error: --set seed: expected dotted.key=value", good__yaml=GOOD),
    c("set-unknown-stage", "validate good.yaml --set stages.bable.end.max_steps=3", "Error: --set stages.bable.end.max_steps=3: stages.bable: unknown stage 'bable'; did you mean 'babble'?", good__yaml=GOOD),
    c("set-unknown-key", "validate good.yaml --set agent.generalization=false", "Error: --set agent.generalization=false: agent.generalization: unknown key 'generalization'; did you mean 'generalisation'?", good__yaml=GOOD),
    # ---- curricula: against the scene -----------------------------------------------
    c("param-unknown", "validate bad.yaml", "Error: bad.yaml:2:81: robot.params.gaze_stp_deg: unknown icub scene parameter 'gaze_stp_deg'; did you mean 'gaze_step_deg'?", bad__yaml=_with(GOOD, "objects: [blue]}", "objects: [blue], params: {gaze_stp_deg: 4}}")),
    c("param-type", "validate bad.yaml", "Error: bad.yaml:2:74: robot.params.depth: icub scene parameter 'depth' must be bool, not 3", bad__yaml=_with(GOOD, "objects: [blue]}", "objects: [blue], params: {depth: 3}}")),
    c("param-colour", "validate bad.yaml", "Error: bad.yaml:2:83: robot.params.objects.1: no 'pink' block in the scenes; expected one of: blue, red, green, orange, purple (see docs/BODY.md, Colours)", bad__yaml=_with(GOOD, "objects: [blue]}", "objects: [blue], params: {objects: [blue, pink]}}")),
    c("param-impossible", "validate bad.yaml", "Error: bad.yaml:2:83: robot.params.grid_step_deg: the adept scene cannot be built with these parameters: configuration move(j1=2.44, j2=0.61) puts the finger outside the camera image; change robot.params (the defaults are in docs/BODY.md)", bad__yaml=_with(ADEPT, "objects: [blue]}", "objects: [blue], params: {grid_step_deg: 5}}")),
    c("object-not-in-scene", "validate bad.yaml", "Error: bad.yaml:2:57: robot.objects.1: object 'orange' is not in the icub scene (its blocks: blue, red, green); add it to robot.params.objects (see docs/BODY.md, Colours)", bad__yaml=_with(GOOD, "objects: [blue]}", "objects: [blue, orange]}")),
    c("location-far-99", "validate bad.yaml", "Error: bad.yaml:7:40: stages.0.caregiver.0.do.place.at: unknown location 'far-99' in the icub scene (it has near-1..near-19 and far-1..far-28, 'random', 'random_unused' and 'random_used')", bad__yaml=_rule("{place: {object: blue, at: far-99}}")),
    c("location-weighted", "validate bad.yaml", "Error: bad.yaml:7:69: stages.0.caregiver.0.do.place.at.weighted.left: unknown location 'left' in the icub scene (it has near-1..near-19 and far-1..far-28, 'random', 'random_unused' and 'random_used')", bad__yaml=_rule("{place: {object: blue, at: {weighted: {near-1: 1, left: 2}}}}")),
    c("fetch-location", "validate bad.yaml", "Error: bad.yaml:7:26: stages.0.caregiver.0.do.fetch.to: unknown location 'table-edge' in the icub scene (it has near-1..near-19 and far-1..far-28, 'random', 'random_unused' and 'random_used')", bad__yaml=_rule("{fetch: {to: table-edge}}")),
    c("unknown-action", "validate bad.yaml", "Error: bad.yaml:5:36: stages.0.constraints.actions.1: unknown action 'push' for the icub scene; expected one of: reach, press, grasp, release, target", bad__yaml=_with(GOOD, "    end:", "    constraints: {actions: [reach, push]}\n    end:")),
    c("after-action-kind", "validate bad.yaml", "Error: bad.yaml:6:37: stages.0.caregiver.0.when.after_action.kind: unknown action 'poke' for the icub scene; expected one of: reach, press, grasp, release", bad__yaml=_rule("{say: {words: hi}}", "{after_action: {kind: poke}}")),
    c("generalised-reach", "validate bad.yaml", "Error: bad.yaml:5:52: stages.0.end.condition.generalised_schema.action: no generalised schema of the icub scene has action 'reach' ('reach' has parameters, so its generalised schemas have action 'target'); one of: target, press, grasp, release", bad__yaml=_with(GOOD, "all_actions_tried: true,", "condition: {generalised_schema: {action: reach}},")),
    c("generalised-unknown", "validate bad.yaml", "Error: bad.yaml:5:52: stages.0.end.condition.generalised_schema.action: no generalised schema of the icub scene has action 'wave'; one of: target, press, grasp, release", bad__yaml=_with(GOOD, "all_actions_tried: true,", "condition: {generalised_schema: {action: wave}},")),
    c("generalised-not-in-stage", "validate bad.yaml", "Error: bad.yaml:6:52: stages.0.end.condition.generalised_schema.action: action 'grasp' cannot be generalised in this stage: none of its constraints.actions (press) produces it", bad__yaml=_with(GOOD, "    end: {all_actions_tried: true,", "    constraints: {actions: [press]}\n    end: {condition: {generalised_schema: {action: grasp}},")),
    c("adept-reach", "validate bad.yaml", "Error: bad.yaml:5:52: stages.0.end.condition.generalised_schema.action: no generalised schema of the adept scene has action 'move' ('move' has parameters, so its generalised schemas have action 'target'); one of: target", bad__yaml=_with(ADEPT, "all_actions_tried: true,", "condition: {generalised_schema: {action: move}},")),
    # ---- run / compare options --------------------------------------------------------
    c("seed-negative", "run good.yaml --seed -1", "Error: --seed must be 0 or more, not -1", good__yaml=GOOD),
    c("set-seed-negative", "run good.yaml --set seed=-1", "Error: --set seed=-1: seed: Input should be greater than or equal to 0", good__yaml=GOOD),
    c("print-config-seed-negative", "run good.yaml --seed -3 --print-config", "Error: --seed must be 0 or more, not -3", good__yaml=GOOD),
    c("perception", "run good.yaml --perception camera", "Error: --perception must be 'rendered' or 'state', not 'camera'", good__yaml=GOOD),
    c("out-is-a-file", "run good.yaml --out good.yaml", "Error: --out good.yaml: is a file, not a folder", good__yaml=GOOD),
    c("out-missing-parent", "run good.yaml --out nowhere/runs", "Error: --out nowhere/runs: folder nowhere does not exist; create it first (only the last folder of the path is created)", good__yaml=GOOD),
    c("run-missing-curriculum", "run nope.yaml", "Error: nope.yaml: cannot read: no such file (see: pschema list curricula)"),
    c("run-from-memory-missing", "run good.yaml --from-memory nope.json", "Error: nope.json: cannot read memory file (No such file or directory)", good__yaml=GOOD),
    c("compare-executor", "compare good.yaml --executor threads", "Error: unknown executor 'threads'; expected one of: process, ray, serial", good__yaml=GOOD),
    c("compare-jobs", "compare good.yaml --jobs 0 --executor process", "Error: --jobs must be at least 1, not 0", good__yaml=GOOD),
    c("compare-seeds", "compare good.yaml --seeds 0", "Error: --seeds must be at least 1, not 0", good__yaml=GOOD),
    c("compare-format", "compare good.yaml --format xml", "Error: unknown format 'xml'; expected one of: csv, json, markdown, table", good__yaml=GOOD),
    c("compare-two-yaml", "compare good.yaml other.yaml", "Error: give one curriculum file, or only run directories / logs (got 2 YAML file(s) among 2 inputs)", good__yaml=GOOD, other__yaml=GOOD),
    c("compare-ablate-twice", "compare good.yaml --ablate no_generalisation --ablate no_generalisation", "Error: ablation 'no_generalisation' given twice", good__yaml=GOOD),
    c("compare-bad-variant", "compare good.yaml --ablate no_stagez", "Error: --ablate no_stagez: unknown ablation 'no_stagez'; did you mean 'no_stages'? (looked in pschema:ablations)", good__yaml=GOOD),
    c("compare-out-file", "compare good.yaml --out good.yaml", "Error: --out good.yaml: is a file, not a folder", good__yaml=GOOD),
    c("compare-seeds-on-runs", "compare sub --seeds 3", "Error: --seeds needs a curriculum file; runs given as directories or logs are only tabulated", sub__keep="x"),
    c("compare-perception", "compare good.yaml --perception camera", "Error: --perception must be 'rendered' or 'state', not 'camera'", good__yaml=GOOD),
    c("compare-seed-set-negative", "compare good.yaml --set seed=-2", "Error: --set seed=-2: seed: Input should be greater than or equal to 0", good__yaml=GOOD),
    # ---- memory files -----------------------------------------------------------------
    c("memory-invalid-json", "run good.yaml --from-memory mem.json", "Error: mem.json:1:12: invalid JSON (Expecting value)", good__yaml=GOOD, mem__json="{\"format\": "),
    c("memory-not-pschema", "run good.yaml --from-memory mem.json", "Error: mem.json: not a pschema memory file (no format: 'pschema.memory')", good__yaml=GOOD, mem__json="[1, 2]"),
    c("memory-newer", "run good.yaml --from-memory mem.json", "Error: mem.json: memory format version 9 is newer than this pschema understands (1); upgrade pschema", setup=_memory(_set("version", 9)), good__yaml=GOOD),
    c("memory-missing-post", "run good.yaml --from-memory mem.json", "Error: mem.json: schemas[2].post: missing", setup=_memory(_set("schemas.2.post", _DEL)), good__yaml=GOOD),
    c("memory-dangling-parent", "run good.yaml --from-memory mem.json", "Error: mem.json: schemas[1].parent: no schema 999 to derive from (the file has schemas 0..29)", setup=_memory(_set("schemas.1.parent", 999)), good__yaml=GOOD),
    c("memory-action-name", "run good.yaml --from-memory mem.json", "Error: mem.json: schemas[0].action.name: input should be a valid string, not 42", setup=_memory(_set("schemas.0.action.name", 42)), good__yaml=GOOD),
    c("memory-schemas-oops", "run good.yaml --from-memory mem.json", "Error: mem.json: schemas: input should be a valid list, not \"oops\"", setup=_memory(_set("schemas", "oops")), good__yaml=GOOD),
    c("memory-id-gap", "run good.yaml --from-memory mem.json", "Error: mem.json: schemas[1].id: is 7, expected 1", setup=_memory(_set("schemas.1.id", 7)), good__yaml=GOOD),
    c("memory-negative-count", "run good.yaml --from-memory mem.json", "Error: mem.json: schemas[0].trials: input should be greater than or equal to 0", setup=_memory(_set("schemas.0.trials", -1)), good__yaml=GOOD),
    c("memory-other-robot", "run arm.yaml --from-memory mem.json", "Error: mem.json: a memory of the icub robot cannot be used with 'arm', whose robot is adept", setup=_memory(lambda d: None), arm__yaml=ADEPT),
    c("memory-other-ontology", "run arm.yaml --from-memory mem.json", "Error: mem.json: a memory of the icub robot's ontology cannot be used with 'arm', whose robot is adept", setup=_memory(_set("robot", _DEL)), arm__yaml=ADEPT),
    c("memory-directory", "run good.yaml --from-memory sub", "Error: sub: cannot read memory file (is a directory)", good__yaml=GOOD, sub__keep="x"),
    # ---- logs and replay --------------------------------------------------------------
    c("replay-missing", "replay nope.mcap", "Error: nope.mcap: no such file"),
    c("replay-not-mcap", "replay good.yaml", "Error: good.yaml: not an MCAP file", good__yaml=GOOD),
    c("replay-not-pschema", "replay other.mcap", "Error: other.mcap: an MCAP file without pschema.run metadata (not written by pschema)", setup=_plain_mcap),
    c("replay-dir-without-log", "replay sub", "Error: sub/log.mcap: no such file", sub__keep="x"),
    c("replay-partial-hint", "replay run/log.mcap", "Error: run/log.mcap: no such file; log.mcap.partial exists (an unfinished run): replay run/log.mcap.partial to recover what it recorded", setup=_partial_log),
    c("replay-from-after-to", "replay log.mcap --from 50 --to 10", "Error: --from 50 is after --to 10: give --from <= --to", setup=_log_copy),
    c("replay-at-negative", "replay log.mcap --at -3", "Error: --at -3: a step is 0 or more (0: before the first step)", setup=_log_copy),
    c("replay-at-beyond", "replay log.mcap --at 5000", "Error: log.mcap: step 5000 is beyond the end of the log (steps 1..6)", setup=_log_copy),
    c("replay-from-text", "replay log.mcap --from soon", "Error: --from 'soon': expected a step (e.g. 120) or seconds (e.g. 12.5s)", setup=_log_copy),
    c("replay-two-modes", "replay log.mcap --at 3 --topics", "Error: use only one of --at, --topics", setup=_log_copy),
    c("replay-plot-no-o", "replay log.mcap --plot excitation", "Error: --plot needs -o FILE.png", setup=_log_copy),
    c("replay-o-no-plot", "replay log.mcap -o x.png", "Error: -o is only used with --plot", setup=_log_copy),
    c("replay-plot-txt", "replay log.mcap --plot excitation -o x.txt", "Error: -o x.txt: a plot is written as .png, .pdf, .svg, .jpg, .jpeg, not '.txt'; e.g. -o x.png", setup=_log_copy),
    c("replay-plot-missing-dir", "replay log.mcap --plot excitation -o nodir/x.png", "Error: -o nodir/x.png: folder nodir does not exist; create it first", setup=_log_copy),
    c("replay-plot-is-dir", "replay log.mcap --plot excitation -o sub.png", "Error: -o sub.png: is a folder; give a file name such as sub.png/plot.png", setup=_log_copy, sub__png__keep="x"),
    c("replay-format", "replay log.mcap --format xml", "Error: Invalid value for '--format': 'xml' is not one of 'table', 'json', 'ndjson'. (see pschema replay --help)", setup=_log_copy),
    c("verify-truncated", "replay cut.mcap --verify", "Error: cut.mcap: truncated log (the run stopped mid-chunk): cannot verify it; 60 messages recovered", code=3, setup=_truncated_log),
    c("verify-memory-gone", "replay log.mcap --verify", "Error: log.mcap: recorded with --from-memory /nowhere/memory.json, which is not there any more; cannot re-run", setup=_log_from_lost_memory),
    c("replay-truncated", "replay cut.mcap --topics", "Error: cut.mcap: truncated log (the run stopped mid-chunk): recovered 60 messages; the rest is lost", code=3, setup=_truncated_log),
    # ---- robot specs (scenes/<name>/robot.yaml, docs/ROBOTS.md) ------------------------
    c("robot-unknown-key", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:30:3: body.tuch: unknown key 'tuch'; did you mean 'touch'?", setup=_robot("  touch: {", "  tuch: {")),
    c("robot-unknown-param", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:20:68: actions.grid.joints.1.step_deg: unknown parameter '$elbo_step_deg'; did you mean 'elbow_step_deg'? (declare it under params: with a default and a doc)", setup=_robot("step_deg: $elbow_step_deg", "step_deg: $elbo_step_deg")),
    c("robot-wrong-type", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:30:19: body.touch.within: Input should be a valid number (and 1 more error)", setup=_robot("touch: {within: 0.006,", "touch: {within: [0.006],")),
    c("robot-unknown-joint", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:21:17: actions.grid.joints.2.joint: no joint 'wrst' in scene.xml; did you mean 'wrist'?", setup=_robot("joint: wrist,", "joint: wrst,")),
    c("robot-unknown-camera", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:25:11: perception.camera: no camera 'overhed' in scene.xml; did you mean 'overhead'?", setup=_robot("camera: overhead", "camera: overhed")),
    c("robot-block-coloured-effector", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:29:46: body.effector.blob: the effector's blob colour 'blue' must be a colour of pschema/body/colours.py that is not a block's nor the other agent's (cyan); expected one of: yellow, magenta", setup=_robot("blob: yellow", "blob: blue")),
    c("robot-missing-body", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:28:1: bodies: unknown key 'bodies'; did you mean 'body'?", setup=_robot("body:\n  effector", "bodies:\n  effector")),
    c("robot-no-folder", "scene check ./nowhere --no-render", "Error: ./nowhere: no scene.xml there (a scene folder holds scene.xml and robot.yaml; scenes by name: adept, icub, planar3)"),
    c("robot-run-bad-spec", "validate arm.yaml", "Error: myarm/robot.yaml:29:46: body.effector.blob: the effector's blob colour 'blue' must be a colour of pschema/body/colours.py that is not a block's nor the other agent's (cyan); expected one of: yellow, magenta", setup=_robot("blob: yellow", "blob: blue"),
      arm__yaml="id: arm\nrobot: {scene: ./myarm, perception: state, objects: [blue]}\nstages:\n  - name: babble\n    end: {all_actions_tried: true, max_steps: 5}\n"),
    # ---- output paths: checked before any work (issue 27) ----------------------------------
    c("out-under-proc", "run good.yaml --out /proc/x", "Error: --out /proc/x: is under /proc (not a folder on disk); give a folder such as runs", good__yaml=GOOD),
    c("out-under-sys", "run good.yaml --out /sys/x", "Error: --out /sys/x: is under /sys (not a folder on disk); give a folder such as runs", good__yaml=GOOD),
    c("out-dev-null", "run good.yaml --out /dev/null", "Error: --out /dev/null: is under /dev (not a folder on disk); give a folder such as runs", good__yaml=GOOD),
    c("out-broken-link", "run good.yaml --out gone", "Error: --out gone: is a broken symbolic link", setup=_broken_link),
    c("out-sys-folder", "run good.yaml --out /sys/kernel", "Error: --out /sys/kernel: is under /sys (not a folder on disk); give a folder such as runs", good__yaml=GOOD),
    c("compare-out-proc", "compare good.yaml --out /proc/x", "Error: --out /proc/x: is under /proc (not a folder on disk); give a folder such as runs", good__yaml=GOOD),
    c("compare-out-missing-parent", "compare good.yaml --out a/b", "Error: --out a/b: folder a does not exist; create it first (only the last folder of the path is created)", good__yaml=GOOD),
    c("compare-interactive", "compare good.yaml", "Error: good.yaml: a stage has an interactive caregiver (a person at the terminal): run it with 'pschema run', not in a sweep", good__yaml=_INTERACTIVE),
    c("replay-plot-proc", "replay log.mcap --plot excitation -o /proc/x.png", "Error: -o /proc/x.png: is under /proc (not a file on disk)", setup=_log_copy),
    c("replay-plot-sys", "replay log.mcap --plot excitation -o /sys/x.png", "Error: -o /sys/x.png: is under /sys (not a file on disk)", setup=_log_copy),
    c("replay-plot-exists", "replay log.mcap --plot excitation -o x.png", "Error: -o x.png: exists; give --force to overwrite it", setup=_log_and_file),
    c("replay-plot-fifo", "replay log.mcap --plot excitation -o x.png --force", "Error: -o x.png: exists and is not a regular file", setup=_fifo("x.png")),
    c("replay-plot-parent-is-file", "replay log.mcap --plot excitation -o log.mcap/x.png", "Error: -o log.mcap/x.png: folder log.mcap is not a folder", setup=_log_copy),
    c("replay-force-without-o", "replay log.mcap --force", "Error: --force is only used with -o (it overwrites an existing plot file)", setup=_log_copy),
    c("export-o-proc", "caregiver export log.mcap -o /proc/s.yaml", "Error: -o /proc/s.yaml: is under /proc (not a file on disk)", setup=_log_copy),
    c("export-o-folder", "caregiver export log.mcap -o sub", "Error: -o sub: is a folder; give a file name such as sub/session.yaml", setup=_log_copy, sub__keep="x"),
    c("export-o-folder-force", "caregiver export log.mcap -o sub --force", "Error: -o sub: is a folder; give a file name such as sub/session.yaml", setup=_log_copy, sub__keep="x"),
    c("export-o-exists", "caregiver export log.mcap -o s.yaml", "Error: -o s.yaml: exists; give --force to overwrite it", setup=_log_and_file),
    c("export-o-missing-parent", "caregiver export log.mcap -o nodir/s.yaml", "Error: -o nodir/s.yaml: folder nodir does not exist; create it first", setup=_log_copy),
    c("export-o-fifo", "caregiver export log.mcap -o s.yaml --force", "Error: -o s.yaml: exists and is not a regular file", setup=_fifo("s.yaml")),
    c("export-truncated", "caregiver export cut.mcap -o s.yaml", "Error: cut.mcap: truncated log (the run stopped before finishing it): cannot export a whole session from it", code=3, setup=_truncated_log),
    c("scene-check-out-file", "scene check planar3 --out good.yaml", "Error: --out good.yaml: is a file, not a folder", good__yaml=GOOD),
    c("scene-check-out-proc", "scene check planar3 --out /proc/x", "Error: --out /proc/x: is under /proc (not a folder on disk); give a folder such as runs"),
    c("scene-check-out-missing-parent", "scene check planar3 --out a/b", "Error: --out a/b: folder a does not exist; create it first (only the last folder of the path is created)"),
    c("init-dir-is-file", "init good.yaml", "Error: good.yaml: is a file, not a folder (init writes good.yaml/curriculum.yaml); give a new or existing folder", good__yaml=GOOD),
    c("init-dir-is-file-force", "init good.yaml --force", "Error: good.yaml: is a file, not a folder (init writes good.yaml/curriculum.yaml); give a new or existing folder", good__yaml=GOOD),
    c("init-under-a-file", "init good.yaml/exp", "Error: good.yaml/exp: good.yaml is a file, not a folder", good__yaml=GOOD),
    c("init-under-proc", "init /proc/exp", "Error: DIR /proc/exp: is under /proc (not a folder on disk)"),
    c("init-target-is-folder", "init exp --force", "Error: exp/curriculum.yaml: exists and is not a regular file", setup=_target_folder),
    # ---- YAML that would hang or exhaust memory ---------------------------------------------
    c("yaml-alias-bomb", "validate bomb.yaml", "Error: bomb.yaml:7:4: f: expands to 597,871 values, more than 100,000 (aliases repeating aliases?): refused", bomb__yaml=_BOMB),
    c("yaml-recursive-alias", "validate rec.yaml", "Error: rec.yaml:2:9: stages.0....: an alias inside itself (endless nesting): refused", rec__yaml="id: rec\nstages: &s [*s]\n"),
    c("yaml-too-deep", "validate deep.yaml", "Error: deep.yaml:2:68: x.0.0.0....: nested more than 64 levels deep: refused", deep__yaml=_DEEP),
    c("yaml-oversized", "validate big.yaml", "Error: big.yaml:1:1: (top level): the document is 1,048,590 characters, more than the 1,048,576 a curriculum or robot spec may have", big__yaml=_BIG),
    # ---- robot.yaml values (issue 27) -------------------------------------------------------
    c("robot-reversed-limits", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:20:47: actions.grid.joints.1.limits_deg: limits [60, -60] are not in order: give [low, high] with low < high (degrees, or metres for a slide joint)", setup=_robot("limits_deg: [-60, 60], step_deg: $elbow", "limits_deg: [60, -60], step_deg: $elbow")),
    c("robot-equal-limits", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:19:50: actions.grid.joints.0.limits_deg: limits [20, 20] are not in order: give [low, high] with low < high (degrees, or metres for a slide joint)", setup=_robot("limits_deg: [20, 160]", "limits_deg: [20, 20]")),
    c("robot-param-default-word", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:8:29: params.elbow_step_deg.default: 'tenth' is not a number (the parameter is used as actions.grid.joints.1.step_deg)", setup=_robot("elbow_step_deg: {default: 30.0", "elbow_step_deg: {default: tenth")),
    c("robot-param-default-bool", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:10:30: params.field_radius_px.default: True is not a number (the parameter is used as perception.fields.radius_px)", setup=_robot("field_radius_px: {default: 10.0", "field_radius_px: {default: true")),
    c("robot-negative-within", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:30:19: body.touch.within: -0.006 must be more than 0", setup=_robot("within: 0.006", "within: -0.006")),
    c("robot-zero-within", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:30:19: body.touch.within: 0 must be more than 0", setup=_robot("within: 0.006", "within: 0")),
    c("robot-image-size-zero", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:26:15: perception.image_size: 0 must be 16 or more", setup=_robot("image_size: {default: [320, 240]", "image_size: {default: [0, 0]")),
    c("robot-image-size-huge", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:26:15: perception.image_size: 100000 must be at most 4096", setup=_robot("image_size: {default: [320, 240]", "image_size: {default: [320, 100000]")),
    c("robot-image-size-fraction", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:26:15: perception.image_size: 320.5 must be a whole number", setup=_robot("image_size: {default: [320, 240]", "image_size: {default: [320.5, 240]")),
    c("robot-image-size-one", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:13:25: params.image_size.default: [320] is not a pair of numbers [a, b]", setup=_robot("image_size: {default: [320, 240]", "image_size: {default: [320]")),
    c("robot-step-zero", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:21:68: actions.grid.joints.2.step_deg: $wrist_step_deg = 0 must be more than 0", setup=_robot("wrist_step_deg: {default: 60.0", "wrist_step_deg: {default: 0")),
    c("robot-step-negative", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:21:68: actions.grid.joints.2.step_deg: $wrist_step_deg = -0.1 must be more than 0", setup=_robot("wrist_step_deg: {default: 60.0", "wrist_step_deg: {default: -0.1")),
    c("robot-step-tiny", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:21:68: actions.grid.joints.2.step_deg: a step of 1e-05 makes 12000000 values between -60 and 60 (at most 1000); give a larger step", setup=_robot("wrist_step_deg: {default: 60.0", "wrist_step_deg: {default: 0.00001")),
    c("robot-limits-beyond-joint-range", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:19:55: actions.grid.joints.0.limits_deg.1: 260 is outside the range of joint 'shoulder', [-180, 180] degrees in scene.xml", setup=_robot("limits_deg: [20, 160]", "limits_deg: [20, 260]")),
    c("robot-low-limit-beyond-joint-range", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:21:48: actions.grid.joints.2.limits_deg.0: -200 is outside the range of joint 'wrist', [-120, 120] degrees in scene.xml", setup=_robot("limits_deg: [-60, 60], step_deg: $wrist", "limits_deg: [-200, 60], step_deg: $wrist")),
    c("robot-radius-zero", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:27:23: perception.fields.radius_px: $field_radius_px = 0 must be more than 0", setup=_robot("field_radius_px: {default: 10.0", "field_radius_px: {default: 0")),
    c("robot-id-max-zero", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:27:49: perception.fields.id_max: $field_id_max = 0 must be 1 or more", setup=_robot("field_id_max: {default: 999", "field_id_max: {default: 0")),
    c("robot-table-negative", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:36:9: table.size: -0.9 must be more than 0", setup=_robot("table_size: {default: [1.2, 0.9]", "table_size: {default: [1.2, -0.9]")),
    c("robot-nudge-steps-fraction", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:37:38: table.survey.nudge_steps: 8.5 must be a whole number", setup=_robot("nudge_steps: 8", "nudge_steps: 8.5")),
    c("robot-far-grid-zero", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:37:54: table.survey.far_grid_mm: 0 must be more than 0", setup=_robot("far_grid_mm: 40", "far_grid_mm: 0")),
    c("robot-keep-out-negative", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:33:34: body.keep_out.0.r: -0.08 must be more than 0", setup=_robot("r: 0.08", "r: -0.08")),
    c("robot-nudge-negative", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:37:22: table.survey.nudge_mm: -2 must be more than 0", setup=_robot("nudge_mm: 2", "nudge_mm: -2")),
    c("robot-limit-infinite", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:19:55: actions.grid.joints.0.limits_deg.1: inf is not a finite number", setup=_robot("limits_deg: [20, 160]", "limits_deg: [20, .inf]")),
    # ---- the "partial" cases, now one exact line (issue 27) ---------------------------
    c("ablate-a-folder", "validate good.yaml --ablate sub", "Error: --ablate sub: is a folder, not an ablation file (a YAML file of overrides)", good__yaml=GOOD, sub__keep="x"),
    c("include-a-folder", "validate bad.yaml", "Error: bad.yaml:4:14: stages.0.include: 'sub' is a folder, not a YAML file of a stage", bad__yaml=_with(GOOD, "  - name: babble\n", "  - include: sub\n    name: babble\n"), sub__keep="x"),
    c("blank-stage-name", "validate bad.yaml", "Error: bad.yaml:4:11: stages.0.name: a stage name cannot be blank (only spaces)", bad__yaml=_with(GOOD, "name: babble", "name: '  '")),
    c("set-value-unparsable", "validate good.yaml --set robot.objects=[blue", "Error: --set robot.objects=[blue: cannot parse the value '[blue' (column 6): syntax: expected ',' or ']', but got '<stream end>' (while parsing a flow sequence at line 1)", good__yaml=GOOD),
    c("validate-ablate-twice", "validate good.yaml --ablate no_generalisation --ablate no_generalisation", "Error: ablation 'no_generalisation' given twice", good__yaml=GOOD),
    c("run-ablate-twice", "run good.yaml --ablate no_stages --ablate no_stages", "Error: ablation 'no_stages' given twice", good__yaml=GOOD),
    c("port-without-live", "run good.yaml --port 9000", "Error: --port is for --live (the port of its Foxglove WebSocket server)", good__yaml=GOOD),
    c("port-too-high", "run good.yaml --live --port 99999", "Error: --port must be between 0 and 65535, not 99999", good__yaml=GOOD),
    c("port-negative", "run good.yaml --live --port -1", "Error: --port must be between 0 and 65535, not -1", good__yaml=GOOD),
    c("run-without-file", "run", "Error: give a curriculum FILE (or --resume RUN_DIR); see pschema run --help"),
    c("validate-without-file", "validate", "Error: give a curriculum FILE; see pschema validate --help"),
    c("replay-a-folder-of-runs", "replay runs/exp", "Error: runs/exp: a folder of 2 run(s), not a run directory; replay one of them, e.g. pschema replay runs/exp/20260102T000000Z-bbbbbbbb (or tabulate them: pschema compare runs/exp)", setup=_folder_of_runs),
    c("scenes-env-nowhere", "validate good.yaml", "Error: $PSCHEMA_SCENES: /nonexistent is not a folder (it lists folders of scenes, separated by ':')", env={"PSCHEMA_SCENES": "/nonexistent"}, good__yaml=GOOD),
    c("goal-object-not-in-run", "validate bad.yaml", "Error: bad.yaml:6:42: stages.0.goals.0.0.props.id: id 3 is the green block, which is not in this run (robot.objects: blue): the goal can never be achieved", bad__yaml=_with(GOOD, "    end:", "    mode: goal\n    goals: [[{type: holding, props: {id: 3}}]]\n    end:")),
    c("goal-colour-not-in-run", "validate bad.yaml", "Error: bad.yaml:6:45: stages.0.goals.0.0.props.colour: colour 'red' is a block, which is not in this run (robot.objects: blue): the goal can never be achieved", bad__yaml=_with(GOOD, "    end:", "    mode: goal\n    goals: [[{type: visual, props: {colour: red}}]]\n    end:")),
    c("robot-step-zero-literal", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:19:71: actions.grid.joints.0.step_deg: 0 must be more than 0", setup=_robot("step_deg: $grid_step_deg", "step_deg: 0")),
    c("robot-step-negative-literal", "scene check ./myarm --no-render", "Error: myarm/robot.yaml:19:71: actions.grid.joints.0.step_deg: -0.1 must be more than 0", setup=_robot("step_deg: $grid_step_deg", "step_deg: -0.1")),
    c("scene-xml-not-well-formed", "scene check ./myarm --no-render", "Error: myarm/scene.xml:9: MJCF error: XML parse error 14: Error=XML_ERROR_MISMATCHED_ELEMENT ErrorID=14 (0xe) Line number=9: XMLElement name=worldbody", setup=_scene_xml("</worldbody>", "</worldbod>")),
    c("scene-xml-missing-common", "scene check ./myarm --no-render", "Error: myarm/scene.xml:6: MJCF error: includes ../common/visual.xml, which does not exist (no common/visual.xml)", setup=_scene_xml("<mujoco ", "<mujoco ", common=False)),
    c("robot-run-reversed-limits", "validate arm.yaml", "Error: myarm/robot.yaml:20:47: actions.grid.joints.1.limits_deg: limits [60, -60] are not in order: give [low, high] with low < high (degrees, or metres for a slide joint)", setup=_robot("limits_deg: [-60, 60], step_deg: $elbow", "limits_deg: [60, -60], step_deg: $elbow"),
      arm__yaml="id: arm\nrobot: {scene: ./myarm, perception: state, objects: [blue]}\nstages:\n  - name: babble\n    end: {all_actions_tried: true, max_steps: 5}\n"),
]


@pytest.fixture(scope="session")
def valid_memory(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from pschema.run.api import execute, prepare

    d = tmp_path_factory.mktemp("memory")
    (d / "good.yaml").write_text(_with(GOOD, "all_actions_tried: true, max_steps: 5",
                                       "max_steps: 30"))
    res = execute(prepare(d / "good.yaml"), d / "runs")
    return res.run_dir / "memory.json"


def _tree(folder: Path) -> dict[str, int]:
    return {str(p.relative_to(folder)): p.lstat().st_size for p in sorted(folder.rglob("*"))}


def _run(argv: tuple[str, ...], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    capsys.readouterr()
    try:
        main(list(argv))
        code = 0
    except SystemExit as exc:
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    return code, out, err


def _prepare(case: Case, folder: Path, valid_memory: Path) -> None:
    for name, content in case.files:
        if name.endswith(".keep"):
            (folder / name.removesuffix(".keep")).mkdir(parents=True)
            continue
        p = folder / name
        p.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            p.write_bytes(content)
        else:
            p.write_text(content)
    if case.setup is not None:
        case.setup(folder, valid_memory)


def test_the_table_has_at_least_140_bad_inputs() -> None:
    assert len(CASES) >= 140
    assert len({k.id for k in CASES}) == len(CASES)


@pytest.mark.parametrize("case", CASES, ids=[k.id for k in CASES])
def test_bad_input_gives_one_error_line_its_exit_code_and_creates_nothing(
    case: Case, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str], valid_memory: Path,
) -> None:
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("PSCHEMA_FULL_ERROR", raising=False)
    for name, value in case.env:
        monkeypatch.setenv(name, value)
    _prepare(case, tmp_path, valid_memory)
    before = _tree(tmp_path)
    code, out, err = _run(case.argv, capsys)
    lines = err.strip().splitlines()
    assert code == case.code, err
    assert lines and lines[0] == case.first_line, err
    if case.code == 2:
        assert len(lines) == 1 and "Traceback" not in err, err
    assert _tree(tmp_path) == before  # nothing created, nothing changed


def test_a_state_run_says_state_in_its_resolved_config_and_hash(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
) -> None:
    """``--perception state`` is part of the run's configuration (issue 27): its
    ``config.resolved.yaml`` says so and its hash is not the rendered run's."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "good.yaml").write_text(_with(GOOD, "perception: state", "perception: rendered"))
    prints = {}
    for p in ("state", "rendered"):
        code, out, err = _run(("run", "good.yaml", "--perception", p, "--print-config"), capsys)
        assert code == 0, err
        prints[p] = out
    assert "perception: state" in prints["state"] and "perception: rendered" not in prints["state"]
    assert "perception: rendered" in prints["rendered"]
    from pschema.run.api import prepare

    state, rendered = (prepare(tmp_path / "good.yaml", perception=p) for p in ("state", "rendered"))
    assert state.config_hash != rendered.config_hash
    assert prepare(tmp_path / "good.yaml").config_hash == rendered.config_hash



def test_an_interactive_run_with_stdin_from_dev_null_is_one_line_and_creates_nothing(
    tmp_path: Path,
) -> None:
    """``< /dev/null`` (a detached job): the session would read an end of file at once; it is
    refused before any run directory, not an 'interrupted' run (issue 27)."""
    from tests.spawn import spawn

    (tmp_path / "inter.yaml").write_text(_INTERACTIVE)
    with open(os.devnull) as null:
        p = spawn("run", "inter.yaml", "--out", "runs", cwd=tmp_path, stdin=null)
        _, err = p.communicate(timeout=120)
    assert p.returncode == 2, err
    assert err.strip() == (
        "Error: an interactive caregiver reads your commands from the terminal, but stdin is "
        "/dev/null; run it in a terminal, or pipe the commands in (docs/LIVE.md)")
    assert not (tmp_path / "runs").exists()


def test_a_rest_pose_in_the_cameras_view_is_warned_about(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
) -> None:
    """The arm starts out of view (§4.1.2); a rest pose the camera sees is a warning of
    ``scene check`` (exit 1), and the shipped pose (folded back) is not (issue 27)."""
    monkeypatch.chdir(tmp_path)
    warning = ("  warning: the rest pose (body.rest_deg) puts the hand in the camera's view: it "
               "is seen between actions; fold it out of view (§4.1.2)")
    _robot("rest_deg: {shoulder: -90", "rest_deg: {shoulder: 90")(tmp_path, tmp_path)
    code, out, _ = _run(("scene", "check", "./myarm", "--no-render"), capsys)
    assert code == 1 and warning in out.splitlines()
    code, out, _ = _run(("scene", "check", "planar3", "--no-render"), capsys)
    assert code == 0 and "rest pose" not in out
