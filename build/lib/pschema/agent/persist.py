"""Saving and loading the whole schema memory as versioned JSON (DESIGN.md §4 Persistence).

Everything the mechanism depends on round-trips exactly: schemas with their outcome counts and
associations, attention counts, observation associations (incl. generalised ones), the Υ/Ω
counters of eq. 3.1–3.2, the step counter, the recorded useful chains and the ontology.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from pschema.agent.associate import ObservationAssociations
from pschema.agent.memory import MemoryConfig, SchemaMemory
from pschema.agent.observation import Observation, Ontology
from pschema.agent.schema import Schema
from pschema.errors import MemoryFileError, PschemaError

FORMAT = "pschema.memory"
VERSION = 1


def memory_to_json(memory: SchemaMemory) -> dict[str, Any]:
    return {
        "format": FORMAT,
        "version": VERSION,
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


def memory_from_json(data: Any, source: str = "<memory>") -> SchemaMemory:
    """Rebuild a memory; malformed or newer-version data raises MemoryFileError."""
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise MemoryFileError(f"{source}: not a pschema memory file (no format: {FORMAT!r})")
    version = data.get("version")
    if not isinstance(version, int):
        raise MemoryFileError(f"{source}: missing or invalid 'version'")
    if version > VERSION:
        raise MemoryFileError(
            f"{source}: memory format version {version} is newer than this pschema "
            f"understands ({VERSION}); upgrade pschema"
        )
    try:
        onto = Ontology.from_json(data["ontology"])
        cfg = MemoryConfig(**data.get("config", {}))
        m = SchemaMemory(onto, cfg)
        m.step = int(data["step"])
        m.upsilon = int(data["upsilon"])
        m.omega = int(data["omega"])
        for i, sd in enumerate(data["schemas"]):
            s = Schema.from_json(sd, onto)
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


def save_memory(memory: SchemaMemory, path: Path) -> None:
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(memory_to_json(memory), indent=1, sort_keys=False) + "\n")
    tmp.replace(path)


def load_memory(path: Path) -> SchemaMemory:
    try:
        text = Path(path).read_text()
    except OSError as exc:
        raise MemoryFileError(f"{path}: cannot read memory file ({exc.strerror})") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise MemoryFileError(
            f"{path}:{exc.lineno}:{exc.colno}: invalid JSON ({exc.msg})"
        ) from None
    return memory_from_json(data, str(path))
