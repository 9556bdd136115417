"""The crease-or-drain outcome of a furrow and its table and figure (crease.plots.wall_tension), on
synthetic rows."""

from __future__ import annotations

import matplotlib.image as mpimg
import numpy as np
import pytest

from crease.plots.style import DPI
from crease.plots.wall_tension import (FIGSIZE, build_threshold_figure, furrow_outcome, threshold_figure,
                                       threshold_table)
from tests.plots.figure_checks import check_layout


@pytest.mark.parametrize("stop, criterion, final, outcome", [
    ("surface_folding", "tip_fold", 0.29, "crease"),
    ("max_curvature", "volume_minimum", 0.44, "crease"),
    ("target_reached", None, 0.1, "drained"),
    ("target_reached", None, 0.2, "target_reached"),  # a run stopped above the drained volume
    ("wall_instability", None, 0.1029, "wall collapses"),  # near the drained volume, but not at it
    ("solver_failure", None, 0.5, "solver_failure"),
])
def test_the_outcome_of_a_furrow(stop, criterion, final, outcome):
    assert furrow_outcome(stop, {"criterion": criterion}, final, 0.1) == outcome


def _rows():
    rows = []
    for gamma in (1.0, 2.0):
        for a, outcome in ((0.6, "drained"), (1.25, "crease" if gamma == 1 else "wall collapses")):
            v = np.linspace(1.0, 0.1 if outcome == "drained" else 0.3, 12)
            lam = 1.0 - (1.0 - v) * (0.2 + 0.3 * a)
            rows.append(dict(status="done", point=f"wall-tension={gamma},radius={a}", radius_over_ell=a,
                             wall_tension=gamma, wall_tension_over_mu_ell=gamma / 2.4, outcome=outcome,
                             volume_fraction=v[-1], d_over_ell=0.3 * a, tip_stretch=lam[-1],
                             tip_stretch_min=lam.min(), wall_stretch=0.25, target_volume=0.1,
                             stop_reason={"drained": "target_reached", "crease": "surface_folding"}.get(
                                 outcome, "wall_instability"), steps=12, dofs=10799, wall_s=30.0,
                             volume_fraction_steps=v, tip_stretch_steps=lam))
    rows.append(dict(status="failed", point="wall-tension=4.0,radius=0.6", outcome="the point failed"))
    return rows


def test_table_has_one_row_per_point_with_its_outcome():
    table = threshold_table(_rows()).splitlines()
    assert len(table) == 2 + 5
    assert table[2].startswith("| 1 | 0.417 | 0.6 | drained | 0.1000 | 0.180 | 0.658 | 0.658 | 0.250 |")
    assert "| crease |" in table[3] and "`surface_folding`" in table[3]
    assert "the point failed (wall-tension=4.0,radius=0.6)" in table[6]


def test_figure_draws_each_furrow_and_marks_its_outcome():
    rows = _rows()
    fig = build_threshold_figure(rows)
    check_layout(fig)
    a, b, c, d = fig.axes
    assert not c.get_visible()  # two wall tensions: panel (c) unused
    for ax, gamma in ((a, 1.0), (b, 2.0)):
        for r in (r for r in rows if r.get("wall_tension") == gamma):
            curve = next(ln for ln in ax.lines if ln.get_label() == f"$R/\\ell$ = {r['radius_over_ell']:g}")
            assert np.array_equal(curve.get_xdata(), r["volume_fraction_steps"])
            assert np.array_equal(curve.get_ydata(), r["tip_stretch_steps"])
            end = next(ln for ln in ax.lines if ln.get_label() == r["outcome"]
                       and ln.get_ydata()[0] == r["tip_stretch"])
            assert end.get_xdata()[0] == r["volume_fraction"]
    # (d): each (R/ell, Gamma) once, by its outcome; the failed point is not drawn
    drawn = sorted((ln.get_label(), ln.get_xdata()[0], ln.get_ydata()[0]) for ln in d.lines)
    assert drawn == sorted((r["outcome"], r["radius_over_ell"], r["wall_tension"]) for r in rows
                           if r["status"] == "done")


def test_figure_file(tmp_path):
    png = threshold_figure(_rows(), tmp_path / "wt.png")
    assert mpimg.imread(png).shape[:2] == (round(FIGSIZE[1] * DPI), round(FIGSIZE[0] * DPI))
