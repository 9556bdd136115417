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


GAMMA = 1e-7  # mu H


@pytest.fixture(scope="module")
def short_crease():
    return rescaled_crease(rescaled_crease(solve_crease(0.05), 0.025), 0.0125)


@pytest.fixture(scope="module")
def response(short_crease):
    """The short crease's slopes at gamma = 1e-7 and 3e-7 mu H, its fold length, and whether it was given
    back as it was (stretch, energy)."""
    m = short_crease
    lam, energy = m.stretch, m.energy()
    slopes = m.tension_response((GAMMA, 3 * GAMMA))
    restored = m.stretch == lam and m.energy() == pytest.approx(energy, rel=1e-14)
    return slopes, fold_observables(m).fold_length, restored


def test_the_response_is_linear_and_leaves_the_crease_as_it_was(response):
    slopes, _, restored = response
    assert restored
    assert slopes[1] == pytest.approx(slopes[0], rel=2e-3)  # measured: 4e-5 apart


def test_a_tension_needs_more_compression_by_a_over_mu_l(response):
    """The faces keep their tension (no adhesion): lambda falls by A gamma / (mu L), A = 0.071."""
    slopes, L, _ = response
    assert slopes[0] * L == pytest.approx(-0.071, rel=0.03)


def test_the_response_is_converged_at_c_and_t(short_crease, response):
    """The line force 2 gamma on T (its displacement diverges as ln(1/h)) and the cusp's curvature above C
    leave lambda's response unchanged to 1 % when T or C is refined tenfold (measured: 0.08 % and 0.96 %)."""
    slope, mo = response[0][0], short_crease.mesh_options
    fine_t = refine_crease(short_crease, mo.cusp_size, 0.1 * mo.tip_size)
    assert fine_t.tension_response((GAMMA,))[0] == pytest.approx(slope, rel=0.005)
    fine_c = refine_crease(short_crease, 0.1 * mo.cusp_size)
    assert fine_c.tension_response((GAMMA,))[0] == pytest.approx(slope, rel=0.015)


def test_the_response_scales_as_one_over_l(short_crease, response):
    """The crease of half the length has the same slope times L, A, to 2 % (measured: 0.0710 and 0.0701)."""
    shorter = rescaled_crease(short_crease, 0.00625)
    a_shorter = shorter.tension_response((GAMMA,))[0] * fold_observables(shorter).fold_length
    assert a_shorter == pytest.approx(response[0][0] * response[1], rel=0.02)


def test_the_run_reports_the_shift_and_says_why_not_with_adhesion(short_crease, response):
    from crease.scenarios.block.config import CreaseConfig
    from crease.scenarios.block.job import (SHIFT_NOT_DETERMINED, SHIFT_WITH_ADHESION, _tension_summary,
                                            tension_shift)

    slopes, L, _ = response
    a = tension_shift(short_crease)  # the job's A: from the same two tensions
    assert a == pytest.approx(-slopes[0] * L, rel=1e-12)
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
