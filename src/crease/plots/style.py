"""One figure style and one saver for every plot of the package (matplotlib's object API, no pyplot state).

Figures are written atomically (a temporary file, then a rename) as PNG, and as PDF too where asked.
"""

from __future__ import annotations

import logging
import textwrap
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


#: gid of the legend entry that says a fit is not determined
NOT_DETERMINED = "not-determined"


def not_determined(ax, law: str, reason: str | None = None) -> None:
    """A legend entry (no marker) ``"<law>: not determined (<reason>)"``: a fit the data do not
    determine is said so where its curve would be, never drawn as a number."""
    text = f"{law}: not determined" + (f" ({reason})" if isinstance(reason, str) and reason else "")
    ax.plot([], [], " ", gid=NOT_DETERMINED, label=textwrap.fill(text, 60))


def legend_below(fig: Figure, *, ncols: int = 2, fontsize: float = 7) -> None:
    """One legend under the panels of ``fig``, with every labelled artist of its axes (insets included)
    once: outside the axes, so that it covers no data. An axes' entries are prefixed with its panel
    letter when the figure has several panels with entries of their own."""
    handles, labels, seen = [], [], set()
    panels = [ax for ax in fig.axes if ax.get_label() != "<colorbar>"]
    entries = [(ax, [(h, lab) for a in (ax, *ax.child_axes) for h, lab in zip(*a.get_legend_handles_labels())])
               for ax in panels]
    lettered = sum(1 for _, e in entries if e) > 1
    for ax, items in entries:
        title = ax.get_title(loc="left")
        letter = title.split()[0] if lettered and title.startswith("(") else None
        for h, lab in items:
            said = getattr(h, "get_gid", lambda: None)() == NOT_DETERMINED
            if not said and hasattr(h, "get_xdata") and len(h.get_xdata()) == 0:
                continue  # a series with no points here
            text = f"{letter} {lab}" if letter and said else lab
            if text in seen:
                continue
            seen.add(text)
            handles.append(h)
            labels.append(text)
    if handles:
        # two columns where they fit: about 16 characters of 7 pt per inch of figure width
        widest = max(len(line) for lab in labels for line in lab.splitlines())
        cols = ncols if ncols * widest <= 16 * fig.get_figwidth() * 7 / fontsize else 1
        fig.legend(handles, labels, loc="outside lower center", ncols=min(cols, len(handles)),
                   fontsize=fontsize, frameon=False)


def table_cell(value, fmt: str, missing: str = "") -> str:
    """``value`` formatted with ``fmt`` for a Markdown table; ``missing`` where it is None or not finite."""
    import math

    return missing if value is None or not math.isfinite(value) else format(value, fmt)


def table_head(*columns: str) -> list[str]:
    """The header and the rule of a Markdown table with these columns."""
    return ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]


def run_columns(summary: dict) -> dict:
    """What a study table shows of a finished run from its ``summary.json``: the stop reason, the steps,
    the DOFs and the wall time (s)."""
    return {"stop_reason": summary["stop_reason"], "steps": int(summary["steps"]),
            "dofs": int(summary["mesh"]["dofs"]), "wall_s": float(summary["timing"]["wall_s"])}


def free_corner(ax, x, y, size: tuple[float, float] = (0.42, 0.42), margin: float = 0.03) -> list[float]:
    """Bounds ``[x0, y0, w, h]`` (axes fraction) of an inset in the corner of ``ax`` that holds the
    fewest of the points ``(x, y)`` (data coordinates; the axes limits and scales set first)."""
    import numpy as np

    ax.get_xlim(), ax.get_ylim()  # apply the pending autoscaling before mapping the points
    pts = ax.transAxes.inverted().transform(ax.transData.transform(np.column_stack([x, y])))
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    w, h = size
    best = None
    for x0, y0 in ((1 - margin - w, 1 - margin - h), (margin, 1 - margin - h), (1 - margin - w, margin),
                   (margin, margin)):
        inside = np.count_nonzero((pts[:, 0] >= x0) & (pts[:, 0] <= x0 + w) & (pts[:, 1] >= y0)
                                  & (pts[:, 1] <= y0 + h))
        if best is None or inside < best[0]:
            best = (inside, [x0, y0, w, h])
    return best[1]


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
