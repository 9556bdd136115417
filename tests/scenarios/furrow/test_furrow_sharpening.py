"""The furrow sharpens on the `sharpening` preset and ends where it loses stability.

R/ell = 3 in plane strain, gamma/(mu ell) = 0.002, wall tension 0.04 N/m, tip mesh 2e-5 ell. Measured
(docs/furrow.md): kappa*ell grows from 0.02 to 22 while d/ell goes to 2.45; there the lowest eigenvalue
of the volume-constrained Hessian crosses zero with its mode at the free surface next to the tip (the
crease nucleates). This is a regression of that physics, not the issue's kappa*ell >= 100 criterion,
which this configuration does not reach.

It also checks the tip-stretch law measured on every plane-strain branch (docs/furrow.md): the tip
curvature is a function of the stretch of the surface at the tip, (kappa ell)^(-1/2) = c (lambda_tip -
lambda_*) with c = 3.2-3.6 and lambda_* = 0.44-0.45 over R/ell = 2-3, gamma/(mu ell) = 0.001-0.004 and
three surface meshes, and the furrow loses stability only once its tip has passed the Biot stretch
0.5437.
"""

import numpy as np
import pytest

from crease.scenarios.furrow.config import FurrowConfig
from crease.scenarios.furrow.job import run_furrow


@pytest.mark.slow
def test_furrow_sharpens_over_a_decade_then_loses_stability_at_the_tip(tmp_path):
    res = run_furrow(FurrowConfig.from_preset("sharpening"), tmp_path / "run", progress=False)
    s = res.summary
    ds = res.branch
    ell = ds.attrs["ell"]
    kappa = ds["kappa"].values * ell
    d = ds["d"].values / ell
    assert s["stop_reason"] == "loss_of_stability"
    # the tip radius shrinks by more than a decade while the tip stays resolved by the mesh
    resolved = ds["kappa_resolved"].values.astype(bool)
    assert np.nanmax(kappa[resolved]) > 10 * np.nanmin(kappa[resolved][kappa[resolved] > 1])
    assert np.all(np.diff(kappa[1:]) > 0)  # monotone sharpening
    assert np.all(np.diff(d) > 0)
    # the unstable mode sits at the free surface within a few tip radii of the tip (reference
    # coordinates; measured: X = (0.0095, 3.9985) ell, tip radius 1/kappa = 0.045 ell)
    x_mode, y_mode = s["stop_where_ell"]
    tip_radius = 1 / kappa[-1]
    assert x_mode < 5 * tip_radius and abs(y_mode - res.config.domain.thickness) < 5 * tip_radius
    eig = ds["min_eigenvalue"].values
    assert np.nanmin(eig) < 0 < np.nanmax(eig)
    # the tip-stretch law (measured on this preset: c = 3.44, lambda_* = 0.450, rms 0.012 over 28
    # steps with kappa ell = 1-22; kappa ell = 9.6 at the Biot stretch)
    law = s["fits"]["tip_stretch"]
    assert law["n_points"] >= 20 and law["kappa_decades"] > 1.2
    assert law["c"] == pytest.approx(3.44, rel=0.07)
    assert law["lambda_star"] == pytest.approx(0.450, abs=0.01)
    assert law["residual"] < 0.025  # (kappa ell)^-1/2 spans 0.2-1 over the fitted steps
    assert 8 < law["kappa_ell_at_biot"] < 12
    # the furrow goes on sharpening past the Biot stretch and loses stability below it
    assert law["lambda_star"] < law["final_tip_stretch"] < law["biot_stretch"]
