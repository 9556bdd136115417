"""Checks of a matplotlib figure shared by the figure tests: labelled, lettered panels, the legend
outside every panel, insets over no data of their panel (a twin y axis and a hidden axes are not panels)."""

from __future__ import annotations

import numpy as np


def legend_texts(fig) -> list[str]:
    return [t.get_text() for leg in fig.legends for t in leg.get_texts()]


def _data_points(ax) -> np.ndarray:
    """Display coordinates of every marker and line vertex drawn in ``ax`` (finite ones)."""
    pts = [np.column_stack(ln.get_data()).astype(float) for ln in ax.lines if len(ln.get_xdata())]
    if not pts:
        return np.zeros((0, 2))
    xy = np.concatenate(pts)
    xy = xy[np.all(np.isfinite(xy), axis=1)]
    return ax.transData.transform(xy)


def _inside(bbox, pts) -> np.ndarray:
    return (pts[:, 0] > bbox.x0) & (pts[:, 0] < bbox.x1) & (pts[:, 1] > bbox.y0) & (pts[:, 1] < bbox.y1)


def _is_twin(ax) -> bool:
    """Whether ``ax`` is the second y axis of an earlier panel (``twinx``): it shares that panel's box."""
    earlier = ax.figure.axes[:ax.figure.axes.index(ax)]
    return any(other.get_position().bounds == ax.get_position().bounds for other in earlier)


def lines_by_label(fig) -> dict:
    """Every labelled line of the figure's axes, by its label."""
    return {ln.get_label(): ln for ax in fig.axes for ln in ax.lines if not ln.get_label().startswith("_")}


def check_layout(fig) -> None:
    """Labelled, lettered panels; the legend outside every panel; insets over no data of their panel."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    panels = [ax for ax in fig.axes if ax.get_label() != "<colorbar>" and ax.get_visible() and not _is_twin(ax)]
    letters = [ax.get_title(loc="left").split()[0] for ax in panels]
    assert letters == [f"({c})" for c in "abcdefgh"[:len(panels)]], letters
    for ax in panels:
        assert ax.get_xlabel() and ax.get_ylabel(), ax.get_title(loc="left")
        assert not ax.get_legend(), "legends go under the panels"
        for leg in fig.legends:
            assert not leg.get_window_extent(renderer).overlaps(ax.get_window_extent(renderer))
        pts = _data_points(ax)
        for inset in ax.child_axes:
            assert not np.any(_inside(inset.get_window_extent(renderer), pts)), ax.get_title(loc="left")


def write_study(path, study, states, summaries):
    """A study directory ``path`` holding only the ``study.nc`` of those point states and summaries."""
    from crease import io
    from crease.study.dataset import study_dataset

    io.write_dataset_atomic(path / "study.nc", study_dataset(study, states, summaries))
    return path
