"""Figures from a log: excitation with the kind of schema executed (Fig. 5.30) and per-word
excitation contributions (Fig. 5.31). matplotlib with the Agg backend (headless)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TypeVar

from pydantic import BaseModel

from pschema.errors import LogError
from pschema.log.reader import LogData
from pschema.log.views import ExcitationPeakView, ExcitationView, StepView
from pschema.messages import ActionMsg, StageMsg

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


def _stage_spans(log: LogData) -> list[tuple[str, int, int]]:
    """(stage, first step, last step) of each stage, from ``/curriculum/stage``."""
    if "/curriculum/stage" not in log.channels:
        return []
    spans: list[tuple[str, int, int]] = []
    start: dict[str, int] = {}
    for m in log.messages("/curriculum/stage", StageMsg):
        if m.event == "start":
            start[m.stage] = m.step + 1
        elif m.stage in start:
            spans.append((m.stage, start.pop(m.stage), m.step))
    last = max((e.step for e in _views(log, StepView, "/agent/action")), default=0)
    spans += [(st, first, max(first, last)) for st, first in start.items()]  # unfinished
    return spans


def _with_gaps(xs: list[int]) -> tuple[list[float], list[int]]:
    """x positions with NaN where steps are missing, so a line breaks instead of bridging."""
    out: list[float] = []
    idx: list[int] = []
    for i, x in enumerate(xs):
        if out and x - xs[i - 1] > 1:
            out.append(float("nan"))
            idx.append(-1)
        out.append(float(x))
        idx.append(i)
    return out, idx


def _title(log: LogData, what: str) -> str:
    """``what`` over a second line naming the run (one line was cut at the figure's edge)."""
    meta = log.metadata
    run = log.path.parent.name if log.path.name.startswith("log.mcap") else log.path.stem
    return f"{what}\n{meta.get('curriculum', '?')} seed {meta.get('seed', '?')} ({run})"


def plot_excitation(log: LogData, out: Path, steps: set[int] | None = None) -> int:
    """Fig. 5.30: the most excited schema's excitation per step (top) and whether the executed
    schema was a touching one (bottom). Stages are shaded, steps that heard words are marked,
    and steps without data are gaps, not lines across them. Returns the steps plotted."""
    top: dict[int, float] = {}
    heard: dict[int, list[str]] = {}
    for m in _views(log, ExcitationPeakView):
        if not _keep(steps, m.step):
            continue
        values = [c.excitation for c in m.candidates]
        if m.selected is not None:
            values.append(m.selected.excitation)
        if values:
            top[m.step] = max(values)
        if m.words:
            heard[m.step] = list(m.words)
    kinds: dict[int, int] = {}
    for a in _views(log, ActionMsg, "/agent/action"):
        if _keep(steps, a.step):
            kinds[a.step] = 1 if a.schema_kind == "touching" else 0
    if not top and not kinds:
        raise LogError(f"{log.path}: no excitation or action messages to plot")
    plt = _pyplot()
    fig, (ax1, ax2) = plt.subplots(
        2, 1, sharex=True, figsize=(9, 4.8), gridspec_kw={"height_ratios": [3, 1]}
    )
    lo = min([*top, *kinds])
    hi = max([*top, *kinds])
    shades = ("#f0f0f0", "#dde6f0", "#e8f0dc")
    for i, (stage, first, last) in enumerate(_stage_spans(log)):
        if last < lo or first > hi:
            continue
        x0, x1 = max(first, lo) - 0.5, min(last, hi) + 0.5
        for ax in (ax1, ax2):
            ax.axvspan(x0, x1, color=shades[i % len(shades)], zorder=0, linewidth=0)
        ax1.text(x0 + 0.5, 0.98, stage, transform=ax1.get_xaxis_transform(), ha="left",
                 va="top", fontsize="x-small", rotation=90 if x1 - x0 < (hi - lo) / 8 else 0)
    xs = sorted(top)
    gx, gi = _with_gaps(xs)
    ax1.plot(gx, [top[xs[i]] if i >= 0 else float("nan") for i in gi], color="tab:blue",
             linewidth=1, label="most excited schema")
    if heard:
        ws = [s for s in sorted(heard) if s in top]
        ax1.scatter(ws, [top[s] for s in ws], marker="v", color="tab:orange", s=18, zorder=3,
                    label="words heard")
        if len(ws) <= 30:
            for s in ws:
                ax1.annotate(" ".join(heard[s]), (s, top[s]), textcoords="offset points",
                             xytext=(0, 6), ha="center", fontsize="xx-small")
    ax1.set_ylabel("excitation (eq. 3.3)")
    ax1.legend(fontsize="x-small", loc="lower right")
    ax1.set_title(_title(log, "Most excited schema per step"), fontsize="small")
    ks = sorted(kinds)
    kx, ki = _with_gaps(ks)
    ax2.step(kx, [kinds[ks[i]] if i >= 0 else float("nan") for i in ki], where="post",
             color="tab:red", linewidth=1)
    ax2.set_yticks([0, 1], ["other", "touching"])
    ax2.set_ylim(-0.2, 1.2)
    ax2.set_ylabel("schema executed")
    ax2.set_xlabel("step")
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return max(len(xs), len(ks))


_CYCLE = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown",
          "tab:pink", "tab:gray", "tab:olive", "tab:cyan")


def _word_colours(words: list[str], cycle: Sequence[str] = _CYCLE) -> list[str]:
    """A colour per word: a colour word ('red', 'purple') is drawn in its own colour, the other
    words in the cycle's colours, skipping those a colour word of the plot already names (so
    'touch' is never drawn red next to 'red')."""
    from matplotlib.colors import is_color_like

    named = {w for w in words if w.isalpha() and is_color_like(w)}
    rest = [c for c in cycle if c.removeprefix("tab:") not in named] or cycle
    out, k = [], 0
    for w in words:
        if w in named:
            out.append(w)
        else:
            out.append(rest[k % len(rest)])
            k += 1
    return out


def _word_of(key: str) -> str:
    """A word observation's text as its word: ``word(word=touch)`` -> ``touch``."""
    inner = key.removeprefix("word(").removesuffix(")")
    return inner.split("=", 1)[1] if "=" in inner else inner


#: Groups of bars a words plot makes room for at least, so one step's bar does not fill it.
_MIN_GROUPS = 4


def words_figure(log: LogData, steps: set[int] | None = None) -> tuple[object, int]:
    """The figure of :func:`plot_words` and the number of steps in it."""
    per_step: dict[int, dict[str, float]] = {}
    selected: dict[int, float] = {}
    for m in _views(log, ExcitationView):
        if not _keep(steps, m.step) or m.selected is None or not m.selected.contributions:
            continue
        words = {k: v for k, v in m.selected.contributions.items() if k.startswith("word(")}
        if words:
            per_step[m.step] = words
            selected[m.step] = m.selected.excitation
    if not per_step:
        raise LogError(f"{log.path}: no word contributions to plot (no step heard words)")
    names = sorted({w for d in per_step.values() for w in d})
    xs = sorted(per_step)
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(9 if len(xs) > 12 else 7, 4.4))
    # a bar is at most a quarter of a step's slot wide, however few words were heard
    width = min(0.8 / len(names), 0.25)
    group = width * len(names)
    colours = _word_colours([_word_of(w) for w in names])
    few = len(xs) <= 40
    pos = list(range(len(xs))) if few else xs  # few steps: one labelled group per step
    for i, w in enumerate(names):
        xw = [p + i * width - group / 2 + width / 2 for p in pos]
        ys = [per_step[s].get(w, 0.0) for s in xs]
        if few:
            ax.bar(xw, ys, width=width, label=_word_of(w), color=colours[i])
        else:  # thousands of steps: lines draw in one collection, bars one patch each
            ax.vlines(xw, 0, ys, label=_word_of(w), color=colours[i], linewidth=1)
    # §5.11: the contributions are measured before habituation and the path length diminish
    # the schema's excitation; the excitation it was selected with is drawn beside them
    ax.scatter(pos, [selected[s] for s in xs], marker="D", color="black", s=16, zorder=3,
               label="selected schema's excitation")
    if few:
        ax.set_xticks(pos, [str(s) for s in xs])
        pad = max(0.0, (_MIN_GROUPS - len(xs)) / 2)
        ax.set_xlim(-0.6 - pad, len(xs) - 0.4 + pad)
    ax.set_xlabel("step")
    ax.set_ylabel("excitation\n(bars: each word's share, before habituation and distance)",
                  fontsize="small")
    ax.set_ylim(0, max([*(v for d in per_step.values() for v in d.values()),
                        *selected.values()]) * 1.15)
    ax.set_title(_title(log, "Word contributions to the selected schema (Fig. 5.31)"),
                 fontsize="small")
    ax.legend(fontsize="small")
    fig.tight_layout()
    return fig, len(xs)


def plot_words(log: LogData, out: Path, steps: set[int] | None = None) -> int:
    """Fig. 5.31: the contribution of each heard word to the selected schema's excitation
    (measured, as in the thesis, before habituation and distance diminish it; the excitation
    the schema was selected with is marked beside), one group of bars per step that had words
    (``steps``: only these). Returns the number of steps plotted."""
    fig, n = words_figure(log, steps)
    fig.savefig(out, dpi=100)  # type: ignore[attr-defined]
    _pyplot().close(fig)
    return n


_MAP_AXES = {  # map -> (sensor axes, motor axes) as in the appendix figures
    "eye": (("retina u (px)", "retina v (px)"), ("eye pan (deg)", "eye tilt (deg)")),
    "head": (("retina u (px)", "retina v (px)"), ("head pan (deg)", "head tilt (deg)")),
    "arm": (("gaze azimuth (deg)", "gaze elevation (deg)"),
            ("shoulder yaw (rad)", "shoulder pitch (rad)")),
}


def plot_maps(log: LogData, out: Path, steps: set[int] | None = None) -> int:
    """The sensorimotor maps learnt in babble stages (``/smc/map``), in the style of the
    appendix figures: for each map its fields in sensor space and the motor values they link
    to, side by side, a field and its motor value in the same colour (arm: the reach links);
    and the growth of every map over the steps. Returns the number of map events plotted."""
    fig, n = maps_figure(log, steps)
    fig.savefig(out, dpi=100)  # type: ignore[attr-defined]
    _pyplot().close(fig)
    return n


def maps_figure(log: LogData, steps: set[int] | None = None) -> tuple[object, int]:
    """The figure of :func:`plot_maps` and the number of map events in it."""
    if "/smc/map" not in log.channels:
        raise LogError(f"{log.path}: no /smc/map messages (the run had no babble stage)")
    from pschema.messages import MapMsg

    msgs = [m for m in log.messages("/smc/map", MapMsg) if _keep(steps, m.step)]
    if not msgs:
        raise LogError(f"{log.path}: no sensorimotor map events in the chosen steps")
    # the final state of each map: a field's motor value after correction; the arm's links
    fields: dict[str, dict[tuple[float, ...], tuple[float, ...]]] = {}
    growth: dict[str, list[tuple[int, int]]] = {}
    for m in msgs:
        if m.kind == "field":
            growth.setdefault(m.map, []).append((m.step, m.fields))
        if m.map == "arm":
            if m.kind == "link":
                fields.setdefault("arm", {})[tuple(m.sensor)] = tuple(m.motor)
        elif m.map != "vision":
            fields.setdefault(m.map, {})[tuple(m.sensor)] = tuple(m.motor)
    shown = [k for k in ("eye", "head", "arm") if fields.get(k)]
    plt = _pyplot()
    rows = len(shown) + 1
    fig, axes = plt.subplots(rows, 2, figsize=(9, 3.2 * rows), squeeze=False)
    cmap = plt.get_cmap("viridis")
    for i, name in enumerate(shown):
        pts = sorted(fields[name].items())
        sx = [p[0] for p, _ in pts]
        sy = [p[1] for p, _ in pts]
        # colour by position in sensor space so linked pairs share a colour
        lo, hi = min(sx), max(sx)
        c = [cmap((x - lo) / (hi - lo) if hi > lo else 0.5) for x in sx]
        (xs_label, ys_label), (xm_label, ym_label) = _MAP_AXES[name]
        a, b = axes[i]
        a.scatter(sx, sy, c=c, s=12)
        a.set_xlabel(xs_label)
        a.set_ylabel(ys_label)
        if name != "arm":
            a.invert_yaxis()  # image rows grow downwards
        created = growth[name][-1][1] if growth.get(name) else len(pts)
        if name == "arm":  # a gaze field is linked to a reach only once the arm reached it
            a.set_title(f"arm: {len(pts)} of {created} gaze fields linked to a reach",
                        fontsize="small")
        else:
            a.set_title(f"{name}: {created} fields in sensor space", fontsize="small")
        b.scatter([q[0] for _, q in pts], [q[1] for _, q in pts], c=c, s=12)
        b.set_xlabel(xm_label)
        b.set_ylabel(ym_label)
        b.set_title(f"{name}: linked motor values", fontsize="small")
    g = axes[-1][0]
    for name, grown in sorted(growth.items()):
        g.step([s for s, _ in grown], [n for _, n in grown], where="post",
               label=f"{name} (fields created)")
    for _st, first, _last in _stage_spans(log):
        g.axvline(first, color="0.8", linewidth=0.8)
    g.set_xlabel("step")
    g.set_ylabel("fields")
    g.set_title("map growth (stage starts marked)", fontsize="small")
    g.legend(fontsize="small")
    axes[-1][1].axis("off")
    fig.suptitle(_title(log, "Sensorimotor maps"), fontsize="small")
    fig.tight_layout()
    return fig, len(msgs)
