"""Figures from a log: excitation with the kind of schema executed (Fig. 5.30) and per-word
excitation contributions (Fig. 5.31). matplotlib with the Agg backend (headless)."""

from __future__ import annotations

from pathlib import Path

from pschema.errors import LogError
from pschema.log.reader import LogData
from pschema.run.events import ActionMsg, ExcitationMsg

PLOTS = ("excitation", "words")


def _pyplot():  # type: ignore[no-untyped-def]
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _keep(steps: set[int] | None, step: int) -> bool:
    return steps is None or step in steps


def plot_excitation(log: LogData, out: Path, steps: set[int] | None = None) -> int:
    """Fig. 5.30: the most excited schema's excitation per step (top) and whether the executed
    schema was a touching one (bottom). Returns the number of steps plotted."""
    top: dict[int, float] = {}
    for m in log.messages("/agent/excitation") if "/agent/excitation" in log.channels else []:
        assert isinstance(m, ExcitationMsg)
        if not _keep(steps, m.step):
            continue
        values = [c.excitation for c in m.candidates]
        if m.selected is not None:
            values.append(m.selected.excitation)
        if values:
            top[m.step] = max(values)
    kinds: dict[int, int] = {}
    for a in log.messages("/agent/action") if "/agent/action" in log.channels else []:
        assert isinstance(a, ActionMsg)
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
    for m in log.messages("/agent/excitation") if "/agent/excitation" in log.channels else []:
        assert isinstance(m, ExcitationMsg)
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
    fig, ax = plt.subplots(figsize=(max(6, 0.5 * len(xs) * max(1, len(names)) / 2), 4))
    width = 0.8 / len(names)
    pos = list(range(len(xs)))
    for i, w in enumerate(names):
        ax.bar(
            [p + i * width - 0.4 + width / 2 for p in pos],
            [per_step[s].get(w, 0.0) for s in xs],
            width=width,
            label=w,
        )
    ax.set_xticks(pos, [str(s) for s in xs], rotation=90 if len(xs) > 30 else 0)
    ax.set_xlabel("step")
    ax.set_ylabel("contribution to excitation")
    ax.set_title("Word contributions to the selected schema")
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return len(xs)
