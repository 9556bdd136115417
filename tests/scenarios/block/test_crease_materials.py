"""Other solids on the crease of the compressed block: each tends to the neo-Hookean crease in its limit
within the discretisation error, and the crease's laws (the 2/3 cusp, the 1/2 traction, the square-root
fold law) hold for a compressible solid, whose lambda_0 is its own.

One neo-Hookean crease (X_C = 0.05 H, C graded to 1e-2 X_C, ~20-30 s) is shared by the module; every
other material is carried from it at K = 0 (one bordered solve each, 1-2 s)."""

import math

import numpy as np
import pytest

from crease.fe.materials import CompressibleNeoHookean, MooneyRivlin
from crease.fold.observables import edge_intensity, fold_observables
from crease.geometry.grading import FoldGrading
from crease.scenarios.block.config import VANISHING_STRETCH, CreaseConfig
from crease.scenarios.block.job import run_fold
from crease.scenarios.block.model import rescaled_crease, solve_crease
from crease.theory.fits import fit_fold_length

K10 = CompressibleNeoHookean(bulk_modulus=10.0)
FINE = FoldGrading(tip_size=1e-4, cusp_size=1e-4)


@pytest.fixture(scope="module")
def nh_crease():
    return solve_crease(0.05)


def _state(model):
    assert abs(edge_intensity(model)) < 1e-10
    return model.stretch, fold_observables(model).fold_length


@pytest.mark.parametrize("material", [MooneyRivlin(fraction=0.2), CompressibleNeoHookean(bulk_modulus=math.inf)],
                         ids=["mooney-rivlin-0.2", "compressible-K-inf"])
def test_each_limit_is_the_neo_hookean_crease_within_the_discretisation_error(nh_crease, material):
    """Mooney-Rivlin in plane strain and the compressible solid at K = inf differ from neo-Hookean only by
    terms of order (J - 1)^2, zero in the continuum (J = 1) and nonzero where the discrete J is not 1: on
    the same mesh the crease's lambda and L differ from the neo-Hookean ones by less than the mesh's own
    error (against C and T refined 100 times). Measured: |d lambda| 8.5e-6 (MR) and 2.8e-5 (K = inf)
    against 3.9e-5, |d L| 2e-6 and 4e-6 against 5e-6 H. (Halving the bulk elements lowers the two
    differences by 1.6 only: they come from the whole graded layer, not from C and T.)"""
    fine = nh_crease.carried_to(mesh_options=FINE)
    lam, L = _state(nh_crease)
    lam_f, L_f = _state(fine)
    other_lam, other_L = _state(nh_crease.carried_to(material=material))
    assert abs(other_lam - lam) < abs(lam_f - lam)
    assert abs(other_L - L) < abs(L_f - L)


def test_compressible_crease_tends_to_the_incompressible_one_as_one_over_K(nh_crease):
    """lambda(K) - lambda(inf) on the same mesh falls as 1/K (first order; K = 1e3 and 1e4 mu), and a
    compressible solid creases with a shorter fold at the same X_C (it gives way by volume change too)."""
    lam_inf, L_inf = _state(nh_crease.carried_to(material=CompressibleNeoHookean(bulk_modulus=math.inf)))
    d = [_state(nh_crease.carried_to(material=CompressibleNeoHookean(bulk_modulus=k)))[0] - lam_inf
         for k in (1e3, 1e4)]
    assert d[0] / d[1] == pytest.approx(10.0, rel=0.03)
    _, L10 = _state(nh_crease.carried_to(material=K10))
    assert L10 < 0.95 * L_inf


@pytest.fixture(scope="module")
def k10_crease(nh_crease):
    return nh_crease.carried_to(material=K10)


@pytest.mark.slow
def test_compressible_crease_has_the_universal_cusp_and_traction(k10_crease, tmp_path):
    """``crease fold --material compressible-neo-hookean --bulk-modulus 10 --fold-length 0.0429``: the
    cusp above C is the 2/3 power over four decades and the contact traction the 1/2 power over two,
    within the tolerances of the neo-Hookean crease (1 % and 3 %), and the contact is Signorini's."""
    import crease.scenarios.block.job as fj

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(fj, "solve_crease", lambda *a, **k: k10_crease)
        s = run_fold(CreaseConfig(fold_length=0.0429, material="compressible-neo-hookean", bulk_modulus=10.0),
                     tmp_path / "run", threads=2)
    assert s["material"]["bulk_modulus"] == 10.0
    cusp, tr = s["fits"]["cusp"], s["fits"]["traction"]
    assert cusp["exponent"] == pytest.approx(2.0 / 3.0, rel=0.01) and cusp["decades"] >= 4.0
    assert tr["exponent"] == pytest.approx(0.5, rel=0.03) and tr["decades"] >= 2.0
    assert s["contact"]["max_penetration"] < 1e-12


@pytest.mark.slow
def test_compressible_fold_length_follows_the_square_root_law_with_its_own_lambda_0(k10_crease):
    """L = c sqrt(H (lambda_0 - lambda)) on the K = 10 mu branch from X_C = 0.05 H down to 0.0066 H, as
    for neo-Hookean (fit residual below 3 % of the smallest fold, Delta E ~ -L^4), with lambda_0 below
    the neo-Hookean 0.6474: the compressible solid needs a larger compression to crease."""
    model = k10_crease
    lam, L, dE = [], [], []
    for k in range(6):
        if k:
            model = rescaled_crease(model, 0.05 / 1.5**k, max_ratio=1.5001)
        lam_k, L_k = _state(model)
        lam.append(lam_k)
        L.append(L_k)
        dE.append(model.energy_difference())
    lam, L, dE = np.array(lam), np.array(L), np.array(dE)
    assert np.all(np.diff(lam) > 0)
    fit = fit_fold_length(-lam, L, 1.0)
    assert fit.residual < 0.03 * L.min()
    assert -fit.d0 < VANISHING_STRETCH - 10 * fit.d0_err - 1e-3
    assert np.all(dE < 0)
    assert np.polyfit(np.log(L), np.log(-dE), 1)[0] == pytest.approx(4.0, abs=0.2)
