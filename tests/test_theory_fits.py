"""Scaling-law fits (paper eqs. (divergence) and (L), free power laws): recovery, honesty, robustness."""

import json

import numpy as np
import pytest

from crease.errors import ConfigError
from crease.theory import fits

N_REP = 150
# one-sigma coverage 0.683; the binomial sd of a rate over 150 replicas is 0.038: accept about +-3 sd
COVERAGE = (0.57, 0.80)


pytestmark = pytest.mark.usefixtures("raise_on_fp_errors")


@pytest.fixture
def rng():
    return np.random.default_rng(2017)


def _curvature_data(rng, *, k=0.08, dc=0.72, n=2.0, ell=2.4e-3, noise=0.03, points=25):
    d = np.linspace(0.25, 0.68, points) * ell
    # kappa = k ell (d_c - d)^-n with k = k~ ell^(n - 2), k~ the nondimensional prefactor given here
    kappa = k * ell ** (n - 1.0) * (dc * ell - d) ** -n
    return d, kappa * np.exp(rng.normal(0.0, noise, points)), ell


def _fold_data(rng, *, c=0.85, d0=0.45, ell=3e-3, noise=2e-3, points=20):
    d = np.linspace(0.5, 0.9, points) * ell
    L = c * np.sqrt(ell * (d - d0 * ell))
    return d, L + rng.normal(0.0, noise * ell, points), ell


def _coverage(estimates, errors, truth):
    estimates, errors = np.asarray(estimates), np.asarray(errors)
    return float(np.mean(np.abs(estimates - truth) <= errors))


# --- kappa = k ell (d_c - d)^-n -----------------------------------------------------------------------------


def test_curvature_fit_recovers_constants_in_any_units(rng):
    d, kappa, ell = _curvature_data(rng, noise=0.01)
    fit = fits.fit_curvature_divergence(d, kappa, ell, exponent=2)
    assert fit.k == pytest.approx(0.08, abs=4 * fit.k_err)
    assert fit.d_c / ell == pytest.approx(0.72, abs=4 * fit.d_c_err / ell)
    assert fit.exponent == 2 and fit.exponent_err == 0.0 and fit.k_dimensionless == pytest.approx(fit.k)
    assert fit.n_points == d.size and fit.inliers.all()
    assert fit.kappa_range == pytest.approx(np.log10(kappa.max() / kappa.min()))
    # the same data in millimetres: k (dimensionless for n = 2) unchanged, d_c scales with d
    mm = fits.fit_curvature_divergence(d * 1e3, kappa * 1e-3, ell * 1e3, exponent=2)
    assert mm.k == pytest.approx(fit.k, rel=1e-6)
    assert mm.d_c == pytest.approx(fit.d_c * 1e3, rel=1e-9)
    json.dumps(fit.to_dict())


def test_curvature_fit_with_free_exponent(rng):
    d, kappa, ell = _curvature_data(rng, n=2.0, noise=0.01)
    fit = fits.fit_curvature_divergence(d, kappa, ell)
    assert fit.exponent == pytest.approx(2.0, abs=4 * fit.exponent_err)
    assert fit.k == pytest.approx(0.08, abs=4 * fit.k_err)
    d, kappa, ell = _curvature_data(rng, n=1.5, k=0.3, noise=0.01)
    fit = fits.fit_curvature_divergence(d, kappa, ell)
    assert fit.exponent == pytest.approx(1.5, abs=4 * fit.exponent_err)
    assert fit.k_dimensionless == pytest.approx(0.3, abs=4 * fit.k_dimensionless_err)
    # k carries (length unit)^(n - 2)
    assert fit.k == pytest.approx(fit.k_dimensionless * ell ** (fit.exponent - 2), rel=1e-12)


@pytest.mark.parametrize("exponent", [2.0, None])
def test_curvature_fit_uncertainties_are_honest(rng, exponent):
    results = [fits.fit_curvature_divergence(*_curvature_data(rng), exponent=exponent) for _ in range(N_REP)]
    for name, truth in (("k", 0.08), ("d_c", 0.72 * 2.4e-3)) + ((("exponent", 2.0),) if exponent is None else ()):
        rate = _coverage([getattr(r, name) for r in results], [getattr(r, name + "_err") for r in results], truth)
        assert COVERAGE[0] <= rate <= COVERAGE[1], (name, rate)


def test_curvature_fit_is_robust_to_bad_points(rng):
    d, kappa, ell = _curvature_data(rng, noise=0.02)
    clean = fits.fit_curvature_divergence(d, kappa, ell, exponent=2)
    bad = kappa.copy()
    bad[[2, 11, 19]] *= [4.0, 0.25, 3.0]
    fit = fits.fit_curvature_divergence(d, bad, ell, exponent=2)
    np.testing.assert_array_equal(np.flatnonzero(~fit.inliers), [2, 11, 19])
    assert fit.k == pytest.approx(clean.k, abs=2 * clean.k_err)
    assert fit.d_c == pytest.approx(clean.d_c, abs=2 * clean.d_c_err)


def test_curvature_fit_bad_input():
    with pytest.raises(ConfigError, match="ell"):
        fits.fit_curvature_divergence([1, 2, 3, 4, 5], [1, 2, 3, 4, 5], 0.0)
    with pytest.raises(ConfigError, match="at least"):
        fits.fit_curvature_divergence([1, 2], [1, 2], 1.0)


# --- L = c sqrt(ell (d - d0)) -------------------------------------------------------------------------------


def test_fold_length_fit_recovers_constants(rng):
    d, L, ell = _fold_data(rng, noise=5e-4)
    L = np.concatenate([[0.0, 0.0], L])                 # furrow points (no fold) are ignored
    d = np.concatenate([[0.3 * ell, 0.4 * ell], d])
    fit = fits.fit_fold_length(d, L, ell)
    assert fit.c == pytest.approx(0.85, abs=4 * fit.c_err)
    assert fit.d0 / ell == pytest.approx(0.45, abs=4 * fit.d0_err / ell)
    assert not fit.inliers[:2].any() and fit.n_points == d.size - 2
    assert fit.residual == pytest.approx(5e-4, rel=0.4)
    json.dumps(fit.to_dict())


def test_fold_length_uncertainties_are_honest(rng):
    results = [fits.fit_fold_length(*_fold_data(rng)) for _ in range(N_REP)]
    for name, truth in (("c", 0.85), ("d0", 0.45 * 3e-3)):
        rate = _coverage([getattr(r, name) for r in results], [getattr(r, name + "_err") for r in results], truth)
        assert COVERAGE[0] <= rate <= COVERAGE[1], (name, rate)


def test_fold_length_fit_is_robust_to_bad_points(rng):
    d, L, ell = _fold_data(rng)
    clean = fits.fit_fold_length(d, L, ell)
    bad = L.copy()
    bad[[4, 13]] += np.array([0.05, -0.04]) * ell
    fit = fits.fit_fold_length(d, bad, ell)
    np.testing.assert_array_equal(np.flatnonzero(~fit.inliers), [4, 13])
    assert fit.c == pytest.approx(clean.c, abs=2 * clean.c_err)
    assert fit.d0 == pytest.approx(clean.d0, abs=2 * clean.d0_err)


# --- (kappa ell)^(-1/2) = c (lambda_tip - lambda_*) ---------------------------------------------------------


def _tip_stretch_data(rng, *, c=3.4, lam_star=0.45, ell=2.4e-3, noise=0.01, points=20):
    lam = np.linspace(0.52, 0.70, points)
    kappa = (c * (lam - lam_star)) ** -2 / ell
    return lam, kappa * np.exp(rng.normal(0.0, noise, points)), ell


def test_tip_stretch_law_is_exact_without_noise():
    lam, kappa, ell = _tip_stretch_data(np.random.default_rng(0), noise=0.0)
    fit = fits.fit_tip_stretch_law(lam, kappa, ell)
    assert fit.c == pytest.approx(3.4, rel=1e-10)
    assert fit.lambda_star == pytest.approx(0.45, abs=1e-10)
    # the law inverted: kappa ell at a stretch, and the stretch at a kappa ell
    assert fit.kappa_ell(0.5437) == pytest.approx((3.4 * (0.5437 - 0.45)) ** -2, rel=1e-9)
    assert fit.stretch_at(100.0) == pytest.approx(0.45 + 0.1 / 3.4, rel=1e-9)
    assert np.isinf(fit.kappa_ell(0.44))          # at and beyond lambda_* the law has no finite kappa
    json.dumps(fit.to_dict())


def test_tip_stretch_uncertainties_are_honest(rng):
    results = [fits.fit_tip_stretch_law(*_tip_stretch_data(rng)) for _ in range(N_REP)]
    for name, truth in (("c", 3.4), ("lambda_star", 0.45)):
        rate = _coverage([getattr(r, name) for r in results], [getattr(r, name + "_err") for r in results], truth)
        assert COVERAGE[0] <= rate <= COVERAGE[1], (name, rate)


def test_tip_stretch_fit_ignores_invalid_points_and_needs_four(rng):
    lam, kappa, ell = _tip_stretch_data(rng)
    kappa[[2, 7]] = [np.nan, -1.0]
    fit = fits.fit_tip_stretch_law(lam, kappa, ell)
    assert not fit.inliers[[2, 7]].any() and fit.n_points == lam.size - 2
    with pytest.raises(ConfigError, match="at least 4"):
        fits.fit_tip_stretch_law(lam[:3], kappa[:3], ell)


# --- y = A x^b ----------------------------------------------------------------------------------------------


def test_power_law_recovers_exponent_and_its_range(rng):
    """y = A x^b (1 + x/x_hi)(1 + x_lo/x): within rtol for x_lo/rtol < x < rtol x_hi, i.e. known decades."""
    A, b, x_lo, x_hi, rtol = 0.8, 2 / 3, 1e-7, 10.0, 0.01
    x = np.geomspace(1e-8, 1e2, 801)
    y = A * x**b * (1 + x / x_hi) * (1 + x_lo / x) * np.exp(rng.normal(0.0, 1e-4, x.size))
    fit = fits.fit_power_law(x, y, rtol=rtol)
    assert fit.exponent == pytest.approx(b, abs=2e-3)
    assert fit.prefactor == pytest.approx(A, rel=1e-2)
    # the true law holds within rtol over 4 decades (as in the paper's Fig. 4(b)); the fitted law may
    # shift by up to rtol, so the range where it holds lies between the true rtol and 2 rtol ranges
    narrow = np.log10((rtol * x_hi) / (x_lo / rtol))
    wide = np.log10((2 * rtol * x_hi) / (x_lo / (2 * rtol)))
    step = np.log10(x[1] / x[0])
    assert narrow - 2 * step <= fit.decades <= wide + 2 * step
    assert x_lo / (2 * rtol) * 0.98 <= fit.x_min <= x_lo / rtol * 1.02
    assert rtol * x_hi * 0.98 <= fit.x_max <= 2 * rtol * x_hi * 1.02
    ranged = fits.fit_power_law(x, y, rtol=rtol, x_range=(1e-4, 1e-2))
    assert ranged.fit_x_min >= 1e-4 and ranged.fit_x_max <= 1e-2
    assert ranged.exponent == pytest.approx(b, abs=5 * ranged.exponent_err + 1e-4)
    json.dumps(fit.to_dict())


def test_power_law_uncertainties_are_honest(rng):
    A, b = 2.0, 1.5
    x = np.geomspace(0.1, 100.0, 30)
    results = [fits.fit_power_law(x, A * x**b * np.exp(rng.normal(0, 0.05, x.size)), rtol=0.5)
               for _ in range(N_REP)]
    assert all(r.n_points == x.size for r in results[:5])
    for name, truth in (("exponent", b), ("prefactor", A)):
        rate = _coverage([getattr(r, name) for r in results], [getattr(r, name + "_err") for r in results], truth)
        assert COVERAGE[0] <= rate <= COVERAGE[1], (name, rate)


def test_power_law_is_robust_to_bad_points(rng):
    x = np.geomspace(1e-3, 1e1, 60)
    y = 0.5 * x**0.75 * np.exp(rng.normal(0, 1e-3, x.size))
    y[[7, 30, 51]] *= [3.0, 0.2, 10.0]
    fit = fits.fit_power_law(x, y, rtol=0.01)
    np.testing.assert_array_equal(np.flatnonzero(~fit.inliers), [7, 30, 51])
    assert fit.exponent == pytest.approx(0.75, abs=5 * fit.exponent_err)
    assert fit.decades == pytest.approx(4.0, abs=1e-9)     # the outliers do not break the run


def test_power_law_bad_input():
    with pytest.raises(ConfigError, match="rtol"):
        fits.fit_power_law([1, 2, 3, 4], [1, 2, 3, 4], rtol=0)
    with pytest.raises(ConfigError, match="x_range"):
        fits.fit_power_law([1, 2, 3, 4], [1, 2, 3, 4], x_range=(3, 1))
