"""The replay plots say what they show: the words plot (Fig. 5.31) keeps its bars narrow and
its title inside the figure and marks the selected excitation beside the raw contributions;
the maps plot tells linked fields from created ones."""

from __future__ import annotations

from pathlib import Path

import pytest

from pschema.log.plots import maps_figure, words_figure
from pschema.log.reader import read_log
from pschema.log.writer import Recorder
from pschema.messages import MapMsg, StageMsg

GOLDEN = Path(__file__).resolve().parents[1] / "golden" / "small.mcap"


def _inside(fig, artist) -> bool:  # type: ignore[no-untyped-def]
    fig.canvas.draw()
    box = artist.get_window_extent(fig.canvas.get_renderer())
    fb = fig.bbox
    return box.x0 >= fb.x0 and box.x1 <= fb.x1 and box.y0 >= fb.y0 and box.y1 <= fb.y1


def test_words_plot_of_one_step_is_readable() -> None:
    log = read_log(GOLDEN)
    fig, n = words_figure(log, {3})
    ax = fig.axes[0]
    assert n == 1
    assert _inside(fig, ax.title)
    lo, hi = ax.get_xlim()
    bars = [p for p in ax.patches]
    assert len(bars) == 2  # 'red' and 'block'
    assert all(b.get_width() / (hi - lo) < 0.1 for b in bars)  # no bar fills the plot
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert sorted(legend) == ["block", "red", "selected schema's excitation"]


def test_words_plot_marks_the_excitation_the_schema_was_selected_with() -> None:
    log = read_log(GOLDEN)
    fig, n = words_figure(log)
    ax = fig.axes[0]
    sel = {m["step"]: m["selected"]["excitation"]
           for m in (e.json() for e in log.entries if e.topic == "/agent/excitation")
           if any(k.startswith("word(") for k in (m["selected"]["contributions"] or {}))}
    marks = [c for c in ax.collections if c.get_label() == "selected schema's excitation"]
    assert len(marks) == 1
    assert [round(y, 6) for _, y in marks[0].get_offsets()] == \
        [round(sel[s], 6) for s in sorted(sel)]
    assert "before habituation" in ax.get_ylabel()
    assert n == len(sel) == 2


@pytest.fixture()
def arm_log(tmp_path: Path) -> Path:
    path = tmp_path / "log.mcap"
    with Recorder(path, metadata={"seed": "0", "curriculum": "synthetic_arm"}) as rec:
        rec.write("/curriculum/stage", StageMsg(step=0, stage="babble", event="start",
                                                index=0), 0.0)
        for i in range(5):  # five gaze fields made ...
            rec.write("/smc/map", MapMsg(step=i + 1, stage="babble", map="arm", kind="field",
                                         sensor=[float(i), 0.0], motor=[], fields=i + 1),
                      0.1 * (i + 1))
        for i in range(3):  # ... three of them linked to a reach
            rec.write("/smc/map", MapMsg(step=6, stage="babble", map="arm", kind="link",
                                         sensor=[float(i), 0.0], motor=[0.1 * i, 0.2],
                                         fields=5), 0.7)
    return path


def test_maps_plot_says_how_many_fields_are_linked_of_those_created(arm_log: Path) -> None:
    fig, n = maps_figure(read_log(arm_log))
    titles = [ax.get_title() for ax in fig.axes]
    assert "arm: 3 of 5 gaze fields linked to a reach" in titles
    growth = fig.axes[2]
    assert [t.get_text() for t in growth.get_legend().get_texts()] == ["arm (fields created)"]
    assert max(growth.lines[0].get_ydata()) == 5
    assert n == 8
