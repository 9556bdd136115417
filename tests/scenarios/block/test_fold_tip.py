"""The fold tip T: the computed state approaches the exact fold solution (SP) near T.

State: the block at lambda = 0.75 with the reference fold segment [0, X_C] pinned to the symmetry line
(bilateral frictionless contact, seeded by ``CreaseModel.seed``). Its traction at C is tensile (it is
not yet the equilibrium crease, see docs/crease.md), but the local structure at T does not depend on
what happens at C: the corner must open to the fold solution, theta = 2 Theta, r = R/sqrt2, principal
stretches sqrt2 and 1/sqrt2, p = -(3/2) ln r + const.
"""

import numpy as np
import pytest

from crease.scenarios.block.model import CreaseModel, FoldGrading
from crease.fold.observables import fold_observables, tip_fields
from crease.geometry.block import BlockDomain

XC = 0.05


@pytest.fixture(scope="module")
def seeded():
    model = CreaseModel(BlockDomain(fold_reference_length=XC), FoldGrading(tip_size=1e-3, cusp_size=1e-2))
    model.seed(0.75)
    return model


def test_stretches_near_T_approach_the_fold_solution(seeded):
    # resolved window: a few elements away from T (element size 1e-3 X_C there) and well inside the fold
    R = XC * np.logspace(np.log10(3e-3), -2, 4)
    tf = tip_fields(seeded, R, angle=np.pi / 4)
    # Tolerance: the point-wise P2 gradient on this graded mesh (netgen grading 0.25, element size about
    # a quarter of the distance to T) scatters by a few per cent from point to point (measured 0.3-5.2 %);
    # 6 % is that discretisation error, not a convergence statement (the refinement study is open,
    # docs/crease.md).
    np.testing.assert_allclose(tf.stretches[:, 0], np.sqrt(2.0), rtol=0.06)
    np.testing.assert_allclose(tf.stretches[:, 1], 1 / np.sqrt(2.0), rtol=0.06)
    # and the deviation from (SP) grows away from T (the outer solution takes over)
    far = tip_fields(seeded, XC * np.array([0.3]), angle=np.pi / 4)
    assert abs(far.stretches[0, 0] - np.sqrt(2.0)) > abs(tf.stretches[0, 0] - np.sqrt(2.0))


def test_pressure_near_T_is_the_logarithm(seeded):
    R = XC * np.logspace(np.log10(3e-3), np.log10(3e-2), 5)
    tf = tip_fields(seeded, R, angle=np.pi / 4)
    # p itself changes by (3/2) ln 10 = 3.45 mu over the decade; p + (3/2) ln r is constant
    assert np.ptp(tf.pressure) > 3.0
    # measured spread 0.07 mu (the same point-wise discretisation scatter as the stretches), 2 % of the
    # 3.45 mu by which p itself changes over the decade
    assert np.ptp(tf.log_offset) < 0.1


def test_fold_is_on_the_symmetry_line_at_round_off(seeded):
    m = seeded.contact_metrics()
    assert m.max_penetration < 1e-15
    ob = fold_observables(seeded)
    # heights in the frame of the fixed bottom (y = -H): the uncreased top is at H (1/lambda - 1)
    assert ob.y_T < ob.y_C < seeded.domain.depth * (1.0 / seeded.stretch - 1.0)
    # fold length: stretch along the fold between 1/sqrt2 (at T) and ~lambda (at C)
    assert 0.6 * XC < ob.fold_length < 0.8 * XC


def test_edge_intensity_fit_recovers_a_synthetic_traction():
    from crease.fold.observables import edge_intensity_fit

    s = np.geomspace(1e-6, 1e-2, 60)
    t = -0.03 * s**-0.5 + 20.0 * s**0.5 - 5.0 * s**1.5
    K, A, B = edge_intensity_fit(s, t, 1e-6, 1e-2)
    assert K == pytest.approx(-0.03, rel=1e-9)
    assert A == pytest.approx(20.0, rel=1e-7)


def test_bilateral_fold_energy_and_edge_intensity_fall_towards_the_maxwell_point():
    """Following the pinned fold down in lambda: K < 0 (it would recede) and Delta E > 0 (a frictionless
    bilateral zone costs dE = c K^2 dX_C >= 0, so a half-space crease has Delta E >= 0, zero only at
    K = 0, the Maxwell point ~0.646). Both |K| and Delta E must fall as lambda falls towards it."""
    from crease.fold.observables import edge_intensity

    model = CreaseModel(BlockDomain(fold_reference_length=XC), FoldGrading(tip_size=1e-3, cusp_size=1e-2))
    model.seed(0.75)
    K, dE = [], []
    for lam in (0.75, 0.74, 0.73, 0.72, 0.71, 0.70):
        model.follow_stretch(lam)
        K.append(edge_intensity(model))
        dE.append(model.energy_difference())
    K, dE = np.array(K), np.array(dE)
    assert np.all(K < 0) and np.all(dE > 0)
    assert np.all(np.diff(np.abs(K)) < 0) and np.all(np.diff(dE) < 0)
    # and they fall faster as lambda falls (towards a zero, not a slow drift)
    assert np.all(np.diff(dE, 2) < 0)
