"""Figures from a log: excitation with the kind of schema executed (Fig. 5.30) and per-word
excitation contributions (Fig. 5.31). matplotlib with the Agg backend (headless)."""

from __future__ import annotations

from pathlib import Path
from typing import TypeVar

from pydantic import BaseModel

from pschema.errors import LogError
from pschema.log.reader import LogData
from pschema.log.views import ExcitationPeakView, ExcitationView
from pschema.messages import ActionMsg

M = TypeVar("M", bound=BaseModel)

PLOTS = ("excitation", "words")


def _pyplot():  # type: ignore[no-untyped-def]
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _views(log: LogData, model: type[M], topic: str = "/agent/excitation") -> list[M]:
    return log.messages(topic, model) if topic in log.channels else []


def _keep(steps: set[int] | None, step: int) -> bool:
    return steps is None or step in steps


def plot_excitation(log: LogData, out: Path, steps: set[int] | None = None) -> int:
    """Fig. 5.30: the most excited schema's excitation per step (top) and whether the executed
    schema was a touching one (bottom). Returns the number of steps plotted."""
    top: dict[int, float] = {}
    for m in _views(log, ExcitationPeakView):
        if not _keep(steps, m.step):
            continue
        values = [c.excitation for c in m.candidates]
        if m.selected is not None:
            values.append(m.selected.excitation)
        if values:
            top[m.step] = max(values)
    kinds: dict[int, int] = {}
    for a in _views(log, ActionMsg, "/agent/action"):
        if _keep(steps, a.step):
            kinds[a.step] = 1 if a.schema_kind == "touching" else 0
    if not top and not kinds:
        raise LogError(f"{log.path}: no excitation or action messages to plot")
    plt = _pyplot()
    fig, (ax1, ax2) = plt.subplots(
        2, 1, sharex=True, figsize=(9, 4.5), gridspec_kw={"height_ratios": [3, 1]}
    )
    xs = sorted(top)
    ax1.plot(xs, [top[s] for s in xs], color="tab:blue", linewidth=1)
    ax1.set_ylabel("excitation")
    ax1.set_title("Most excited schema per step")
    ks = sorted(kinds)
    ax2.step(ks, [kinds[s] for s in ks], where="post", color="tab:red", linewidth=1)
    ax2.set_yticks([0, 1], ["other", "touching"])
    ax2.set_ylim(-0.2, 1.2)
    ax2.set_xlabel("step")
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return max(len(xs), len(ks))


def plot_words(log: LogData, out: Path, steps: set[int] | None = None) -> int:
    """Fig. 5.31: the contribution of each heard word to the selected schema's excitation, one
    group of bars per step that had words (``steps``: only these). Returns the number of steps plotted."""
    per_step: dict[int, dict[str, float]] = {}
    for m in _views(log, ExcitationView):
        if not _keep(steps, m.step) or m.selected is None or not m.selected.contributions:
            continue
        words = {k: v for k, v in m.selected.contributions.items() if k.startswith("word(")}
        if words:
            per_step[m.step] = words
    if not per_step:
        raise LogError(f"{log.path}: no word contributions to plot (no step heard words)")
    names = sorted({w for d in per_step.values() for w in d})
    xs = sorted(per_step)
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(9 if len(xs) > 12 else 6, 4))
    width = 0.8 / len(names)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    few = len(xs) <= 40
    pos = list(range(len(xs))) if few else xs  # few steps: one labelled group per step
    for i, w in enumerate(names):
        xw = [p + i * width - 0.4 + width / 2 for p in pos]
        ys = [per_step[s].get(w, 0.0) for s in xs]
        label = w.removeprefix("word(").removesuffix(")")
        if few:
            ax.bar(xw, ys, width=width, label=label, color=colours[i % len(colours)])
        else:  # thousands of steps: lines draw in one collection, bars one patch each
            ax.vlines(xw, 0, ys, label=label, color=colours[i % len(colours)], linewidth=1)
    if few:
        ax.set_xticks(pos, [str(s) for s in xs])
    ax.set_xlabel("step")
    ax.set_ylabel("contribution to excitation")
    ax.set_title("Word contributions to the selected schema")
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return len(xs)
