"""A synthetic run's event sequence built from the real message models (no simulator).

One "learning to touch" stage: the robot reaches at blocks, creates specific touching schemas,
generalises them into ``[visual(colour=$x, id=$y)] reach -> [touch(id=$y)]`` (Fig. 5.3), hears
words from the caregiver and ends the stage with a full memory snapshot. Used by the log tests,
the golden log and ``bench/bench_log.py``.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

from pydantic import BaseModel

from pschema.agent.observation import Action, Observation, Ontology
from pschema.agent.schema import Schema
from pschema.log.topics import SceneBody
from pschema.log.writer import Recorder
from pschema.run.events import (
    ActionModel,
    ActionMsg,
    CandidateModel,
    CaregiverMsg,
    ExcitationMsg,
    ObservationModel,
    PlanMsg,
    SchemaEventMsg,
    StageMsg,
    SummaryRow,
    WorldStateMsg,
)

STAGE = "learning to touch"
METADATA = {
    "seed": "7",
    "curriculum": "synthetic_touching",
    "config_hash": "0123456789abcdef",
    "git_commit": "0000000000000000000000000000000000000000",
    "versions": "pschema=0.1.0",
}
CONFIG_YAML = b"id: synthetic_touching\nseed: 7\nstages:\n  - name: learning to touch\n"
GENERALISE_AT = 4  # the step at which the touching schema is generalised

Event = tuple[str, BaseModel, float]


def _onto() -> Ontology:
    return Ontology()


def _touch_schema(sid: int, colour: str | int, bid: str | int, trials: int = 1) -> Schema:
    s = Schema(
        sid,
        [Observation("visual", colour=colour, id=bid)],
        Action.of("reach"),
        [Observation("touch", id=bid)],
        ontology=_onto(),
        kind="generalised" if str(colour).startswith("$") else "specific",
        created_step=sid,
    )
    for _ in range(trials - 1):
        s.record([Observation("touch", id=bid)])
    return s


def _obs(n: int, step: int) -> list[ObservationModel]:
    out = [ObservationModel(type="proprioception", props={"x": step % 7, "y": -3, "hand": "open"})]
    for i in range(n - 1):
        out.append(
            ObservationModel(
                type="visual",
                props={"id": i, "colour": ["red", "green", "blue"][i % 3], "field": 10 + i},
            )
        )
    return out


def events(
    steps: int = 8, *, candidates: int = 6, observations: int = 4, words_every: int = 3
) -> Iterator[Event]:
    """Yield ``(topic, message, sim_time)`` for a run of ``steps`` steps."""
    yield "/curriculum/stage", StageMsg(step=0, stage=STAGE, event="start", index=0), 0.0
    schemas: dict[int, Schema] = {}
    next_id = 1
    gen_id: int | None = None
    for step in range(1, steps + 1):
        t = float(step)
        yield (
            "/world/state",
            WorldStateMsg(
                step=step,
                stage=STAGE,
                phase="before",
                sim_time=t,
                observations=_obs(observations, step),
            ),
            t,
        )
        words = ["red", "block"] if words_every and step % words_every == 0 else []
        cands = [
            CandidateModel(
                schema_id=1 + c,
                binding={"$x": "red", "$y": c} if c % 2 else {},
                excitation=round(0.9 - 0.01 * c - 0.001 * step, 6),
                raw=round(1.2 - 0.01 * c, 6),
                distance=c % 3,
                contributions={f"visual(colour=red, id={c})": 0.5}
                | {f"word(text={w})": 0.1 + 0.05 * i for i, w in enumerate(words)},
            )
            for c in range(candidates)
        ]
        selected = cands[0] if cands else None
        yield (
            "/agent/excitation",
            ExcitationMsg(step=step, stage=STAGE, candidates=cands, selected=selected, words=words),
            t + 0.01,
        )
        touching = step % 2 == 1 or step >= GENERALISE_AT
        yield (
            "/agent/action",
            ActionMsg(
                step=step,
                stage=STAGE,
                action=ActionModel(name="reach", params={"x": step, "y": -66}),
                schema_id=selected.schema_id if selected and step > 1 else None,
                reason="excitation" if step > 1 else "untried",
                schema_kind="touching" if touching else "other",
            ),
            t + 0.02,
        )
        if step < GENERALISE_AT:
            s = _touch_schema(next_id, ["red", "green", "blue"][step % 3], step)
            schemas[s.id] = s
            yield (
                "/agent/schemas",
                SchemaEventMsg(
                    step=step, stage=STAGE, kind="created", schema_id=s.id, schema=s.to_json()
                ),
                t + 0.03,
            )
            next_id += 1
        elif step == GENERALISE_AT:
            g = _touch_schema(next_id, "$x", "$y", trials=2)
            g.parent = 1
            schemas[g.id] = g
            gen_id = g.id
            yield (
                "/agent/schemas",
                SchemaEventMsg(
                    step=step,
                    stage=STAGE,
                    kind="generalised",
                    schema_id=g.id,
                    schema=g.to_json(),
                    detail={"from": [1, 2]},
                ),
                t + 0.03,
            )
            next_id += 1
        elif gen_id is not None:
            g = schemas[gen_id]
            g.record([Observation("touch", id="$y")])
            g.executions += 1
            yield (
                "/agent/schemas",
                SchemaEventMsg(
                    step=step, stage=STAGE, kind="updated", schema_id=g.id, schema=g.to_json()
                ),
                t + 0.03,
            )
        if words:
            yield (
                "/caregiver/event",
                CaregiverMsg(
                    step=step,
                    stage=STAGE,
                    rule=1,
                    trigger="touch(id=0)",
                    response="say red block",
                    detail={"words": words},
                ),
                t + 0.04,
            )
        if step == steps - 1:
            yield (
                "/agent/plan",
                PlanMsg(
                    step=step,
                    stage=STAGE,
                    event="plan",
                    goal=[ObservationModel(type="touch", props={"id": 0})],
                    plan={"schemas": [gen_id]},
                ),
                t + 0.05,
            )
        yield (
            "/world/state",
            WorldStateMsg(
                step=step,
                stage=STAGE,
                phase="after",
                sim_time=t + 0.5,
                observations=_obs(observations, step)
                + [ObservationModel(type="touch", props={"id": 0})],
            ),
            t + 0.5,
        )
    memory = {
        "format": "pschema.memory",
        "version": 1,
        "step": steps,
        "schemas": [s.to_json() for s in schemas.values()],
    }
    yield (
        "/agent/schemas",
        SchemaEventMsg(step=steps, stage=STAGE, kind="snapshot", memory=memory),
        steps + 0.9,
    )
    yield (
        "/curriculum/stage",
        StageMsg(
            step=steps,
            stage=STAGE,
            event="end",
            index=0,
            summary=SummaryRow(
                stage=STAGE,
                schemas=len(schemas),
                generalised=1 if gen_id else 0,
                actions=steps,
                placements=0,
                steps=steps,
                end_reason="max_steps",
            ),
        ),
        steps + 0.9,
    )


def scene(step: int) -> list[SceneBody]:
    return [
        SceneBody(
            "block0", "cube", (0.3, 0.0 + 0.01 * step, 0.02), (0.04, 0.04, 0.04), (1, 0, 0, 1)
        ),
        SceneBody("hand", "sphere", (0.25, 0.1, 0.1), (0.03, 0.03, 0.03), (0.9, 0.8, 0.7, 1)),
    ]


def record(
    path: Path,
    steps: int = 8,
    *,
    images: bool = False,
    metadata: dict[str, str] | None = None,
    chunk_size: int = 256 * 1024,
    **kw: Any,
) -> Path:
    """Write the synthetic run to ``path``; returns the finished log's path."""
    with Recorder(
        path,
        metadata=metadata or METADATA,
        attachments={"config.resolved.yaml": CONFIG_YAML},
        chunk_size=chunk_size,
    ) as rec:
        for topic, msg, t in events(steps, **kw):
            rec.write(topic, msg, t)
            if images and topic == "/world/state":
                rec.write_image("eye", b"\xff\xd8\xff\xe0fakejpeg\xff\xd9", t)
                rec.write_scene(scene(int(t)), t)
    return path
