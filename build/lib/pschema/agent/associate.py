"""Associated observations (§3.2.4) and their generalisation (§3.7, Alg. 8).

Two kinds of association are counted:

* *schema associations* — an observation (a word) perceived while a schema executes is
  associated with that schema (kept on the schema itself, ``Schema.associations``);
* *observation associations* — an observation (a word) perceived alongside another
  observation (a red object) is associated with it; these live here.

Each association's excitation weight is the co-occurrence ratio: times seen together divided
by times the associated observation was seen at all, so a word heard in every context ('this',
'is') weighs little (§3.4.1, Fig. 5.31–5.32).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

from pschema.agent.matching import match_one
from pschema.agent.observation import Observation


def _var_name(prop: str, used: set[str]) -> str:
    base = {"id": "a", "field": "x", "x": "x", "y": "y", "colour": "c"}.get(prop, prop)
    name, i = f"${base}", 2
    while name in used:
        name, i = f"${base}{i}", i + 1
    used.add(name)
    return name


@dataclass
class ObservationAssociations:
    """Counts of observations seen together with associated observations (words)."""

    together: dict[tuple[Observation, Observation], int] = field(default_factory=dict)
    seen: dict[Observation, int] = field(default_factory=dict)
    #: generalised associations (Alg. 8): (pattern with variables, associated observation)
    generalised: list[tuple[Observation, Observation]] = field(default_factory=list)
    #: bumped on every change, so excitation caches know when to refresh
    version: int = 0
    by_first: dict[Observation, list[Observation]] = field(default_factory=dict)

    def observe(
        self, associated: Iterable[Observation], others: Iterable[Observation]
    ) -> list[tuple[Observation, Observation]]:
        """Count one step in which ``associated`` (words) were perceived with ``others``.

        Returns the generalised associations created by Alg. 8 during this step.
        """
        words = sorted(set(associated), key=Observation.sort_key)
        if not words:
            return []
        others = sorted(set(others), key=Observation.sort_key)
        created: list[tuple[Observation, Observation]] = []
        for w in words:
            self.seen[w] = self.seen.get(w, 0) + 1
            for o in others:
                key = (o, w)
                is_new = key not in self.together
                self.together[key] = self.together.get(key, 0) + 1
                if is_new:
                    self.by_first.setdefault(o, []).append(w)
                    g = self.generalise(o, w)
                    if g is not None:
                        created.append(g)
        self.version += 1
        return created

    # §3.7 Alg. 8
    def generalise(
        self, first: Observation, second: Observation
    ) -> tuple[Observation, Observation] | None:
        """Generalise the new association (first, second) over the similar existing ones."""
        different: list[str] = []
        similar = 0
        mine = first.properties
        for (o, w) in self.together:
            if w != second or o.type != first.type or o == first:
                continue
            for prop, value in o.props:
                if mine.get(prop) != value and prop not in different:
                    different.append(prop)
            similar += 1
        if similar < 2:
            return None
        if not different or len(different) >= len(first.props):
            return None
        used: set[str] = set()
        replaced = {p: _var_name(p, used) for p in sorted(different) if p in mine}
        pattern = first.replace(**replaced)
        entry = (pattern, second)
        if entry in self.generalised:
            return None
        self.generalised.append(entry)
        return entry

    def together_count(self, first: Observation, second: Observation) -> int:
        """Times ``first`` (or anything a generalised pattern covers) was seen with ``second``."""
        best = self.together.get((first, second), 0)
        for pattern, w in self.generalised:
            if w == second and match_one(pattern, first, {}) is not None:
                n = sum(
                    c for (o, ww), c in self.together.items()
                    if ww == w and match_one(pattern, o, {}) is not None
                )
                best = max(best, n)
        return best

    def associated_with(self, first: Observation) -> Iterator[tuple[Observation, float]]:
        """(associated observation, co-occurrence ratio) for everything linked to ``first``."""
        ratios: dict[Observation, float] = {w: 0.0 for w in self.by_first.get(first, ())}
        for pattern, w in self.generalised:
            if w not in ratios and match_one(pattern, first, {}) is not None:
                ratios[w] = 0.0
        for w in ratios:
            seen = self.seen.get(w, 0)
            if seen:
                ratios[w] = min(1.0, self.together_count(first, w) / seen)
        return iter(sorted(ratios.items(), key=lambda kv: kv[0].sort_key()))

    def patterns_for(self, second: Observation) -> list[Observation]:
        """The generalised observations associated with ``second`` (Fig. 5.33–5.36)."""
        return [p for p, w in self.generalised if w == second]

    def to_json(self) -> dict[str, Any]:
        return {
            "together": [
                {"first": o.to_json(), "second": w.to_json(), "count": n}
                for (o, w), n in self.together.items()
            ],
            "seen": [{"obs": w.to_json(), "count": n} for w, n in self.seen.items()],
            "generalised": [
                {"first": p.to_json(), "second": w.to_json()} for p, w in self.generalised
            ],
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> ObservationAssociations:
        a = cls()
        for e in data.get("together", []):
            key = (Observation.from_json(e["first"]), Observation.from_json(e["second"]))
            a.together[key] = int(e["count"])
            a.by_first.setdefault(key[0], []).append(key[1])
        for e in data.get("seen", []):
            a.seen[Observation.from_json(e["obs"])] = int(e["count"])
        for e in data.get("generalised", []):
            a.generalised.append(
                (Observation.from_json(e["first"]), Observation.from_json(e["second"]))
            )
        return a
