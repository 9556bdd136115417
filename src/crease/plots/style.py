"""One figure style and one saver for every plot of the package (matplotlib's object API, no pyplot state).

Figures are written atomically (a temporary file, then a rename) as PNG, and as PDF too where asked.
"""

from __future__ import annotations

import logging
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from crease import io

log = logging.getLogger(__name__)

DPI = 150


def new_figure(figsize: tuple[float, float]) -> Figure:
    fig = Figure(figsize=figsize, dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def panel_title(ax, letter: str, text: str) -> None:
    """A panel's title, lettered as in the paper: '(a) text'."""
    ax.set_title(f"({letter}) {text}", loc="left", fontsize=10)


def save(fig: Figure, path: Path | str, *, formats: tuple[str, ...] = ("png",)) -> Path:
    """Write ``fig`` to ``path`` (its suffix replaced by each of ``formats``); returns the PNG path."""
    path = Path(path)
    try:
        for fmt in formats:
            target = path.with_suffix(f".{fmt}")
            io.write_atomic(target, lambda tmp, fmt=fmt: fig.savefig(tmp, format=fmt, dpi=DPI))
            log.info("wrote %s", target)
    finally:
        fig.clear()
    return path.with_suffix(f".{formats[0]}")
