"""The furrow sharpens on the `sharpening` preset and ends where it loses stability.

R/ell = 3 in plane strain, gamma/(mu ell) = 0.002, wall tension 0.04 N/m, tip mesh 2e-5 ell. Measured
(docs/furrow.md): kappa*ell grows from 0.02 to 22 while d/ell goes to 2.45; there the lowest eigenvalue
of the volume-constrained Hessian crosses zero with its mode at the free surface next to the tip (the
crease nucleates). This is a regression of that physics, not the issue's kappa*ell >= 100 criterion,
which this configuration does not reach.
"""

import numpy as np
import pytest

from crease.config import FurrowConfig
from crease.furrow import run_furrow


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
