"""Render a captured terminal session (text, e.g. from ``tmux capture-pane -p``) as a PNG.

Usage: ``python scripts/terminal_png.py docs/live_session.txt docs/live_session.png``.
Used for the screenshot in docs/LIVE.md; the text file stays the source of truth.
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def render(text: str, out: Path) -> None:
    lines = text.rstrip("\n").splitlines()
    width = max((len(line) for line in lines), default=1)
    char_w, line_h = 0.076, 0.155  # inches per character / line at 9 pt DejaVu Sans Mono
    fig = plt.figure(figsize=(width * char_w + 0.4, len(lines) * line_h + 0.4), dpi=110)
    fig.patch.set_facecolor("#1e1e1e")
    for i, line in enumerate(lines):
        prompt = "> " in line and line.split(">")[0].rstrip(" 0123456789") != line.split(">")[0]
        colour = "#9cdcfe" if prompt else ("#6a9955" if line.startswith("─") else "#d4d4d4")
        fig.text(0.2 / fig.get_figwidth(), 1 - (0.2 + (i + 0.8) * line_h) / fig.get_figheight(),
                 line, family="DejaVu Sans Mono", fontsize=9, color=colour, parse_math=False)
    fig.savefig(out, facecolor=fig.get_facecolor())
    plt.close(fig)


if __name__ == "__main__":
    render(Path(sys.argv[1]).read_text(encoding="utf-8"), Path(sys.argv[2]))
