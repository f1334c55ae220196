"""Exp. 14 (§6.2.4): naming and translation through experience, over seeds.

``curricula/experiments/exp14_translation.yaml`` teaches three blocks' names and a word for
every block in one language, then — in other stages, at other places, in another order — in a
second; no sentence pairs them. Then the caregiver asks (``ask`` rules), and the robot answers
from its memory on ``/agent/answer`` (:mod:`pschema.agent.naming`). Read back from each run:

* **naming** — "what is this (block) called in L?", per language;
* **translation** — "what is X in L?" for each block's name, with the blocks in view;
* **contextual** — "what is <the word for every block> in L?" with one block in view: right
  when it names *that* block in L.

Translation and the contextual case are scored for the robot (``embodied``) and for two
baselines without a body: ``cooccurrence``, a dictionary of word pairs heard close together in
the same utterance stream (:class:`pschema.agent.naming.CooccurrenceDictionary`), and
``no_context``, the same memory asked without the current context (every observation and
schema the word was ever heard with).

The right answers come from the lexicon the curriculum was written with (:data:`LEXICON`);
``run_translation(..., lexicon=...)`` runs the same curriculum with the words replaced by
another lexicon (the figures must not depend on the tokens). ``write_translation(out, seeds)``
writes ``results/translation.md`` and ``results/translation.json`` (``make tables``).
"""

from __future__ import annotations

import json
import re
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
CURRICULUM = ROOT / "curricula" / "experiments" / "exp14_translation.yaml"
#: language -> object -> its word in the curriculum; "*" is the word for every block
LEXICON: dict[str, dict[str, str]] = {
    "en": {"red": "apple", "green": "pear", "blue": "plum", "*": "fruit"},
    "cy": {"red": "afal", "green": "gellygen", "blue": "eirinen", "*": "ffrwyth"},
}
METHODS = ("embodied", "cooccurrence", "no_context")


@dataclass
class Trial:
    """One question asked in a run, what the robot and the baselines answered, the truth."""

    kind: str  # naming | translation | contextual
    lang: str
    asked: str
    expected: str
    answers: dict[str, str | None] = field(default_factory=dict)  # method -> answer

    def ok(self, method: str) -> bool:
        return self.answers.get(method) == self.expected


def renamed(config_yaml: str, lexicon: Mapping[str, Mapping[str, str]]) -> str:
    """The resolved curriculum with :data:`LEXICON`'s words replaced by ``lexicon``'s."""
    swap = {LEXICON[lang][k]: lexicon[lang][k] for lang in LEXICON for k in LEXICON[lang]}
    pat = re.compile(r"\b(" + "|".join(map(re.escape, sorted(swap, key=len, reverse=True)))
                     + r")\b")
    return pat.sub(lambda m: swap[m.group(1)], config_yaml)


def trials(run_dir: Path, lexicon: Mapping[str, Mapping[str, str]] = LEXICON) -> list[Trial]:
    """Every question of one exp14 run, scored for the robot and both baselines."""
    import yaml

    from pschema.agent import naming
    from pschema.agent.persist import load_memory
    from pschema.log import read_log

    cfg = yaml.safe_load((run_dir / "config.resolved.yaml").read_text())
    in_view = {s["name"]: (s.get("constraints") or {}).get("objects") for s in cfg["stages"]}
    memory = load_memory(run_dir / "memory.json")
    stream = naming.CooccurrenceDictionary()
    answers = []
    for e in read_log(run_dir / "log.mcap").entries:
        if e.topic == "/caregiver/event":
            m = e.json()
            if m["response"] == "say":
                for w in m["detail"].get("words", []):
                    stream.add(int(m["step"]), str(w), m["detail"].get("lang"))
        elif e.topic == "/agent/answer":
            answers.append(e.json())
    object_of = {lang: {w: o for o, w in lex.items() if o != "*"} for lang, lex in lexicon.items()}
    out = []
    for a in answers:
        lang = a["lang"]
        if a["question"] == "name":
            t = Trial("naming", lang, a["object"], lexicon[lang][a["object"]])
        elif a["question"] == "translate":
            src = next(lg for lg, lex in lexicon.items() if a["word"] in lex.values())
            if a["word"] == lexicon[src]["*"]:
                (obj,) = in_view[a["stage"]] or [None]
                t = Trial("contextual", lang, a["word"], lexicon[lang][obj])
            else:
                t = Trial("translation", lang, a["word"], lexicon[lang][object_of[src][a["word"]]])
            w = naming.find_word(memory, a["word"], src)
            blind = None if w is None else naming.translate(memory, w, lang, None).word
            t.answers["cooccurrence"] = stream.translate(a["word"], lang)
            t.answers["no_context"] = blind
        else:
            continue
        t.answers["embodied"] = a["answer"]
        out.append(t)
    return out


def plan_translation(seeds: Sequence[int], work: Path,
                     lexicon: Mapping[str, Mapping[str, str]] = LEXICON) -> list[Any]:
    """The jobs of :func:`run_translation`."""
    from pschema.run.launchers import JobSpec
    from pschema.run.sweep import plan_sweep

    plan = plan_sweep(CURRICULUM, seeds=len(seeds), first_seed=min(seeds), perception="state")
    return [JobSpec(s.key, s.variant, renamed(s.config_yaml, lexicon), s.source, s.seed,
                    s.perception, str(work / str(s.seed)))
            for s in plan.specs if s.seed in seeds]


def run_translation(
    seeds: Sequence[int], work: Path, *, lexicon: Mapping[str, Mapping[str, str]] = LEXICON,
    executor: str = "process", jobs: int | None = None,
) -> dict[int, list[Trial]]:
    """Run exp14 (state perception) on ``seeds`` with ``lexicon``'s words; trials per seed."""
    from pschema.run.launchers import run_jobs

    specs = plan_translation(seeds, work, lexicon)
    outs = run_jobs(specs, executor, jobs=jobs)
    failed = [o for o in outs if o.status != "COMPLETED"]
    if failed:
        raise RuntimeError("; ".join(f"{o.key}: {o.error}" for o in failed))
    return {o.seed: trials(Path(str(o.run_dir)), lexicon) for o in outs}


def _acc(ts: Sequence[Trial], method: str) -> float:
    return round(sum(t.ok(method) for t in ts) / len(ts), 4) if ts else 0.0


def figures(by_seed: Mapping[int, Sequence[Trial]]) -> dict[str, Any]:
    """The figures of ``results/translation.json`` (accuracies over every seed's trials)."""
    every = [t for ts in by_seed.values() for t in ts]
    langs = sorted({t.lang for t in every if t.kind == "naming"})
    return {
        "seeds": len(by_seed),
        "naming": {lg: _acc([t for t in every if t.kind == "naming" and t.lang == lg],
                            "embodied") for lg in langs},
        "translation": {m: _acc([t for t in every if t.kind == "translation"], m)
                        for m in METHODS},
        "contextual": {m: _acc([t for t in every if t.kind == "contextual"], m)
                       for m in METHODS},
    }


def _per_seed(ts: Sequence[Trial], kind: str, method: str) -> str:
    sel = [t for t in ts if t.kind == kind]
    return f"{sum(t.ok(method) for t in sel)}/{len(sel)}"


def markdown(by_seed: Mapping[int, Sequence[Trial]], fig: Mapping[str, Any]) -> str:
    lines = [
        "# Exp. 14 — naming and translation through experience (§6.2.4)",
        "",
        "`curricula/experiments/exp14_translation.yaml`, state perception, seeds "
        f"0-{len(by_seed) - 1}; generated by `pschema.report.translation` (`make tables`). "
        "Two languages (en, cy) taught in separate stages, at other places, in another order, "
        "no parallel sentences. Answers from `/agent/answer`; see docs/LANGUAGE.md.",
        "",
        "| measure | embodied | co-occurrence dictionary | same memory, no context |",
        "|---|---|---|---|",
    ]
    for lg, v in fig["naming"].items():
        lines.append(f"| naming, {lg} | {v:.3f} | - | - |")
    for kind, label in (("translation", "translation (name X in L, blocks in view)"),
                        ("contextual", "contextual (word for every block, one block in view)")):
        row = fig[kind]
        lines.append(f"| {label} | {row['embodied']:.3f} | {row['cooccurrence']:.3f} | "
                     f"{row['no_context']:.3f} |")
    lines += ["", "Per seed (correct / asked):", "",
              "| seed | naming | translation | contextual | contextual, co-occurrence | "
              "contextual, no context |", "|---|---|---|---|---|---|"]
    for seed in sorted(by_seed):
        ts = by_seed[seed]
        lines.append(f"| {seed} | {_per_seed(ts, 'naming', 'embodied')} | "
                     f"{_per_seed(ts, 'translation', 'embodied')} | "
                     f"{_per_seed(ts, 'contextual', 'embodied')} | "
                     f"{_per_seed(ts, 'contextual', 'cooccurrence')} | "
                     f"{_per_seed(ts, 'contextual', 'no_context')} |")
    return "\n".join(lines) + "\n"


def write_translation(out: Path, seeds: Sequence[int], *, executor: str = "process",
                      jobs: int | None = None) -> dict[str, Any]:
    """Write ``translation.md`` and ``translation.json`` into ``out``; return the figures."""
    with tempfile.TemporaryDirectory(prefix="pschema-exp14-") as tmp:
        by_seed = run_translation(list(seeds), Path(tmp), executor=executor, jobs=jobs)
    fig = figures(by_seed)
    out.mkdir(parents=True, exist_ok=True)
    (out / "translation.json").write_text(json.dumps(fig, indent=2) + "\n")
    (out / "translation.md").write_text(markdown(by_seed, fig))
    return fig


def main(argv: Sequence[str] | None = None) -> int:
    import argparse
    import sys

    ap = argparse.ArgumentParser(prog="python -m pschema.report.translation",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=ROOT / "results")
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--executor", default="process", choices=("serial", "process", "ray"))
    ap.add_argument("--jobs", type=int, default=None)
    ap.add_argument("--lexicon", type=Path, default=None,
                    help="a JSON file {lang: {red|green|blue|*: word}}: run with these words "
                         "instead and print the figures (nothing is written)")
    a = ap.parse_args(argv)
    if a.lexicon is not None:
        lex = json.loads(a.lexicon.read_text())
        with tempfile.TemporaryDirectory(prefix="pschema-exp14-") as tmp:
            fig = figures(run_translation(range(a.seeds), Path(tmp), lexicon=lex,
                                          executor=a.executor, jobs=a.jobs))
        print(json.dumps(fig, indent=2))
        return 0
    fig = write_translation(a.out, range(a.seeds), executor=a.executor, jobs=a.jobs)
    print(json.dumps(fig, indent=2), file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
