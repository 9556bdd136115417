"""The stable furrow over R/ell (crease.plots.furrow_map): its table and figure on synthetic rows."""

from __future__ import annotations

import math

import matplotlib.image as mpimg
import numpy as np
import pytest

from crease.plots.furrow_map import FIGSIZE, build_furrow_map_figure, furrow_map_figure, furrow_map_table
from crease.plots.style import DPI
from tests.plots.figure_checks import check_layout, legend_texts, lines_by_label


def _rows():
    nan = math.nan
    wall = dict(criterion=None, reason="no minimum of V before the run ended (wall_instability)",
                d_over_ell=nan, volume_fraction=nan, kappa_ell=nan, tip_stretch=nan, exponent=nan,
                kappa_decades=0.3, stop_reason="wall_instability")
    rows = [dict(status="done", point=f"radius={a}", radius_over_ell=a, gamma_over_mu_ell=0.008, k_n2=0.01,
                 d_c_n2=0.4 * a, k=nan, d_c=nan, steps=28, dofs=10799, wall_s=22.0, **wall) for a in (0.4, 0.6)]
    rows += [dict(status="done", point=f"radius={a}", radius_over_ell=a, gamma_over_mu_ell=0.008,
                  criterion="volume_minimum", reason=None, d_over_ell=0.8 * a, volume_fraction=0.5, kappa_ell=30.0,
                  tip_stretch=0.45, k_n2=0.15, d_c_n2=0.85 * a, k=0.1, d_c=0.9 * a, exponent=0.6, kappa_decades=0.92,
                  stop_reason="surface_folding", steps=30, dofs=15339, wall_s=41.0) for a in (1.5, 2.0)]
    rows.append(dict(status="failed", point="radius=14.4", criterion=None, reason="the point failed: boom"))
    return rows


def test_table_says_not_determined_and_keeps_the_fit_of_every_point():
    table = furrow_map_table(_rows()).splitlines()
    assert len(table) == 2 + 5
    assert table[2].startswith("| 0.4 | not determined: no minimum of V before the run ended (wall_instability) |  |")
    assert "| 1.5 | volume_minimum | 1.2000 | 0.5000 | 30 | 0.450 | 0.15 | 1.275 | 0.60 (0.92) |" in table[4]
    assert "not run: the point failed: boom" in table[6]


def test_figure_draws_d_b_and_d_c_only_where_the_furrow_ended_and_names_the_others():
    fig = build_furrow_map_figure(_rows(), reference={1.5: (1.105, 5.31), 2.0: (1.417, 5.52)}, reference_label="ref")
    check_layout(fig)
    lines = lines_by_label(fig)
    d_b = lines["$d_b$, $\\gamma/\\mu\\ell$ = 0.008"]
    assert list(d_b.get_xdata()) == [0.4, 0.6, 1.5, 2.0]
    y = np.asarray(d_b.get_ydata(), float)
    assert np.all(np.isnan(y[:2])) and y[2:] == pytest.approx([1.2, 1.6])  # not drawn where not determined
    d_c = lines["$d_c$ of eq. (1), $n$ = 2"]  # eq. (1) only where the tip sharpened to an end
    assert list(d_c.get_xdata()) == [1.5, 2.0] and list(d_c.get_ydata()) == pytest.approx([1.275, 1.7])
    assert list(lines["$d_b$, ref"].get_ydata()) == [1.105, 1.417]
    assert list(lines["tip stretch at $d_b$ (right)"].get_ydata())[2:] == [0.45, 0.45]
    assert any("d_b at R/ell = 0.4, 0.6: not determined (no minimum of V before the run ended" in t
               for t in (t.replace("\n", " ") for t in legend_texts(fig)))


def test_figure_file(tmp_path):
    png = furrow_map_figure(_rows(), tmp_path / "map.png")
    assert mpimg.imread(png).shape[:2] == (round(FIGSIZE[1] * DPI), round(FIGSIZE[0] * DPI))
