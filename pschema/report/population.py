"""Populations over generations: what robots teach robots (appendix A.1, docs/POPULATIONS.md).

Each learner's final memory is read for its **lexicon**: every word it knows mapped to the
referent it is most strongly associated with — a schema (by its co-occurrence ratio, as
excitation weighs it, §3.4.1) or an observation (:func:`pschema.agent.naming.strength`), the
rule a robot names by (:mod:`pschema.agent.naming`). Referents are compared across memories by
what they are, not by their ids: ``touching`` (a generalised target schema predicting a touch,
Fig. 5.3), ``grasping``, ``action:<name>`` for other schemas, ``object:<colour>`` for a block.

Per generation (``results/population.md`` + ``.json``, ``make tables``):

* **agreement with generation 0**: the share of generation 0's words (the reference lexicon:
  each word's most common referent among the script-taught learners) a learner maps to the
  same referent; mean over the generation's learners;
* **agreement within the generation**: over every pair of its learners, the share of the words
  either knows that both map to the same referent;
* **vocabulary**: the words a learner has a referent for (strength at least 0.2);
* **commands** (Exp. 11, §5.12.1): in the last stage's scene (both blocks on the table), the
  learner hears *its own* words for touching, and for touching + each block ('touch',
  'touch red', 'touch green' in generation 0's words); right when the most excited
  instantiation (Fig. 5.38-5.41) is the touching schema on the named block (either block for
  the verb alone). A learner without a word for the verb or the block fails that command.

Noise levels 0, 0.1 and 0.3 share one script-taught generation 0. Besides, the done-when of
issue 25: 20 learners taught by the script and 20 taught by robots drawn from them (noise 0), each
checked for the touching schema, a word for it, and the commands.
"""

from __future__ import annotations

import itertools
import json
import statistics
import tempfile
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pschema.run.population import Learner, Population, run_generations

ROOT = Path(__file__).resolve().parents[2]
CURRICULUM = ROOT / "curricula" / "population_touch.yaml"
NOISE = (0.0, 0.1, 0.3)
GENERATIONS = 5
POPULATION = 6
#: the learners of the robot-taught vs script-taught comparison (issue 25's done-when)
PAIRED = 20
#: a robot-taught learner's commands succeed "as well as" a script-taught one's within this
MARGIN = 0.1
THRESHOLD = 0.2
TOUCHING = "touching"
COMMANDS = ((TOUCHING,), (TOUCHING, "object:red"), (TOUCHING, "object:green"))


# ----------------------------------------------------------------------------- lexicon
def schema_referent(schema: Any) -> str:
    """What a schema is, comparable across memories."""
    types = {o.type for o in schema.predicted()}
    if schema.generalised and schema.action_name == "target" and "touch" in types:
        return TOUCHING
    if schema.action_name == "grasp" and "holding" in types:
        return "grasping"
    return f"action:{schema.action_name}"


def observation_referent(o: Any) -> str:
    from pschema.agent.observation import is_variable

    colour = o.get("colour")
    if colour is not None and not is_variable(colour):
        return f"object:{colour}"
    return o.type


def lexicon(memory: Any, threshold: float = THRESHOLD) -> dict[str, tuple[str, float]]:
    """Each word the memory knows -> (its strongest referent, the strength), at least
    ``threshold`` (ties: an act before a block, then the referent's name)."""
    from pschema.agent import naming

    assoc = memory.obs_assoc
    out: dict[str, tuple[str, float]] = {}
    words = {w for w in set(assoc.seen) | set(memory.schema_assoc_totals) if w.type == naming.WORD}
    for w in sorted(words, key=lambda o: o.sort_key()):
        cands: dict[str, float] = {}
        acts: set[str] = set()
        for s in memory.schemas:
            r = naming.schema_word_ratios(memory, s).get(w, 0.0)
            if r > 0:
                k = schema_referent(s)
                acts.add(k)
                cands[k] = max(cands.get(k, 0.0), r)
        # a block heard with the word: its strength counts the generalised pattern that
        # covers it too (Alg. 8), as naming does
        for o in {o for (o, ww) in assoc.together if ww == w}:
            r = naming.strength(assoc, o, w)
            if r > 0:
                k = observation_referent(o)
                cands[k] = max(cands.get(k, 0.0), r)
        if not cands:
            continue
        # a tie between an act and what was perceived when the word was heard goes to the
        # act: 'touch', heard twice while touching the blue block where it stood, names the
        # touching schema (Exp. 8) as strongly as that block and that touch sensation
        ref, score = min(cands.items(), key=lambda kv: (-kv[1], kv[0] not in acts, kv[0]))
        if score >= threshold:
            out[str(w.get("word"))] = (ref, round(score, 6))
    return out


def words_for(lex: Mapping[str, tuple[str, float]], referent: str) -> str | None:
    """The learner's word for ``referent``: the strongest of those naming it."""
    hits = [(s, w) for w, (r, s) in lex.items() if r == referent]
    return min(hits, key=lambda t: (-t[0], t[1]))[1] if hits else None


# ----------------------------------------------------------------------------- commands
def command_scene(run_dir: Path) -> list[Any]:
    """The observations of the last stage's scene (both blocks on the table)."""
    from pschema.agent.observation import Observation
    from pschema.log import read_log

    last: dict[str, Any] | None = None
    for e in read_log(run_dir / "log.mcap").entries:
        if e.topic == "/world/state":
            last = e.json()
    assert last is not None, f"{run_dir}: no world state logged"
    return [Observation(o["type"], o["props"]) for o in last["observations"]]


def command_results(memory: Any, lex: Mapping[str, tuple[str, float]],
                    scene: Sequence[Any]) -> list[bool]:
    """Each of :data:`COMMANDS` said in the learner's own words: obeyed? (module docstring)"""
    from pschema.agent import naming
    from pschema.agent.controller import Agent
    from pschema.agent.observation import WorldState

    agent = Agent(memory)
    out = []
    for meanings in COMMANDS:
        said = [words_for(lex, m) for m in meanings]
        if any(w is None for w in said):
            out.append(False)
            continue
        world = WorldState([*scene, *(naming.word_observation(str(w)) for w in said)])
        ex = agent.excite(world)
        sel = ex.selected
        if sel is None or schema_referent(memory.schemas[sel.schema_id]) != TOUCHING:
            out.append(False)
            continue
        inst = memory.instance_of(sel)
        colours = {o.get("colour") for o in inst.pre if o.type == "visual"}
        want = {m.split(":", 1)[1] for m in meanings if m.startswith("object:")}
        out.append(not want or want <= colours)
    return out


# ----------------------------------------------------------------------------- measures
@dataclass(frozen=True)
class LearnerFacts:
    generation: int
    index: int
    seed: int
    teacher: int | None
    lexicon: dict[str, tuple[str, float]]
    touching: bool  # has the generalised touching schema
    commands: tuple[bool, ...]
    misnamed: int  # utterances its teacher mis-named


def facts(m: Learner) -> LearnerFacts:
    from pschema.agent.persist import load_memory
    from pschema.log import read_log

    run = Path(m.run_dir)
    mem = load_memory(run / "memory.json")
    lex = lexicon(mem)
    misnamed = sum(1 for e in read_log(run / "log.mcap").entries if e.topic == "/caregiver/event"
                   and e.json()["detail"].get("misnamed"))
    touching = any(schema_referent(s) == TOUCHING for s in mem.generalised())
    return LearnerFacts(m.generation, m.index, m.seed, m.teacher, lex, touching,
                        tuple(command_results(mem, lex, command_scene(run))), misnamed)


def reference(gen0: Sequence[LearnerFacts]) -> dict[str, str]:
    """Generation 0's lexicon: each word's most common referent among its learners."""
    votes: dict[str, Counter[str]] = {}
    for f in gen0:
        for w, (r, _) in f.lexicon.items():
            votes.setdefault(w, Counter())[r] += 1
    return {w: min(c.items(), key=lambda kv: (-kv[1], kv[0]))[0] for w, c in sorted(votes.items())}


def agreement(lex: Mapping[str, tuple[str, float]], ref: Mapping[str, str]) -> float:
    return sum(1 for w, r in ref.items() if w in lex and lex[w][0] == r) / len(ref) if ref else 0.0


def pair_agreement(a: Mapping[str, tuple[str, float]], b: Mapping[str, tuple[str, float]]) -> float:
    words = set(a) | set(b)
    if not words:
        return 1.0
    return sum(1 for w in words if w in a and w in b and a[w][0] == b[w][0]) / len(words)


def _ms(xs: Sequence[float]) -> dict[str, float]:
    return {"mean": round(statistics.fmean(xs), 4) if xs else 0.0,
            "sd": round(statistics.pstdev(xs), 4) if len(xs) > 1 else 0.0}


def generation_rows(gens: Sequence[Sequence[LearnerFacts]], ref: Mapping[str, str]
                    ) -> list[dict[str, Any]]:
    rows = []
    for g, fs in enumerate(gens):
        within = [pair_agreement(a.lexicon, b.lexicon) for a, b in itertools.combinations(fs, 2)]
        vocab = Counter(w for f in fs for w in f.lexicon)
        rows.append({
            "generation": g,
            "learners": len(fs),
            "agreement_with_g0": _ms([agreement(f.lexicon, ref) for f in fs]),
            "agreement_within": _ms(within),
            "vocabulary": _ms([float(len(f.lexicon)) for f in fs]),
            "words": dict(sorted(vocab.items())),
            "touching": sum(f.touching for f in fs),
            "commands": _ms([statistics.fmean(f.commands) for f in fs]),
            "misnamed": sum(f.misnamed for f in fs),
        })
    return rows


def population_facts(pop: Population) -> list[list[LearnerFacts]]:
    return [[facts(m) for m in gen] for gen in pop.learners]


def table(rows: Sequence[Mapping[str, Any]]) -> str:
    """The per-generation table (what ``pschema generations`` prints)."""

    def ms(d: Mapping[str, float], fmt: str = ".3f") -> str:
        return f"{d['mean']:{fmt}} ± {d['sd']:{fmt}}"

    lines = ["| generation | learners | agreement with g0 | agreement within | vocabulary | "
             "words (learners knowing each) | touching | commands obeyed | mis-named |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        words = ", ".join(f"{w} {n}" for w, n in r["words"].items()) or "-"
        lines.append(f"| {r['generation']} | {r['learners']} | {ms(r['agreement_with_g0'])} | "
                     f"{ms(r['agreement_within'])} | {ms(r['vocabulary'], '.2f')} | {words} | "
                     f"{r['touching']}/{r['learners']} | {ms(r['commands'])} | {r['misnamed']} |")
    return "\n".join(lines) + "\n"


# ----------------------------------------------------------------------------- the study
def paired(work: Path, n: int = PAIRED, *, executor: str = "process", jobs: int | None = None,
           ray_address: str | None = None) -> dict[str, Any]:
    """n script-taught learners and n robot-taught ones (noise 0): the done-when figures."""
    pop = run_generations(CURRICULUM, generations=1, population=n, noise=0.0,
                          out=work / "paired", executor=executor, jobs=jobs,
                          ray_address=ray_address, first_seed=1000)
    g0, g1 = population_facts(pop)
    out: dict[str, Any] = {"learners": n, "margin": MARGIN}
    for label, fs in (("script_taught", g0), ("robot_taught", g1)):
        word_ok = [f.touching and words_for(f.lexicon, TOUCHING) is not None for f in fs]
        out[label] = {
            "touching": sum(f.touching for f in fs),
            "touching_and_word": sum(word_ok),
            "commands": _ms([statistics.fmean(f.commands) for f in fs]),
            "all_commands_obeyed": sum(all(f.commands) for f in fs),
        }
    gap = out["script_taught"]["commands"]["mean"] - out["robot_taught"]["commands"]["mean"]
    out["commands_gap"] = round(gap, 4)
    out["as_well_as_script"] = gap <= MARGIN
    return out


def study(work: Path, *, generations: int = GENERATIONS, population: int = POPULATION,
          noise: Sequence[float] = NOISE, executor: str = "process", jobs: int | None = None,
          ray_address: str | None = None) -> dict[str, Any]:
    """Every noise level over ``generations`` (one shared generation 0); the figures."""
    base: Population | None = None
    levels: dict[str, Any] = {}
    ref: dict[str, str] = {}
    for p in noise:
        pop = run_generations(CURRICULUM, generations=generations, population=population,
                              noise=p, out=work / f"noise-{p}", executor=executor, jobs=jobs,
                              ray_address=ray_address, base=base)
        base = base or pop
        gens = population_facts(pop)
        ref = reference(gens[0])
        levels[f"{p:g}"] = {
            "noise": p,
            "generations": generation_rows(gens, ref),
            "teachers": [[m.teacher for m in gen] for gen in pop.learners[1:]],
        }
    return {"curriculum": "curricula/population_touch.yaml", "perception": "state",
            "generations": generations, "population": population, "reference": ref,
            "noise": levels}


def closing_note(fig: Mapping[str, Any]) -> str:
    """What the curves show, read from the figures (not written ahead of them)."""
    parts = []
    for key, lv in fig["noise"].items():
        rows = lv["generations"]
        first, last = rows[1] if len(rows) > 1 else rows[0], rows[-1]
        parts.append(f"noise {key}: agreement with generation 0 "
                     f"{first['agreement_with_g0']['mean']:.2f} in generation 1 → "
                     f"{last['agreement_with_g0']['mean']:.2f} in generation {last['generation']}, "
                     f"within {last['agreement_within']['mean']:.2f}, vocabulary "
                     f"{last['vocabulary']['mean']:.2f}, commands {last['commands']['mean']:.2f}")
    return "; ".join(parts)


def interpretation(fig: Mapping[str, Any]) -> str:
    """The closing note's reading of the curves, each claim checked on the figures."""
    ref = fig["reference"]
    out = []
    zero = fig["noise"].get("0")
    if zero is not None and len(zero["generations"]) > 1:
        rows = zero["generations"]
        lost = sorted(set(ref) - set(rows[1]["words"]))
        steady = all(r["agreement_with_g0"] == rows[1]["agreement_with_g0"] for r in rows[1:])
        whole = all(r["agreement_within"]["mean"] == 1.0 for r in rows)
        out.append(
            "Without noise the lexicon is passed on "
            + ("unchanged from generation 1 on" if steady else "with changes")
            + (", every learner of a generation mapping its words alike" if whole else "")
            + (", except the words for what a watching robot cannot see: "
               + ", ".join(f"'{w}'" for w in lost)
               + " (said on an act whose only effect is on the learner's own body, a release "
                 "with nothing held: §3.8's interpretation needs a visible effect, so no robot "
                 "names it)" if lost else "")
            + ".")
    noisy = {k: lv["generations"] for k, lv in fig["noise"].items() if k != "0"}
    if noisy and all(len(r) > 1 for r in noisy.values()):
        falls = all(r[-1]["agreement_with_g0"]["mean"] < r[1]["agreement_with_g0"]["mean"]
                    for r in noisy.values())
        converged = any(r[-1]["agreement_within"]["mean"] == 1.0 for r in noisy.values())
        ordered = [r[-1]["agreement_with_g0"]["mean"]
                   for _, r in sorted(noisy.items(), key=lambda kv: float(kv[0]))]
        more = all(a > b for a, b in itertools.pairwise(ordered))
        out.append(
            "With noise, agreement with generation 0 "
            + ("falls over the generations at every noise level" if falls
               else "does not fall at every noise level")
            + (", lower in the last generation the higher the noise" if more else "")
            + ", and "
            + ("no noisy population converges on a shared lexicon of its own (agreement within "
               "the last generation below 1)" if not converged
               else "a noisy population converges on a shared lexicon of its own")
            + ".")
        if not converged:
            out.append(
                "This is not the Steels-style outcome, nor should it be: in Steels' language "
                "games speaker and hearer learn from each game's success or failure and align, "
                "horizontally, so a population converges on a shared lexicon despite the "
                "randomness of communication (§2.3.5, [106]). Here transmission is vertical and "
                "one-way — the teacher speaks, the learner never answers — so every "
                "generation's mis-namings are inherited and add up, as in iterated learning "
                "without feedback. One mis-naming can cost a word: Alg. 8 keeps only what the "
                "observations heard with a word share, so a name once heard with the other "
                "block names neither (docs/POPULATIONS.md).")
    return " ".join(out)


def markdown(fig: Mapping[str, Any]) -> str:
    p = fig["paired"]
    st, rt = p["script_taught"], p["robot_taught"]
    lines = [
        "# Populations: robots teaching robots over generations (appendix A.1)",
        "",
        f"`{fig['curriculum']}`, state perception; generated by `pschema.report.population` "
        "(`make tables`; `python -m pschema.report.population` for this file alone). "
        f"Generation 0: {fig['population']} learners taught by the script; each learner of "
        "generation g+1 is taught by a robot drawn from generation g (its `memory.json` as "
        "`caregiver: {robot: ...}`), which says its own word for what it sees the learner do "
        "(§3.8) or what it shows, mis-naming with probability `noise`. See docs/POPULATIONS.md.",
        "",
        "Reference lexicon (generation 0's words and their referents): "
        + ", ".join(f"'{w}' → {r}" for w, r in fig["reference"].items()) + ".",
        "",
        "## Robot-taught vs script-taught",
        "",
        f"{p['learners']} learners taught by the script (seeds 1000-{1000 + p['learners'] - 1}) "
        f"and {p['learners']} taught by robots drawn from them (noise 0, seeds "
        f"{1000 + p['learners']}-{1000 + 2 * p['learners'] - 1}):",
        "",
        "| taught by | touching schema | touching and a word for it | commands obeyed "
        "(mean ± sd) | all three commands obeyed |",
        "|---|---|---|---|---|",
    ]
    for label, d in (("script", st), ("robot", rt)):
        lines.append(f"| {label} | {d['touching']}/{p['learners']} | "
                     f"{d['touching_and_word']}/{p['learners']} | {d['commands']['mean']:.3f} ± "
                     f"{d['commands']['sd']:.3f} | {d['all_commands_obeyed']}/{p['learners']} |")
    lines += ["", f"Commands: the robot-taught learners obey {rt['commands']['mean']:.3f} of "
              f"theirs, the script-taught {st['commands']['mean']:.3f} (gap "
              f"{p['commands_gap']:.3f}; margin {p['margin']}: "
              f"{'as well as' if p['as_well_as_script'] else 'NOT as well as'} the script's)."]
    for key, lv in fig["noise"].items():
        lines += ["", f"## Noise {key}", "", table(lv["generations"]).rstrip()]
    lines += ["", "Plot: `population.png` (agreement with generation 0 and within each "
              "generation, per noise level).", "", "## What the curves show", "",
              closing_note(fig) + ".", "", interpretation(fig)]
    return "\n".join(lines) + "\n"


def plot(fig: Mapping[str, Any], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    f, (ax, bx) = plt.subplots(1, 2, figsize=(9, 3.6), sharey=True)
    for key, lv in fig["noise"].items():
        rows = lv["generations"]
        gs = [r["generation"] for r in rows]
        ax.errorbar(gs, [r["agreement_with_g0"]["mean"] for r in rows],
                    yerr=[r["agreement_with_g0"]["sd"] for r in rows], marker="o", capsize=3,
                    label=f"noise {key}")
        bx.plot(gs, [r["agreement_within"]["mean"] for r in rows], marker="o",
                label=f"noise {key}")
    ax.set_title("agreement with generation 0")
    bx.set_title("agreement within the generation")
    for x in (ax, bx):
        x.set_xlabel("generation")
        x.set_ylim(-0.05, 1.05)
    ax.set_ylabel("share of words, same referent")
    ax.legend(fontsize=8)
    f.tight_layout()
    f.savefig(path, dpi=90, metadata={"Software": None})
    plt.close(f)


def write_population(out: Path, *, executor: str = "process", jobs: int | None = None,
                     generations: int = GENERATIONS, population: int = POPULATION,
                     paired_n: int = PAIRED) -> dict[str, Any]:
    """Write ``population.md``, ``population.json`` and ``population.png`` into ``out``."""
    with tempfile.TemporaryDirectory(prefix="pschema-population-") as tmp:
        fig = study(Path(tmp), generations=generations, population=population,
                    executor=executor, jobs=jobs)
        fig["paired"] = paired(Path(tmp), paired_n, executor=executor, jobs=jobs)
    fig["note"] = closing_note(fig)
    out.mkdir(parents=True, exist_ok=True)
    (out / "population.json").write_text(json.dumps(fig, indent=2) + "\n")
    (out / "population.md").write_text(markdown(fig))
    plot(fig, out / "population.png")
    return fig


def main(argv: Sequence[str] | None = None) -> int:
    import argparse
    import sys

    ap = argparse.ArgumentParser(prog="python -m pschema.report.population",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=ROOT / "results")
    ap.add_argument("--executor", default="process", choices=("serial", "process", "ray"))
    ap.add_argument("--jobs", type=int, default=None)
    a = ap.parse_args(argv)
    fig = write_population(a.out, executor=a.executor, jobs=a.jobs)
    print(fig["note"], file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
