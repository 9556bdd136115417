"""The first-order response of the sharp crease to a small surface tension gamma (``tension_response``),
on the crease of X_C = 0.0125 H (L = 0.0107 H; C at 1e-2 X_C, T at 1e-3 X_C, 35k DOFs), rescaled from the
seeded X_C = 0.05 H through 0.025 H.

Dimensional analysis: with L << H the only lengths are L and gamma/mu, so d lambda/d gamma = -A / (mu L).
Measured (docs/adhesion.md): A = 0.088, 0.075, 0.071, 0.070 at L = 0.043, 0.021, 0.011, 0.0053 H, and at
L = 0.011 H the slope moves by less than 1 % a decade of refinement at C or at T.
"""

import math

import pytest

from crease.fold.observables import fold_observables
from crease.scenarios.block.model import refine_crease, rescaled_crease, solve_crease


@pytest.fixture(scope="module")
def short_crease():
    return rescaled_crease(rescaled_crease(solve_crease(0.05), 0.025), 0.0125)


def test_the_response_is_linear_and_leaves_the_crease_as_it_was(short_crease):
    m = short_crease
    lam, energy = m.stretch, m.energy()
    slopes = m.tension_response((1e-7, 3e-7))
    assert m.stretch == lam and m.energy() == pytest.approx(energy, rel=1e-14)
    assert slopes[1] == pytest.approx(slopes[0], rel=2e-3)  # measured: 4e-5 apart


def test_a_tension_needs_more_compression_by_a_over_mu_l(short_crease):
    """The faces keep their tension (no adhesion): lambda falls by A gamma / (mu L), A = 0.071."""
    m = short_crease
    L = fold_observables(m).fold_length
    assert m.tension_response((1e-7,))[0] * L == pytest.approx(-0.071, rel=0.03)


def test_the_response_is_converged_at_c_and_t(short_crease):
    """The line force 2 gamma on T (its displacement diverges as ln(1/h)) and the cusp's curvature above C
    leave lambda's response unchanged to 1 % when T or C is refined tenfold (measured: 0.08 % and 0.96 %)."""
    m = short_crease
    slope = m.tension_response((1e-7,))[0]
    mo = m.mesh_options
    fine_t = refine_crease(m, mo.cusp_size, 0.1 * mo.tip_size)
    assert fine_t.tension_response((1e-7,))[0] == pytest.approx(slope, rel=0.005)
    fine_c = refine_crease(m, 0.1 * mo.cusp_size)
    assert fine_c.tension_response((1e-7,))[0] == pytest.approx(slope, rel=0.015)


def test_the_response_scales_as_one_over_l(short_crease):
    """The crease of half the length has the same slope times L, A, to 2 % (measured: 0.0710 and 0.0701)."""
    shorter = rescaled_crease(short_crease, 0.00625)
    a = [m.tension_response((1e-7,))[0] * fold_observables(m).fold_length for m in (short_crease, shorter)]
    assert a[1] == pytest.approx(a[0], rel=0.02)


def test_the_run_reports_the_shift_and_says_why_not_with_adhesion(short_crease):
    from crease.scenarios.block.config import CreaseConfig
    from crease.scenarios.block.job import (SHIFT_NOT_DETERMINED, SHIFT_WITH_ADHESION, _tension_summary,
                                            tension_shift)

    L = fold_observables(short_crease).fold_length
    a = tension_shift(short_crease)
    assert a == pytest.approx(-short_crease.tension_response((1e-7,))[0] * L, rel=1e-12)
    cfg = CreaseConfig()
    s = _tension_summary(a, L, cfg)
    assert s["dlambda_dgamma_m_per_N"] == pytest.approx(-a / (cfg.modulus * L * cfg.block_size * 1e-3))
    assert math.isnan(tension_shift(short_crease, adhesion=1e-3))
    none = _tension_summary(float("nan"), L, CreaseConfig(adhesion=1e-3))
    assert none["A"] is None and none["reason"] == SHIFT_WITH_ADHESION
    assert _tension_summary(float("nan"), L, cfg)["reason"] == SHIFT_NOT_DETERMINED


def test_a_response_that_is_not_linear_is_not_determined():
    from crease.scenarios.block.job import SHIFT_LINEARITY, tension_shift

    class Bent:  # slopes at the two tensions further apart than SHIFT_LINEARITY
        def tension_response(self, tensions):
            return [-2.0, -2.0 * (1 + 2 * SHIFT_LINEARITY)]

    assert math.isnan(tension_shift(Bent()))
