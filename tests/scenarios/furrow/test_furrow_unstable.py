"""The furrow followed past its minimum of V (``--control tip --follow-unstable``) is measured unstable.

R/ell = 2 in plane strain, gamma/(mu ell) = 0.008 (PDMS against air), wall tension 0.2 N/m, on a coarse
surface band (0.004 ell, 11k DOFs, about 40 s). Under volume control the furrow ends at the minimum of V
(docs/furrow.md); beyond it the branch goes on sharpening with a mode local to the tip whose eigenvalue
falls like -mu kappa^2 and leaves the window of the stability solve about zero at once. The continuation
follows it with a second shift (crease.fe.stability): measured on this mesh -76 and -183 mu/ell^2 at
kappa*ell = 56 and 74 (-0.025 and -0.033 kappa^2), on 19.6k DOFs -18.5 ... -465 at kappa*ell = 45 ... 154 (about -0.02 mu kappa^2).
Without that shift the same steps report +1.6, the nearest positive eigenvalue.
"""

import numpy as np
import pytest

from crease.scenarios.furrow.config import FurrowConfig
from crease.scenarios.furrow.job import run_furrow

BEYOND = dict(radius=4.8, wall_tension=0.2, surface_tension=0.0192, control="tip", follow_unstable=True,
              max_curvature=90.0, surface_size=0.004, tip_size=1e-4, max_step=0.04)


@pytest.mark.slow
def test_the_branch_beyond_the_volume_minimum_is_unstable(tmp_path):
    res = run_furrow(FurrowConfig.from_preset("sharpening", **BEYOND), tmp_path / "run", progress=False)
    s, ds = res.summary, res.branch
    ell = ds.attrs["ell"]
    kappa = ds["kappa"].values * ell
    eig = ds["min_eigenvalue"].values
    past = ds["past_volume_minimum"].values.astype(bool)
    assert s["stop_reason"] == "max_curvature"
    assert len(s["limit_points"]) == 1 and past.sum() >= 2
    # stable up to the minimum of V: the lowest eigenvalue (about 1.6 mu/ell^2) stays positive
    before = ~past & np.isfinite(eig) & (np.arange(eig.size) > 0)
    assert np.all(eig[before] > 0)
    # beyond it, one mode is unstable at every step, ever more so as the tip sharpens, on the scale
    # mu kappa^2 (measured -omega / kappa^2 = 0.025, 0.033, 0.034, 0.029, 0.030)
    assert np.all(eig[past] < 0)
    assert np.all(np.diff(eig[past]) < 0) and np.all(np.diff(kappa[past]) > 0)
    ratio = -eig[past] / kappa[past] ** 2
    assert np.all((ratio > 0.015) & (ratio < 0.05)), ratio
    # the paper's fits leave those steps out; they are summarised apart
    beyond = s["fits"]["beyond_volume_minimum"]
    assert beyond["n_steps"] == int(past.sum())
    assert beyond["kappa_ell_max"] == pytest.approx(kappa[past].max())
