"""Saving and loading the whole schema memory as versioned JSON (docs/ARCHITECTURE.md,
Persistence).

Everything the mechanism depends on round-trips exactly: schemas with their outcome counts and
associations, attention counts, observation associations (incl. generalised ones), the Υ/Ω
counters of eq. 3.1–3.2, the step counter, the recorded useful chains and the ontology.

A file is validated in full before anything is rebuilt (:class:`MemoryFile`, pydantic): a
missing or mistyped field, or a ``parent`` naming no schema, is one error line with the JSON
path (``memory.json: schemas[3].post: missing``).

A file this code wrote carries a checksum of its own text and the name of its writer
(:func:`save_memory`): when the text read back still has the checksum and was written by this
release (:data:`WRITER`, :func:`load_memory_file`), the file is the one written, already valid,
and pydantic's validation — half of loading a 20,000-schema memory — is skipped (issue 28).
Any edit to the file breaks the checksum, and a file another pschema release wrote (same
format version, another writer) is validated in full as before: what that release wrote is
not known to fit this one's model.
"""

from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, StrictBool, StrictFloat, StrictInt, StrictStr
from pydantic import ValidationError as _ValidationError

from pschema.agent.associate import ObservationAssociations
from pschema.agent.memory import MemoryConfig, SchemaMemory
from pschema.agent.observation import Observation, Ontology
from pschema.agent.schema import Schema
from pschema.errors import MemoryFileError, PschemaError

FORMAT = "pschema.memory"
VERSION = 1
#: the checksum's field: sha256 of the file's text with the digest itself written as zeros
CHECKSUM = "checksum"
#: the writer's field: the pschema release, and a digest of the model a file is validated
#: against (:class:`MemoryFile`: two development builds of one release number may differ)
WRITER_FIELD = "writer"
_ZERO = "0" * 64
_CHECKSUM_AT = re.compile(r'\A\{\s*"format": "pschema\.memory",\s*"version": \d+,\s*'
                          r'"checksum": "([0-9a-f]{64})"')


Scalar = StrictBool | StrictInt | StrictFloat | StrictStr
Count = Annotated[StrictInt, Field(ge=0)]


class _Model(BaseModel):
    # extra keys are ignored: a newer pschema may add fields within the same version
    model_config = ConfigDict(extra="ignore")


class ObsJson(_Model):
    type: StrictStr
    props: dict[str, Scalar] = Field(default_factory=dict)


class CountedObs(_Model):
    obs: ObsJson
    count: Count


class PrimitiveJson(_Model):
    name: StrictStr
    params: dict[str, Scalar] = Field(default_factory=dict)


class TargetJson(_Model):
    target: list[ObsJson]


class BindingCount(_Model):
    binding: dict[str, Scalar]
    count: Count


class SchemaJson(_Model):
    id: Count
    kind: StrictStr = "specific"
    parent: Count | None = None
    created_step: Count = 0
    pre: list[ObsJson]
    action: TargetJson | PrimitiveJson
    post: list[list[CountedObs]]
    trials: Count = 0
    executions: Count = 0
    successes: Count = 0
    associations: list[CountedObs] = Field(default_factory=list)
    conditions: dict[str, tuple[StrictStr, Scalar]] = Field(default_factory=dict)
    repeats: Count = 0
    instance_repeats: list[BindingCount] = Field(default_factory=list)


class MemoryFile(_Model):
    """The shape of ``memory.json`` (format ``pschema.memory``, version 1)."""

    format: Literal["pschema.memory"]
    version: StrictInt
    robot: StrictStr | None = None  # the scene that learnt it (absent in older files)
    ontology: dict[str, Any]
    config: dict[str, Any] = Field(default_factory=dict)
    step: Count
    upsilon: Count
    omega: Count
    schemas: list[SchemaJson]
    attention: list[CountedObs] = Field(default_factory=list)
    schema_assoc_totals: list[CountedObs] = Field(default_factory=list)
    obs_assoc: dict[str, Any] = Field(default_factory=dict)
    useful_chains: list[list[Count]] = Field(default_factory=list)


def _json_path(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif part in ("TargetJson", "PrimitiveJson") or "[" in str(part):
            continue  # pydantic's union branch names are not part of the data
        else:
            out += f".{part}" if out else str(part)
    return out or "(top level)"


def _message(err: Any) -> str:
    kind = err["type"]
    if kind == "missing":
        return "missing"
    if kind == "literal_error":
        return f"expected {err.get('ctx', {}).get('expected', 'another value')}"
    msg = str(err["msg"])
    given = err.get("input")
    if kind.endswith("_type") and not isinstance(given, dict | list):
        msg += f", not {json.dumps(given)[:40]}"
    return msg[0].lower() + msg[1:]


def validate_memory_json(data: Any, source: str) -> MemoryFile:
    """Check the whole file's shape and its internal references; MemoryFileError if wrong."""
    _check_head(data, source)
    try:
        doc = MemoryFile.model_validate(data)
    except _ValidationError as exc:
        errors = exc.errors()
        # a union (the action) reports one error per branch: show the one of the branch
        # the data was meant for
        first = errors[0]
        if "action" in first["loc"]:
            act = _at(data, first["loc"][: first["loc"].index("action") + 1])
            branch = "TargetJson" if isinstance(act, dict) and "target" in act else "PrimitiveJson"
            first = next((e for e in errors if branch in e["loc"]), first)
            other = "PrimitiveJson" if branch == "TargetJson" else "TargetJson"
            errors = [e for e in errors if other not in e["loc"]]
        more = len(errors) - 1
        tail = f" (and {more} more error{'s' if more > 1 else ''})" if more else ""
        raise MemoryFileError(
            f"{source}: {_json_path(tuple(first['loc']))}: {_message(first)}{tail}"
        ) from None
    ids = set()
    for i, sc in enumerate(doc.schemas):
        if sc.id != i:
            raise MemoryFileError(f"{source}: schemas[{i}].id: is {sc.id}, expected {i}")
        ids.add(i)
    for i, sc in enumerate(doc.schemas):
        if sc.parent is not None and (sc.parent not in ids or sc.parent == i):
            raise MemoryFileError(
                f"{source}: schemas[{i}].parent: no schema {sc.parent} to derive from "
                f"(the file has schemas 0..{len(ids) - 1})"
            )
    for ci, chain in enumerate(doc.useful_chains):
        for k, sid in enumerate(chain):
            if sid not in ids:
                raise MemoryFileError(
                    f"{source}: useful_chains[{ci}][{k}]: no schema {sid}")
    return doc


def _writer() -> str:
    from pschema import __version__

    model = json.dumps(MemoryFile.model_json_schema(), sort_keys=True)
    return f"pschema {__version__} ({hashlib.sha256(model.encode()).hexdigest()[:16]})"


#: who wrote a file, as :func:`memory_text` records it: only this writer's files are trusted
WRITER = _writer()


def _check_head(data: Any, source: str) -> None:
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise MemoryFileError(f"{source}: not a pschema memory file (no format: {FORMAT!r})")
    version = data.get("version")
    if not isinstance(version, int) or isinstance(version, bool):
        raise MemoryFileError(f"{source}: version: missing or not an integer")
    if version > VERSION:
        raise MemoryFileError(
            f"{source}: memory format version {version} is newer than this pschema "
            f"understands ({VERSION}); upgrade pschema"
        )


def _digest(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def memory_text(data: dict[str, Any]) -> str:
    """The text :func:`save_memory` writes for ``data`` (from :func:`memory_to_json`), with its
    checksum (the sha256 of the text with the digest written as zeros) and its writer
    (:data:`WRITER`)."""
    head = {"format": data["format"], "version": data["version"], CHECKSUM: _ZERO,
            WRITER_FIELD: WRITER}
    rest = {k: v for k, v in data.items() if k not in head}
    text = json.dumps({**head, **rest}, indent=1, sort_keys=False) + "\n"
    m = _CHECKSUM_AT.match(text)
    assert m is not None and m.group(1) == _ZERO
    return text[: m.start(1)] + _digest(text) + text[m.end(1):]


def written_by_pschema(text: str, data: Any) -> bool:
    """Is ``text`` (parsed: ``data``) a memory file :func:`save_memory` of this release
    (:data:`WRITER`) wrote, unchanged?"""
    m = _CHECKSUM_AT.match(text)
    if m is None or not isinstance(data, dict) or data.get(CHECKSUM) != m.group(1):
        return False
    if data.get(WRITER_FIELD) != WRITER:
        return False  # another release's file: valid for its model, not known for ours
    return _digest(text[: m.start(1)] + _ZERO + text[m.end(1):]) == m.group(1)


def _at(data: Any, loc: tuple[Any, ...]) -> Any:
    for part in loc:
        try:
            data = data[part]
        except (KeyError, IndexError, TypeError):
            return None
    return data


def memory_to_json(
    memory: SchemaMemory, robot: str | None = None, body: dict[str, Any] | None = None
) -> dict[str, Any]:
    """``body``: the developed body's learnt sensorimotor maps (babble stages), kept with the
    memory so ``--from-memory`` starts a developed robot; opaque JSON to the agent."""
    head: dict[str, Any] = {"format": FORMAT, "version": VERSION}
    if robot is not None:
        head["robot"] = robot
    if body is not None:
        head["body"] = body
    return {
        **head,
        "ontology": memory.ontology.to_json(),
        "config": memory.config.to_json(),
        "step": memory.step,
        "upsilon": memory.upsilon,
        "omega": memory.omega,
        "schemas": [s.to_json() for s in memory.schemas],
        "attention": [
            {"obs": o.to_json(), "count": n}
            for o, n in sorted(memory.attention.items(), key=lambda kv: kv[0].sort_key())
        ],
        "schema_assoc_totals": [
            {"obs": o.to_json(), "count": n} for o, n in memory.schema_assoc_totals.items()
        ],
        "obs_assoc": memory.obs_assoc.to_json(),
        "useful_chains": [list(c) for c in memory.useful_chains],
    }


def memory_from_json(data: Any, source: str = "<memory>", *, trusted: bool = False) -> SchemaMemory:
    """Rebuild a memory; malformed or newer-version data raises MemoryFileError.

    ``trusted``: the data is a file this code wrote, unchanged (its checksum holds,
    :func:`load_memory_file`): only the format and version are checked, not the whole shape
    (anything malformed that slips through still ends in a MemoryFileError)."""
    if trusted:
        _check_head(data, source)
    else:
        validate_memory_json(data, source)
    try:
        onto = Ontology.from_json(data["ontology"])
        cfg = MemoryConfig(**data.get("config", {}))
        m = SchemaMemory(onto, cfg)
        m.step = int(data["step"])
        m.upsilon = int(data["upsilon"])
        m.omega = int(data["omega"])
        intern: dict[Any, Observation] = {}
        for i, sd in enumerate(data["schemas"]):
            s = Schema.from_json(sd, onto, intern, m.observations)
            if s.id != i:
                raise MemoryFileError(f"{source}: schemas[{i}] has id {s.id}, expected {i}")
            m.add(s)
        for e in data.get("attention", []):
            m.attention[Observation.from_json(e["obs"])] = int(e["count"])
        for e in data.get("schema_assoc_totals", []):
            m.schema_assoc_totals[Observation.from_json(e["obs"])] = int(e["count"])
        m.obs_assoc = ObservationAssociations.from_json(data.get("obs_assoc", {}))
        m.useful_chains = [tuple(int(x) for x in c) for c in data.get("useful_chains", [])]
    except MemoryFileError:
        raise
    except PschemaError as exc:
        raise MemoryFileError(f"{source}: {exc}") from None
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise MemoryFileError(f"{source}: malformed memory ({type(exc).__name__}: {exc})") from None
    return m


def save_memory(
    memory: SchemaMemory, path: Path, robot: str | None = None, body: dict[str, Any] | None = None
) -> None:
    """Write atomically (a temporary file renamed): an interrupt never leaves half a file."""
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(memory_text(memory_to_json(memory, robot, body)), encoding="utf-8")
    tmp.replace(path)


def load_memory(path: Path) -> SchemaMemory:
    return load_memory_file(path)[0]


def load_memory_file(path: Path) -> tuple[SchemaMemory, str | None]:
    """The memory in ``path`` and the robot (scene) that learnt it, when the file says."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        reason = "is a directory" if Path(path).is_dir() else exc.strerror
        raise MemoryFileError(f"{path}: cannot read memory file ({reason})") from None
    except UnicodeDecodeError:
        raise MemoryFileError(f"{path}: not a pschema memory file (not UTF-8 text)") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise MemoryFileError(
            f"{path}:{exc.lineno}:{exc.colno}: invalid JSON ({exc.msg})"
        ) from None
    memory = memory_from_json(data, str(path), trusted=written_by_pschema(text, data))
    return memory, data.get("robot")


def load_body(path: Path) -> dict[str, Any] | None:
    """The learnt sensorimotor maps saved with a memory file (:func:`memory_to_json`), if any."""
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return None  # load_memory_file reports what is wrong with the file
    body = data.get("body") if isinstance(data, dict) else None
    return body if isinstance(body, dict) else None
