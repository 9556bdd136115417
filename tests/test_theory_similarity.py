"""Similarity function of the furrow (paper eqs. (map) and (collapse)) and its fits."""

import json

import numpy as np
import pytest

from crease.errors import ConfigError
from crease.theory import similarity as sim

A_VALUES = [0.05, 0.3, 1.0, 2.5, 40.0]


pytestmark = pytest.mark.usefixtures("raise_on_fp_errors")


@pytest.fixture
def rng():
    return np.random.default_rng(31415)


@pytest.mark.parametrize("a", A_VALUES)
def test_phi_solves_its_defining_equation_to_round_off(a):
    xi = np.concatenate([np.linspace(-1e4, 1e4, 40001), np.geomspace(1e-10, 1e8, 300), [0.0]])
    phi = sim.similarity_function(xi, a)
    assert np.all(phi >= 0.0)
    residual = sim.similarity_residual(xi, phi, a)
    assert np.max(np.abs(residual)) < 8 * np.finfo(float).eps
    np.testing.assert_array_equal(sim.similarity_function(-xi, a), phi)   # even, exactly
    assert sim.similarity_function(0.0, a) == 0.0


@pytest.mark.parametrize("a", A_VALUES)
def test_phi_is_the_rescaled_parametric_curve(a):
    """Every point of x = eps s + s^3/(2^1.5 a), y = s^2/2, rescaled with kappa = eps^-2, lies on Phi."""
    s = np.linspace(-50.0, 50.0, 2001)
    for eps in (1e-3, 0.2, 1.0, 7.0):
        x, y = sim.cusp_curve(s, eps, a)
        xi, eta = sim.rescale_profile(x, y, eps**-2)
        phi = sim.similarity_function(xi, a)
        np.testing.assert_allclose(phi, eta, rtol=4 * np.finfo(float).eps, atol=1e-300)


def test_curvature_of_the_parametric_curve_at_the_tip_is_eps_to_minus_two():
    a = 0.8
    for eps in (0.05, 0.3, 2.0):
        # analytic curvature formula
        assert sim.cusp_curve_curvature(0.0, eps, a) == pytest.approx(eps**-2, rel=1e-14)
        # independent check: finite differences of the curve itself
        h = 1e-4 * eps
        (xm, x0, xp), (ym, y0, yp) = sim.cusp_curve(np.array([-h, 0.0, h]), eps, a)
        dx, dy = (xp - xm) / (2 * h), (yp - ym) / (2 * h)
        d2x, d2y = (xp - 2 * x0 + xm) / h**2, (yp - 2 * y0 + ym) / h**2
        kappa_fd = (dx * d2y - dy * d2x) / (dx**2 + dy**2) ** 1.5
        assert kappa_fd == pytest.approx(eps**-2, rel=1e-6)


def test_cusp_at_eps_zero_is_the_two_thirds_power():
    a = 1.7
    s = np.geomspace(1e-4, 1e2, 50)
    x, y = sim.cusp_curve(s, 0.0, a)
    np.testing.assert_allclose(y, (a * x) ** (2 / 3), rtol=1e-13)


@pytest.mark.parametrize("a", [0.2, 1.0, 5.0])
def test_limits_near_the_tip_and_far_away(a):
    """Phi = xi^2/2 - xi^4/(2^1.5 a) + ... and Phi = (a xi)^(2/3) - 2^1.5 a/3 + ...; both derived in the docs."""
    xi_small = np.geomspace(1e-4, 1e-2, 5) * min(a, 1.0)
    correction = (sim.similarity_function(xi_small, a) - sim.similarity_tip_limit(xi_small)) / xi_small**4
    np.testing.assert_allclose(correction, -1.0 / (2**1.5 * a), rtol=1e-3)
    xi_big = np.geomspace(1e6, 1e9, 5) * max(a, 1.0)
    offset = sim.similarity_function(xi_big, a) - sim.similarity_far_limit(xi_big, a)
    np.testing.assert_allclose(offset, -(2**1.5) * a / 3, rtol=1e-3)


def test_profiles_of_different_curvature_collapse():
    a = 0.9
    s = np.linspace(-4, 4, 101)
    curves = [sim.rescale_profile(*sim.cusp_curve(s * np.sqrt(eps), eps, a), eps**-2) for eps in (0.1, 0.5, 2)]
    for xi, eta in curves[1:]:
        np.testing.assert_allclose(xi, curves[0][0], rtol=1e-13, atol=1e-13)
        np.testing.assert_allclose(eta, curves[0][1], rtol=1e-13, atol=1e-13)


def test_bad_arguments_raise():
    with pytest.raises(ConfigError, match="a must"):
        sim.similarity_function(1.0, 0.0)
    with pytest.raises(ConfigError, match="kappa"):
        sim.rescale_profile([1.0], [1.0], -2.0)
    with pytest.raises(ConfigError, match="kappa is required"):
        sim.fit_similarity_profile([0, 1, 2], [0, 1, 2], fit_kappa=False)


# --- fits -----------------------------------------------------------------------------------------------


def _synthetic_profile(rng, a, kappa, noise, n=121, half_width=None, x0=0.0, y0=0.0):
    half_width = half_width if half_width is not None else 6.0 * kappa**-0.75
    x = np.linspace(-half_width, half_width, n)
    y = kappa**-0.5 * sim.similarity_function(x * kappa**0.75, a)
    return x + x0, y + y0 + rng.normal(0.0, noise, n)


def test_fit_recovers_a_and_kappa(rng):
    a, kappa = 1.3, 250.0
    x, y = _synthetic_profile(rng, a, kappa, noise=1e-4)
    fit = sim.fit_similarity_profile(x, y)
    assert fit.a == pytest.approx(a, abs=4 * fit.a_err)
    assert fit.kappa == pytest.approx(kappa, abs=4 * fit.kappa_err)
    assert fit.n_points == x.size and fit.n_profiles == 1
    # residual in rescaled units: the noise times kappa^(1/2)
    assert fit.residual == pytest.approx(1e-4 * np.sqrt(kappa), rel=0.25)
    payload = json.loads(json.dumps(fit.to_dict()))
    assert payload["a"] == pytest.approx(fit.a)


def test_fit_with_fixed_kappa_and_with_the_tip(rng):
    a, kappa = 0.7, 40.0
    x, y = _synthetic_profile(rng, a, kappa, noise=2e-4)
    fixed = sim.fit_similarity_profile(x, y, fit_kappa=False, kappa=kappa)
    assert fixed.kappa == kappa and fixed.kappa_err == 0.0
    assert fixed.a == pytest.approx(a, abs=4 * fixed.a_err)
    x, y = _synthetic_profile(rng, a, kappa, noise=2e-4, x0=0.013, y0=-0.004)
    tip = sim.fit_similarity_profile(x, y, fit_tip=True)
    assert tip.x0 == pytest.approx(0.013, abs=4 * tip.x0_err)
    assert tip.y0 == pytest.approx(-0.004, abs=4 * tip.y0_err)
    assert tip.a == pytest.approx(a, abs=4 * tip.a_err)


def test_fit_uncertainties_are_honest(rng):
    """Coverage of the one-sigma intervals of a and kappa over seeded replicas: 68 % expected."""
    a, kappa, n_rep = 1.1, 100.0, 150
    hits_a = hits_k = 0
    for _ in range(n_rep):
        x, y = _synthetic_profile(rng, a, kappa, noise=5e-4, n=61)
        fit = sim.fit_similarity_profile(x, y)
        hits_a += abs(fit.a - a) <= fit.a_err
        hits_k += abs(fit.kappa - kappa) <= fit.kappa_err
    # binomial standard deviation of the rate is 0.038 for 150 replicas: accept +-3 of them
    assert 0.57 <= hits_a / n_rep <= 0.80
    assert 0.57 <= hits_k / n_rep <= 0.80


def test_family_fit_has_one_common_a_and_honest_uncertainty(rng):
    a, kappas, n_rep = 0.6, np.array([10.0, 40.0, 160.0, 640.0]), 120
    hits = 0
    for _ in range(n_rep):
        profiles = [_synthetic_profile(rng, a, k, noise=3e-4, n=41) for k in kappas]
        fit = sim.fit_similarity_family(profiles, kappas)
        hits += abs(fit.a - a) <= fit.a_err
    assert 0.56 <= hits / n_rep <= 0.81
    assert fit.n_profiles == 4 and fit.n_points == 4 * 41
    np.testing.assert_array_equal(fit.kappa, kappas)
    free = sim.fit_similarity_family(profiles, kappas * 1.2, fit_kappa=True)
    np.testing.assert_allclose(free.kappa, kappas, rtol=6 * np.max(free.kappa_err / free.kappa))
    json.dumps(free.to_dict())


def test_family_fit_restricted_to_the_tip_region(rng):
    a, kappas = 1.5, [20.0, 200.0]
    profiles = []
    for k in kappas:
        x, y = _synthetic_profile(rng, a, k, noise=1e-5, half_width=30 * k**-0.75, n=301)
        y = y + 0.3 * (np.abs(x) * k**0.75 > 8) * (np.abs(x) * k**0.75 - 8) ** 2 * k**-0.5  # outer geometry
        profiles.append((x, y))
    fit = sim.fit_similarity_family(profiles, kappas, xi_max=8.0)
    assert fit.a == pytest.approx(a, abs=5 * fit.a_err)
    assert fit.residual < 1e-3
