"""The exact fold solution at T (paper eq. (SP)): theta = 2 Theta, r = R/sqrt2, p = -3 mu ln r / 2."""

import numpy as np
import pytest
import sympy as sp

from crease.errors import ConfigError
from crease.theory.fold_solution import (
    fold_contact_traction,
    fold_deformation_gradient,
    fold_map,
    fold_solution,
)


pytestmark = pytest.mark.usefixtures("raise_on_fp_errors")


@pytest.fixture
def points():
    rng = np.random.default_rng(1965)
    R = 10 ** rng.uniform(-4, 2, 500)
    Theta = rng.uniform(-np.pi / 2, np.pi / 2, 500)
    return R * np.sin(Theta), -R * np.cos(Theta), R, Theta


def test_polar_form_theta_two_Theta_r_R_over_sqrt2(points):
    X, Y, R, Theta = points
    x, y = fold_map(X, Y)
    np.testing.assert_allclose(np.hypot(x, y), R / np.sqrt(2), rtol=1e-14)
    theta = np.arctan2(x, -y)          # angle from the downward vertical, as Theta
    np.testing.assert_allclose(np.exp(1j * theta), np.exp(2j * Theta), atol=1e-13)


def test_incompressible_to_round_off(points):
    X, Y, _, _ = points
    F = fold_deformation_gradient(X, Y)
    np.testing.assert_allclose(np.linalg.det(F), 1.0, rtol=0, atol=1e-14)


def test_gradient_against_finite_differences(points):
    X, Y, R, _ = points
    h = 1e-6 * R
    F = fold_deformation_gradient(X, Y)
    dxdX = (np.array(fold_map(X + h, Y)) - np.array(fold_map(X - h, Y))) / (2 * h)
    dxdY = (np.array(fold_map(X, Y + h)) - np.array(fold_map(X, Y - h))) / (2 * h)
    np.testing.assert_allclose(F[..., :, 0], dxdX.T, atol=1e-7)
    np.testing.assert_allclose(F[..., :, 1], dxdY.T, atol=1e-7)


def test_incompressibility_and_equilibrium_symbolically():
    """det F = 1 and Div P = 0 with P = mu F - p F^-T, p = -(3 mu / 2) ln r, exactly (sympy)."""
    X = sp.Symbol("X", positive=True)
    Y = sp.Symbol("Y", negative=True)
    mu = sp.Symbol("mu", positive=True)
    R = sp.sqrt(X**2 + Y**2)
    x = -sp.sqrt(2) * X * Y / R
    y = (X**2 - Y**2) / (sp.sqrt(2) * R)
    F = sp.Matrix([[sp.diff(x, X), sp.diff(x, Y)], [sp.diff(y, X), sp.diff(y, Y)]])
    assert sp.simplify(F.det() - 1) == 0
    assert sp.simplify(x**2 + y**2 - R**2 / 2) == 0       # r = R / sqrt2
    p = -sp.Rational(3, 4) * mu * sp.log((X**2 + Y**2) / 2)  # -(3 mu / 2) ln r
    P = mu * F - p * F.inv().T
    div = [sp.simplify(sp.diff(P[i, 0], X) + sp.diff(P[i, 1], Y)) for i in range(2)]
    assert div == [0, 0]
    # the code's map is the same map
    vals = {X: 0.37, Y: -1.21}
    xc, yc = fold_map(0.37, -1.21)
    assert float(x.subs(vals)) == pytest.approx(float(xc), rel=1e-14)
    assert float(y.subs(vals)) == pytest.approx(float(yc), rel=1e-14)


def test_equilibrium_numerically_in_current_coordinates(points):
    """d sigma_ij / d x_j = 0 by central differences of the code's Cauchy stress, mapped with F^-1."""
    X, Y, R, _ = points
    mu = 2.3
    h = 1e-5 * R
    sol = fold_solution(X, Y, mu)
    Yp = np.minimum(Y + h, 0.0)  # stay in the material, Y <= 0
    dX = (fold_solution(X + h, Y, mu).cauchy_stress
          - fold_solution(X - h, Y, mu).cauchy_stress) / (2 * h)[:, None, None]
    dY = (fold_solution(X, Yp, mu).cauchy_stress
          - fold_solution(X, Y - h, mu).cauchy_stress) / (Yp - Y + h)[:, None, None]
    finv = np.linalg.inv(sol.F)
    # d sigma_ij/dx_j = d sigma_ij/dX_K Finv_Kj
    div = np.einsum("nij,nj->ni", dX, finv[:, 0, :]) + np.einsum("nij,nj->ni", dY, finv[:, 1, :])
    scale = mu / R  # the stress gradient scale
    assert np.max(np.abs(div) / scale[:, None]) < 1e-5


def test_stretches_and_energy(points):
    X, Y, _, _ = points
    mu = 3.7
    sol = fold_solution(X, Y, mu)
    np.testing.assert_allclose(sol.stretches[:, 0], np.sqrt(2), rtol=1e-14)
    np.testing.assert_allclose(sol.stretches[:, 1], 1 / np.sqrt(2), rtol=1e-14)
    # (mu/2) tr(F F^T) = 5 mu / 4 (the paper's W) and mu/4 above the reference state (tr I = 2)
    np.testing.assert_allclose(sol.energy_density_paper, 5 * mu / 4, rtol=1e-14)
    np.testing.assert_allclose(sol.energy_density, mu / 4, rtol=1e-13)
    np.testing.assert_allclose(sol.cauchy_stress, np.swapaxes(sol.cauchy_stress, -1, -2), atol=1e-12)
    np.testing.assert_allclose(sol.nominal_stress,
                               sol.cauchy_stress @ np.swapaxes(np.linalg.inv(sol.F), -1, -2),
                               rtol=1e-10, atol=1e-10)


def test_on_the_fold_stretch_is_sqrt2_across_and_one_over_sqrt2_along():
    """The surface Y = 0 folds onto x = 0, y = |X|/sqrt2 > 0, stretched sqrt2 in x and 1/sqrt2 in y."""
    X = np.array([-3.0, -0.2, 0.01, 1.0, 5.0])
    Y = np.zeros_like(X)
    sol = fold_solution(X, Y)
    np.testing.assert_allclose(sol.x, 0.0, atol=1e-15)
    np.testing.assert_allclose(sol.y, np.abs(X) / np.sqrt(2), rtol=1e-15)
    along = sol.F @ np.array([1.0, 0.0])       # surface tangent -> along the fold (y)
    across = sol.F @ np.array([0.0, -1.0])     # inward normal -> across the fold (x)
    np.testing.assert_allclose(np.abs(along[:, 1]), 1 / np.sqrt(2), rtol=1e-14)
    np.testing.assert_allclose(along[:, 0], 0.0, atol=1e-15)
    np.testing.assert_allclose(np.abs(across[:, 0]), np.sqrt(2), rtol=1e-14)
    np.testing.assert_allclose(across[:, 1], 0.0, atol=1e-15)
    # frictionless contact: no shear on the fold, normal traction sigma_xx = 2 mu - p
    np.testing.assert_allclose(sol.cauchy_stress[:, 0, 1], 0.0, atol=1e-14)
    np.testing.assert_allclose(sol.cauchy_stress[:, 0, 0], fold_contact_traction(sol.y), rtol=1e-13)


def test_pressure_constant_and_bad_input():
    sol = fold_solution([0.5], [-0.5], mu=2.0, p0=1.5)
    r = np.hypot(sol.x, sol.y)
    np.testing.assert_allclose(sol.pressure, -3.0 * np.log(r) + 1.5, rtol=1e-14)
    with pytest.raises(ConfigError, match="Y <= 0"):
        fold_solution([1.0], [0.1])
    with pytest.raises(ConfigError, match="mu"):
        fold_solution([1.0], [-1.0], mu=0.0)
    tip = fold_solution(0.0, 0.0)
    assert tip.x == 0.0 and tip.y == 0.0 and np.all(np.isnan(tip.F))
