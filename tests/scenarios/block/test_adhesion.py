"""Adhesion of the faces in contact: the energy released at the end C of the fold, and the adhesive crease.

One seeded crease (X_C = 0.05 H, coarse at C and T, K = 0) and its two neighbours at X_C (1 +- 2 %)
are shared by the module. The release rate G_C = -dE/dX_C (``edge_release_rate``, a domain integral at
C) is held against the energy of the three creases at one compression, and the adhesive crease
against the balance -G_C = w.
"""

import numpy as np
import pytest

from crease.fold.observables import edge_intensity, edge_release_rate, fold_observables
from crease.scenarios.block.model import CreaseModel, rescaled_crease, solve_crease

XC, DX = 0.05, 0.02
RINGS = ((0.05, 0.4), (0.1, 0.6), (0.02, 0.2))


@pytest.fixture(scope="module")
def creases():
    """The K = 0 crease of X_C = 0.05 H and the creases of X_C (1 +- 2 %), each on its own mesh."""
    mid = solve_crease(XC)
    return mid, rescaled_crease(mid, XC * (1 + DX)), rescaled_crease(mid, XC * (1 - DX))


def _copy(model: CreaseModel) -> CreaseModel:
    return CreaseModel.from_arrays(model.state_arrays())


def test_release_rate_is_the_energy_derivative_and_path_independent(creases):
    """At the Signorini end (K = 0) nothing is released; at a compression eased by 0.003 the contact
    would recede (K < 0), and G_C of the domain integral is -dE/dX_C of the three creases at that
    compression (central difference; the offset of the three meshes' energies measured at the K = 0
    compression, where dE/dX_C = 0, taken off). Measured: 0.3 % apart; the rings agree to 0.2 %."""
    mid, plus, minus = (_copy(m) for m in creases)
    lam0 = mid.stretch
    assert abs(edge_release_rate(mid)) < 2e-6  # measured -8e-7, against 7e-4 below

    def slope(lam):
        for m in (mid, plus, minus):
            m.follow_stretch(lam)
        return -(plus.energy() - minus.energy()) / (2 * DX * XC)

    offset = slope(lam0)
    eased = slope(lam0 + 0.003)
    assert edge_intensity(mid) < 0
    g = [edge_release_rate(mid, inner=a, outer=b) for a, b in RINGS]
    assert g[0] < -1e-4
    assert np.ptp(g) < 5e-3 * abs(g[0])
    assert eased - offset == pytest.approx(g[0], rel=0.02)


def test_adhesive_crease_balances_the_work_of_adhesion_at_less_compression(creases):
    """With a work of adhesion w the end of contact sits where -G_C = w, with a tensile K at C: the
    crease holds at a smaller compression, by about sqrt(w) (G_C ~ K^2 ~ (lambda - lambda_K=0)^2), and
    the fold of the same X_C keeps its length to 1 %."""
    model = _copy(creases[0])
    lam0, L0 = model.stretch, fold_observables(model).fold_length
    shifts = []
    for w in (1e-4, 1e-3):
        model.adhesion = w
        model.solve_contact_end()
        assert edge_release_rate(model) == pytest.approx(-w, rel=2e-3)
        assert edge_release_rate(model, inner=0.1, outer=0.6) == pytest.approx(-w, rel=5e-3)
        assert edge_intensity(model) < 0
        assert fold_observables(model).fold_length == pytest.approx(L0, rel=0.01)
        shifts.append(model.stretch - lam0)
    assert shifts[0] > 0
    # measured 1.22e-3 and 4.44e-3: the power 0.56 over a decade of w
    power = np.log(shifts[1] / shifts[0]) / np.log(10.0)
    assert power == pytest.approx(0.5, abs=0.1)
