"""Every language figure (Fig. 5.30-5.41, Exp. 8-11) from curriculum runs over seeds.

Each experiment's curriculum is run on every seed twice: as written, and with the
``no_words`` control (``curricula/ablations/no_words.yaml``: the caregiver says the same things
at the same moments, the robot hears nothing). Every figure file gives, per seed, what the
thesis states (the claim is checked on the run) and the same measure in the control, so an
effect that also appears without the words is visibly not theirs.

The runs go through :mod:`pschema.run.sweep` and :mod:`pschema.run.launchers` (the executors
``pschema compare`` uses); the figures are read back from each run's log and memory. The
output is deterministic: no timings, timestamps or absolute paths.

``write_language(out, seeds)`` is called by ``make tables`` (:mod:`pschema.report.tables`).
"""

from __future__ import annotations

import json
import statistics
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
EXP = ROOT / "curricula" / "experiments"
CURRICULA = {
    "exp08": EXP / "exp08_verbs.yaml",
    "exp09": EXP / "exp09_noisy_verbs.yaml",
    "exp10": EXP / "exp10_nouns_adjectives.yaml",
    "exp11": EXP / "exp11_sentences.yaml",
}
CONTROL = "no_words"
#: Exp. 11's utterances, in the thesis's figure order (Fig. 5.38-5.41)
UTTERANCES = ("touch", "red", "touch red", "touch green")
SENTENCES = ("this is touch", "this is grasp", "this is drop")


# ----------------------------------------------------------------------------- runs
@dataclass
class RunData:
    """One finished run, read back: its log messages by topic and its final memory."""

    seed: int
    variant: str
    messages: dict[str, list[dict[str, Any]]]
    memory: Any
    stages: list[dict[str, Any]]

    def topic(self, name: str) -> list[dict[str, Any]]:
        return self.messages.get(name, [])


def load_run(run_dir: Path, seed: int, variant: str) -> RunData:
    from pschema.agent.persist import load_memory
    from pschema.log import read_log

    msgs: dict[str, list[dict[str, Any]]] = {}
    for e in read_log(run_dir / "log.mcap").entries:
        msgs.setdefault(e.topic, []).append(e.json())
    summary = json.loads((run_dir / "summary.json").read_text())
    return RunData(seed, variant, msgs, load_memory(run_dir / "memory.json"), summary["stages"])


def plan_curricula(keys: Sequence[str], seeds: Sequence[int], work: Path) -> list[Any]:
    """The jobs of :func:`run_curricula` (each curriculum with and without words)."""
    from pschema.run.launchers import JobSpec
    from pschema.run.sweep import plan_sweep

    specs: list[JobSpec] = []
    for key in keys:
        plan = plan_sweep(CURRICULA[key], ablations=[CONTROL], seeds=len(seeds),
                          first_seed=min(seeds), perception="state")
        for s in plan.specs:
            if s.seed in seeds:
                specs.append(JobSpec(f"{key}/{s.key}", s.variant, s.config_yaml, s.source,
                                     s.seed, s.perception, str(work / key / s.variant / str(s.seed))))
    return specs


def run_curricula(
    keys: Sequence[str], seeds: Sequence[int], work: Path, *, executor: str = "process",
    jobs: int | None = None,
) -> dict[str, dict[str, dict[int, RunData]]]:
    """Run each curriculum on ``seeds`` with and without words; {key: {variant: {seed: run}}}."""
    from pschema.run.launchers import run_jobs

    specs = plan_curricula(keys, seeds, work)
    outs = run_jobs(specs, executor, jobs=jobs)
    failed = [o for o in outs if o.status != "COMPLETED"]
    if failed:
        raise RuntimeError("; ".join(f"{o.key}: {o.error}" for o in failed))
    res: dict[str, dict[str, dict[int, RunData]]] = {}
    for spec, o in zip(specs, outs, strict=True):
        key = spec.key.split("/")[0]
        res.setdefault(key, {}).setdefault(o.variant, {})[o.seed] = load_run(
            Path(str(o.run_dir)), o.seed, o.variant)
    return res


# ----------------------------------------------------------------------------- helpers
def touching_ids(mem: Any) -> set[int]:
    """Generalised schemas with a target action predicting a touch (Fig. 5.3)."""
    return {s.id for s in mem.generalised() if s.action_name == "target"
            and any(o.type == "touch" for o in s.predicted())}


def grasping_ids(mem: Any) -> set[int]:
    return {s.id for s in mem.generalised() if s.action_name == "grasp"
            and any(o.type == "holding" for o in s.predicted())}


def _by_step(run: RunData, topic: str, stage: str | None = None) -> dict[int, dict[str, Any]]:
    return {m["step"]: m for m in run.topic(topic) if stage is None or m["stage"] == stage}


def _selected_exc(m: dict[str, Any] | None) -> float:
    if m is None or m.get("selected") is None:
        return 0.0
    return float(m["selected"]["excitation"])


def _touched(run: RunData, step: int) -> set[Any]:
    for m in run.topic("/world/state"):
        if m["step"] == step and m["phase"] == "after":
            return {o["props"].get("id") for o in m["observations"] if o["type"] == "touch"}
    return set()


def _ms(xs: Sequence[float]) -> str:
    if not xs:
        return "-"
    sd = statistics.pstdev(xs) if len(xs) > 1 else 0.0
    return f"{statistics.fmean(xs):.3f} ± {sd:.3f}"


def _md(cols: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    lines = ["| " + " | ".join(cols) + " |", "|" + "|".join("---" for _ in cols) + "|"]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def _thesis(key: str) -> str:
    from pschema.curriculum.thesis import load_thesis_results

    return str(load_thesis_results()["qualitative"][key])


# ----------------------------------------------------------------------------- Exp. 8
@dataclass
class Cue:
    """One 'touch' said on the robot's boredom (peak b or d) and what followed."""

    label: str
    step: int  # the step whose decision heard it
    before: float  # top excitation of the step before (the bored robot)
    heard: float  # top excitation on hearing it
    selected_touching: bool
    kind: str  # what the step's act was (touching | other ...)


#: the caregiver triggers that say the robot is bored (Exp. 8's cue: a reaction to the robot
#: turning away from a schema it repeated, issue 22; or an excitation level, as before)
BOREDOM_TRIGGERS = ("turned_away", "excitation_below")


def exp08_cues(run: RunData) -> list[Cue]:
    """Peaks b and d: the boredom cues, each with the step that heard it."""
    exc = _by_step(run, "/agent/excitation")
    acts = _by_step(run, "/agent/action")
    touch = touching_ids(run.memory)
    out = []
    stages = ("learning the verb touch", "the verb at a new place")
    for label, stage in zip(("b", "d"), stages, strict=True):
        cues = [m for m in run.topic("/caregiver/event") if m["stage"] == stage
                and m["response"] == "say" and m["trigger"] in BOREDOM_TRIGGERS]
        if not cues:
            continue
        h = cues[0]["step"] + 1  # said between steps: heard by the next decision
        m = exc.get(h)
        sel = None if m is None or m.get("selected") is None else m["selected"]["schema_id"]
        out.append(Cue(label, h, _selected_exc(exc.get(h - 1)), _selected_exc(m),
                       sel in touch, str(acts.get(h, {}).get("schema_kind", "-"))))
    return out


def exp08_ok(cues: Sequence[Cue]) -> bool:
    return len(cues) == 2 and all(c.selected_touching and c.heard > c.before for c in cues)


def write_fig_5_30(out: Path, runs: dict[str, dict[int, RunData]]) -> dict[str, Any]:
    base, ctl = runs["base"], runs[CONTROL]
    rows, ok_n, ctl_n = [], 0, 0
    for seed in sorted(base):
        cb, cc = exp08_cues(base[seed]), exp08_cues(ctl[seed])
        ok, cok = exp08_ok(cb), exp08_ok(cc)
        ok_n += ok
        ctl_n += cok
        cmap = {c.label: c for c in cc}

        def cell(c: Cue, cmap: dict[str, Cue] = cmap) -> str:
            k = cmap.get(c.label)
            ctl_txt = "-" if k is None else f"{k.heard:.3f} {'touch' if k.selected_touching else 'other'}"
            return (f"{c.before:.3f} → **{c.heard:.3f}** "
                    f"{'touch' if c.selected_touching else 'other'} ({c.kind}) / ctl {ctl_txt}")

        by = {c.label: c for c in cb}
        rows.append([seed, *(cell(by[k]) if k in by else "no cue" for k in ("b", "d")),
                     "yes" if ok else "no", "yes" if cok else "no"])
    _plot_fig_5_30(base[min(base)], ctl[min(ctl)], out / "fig_5_30.png")
    n = len(base)
    (out / "fig_5_30.md").write_text(
        "# Fig. 5.30: excitation over time in Exp. 8 (the verb 'touch', Adept)\n\n"
        f"Thesis: {_thesis('fig_5_30')}.\n\n"
        "Peaks (b) and (d) are the caregiver's 'touch', said when the robot is bored (it "
        "turned away from a schema it had repeated, §3.4.1). Per cue: the top excitation "
        "of the step before → on hearing 'touch', whether the most excited schema is the "
        "generalised touching schema, what the act was (a touch that misses is `other`), and "
        "the same step of the no-words control.\n\n"
        + _md(["seed", "peak (b)", "peak (d)", "holds", "holds without words"], rows)
        + f"\nHolds (touching selected and a peak at both b and d): **{ok_n}/{n}** seeds; "
        f"without the words: {ctl_n}/{n}. Plot (seed {min(base)}, with the control): "
        "`fig_5_30.png`.\n")
    return {"holds": ok_n, "control": ctl_n, "seeds": n}


def _plot_fig_5_30(run: RunData, ctl: RunData, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    stages = {"learning the verb touch", "the verb at a new place"}
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(8, 4.5), sharex=True,
                                 gridspec_kw={"height_ratios": [3, 1]})
    for r, style, name in ((run, "-", "with words"), (ctl, ":", "no words (control)")):
        ex = [(m["step"], _selected_exc(m)) for m in r.topic("/agent/excitation")
              if m["stage"] in stages]
        if ex:
            ax.plot([s for s, _ in ex], [e for _, e in ex], style, label=name)
    acts = [(m["step"], m["schema_kind"] == "touching") for m in run.topic("/agent/action")
            if m["stage"] in stages]
    bx.step([s for s, _ in acts], [int(t) for _, t in acts], where="mid")
    marks = []  # (a) 'touch' at the first touch, (b)/(d) on boredom, (c) the new place
    for m in run.topic("/caregiver/event"):
        if m["stage"] not in stages:
            continue
        if m["response"] == "say" and m["trigger"] == "robot_touches":
            marks.append(("a", m["step"]))  # heard with the touch's outcome
        elif m["response"] == "say" and m["trigger"] == "excitation_below":
            marks.append(("b" if m["stage"] == "learning the verb touch" else "d", m["step"] + 1))
        elif m["response"] == "place" and m["stage"] == "the verb at a new place":
            marks.append(("c", m["step"] + 1))
    top = ax.get_ylim()[1]
    for lab, x in marks:
        ax.axvline(x, color="grey", lw=0.6, ls="--" if lab == "c" else "-")
        ax.annotate(f"({lab})", (x + 0.3, top * 0.92), fontsize=8)
    ax.set_ylabel("top excitation")
    ax.legend(fontsize=8)
    bx.set_ylabel("touching")
    bx.set_xlabel("step")
    fig.tight_layout()
    fig.savefig(path, dpi=90, metadata={"Software": None})
    plt.close(fig)


# ----------------------------------------------------------------------------- Exp. 9
def exp09_sentences(run: RunData) -> dict[str, dict[str, Any]]:
    """Per sentence: the selected schema's kind and each word's contribution (Fig. 5.31)."""
    acts = _by_step(run, "/agent/action")
    out: dict[str, dict[str, Any]] = {}
    for m in run.topic("/agent/excitation"):
        if m["stage"] != "hearing the sentences" or not m["words"]:
            continue
        words = set(m["words"])
        verb = next((v for v in ("touch", "grasp", "drop") if v in words), None)
        if verb is None:
            continue
        c = (m.get("selected") or {}).get("contributions") or {}
        out[f"this is {verb}"] = {
            "kind": acts.get(m["step"], {}).get("schema_kind", "-"),
            "step": m["step"],
            **{w: float(c.get(f"word(word={w})", 0.0)) for w in ("this", "is", verb)},
        }
    return out


KIND = {"touch": "touching", "grasp": "grasping", "drop": "releasing"}


def write_fig_5_31_32(out: Path, runs: dict[str, dict[int, RunData]]) -> dict[str, Any]:
    base, ctl = runs["base"], runs[CONTROL]
    rows, holds, kind_ok, ctl_kind = [], 0, 0, 0
    for seed in sorted(base):
        sb, sc = exp09_sentences(base[seed]), exp09_sentences(ctl[seed])
        cacts = _by_step(ctl[seed], "/agent/action")
        ok_all, kinds_all, ckinds = True, True, True
        cells = []
        for sent in SENTENCES:
            verb = sent.split()[-1]
            d = sb.get(sent)
            if d is None:
                cells.append("not heard")
                ok_all = kinds_all = False
                continue
            ok = d[verb] > d["this"] > 0 and d[verb] > d["is"]
            kind = d["kind"] == KIND[verb]
            ck = cacts.get(d["step"], {}).get("schema_kind", "-")
            ok_all &= ok
            kinds_all &= kind
            ckinds &= ck == KIND[verb]
            cells.append(f"{verb} {d[verb]:.2f} / this {d['this']:.2f} / is {d['is']:.2f}: "
                         f"{d['kind']} (ctl {ck})")
        del sc
        holds += ok_all
        kind_ok += kinds_all
        ctl_kind += ckinds
        rows.append([seed, *cells])
    n = len(base)
    (out / "fig_5_31.md").write_text(
        "# Fig. 5.31: each word's contribution to the selected schema (Exp. 9, iCub)\n\n"
        f"Thesis: {_thesis('fig_5_31')}.\n\n"
        "Each sentence is said as a reaction to the robot: 'this is touch' when the object is "
        "put down, 'this is grasp' when the robot touches it, 'this is drop' when it has "
        "grasped it; each is heard by the next decision. Per seed and sentence: the "
        "contribution of the action word, 'this' and 'is' to the schema selected on hearing it (before the division by executions and distance, as "
        "the thesis measures), the kind of act that followed, and the act at the same step "
        "of the no-words control.\n\n"
        + _md(["seed", *(f"'{s}'" for s in SENTENCES)], rows)
        + f"\nThe action word contributes most on **{holds}/{n}** seeds. The act matches the "
        f"sentence's verb on {kind_ok}/{n} seeds; without the words on {ctl_kind}/{n} (an act "
        "that also happens without the words is not the sentence's doing).\n")
    # Fig. 5.32 from the runs' final memories: the co-occurrence ratio (excitation weight) of
    # 'this' and 'grasp' with the grasping schema, and how many schemas 'this' was heard with
    rows32, ok32 = [], 0
    for seed in sorted(base):
        mem = base[seed].memory
        g = sorted(grasping_ids(mem))
        if not g:
            rows32.append([seed, "-", "-", "-"])
            continue
        s = mem.schemas[g[0]]
        ratio = {str(w.get("word")): n / mem.schema_assoc_totals[w]
                 for w, n in s.associations.items() if mem.schema_assoc_totals.get(w)}
        n_this = sum(1 for x in mem.schemas if any(w.get("word") == "this" for w in x.associations))
        ok = ratio.get("grasp", 0.0) > ratio.get("this", 0.0)
        ok32 += ok
        rows32.append([seed, n_this, f"{ratio.get('this', 0.0):.3f}",
                       f"{ratio.get('grasp', 0.0):.3f}"])
    (out / "fig_5_32.md").write_text(
        "# Fig. 5.32: weight of 'this' and 'grasp' for the grasping schema (Exp. 9)\n\n"
        f"Thesis: {_thesis('fig_5_32')}.\n\n"
        "From each run's final memory: how many schemas 'this' was heard with, and the "
        "co-occurrence ratio of 'this' and of 'grasp' with the generalised grasping schema "
        "(the weight of their excitation, §3.4.1). The control hears no word, so it has no "
        "ratio at all.\n\n"
        + _md(["seed", "schemas 'this' heard with", "'this'", "'grasp'"], rows32)
        + f"\n'grasp' weighs more than 'this' on **{ok32}/{n}** seeds.\n")
    return {"fig_5_31": holds, "fig_5_31_act": kind_ok, "fig_5_31_act_control": ctl_kind,
            "fig_5_32": ok32, "seeds": n}


# ----------------------------------------------------------------------------- Exp. 10
def exp10_patterns(run: RunData) -> dict[str, list[Any]]:
    out: dict[str, list[Any]] = {}
    for p, w in run.memory.obs_assoc.generalised:
        out.setdefault(str(w.get("word")), []).append(p)
    return out


def _var(v: Any) -> bool:
    return isinstance(v, str) and v.startswith("$")


def exp10_checks(run: RunData) -> dict[str, bool]:
    """Fig. 5.33-5.36: names keep colour and id, near/far keep only reachability."""
    pats = exp10_patterns(run)
    ids = {"red": 2, "green": 3}
    res = {}
    for word in ("red", "green"):
        res[word] = any(p.get("colour") == word and p.get("id") == ids[word]
                        and _var(p.get("x")) and _var(p.get("y")) and _var(p.get("reachable"))
                        for p in pats.get(word, []))
    for word, reach in (("near", True), ("far", False)):
        res[word] = any(p.get("reachable") is reach
                        and all(_var(p.get(k)) for k in ("colour", "id", "x", "y"))
                        for p in pats.get(word, []))
    return res


def write_fig_5_33_36(out: Path, runs: dict[str, dict[int, RunData]]) -> dict[str, Any]:
    base, ctl = runs["base"], runs[CONTROL]
    rows, counts = [], dict.fromkeys(("red", "green", "near", "far"), 0)
    for seed in sorted(base):
        c = exp10_checks(base[seed])
        pats = exp10_patterns(base[seed])
        for k, v in c.items():
            counts[k] += v
        n_ctl = len(ctl[seed].memory.obs_assoc.generalised)
        rows.append([seed, *("yes" if c[w] else "**no**" for w in counts),
                     "; ".join(f"{w}: {' / '.join(str(p) for p in pats.get(w, []))}"
                               for w in counts), n_ctl])
    n = len(base)
    figs = {"red": "5.33", "green": "5.34", "near": "5.35", "far": "5.36"}
    (out / "fig_5_33_36.md").write_text(
        "# Fig. 5.33-5.36: generalised associations of nouns and adjectives (Exp. 10)\n\n"
        "Thesis (§5.11.1): for 'red' and 'green' \"the colour and ID components both retain "
        "specific values ... All other components are generalised\"; for 'near' and 'far' "
        "\"all components of the visual observation other than the reachability property "
        "are generalised\".\n\n"
        + _md(["seed", *(f"'{w}' (Fig. {figs[w]})" for w in counts), "patterns",
               "patterns without words"], rows)
        + "\nHolds: " + ", ".join(f"'{w}' **{counts[w]}/{n}**" for w in counts)
        + ". Without the words no association forms (last column).\n")
    return {**counts, "seeds": n}


# ----------------------------------------------------------------------------- Exp. 11
@dataclass
class Heard:
    """The first decision of an utterance stage: instantiation excitations and the act."""

    utterance: str
    touch: dict[str, float] = field(default_factory=dict)  # colour -> excitation
    grasp: dict[str, float] = field(default_factory=dict)
    kind: str = "-"
    colour: str | None = None  # the colour the executed instance was bound to
    touched: set[Any] = field(default_factory=set)
    reason: str = "-"


def exp11_heard(run: RunData) -> dict[str, Heard]:
    touch, grasp = touching_ids(run.memory), grasping_ids(run.memory)
    colour_of = {2: "red", 3: "green"}
    acts = _by_step(run, "/agent/action")
    out: dict[str, Heard] = {}
    for u in UTTERANCES:
        stage = f"hearing '{u}'"
        ms = [m for m in run.topic("/agent/excitation") if m["stage"] == stage]
        if not ms:
            continue
        m = ms[0]
        h = Heard(u)
        for c in m["candidates"]:
            col = colour_of.get(c["binding"].get("$a"))
            if col is None:
                continue
            if c["schema_id"] in touch:
                h.touch[col] = max(h.touch.get(col, 0.0), c["excitation"])
            elif c["schema_id"] in grasp:
                h.grasp[col] = max(h.grasp.get(col, 0.0), c["excitation"])
        a = acts.get(m["step"], {})
        h.kind = str(a.get("schema_kind", "-"))
        h.reason = str(a.get("reason", "-"))
        h.colour = colour_of.get(a.get("binding", {}).get("$a"))
        h.touched = {colour_of.get(i, i) for i in _touched(run, m["step"])}
        out[u] = h
    return out


def exp11_outcome(u: str, h: Heard | None) -> bool:
    """What the thesis states for the act on hearing ``u`` (§5.12.1)."""
    if h is None:
        return False
    if u == "touch":  # "either the red or green object may be touched"
        return h.kind == "touching" and bool(h.touched & {"red", "green"})
    if u == "red":  # a red instantiation (of grasping in the thesis) is the most excited
        return h.colour == "red"
    colour = u.split()[1]  # "the red instantiation of the generalised touching schema"
    return h.kind == "touching" and h.touched == {colour} and h.colour == colour


def write_fig_5_38_41(out: Path, runs: dict[str, dict[int, RunData]]) -> dict[str, Any]:
    base, ctl = runs["base"], runs[CONTROL]
    counts = dict.fromkeys(UTTERANCES, 0)
    ctl_counts = dict.fromkeys(UTTERANCES, 0)
    margins: dict[str, list[float]] = {u: [] for u in UTTERANCES}
    ctl_margins: dict[str, list[float]] = {u: [] for u in UTTERANCES}
    rows = []
    for seed in sorted(base):
        hb, hc = exp11_heard(base[seed]), exp11_heard(ctl[seed])
        cells = []
        for u in UTTERANCES:
            b, c = hb.get(u), hc.get(u)
            ok, cok = exp11_outcome(u, b), exp11_outcome(u, c)
            counts[u] += ok
            ctl_counts[u] += cok
            named = "green" if u == "touch green" else "red"
            other = "red" if named == "green" else "green"
            for h, acc in ((b, margins), (c, ctl_margins)):
                if h is not None:
                    acc[u].append(h.touch.get(named, 0.0) - h.touch.get(other, 0.0))
            if b is None:
                cells.append("not heard")
                continue
            cells.append(
                f"T r {b.touch.get('red', 0):.2f} g {b.touch.get('green', 0):.2f} · "
                f"G r {b.grasp.get('red', 0):.2f} g {b.grasp.get('green', 0):.2f} → "
                f"{b.kind} {b.colour or '-'}{'' if ok else ' **✗**'}"
                + ("" if c is None else f" (ctl {c.kind} {c.colour or '-'})"))
        rows.append([seed, *cells])
    n = len(base)
    equal = sum(abs(m) < 1e-9 for m in margins["touch"])
    claims = "\n".join(
        f"- Fig. {fig} '{u}': {_thesis(key)}. Ours: the act {act} on **{counts[u]}/{n}** "
        f"seeds (without the words {ctl_counts[u]}/{n}); red - green touch excitation "
        f"{_ms(margins[u])} (without the words {_ms(ctl_margins[u])})."
        for fig, key, u, act in (
            ("5.38", "fig_5_38", "touch", "is a touch of the red or the green object"),
            ("5.39", "fig_5_39", "red", "is on the red object"),
            ("5.40", "fig_5_40", "touch red", "is a touch of the red object"),
            ("5.41", "fig_5_41", "touch green", "is a touch of the green object"),
        ))
    (out / "fig_5_38_41.md").write_text(
        "# Fig. 5.38-5.41: excitation of the touch and grasp instantiations per utterance "
        "(Exp. 11, iCub)\n\n"
        "Each utterance has its own stage: a red and a green object are put on the table, "
        "the caregiver says it, and the robot's first decision is recorded. The whole "
        "repertoire is available (grasping included, as in the thesis). T = the generalised "
        "touching schema's red (r) and green (g) instantiations, G = the generalised grasping "
        "schema's (at chain distance 2 unless the object is being touched: grasping needs a "
        "touch); then the act and the colour it was bound to, and the control's act.\n\n"
        + _md(["seed", *(f"'{u}'" for u in UTTERANCES)], rows)
        + f"\n{claims}\n\n(For 'touch green' the margin is green - red.) On 'touch' the two "
        f"touch instantiations are exactly equal on **{equal}/{n}** seeds (unequal where a "
        "block was put on a place the robot already knows).\n")
    return {"holds": counts, "control": ctl_counts, "seeds": n, "touch_equal": equal}


# ----------------------------------------------------------------------------- entry point
WRITERS: dict[str, Callable[[Path, dict[str, dict[int, RunData]]], dict[str, Any]]] = {
    "exp08": write_fig_5_30,
    "exp09": write_fig_5_31_32,
    "exp10": write_fig_5_33_36,
    "exp11": write_fig_5_38_41,
}


def write_language(
    out: Path, seeds: Sequence[int], *, executor: str = "process", jobs: int | None = None,
    keys: Sequence[str] = tuple(CURRICULA), work: Path | None = None,
) -> dict[str, Any]:
    """Run Exp. 8-11 over ``seeds`` (and their no-words control) and write every language
    figure into ``out``; returns the per-figure success counts (also ``language.json``)."""
    out.mkdir(parents=True, exist_ok=True)
    seeds = sorted(set(seeds))
    with tempfile.TemporaryDirectory(prefix="pschema-language-") as tmp:
        runs = run_curricula(keys, seeds, Path(work) if work is not None else Path(tmp),
                             executor=executor, jobs=jobs)
        summary = {k: WRITERS[k](out, runs[k]) for k in keys}
    path = out / "language.json"
    if set(keys) != set(CURRICULA) and path.exists():  # regenerating some figures only
        summary = {**json.loads(path.read_text()), **summary}
    path.write_text(json.dumps(summary, indent=2, sort_keys=True) + "\n")
    return summary


if __name__ == "__main__":  # pragma: no cover - a convenience for one-off regeneration
    import argparse

    ap = argparse.ArgumentParser(prog="python -m pschema.report.language")
    ap.add_argument("--out", type=Path, default=ROOT / "results")
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--executor", default="process")
    ap.add_argument("--jobs", type=int, default=None)
    ap.add_argument("--only", nargs="*", default=list(CURRICULA), choices=list(CURRICULA))
    a = ap.parse_args()
    print(json.dumps(write_language(a.out, range(a.seeds), executor=a.executor, jobs=a.jobs,
                                    keys=a.only), indent=2))
