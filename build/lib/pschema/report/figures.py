"""Fig. 5.31, 5.32 and 5.38-5.41 (word contributions, instantiation excitations).

These come from **hand-fed memories**, not from curriculum runs: the language experiments
(Exp. 9-11) have no curriculum yet, so the drivers are the agent tests that build a developed
iCub memory step by step and teach it sentences (``tests/agent/test_language.py``,
``tests/agent/test_others_and_sentences.py``). They need a repository checkout (the drivers
live under ``tests/``); each figure file says so.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
SOURCE_NOTE = (
    "Computed from hand-fed memories: the drivers in `tests/agent/test_language.py` and "
    "`tests/agent/test_others_and_sentences.py` build a developed iCub memory (touching and "
    "grasping generalised) and teach it the sentences, then the excitations are read off "
    "(`SchemaMemory.breakdown`). Not from a curriculum run."
)


def _drivers() -> tuple[Any, Any]:
    if str(ROOT) not in sys.path:
        sys.path.insert(0, str(ROOT))
    from importlib import import_module

    # by name, so type checkers do not follow into the test suite
    return (import_module("tests.agent.test_language"),
            import_module("tests.agent.test_others_and_sentences"))


def fig_5_31() -> dict[str, dict[str, float]]:
    """Per sentence 'this is <verb>': each word's contribution to the selected schema."""
    from pschema.agent import Observation, WorldState

    lang, _ = _drivers()
    agent, here, touch_g, grasp_g = lang.developed_icub()
    m = agent.memory
    o = lang._teach_sentences(m, touch_g, grasp_g, here)
    release = m.find((), lang.RELEASE)
    x, y = 18.86, 78.79
    hand, word = lang.hand, lang.word
    cases = [
        ("touch", touch_g.id, WorldState([hand(0.0, 0.0), o])),
        ("grasp", grasp_g.id, WorldState([hand(x, y), o, Observation("touch", id=1)])),
        ("drop", release.id, WorldState([hand(x, y)])),
    ]
    out: dict[str, dict[str, float]] = {}
    for verb, sid, base in cases:
        world = WorldState(list(base.observations) + [word("this"), word("is"), word(verb)])
        contrib, _ = lang._word_contributions(agent, sid, world)
        out[f"this is {verb}"] = {str(k): float(v) for k, v in contrib.items()}
    return out


def fig_5_32(max_extra: int = 4) -> list[dict[str, float]]:
    """Contribution of 'this' and 'grasp' to grasping as 'this' is heard with more actions."""
    from pschema.agent import Observation, WorldState

    lang, _ = _drivers()
    series = []
    for n_extra in range(max_extra):
        agent, here, touch_g, grasp_g = lang.developed_icub()
        m = agent.memory
        reaches = [s for s in m.schemas if s.action_name == "reach" and not s.pre][:n_extra]
        o = lang._teach_sentences(m, touch_g, grasp_g, here, reaches)
        world = WorldState([lang.hand(18.86, 78.79), o, Observation("touch", id=1),
                            lang.word("this"), lang.word("grasp")])
        contrib, _ = lang._word_contributions(agent, grasp_g.id, world)
        series.append({"actions_with_this": 3 + n_extra, "this": float(contrib["this"]),
                       "grasp": float(contrib["grasp"])})
    return series


def fig_5_38_41() -> dict[str, dict[str, float]]:
    """Excitation of the red/green touch and grasp instantiations for each utterance."""
    _, others = _drivers()
    out: dict[str, dict[str, float]] = {}
    for words in (["touch"], ["red"], ["touch", "red"], ["touch", "green"]):
        agent, toy, touch_g, grasp_g = others._exp11()
        s = others._scores(agent, toy, words)
        names = {(touch_g.id, 1): "touch red", (touch_g.id, 3): "touch green",
                 (grasp_g.id, 1): "grasp red", (grasp_g.id, 3): "grasp green"}
        out[" ".join(words)] = {names[k]: float(v) for k, v in s.items() if k in names}
    return out


def orderings(f31: dict[str, dict[str, float]], f32: list[dict[str, float]],
              f38: dict[str, dict[str, float]]) -> dict[str, bool]:
    """The orderings the thesis text states (thesis_results.yaml ``qualitative``)."""
    t = f38
    return {
        "fig_5_31": all(c[v] > c["this"] and c[v] > c["is"]
                        for v, c in ((k.split()[-1], c) for k, c in f31.items())),
        "fig_5_32": all(a["this"] > b["this"] for a, b in zip(f32, f32[1:], strict=False))
        and len({round(p["grasp"], 9) for p in f32}) == 1,
        "fig_5_38": abs(t["touch"]["touch red"] - t["touch"]["touch green"]) < 1e-9,
        "fig_5_39": t["red"]["grasp red"] > max(
            v for k, v in t["red"].items() if k != "grasp red"),
        "fig_5_40": t["touch red"]["touch red"] > t["touch red"]["touch green"],
        "fig_5_41": t["touch green"]["touch green"] > t["touch green"]["touch red"],
    }


def plot_fig_5_31(f31: dict[str, dict[str, float]], path: Path) -> None:
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(f31), figsize=(3.2 * len(f31), 3), sharey=True)
    for ax, (sentence, c) in zip(axes, f31.items(), strict=False):
        words = sentence.split()
        ax.bar(words, [c.get(w, 0.0) for w in words], color=["#999", "#999", "#c33"])
        ax.set_title(f"'{sentence}'")
    axes[0].set_ylabel("contribution to the selected schema")
    fig.suptitle("Fig. 5.31 (ours): word contributions")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_fig_5_32(f32: list[dict[str, float]], path: Path) -> None:
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5, 3.2))
    xs = [p["actions_with_this"] for p in f32]
    ax.plot(xs, [p["this"] for p in f32], "o-", label="'this'")
    ax.plot(xs, [p["grasp"] for p in f32], "s-", label="'grasp'")
    ax.set_xticks(xs)
    ax.set_xlabel("actions 'this' has been heard with")
    ax.set_ylabel("contribution to grasping")
    ax.set_title("Fig. 5.32 (ours)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _pyplot():  # type: ignore[no-untyped-def]
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt
