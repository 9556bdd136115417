"""The d_b-against-surface-tension table and figure (crease.plots.surface_tension) on synthetic rows."""

from __future__ import annotations

import math

import matplotlib.image as mpimg

from crease.plots.surface_tension import FIGSIZE, furrow_end_table, surface_tension_figure
from crease.plots.style import DPI


def _rows():
    rows = [dict(gamma_over_mu_ell=g, d_over_ell=1.27 + 2 * g + dt, kappa_ell=6.0 + 500 * g, volume_fraction=0.44,
                 tip_stretch=0.55, criterion="volume_minimum" if g < 0.004 else "loss_of_stability",
                 stop_reason="max_curvature", steps=30, dofs=11236, wall_s=61.0, status="done",
                 point=f"surface-tension={g}", tip_size=tip, surface_size=surface)
            for tip, surface, dt in ((1e-4, 0.004, 0.0), (5e-5, 0.003, 0.01)) for g in (0.0, 0.002, 0.004)]
    rows.append(dict(gamma_over_mu_ell=0.008, d_over_ell=math.nan, kappa_ell=math.nan, volume_fraction=math.nan,
                     tip_stretch=math.nan, criterion=None, reason="no minimum of V before the run ended",
                     stop_reason="solver_failure", status="done", point="surface-tension=0.0192", tip_size=1e-4,
                     surface_size=0.004))
    return rows


def test_table_says_not_determined_instead_of_a_number():
    table = furrow_end_table(_rows()).splitlines()
    assert len(table) == 2 + 7
    assert "| 0.0001, 0.004 | 0.002 | 1.2740 | 0.44000 | 7 | 0.550 | volume_minimum |" in table[3]
    assert "| 5e-05, 0.003 | 0.004 | 1.2880 |" in table[7]
    assert "not determined: no minimum of V" in table[8] and "1.2" not in table[8].split("|")[3]


def test_figure(tmp_path):
    png = surface_tension_figure(_rows(), tmp_path / "st.png", reference=(1.2709, 6.37))
    img = mpimg.imread(png)
    assert img.shape[:2] == (round(FIGSIZE[1] * DPI), round(FIGSIZE[0] * DPI))
