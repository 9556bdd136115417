"""Cusp exponents near C (paper eqs. (bi)-(integral)): zeros of the boundary-condition determinant.

The zeros must come out of the numerically built determinant (quadratures of I_1, I_2, the traction
of each solution at theta = pi); the closed form derived in docs/theory-cusp-exponents.md is used here
only as an independent check.
"""

import numpy as np
import pytest
import sympy as sp

from crease.errors import ConfigError
from crease.theory import exponents as ex

STRETCHES = [0.6, 0.8, 1.0, 1.5, 2.0]


pytestmark = pytest.mark.usefixtures("raise_on_fp_errors")


@pytest.fixture
def rng():
    return np.random.default_rng(20170914)


# --- the zeros --------------------------------------------------------------------------------------


@pytest.mark.parametrize("lam", STRETCHES)
def test_zeros_are_the_half_integers(lam):
    """Paper: D = 0 only for sin(2 pi alpha) = 0, i.e. alpha = i/2, whatever the stretch."""
    zeros = ex.cusp_exponents(lam, alpha_max=4.0)
    expected = np.arange(1, 9) / 2.0
    assert zeros.shape == expected.shape, zeros
    np.testing.assert_allclose(zeros, expected, rtol=0, atol=1e-8)


@pytest.mark.parametrize("lam", STRETCHES)
def test_zeros_are_simple_sign_changes(lam):
    """After normalisation every zero is simple: D changes sign across it (alpha = 1 included)."""
    for a in ex.cusp_exponents(lam):
        left, right = ex.determinant(a - 1e-3, lam), ex.determinant(a + 1e-3, lam)
        assert left * right < 0.0, a


def test_zeros_in_the_map_convention_are_the_same():
    """The exponents do not depend on which way the stretch is counted."""
    np.testing.assert_allclose(ex.cusp_exponents(0.7, convention="map"),
                               ex.cusp_exponents(1 / 0.7), atol=1e-10)


@pytest.mark.parametrize("lam", STRETCHES)
def test_dominant_regular_is_five_halves(lam):
    assert ex.dominant_regular_exponent(lam) == pytest.approx(2.5, abs=1e-8)


def test_alpha_max_bounds_the_search():
    zeros = ex.cusp_exponents(1.2, alpha_max=2.2)
    np.testing.assert_allclose(zeros, [0.5, 1.0, 1.5, 2.0], atol=1e-8)
    with pytest.raises(ConfigError, match="alpha_max"):
        ex.cusp_exponents(1.2, alpha_max=0.0)
    with pytest.raises(ConfigError, match="stretch"):
        ex.cusp_exponents(-1.0)


# --- the identity and the closed form -----------------------------------------------------------------


def test_i1_identity_holds_for_random_alpha_and_stretch(rng):
    """2 alpha (alpha - 1) I_1(pi) = -lambda^(2 - alpha) sin(2 pi alpha)/(lambda^2 + 1), paper convention."""
    for alpha, lam in zip(rng.uniform(0.05, 6.0, 40), rng.uniform(0.4, 2.5, 40)):
        assert abs(ex.i1_identity_residual(alpha, lam)) < 1e-10, (alpha, lam)


def test_i1_identity_fails_in_the_other_convention(rng):
    """The identity belongs to the paper's g and Theta: with the stretch read as x = lambda X it fails."""
    alpha, lam = 1.3, 1.4
    i1_map, _ = ex.integrals(alpha, lam, convention="map")  # i.e. g with 1/lambda
    lhs = 2 * alpha * (alpha - 1) * i1_map
    rhs = -lam ** (2 - alpha) * np.sin(2 * np.pi * alpha) / (lam**2 + 1)
    assert abs(lhs - rhs) > 1e-3


def test_determinant_matches_the_closed_form(rng):
    """Numerical D against the algebra of the docs: sin(2 pi a) lam^(a-2) (lam^6-3lam^4-lam^2-1)/(2(1+lam^2))."""
    for alpha, lam in zip(rng.uniform(0.05, 4.0, 30), rng.uniform(0.5, 2.5, 30)):
        d_num = ex.determinant(alpha, lam)
        d_alg = ex.closed_form_determinant(alpha, lam)
        assert d_num == pytest.approx(float(d_alg), rel=1e-9, abs=1e-12), (alpha, lam)


def test_normalisation_removes_exactly_alpha_alpha_minus_one(rng):
    """raw det = alpha (alpha - 1) D: the f_1 column is a stress-free mode at alpha = 0 and 1."""
    for alpha, lam in zip(rng.uniform(0.05, 4.0, 10), rng.uniform(0.5, 2.5, 10)):
        raw = ex.raw_determinant(alpha, lam)
        assert raw == pytest.approx(alpha * (alpha - 1) * ex.determinant(alpha, lam), rel=1e-9, abs=1e-13)
        m_raw = ex.boundary_matrix(alpha, lam, normalised=False)
        m_norm = ex.boundary_matrix(alpha, lam)
        np.testing.assert_allclose(m_raw[:, 0], m_norm[:, 0], rtol=1e-14)
        np.testing.assert_allclose(m_raw[:, 1], alpha * (alpha - 1) * m_norm[:, 1], rtol=1e-9,
                                   atol=1e-13 * np.abs(m_raw).max())


def test_raw_determinant_has_a_double_zero_at_one():
    """Why the normalisation is needed: the raw determinant touches zero at alpha = 1 without a sign change."""
    lam = 1.3
    assert ex.raw_determinant(1 - 1e-3, lam) * ex.raw_determinant(1 + 1e-3, lam) > 0
    assert ex.determinant(1 - 1e-3, lam) * ex.determinant(1 + 1e-3, lam) < 0


def test_biot_stretch_makes_the_determinant_vanish_for_every_alpha(rng):
    """At the Biot stretch the pre-stretched flat face itself is unstable: D = 0 for every alpha."""
    lam_b = ex.biot_stretch()
    # Biot (1963): plane-strain neo-Hookean surface instability at compressive stretch about 0.544
    assert 1.0 / lam_b == pytest.approx(0.544, abs=5e-4)
    assert ex.biot_stretch("map") == pytest.approx(1.0 / lam_b, rel=1e-15)
    t = lam_b**2
    assert t**3 - 3 * t**2 - t - 1 == pytest.approx(0.0, abs=1e-12)
    for alpha in rng.uniform(0.1, 4.0, 10):
        typical = max(abs(ex.determinant(alpha, s)) for s in (1.0, 1.5))
        assert abs(ex.determinant(alpha, lam_b)) < 1e-11 * max(typical, 1.0)
    with pytest.raises(ConfigError, match="Biot"):
        ex.cusp_exponents(lam_b)


def test_true_normal_matters_for_biot_not_for_the_exponents():
    """Dropping the rotation of the normal keeps the zeros i/2 but loses the Biot degeneracy."""
    lam_b = ex.biot_stretch()
    for alpha in (0.3, 1.7, 2.8):
        wrong = ex.raw_determinant(alpha, lam_b, true_normal=False) / (alpha * (alpha - 1))
        assert abs(wrong) > 0.1 * abs(np.sin(2 * np.pi * alpha))
        assert wrong == pytest.approx(float(ex.closed_form_determinant(alpha, lam_b, true_normal=False)),
                                      rel=1e-9)


# --- the pieces: branch, homogeneous and particular solutions ---------------------------------------------


def test_reference_angle_is_the_continuous_branch():
    lam = 1.7
    theta = np.linspace(0.0, np.pi, 2001)
    big = ex.reference_angle(theta, lam)
    assert big[0] == 0.0 and big[-1] == pytest.approx(np.pi, abs=1e-15)
    assert np.all(np.diff(big) > 0.0)
    inner = theta[1:-1][np.abs(np.cos(theta[1:-1])) > 1e-3]
    np.testing.assert_allclose(lam**2 * np.tan(ex.reference_angle(inner, lam)), np.tan(inner),
                               rtol=1e-9, atol=1e-12)
    # and it is the angle of the reference point X = lambda x, Y = y / lambda
    x, y = np.cos(theta), np.sin(theta)
    np.testing.assert_allclose(big, np.arctan2(y / lam, lam * x), atol=1e-15)
    np.testing.assert_allclose(ex.radius_ratio(theta, lam), np.hypot(lam * x, y / lam), rtol=1e-15)


@pytest.mark.parametrize("lam", [0.6, 1.3, 2.0])
def test_homogeneous_and_particular_solutions_solve_their_equations(rng, lam):
    """Lapbar(r^a f_{1,2}) = 0 and Lapbar(r^a f_p) = r^(a-2) sin((a-2) theta), Lapbar = lam^-2 d_xx + lam^2 d_yy."""
    for alpha, theta in zip(rng.uniform(0.1, 4.0, 6), rng.uniform(0.05, np.pi - 0.05, 6)):
        f1, f2 = ex.homogeneous_solutions(alpha, lam, theta)
        fp = ex.particular_solution(alpha, lam, theta)
        for f, rhs in ((f1, 0.0), (f2, 0.0), (fp, np.sin((alpha - 2) * theta))):
            pxx, pyy, _ = ex.polar_hessian(alpha, f, theta)
            scale = abs(pxx) / lam**2 + abs(pyy) * lam**2 + 1.0
            assert pxx / lam**2 + lam**2 * pyy - rhs == pytest.approx(0.0, abs=1e-12 * scale)


def test_homogeneous_solution_values_against_finite_differences(rng):
    lam, alpha, h = 1.4, 2.3, 1e-4
    for theta in rng.uniform(0.1, 3.0, 4):
        f = lambda t: ex.homogeneous_solutions(alpha, lam, t)[0].f  # noqa: E731
        f1 = ex.homogeneous_solutions(alpha, lam, theta)[0]
        assert f1.df == pytest.approx((f(theta + h) - f(theta - h)) / (2 * h), rel=1e-7)
        assert f1.d2f == pytest.approx((f(theta + h) - 2 * f(theta) + f(theta - h)) / h**2,
                                       rel=1e-5, abs=1e-6)


def test_integrals_against_adaptive_quadrature(rng):
    from scipy.integrate import quad

    for alpha, lam in zip(rng.uniform(0.2, 4.0, 5), rng.uniform(0.5, 2.0, 5)):
        def integrand(t, trig):
            big = np.arctan2(np.sin(t), lam**2 * np.cos(t))
            g = np.sqrt(lam**2 * np.cos(t) ** 2 + np.sin(t) ** 2 / lam**2)
            return trig(alpha * big) * np.sin((alpha - 2) * t) / (alpha * g**alpha)

        i1, i2 = ex.integrals(alpha, lam)
        assert i1 == pytest.approx(quad(integrand, 0, np.pi, args=(np.sin,), limit=200)[0], abs=1e-10)
        assert i2 == pytest.approx(quad(integrand, 0, np.pi, args=(np.cos,), limit=200)[0], abs=1e-10)


# --- the linearisation itself, symbolically -------------------------------------------------------------


def _linearised_setup():
    x, y, eps, lam, mu = sp.symbols("x y epsilon lambda mu", positive=True)
    c = sp.symbols("c0:10")
    # a generic cubic stream function (enough to test second-derivative identities pointwise)
    psi = (c[0] * x**2 + c[1] * x * y + c[2] * y**2 + c[3] * x**3 + c[4] * x**2 * y
           + c[5] * x * y**2 + c[6] * y**3)
    u, v = sp.diff(psi, y), -sp.diff(psi, x)
    lam1, lam2 = 1 / lam, lam                      # paper convention: stretch 1/lam along x
    F0 = sp.diag(lam1, lam2)
    H = sp.Matrix([[sp.diff(u, x), sp.diff(u, y)], [sp.diff(v, x), sp.diff(v, y)]])
    F = (sp.eye(2) + eps * H) * F0
    p1 = sp.Function("p1")(x, y)
    p = mu * lam2**2 + eps * p1                    # base pressure makes the face y = 0 traction free
    sigma = mu * F * F.T - p * sp.eye(2)
    return x, y, eps, lam, mu, psi, u, v, H, sigma, p1


def test_linearised_face_traction_with_the_true_normal():
    """d/d eps of sigma n on the deformed face y = 0 equals the rows of face_traction."""
    x, y, eps, lam, mu, psi, u, v, H, sigma, p1 = _linearised_setup()
    tangent = sp.Matrix([1 + eps * sp.diff(u, x), eps * sp.diff(v, x)])
    normal = sp.Matrix([-tangent[1], tangent[0]])
    traction = sigma * normal
    lin = [sp.diff(traction[i], eps).subs(eps, 0) for i in range(2)]
    shear_expected = mu * lam**2 * (sp.diff(psi, y, 2) - sp.diff(psi, x, 2))
    normal_expected = -2 * mu * lam**2 * sp.diff(psi, x, y) - p1
    assert sp.simplify(lin[0] - shear_expected) == 0
    assert sp.simplify(lin[1] - normal_expected) == 0
    # and the code's rows are these expressions at theta = pi for psi = r^alpha f
    rng = np.random.default_rng(1)
    alpha, lam_v = 2.7, 1.3
    f = ex.AngularFunction(*rng.normal(size=3))
    pxx, pyy, pxy = ex.polar_hessian(alpha, f, np.pi)
    shear, normal_row = ex.face_traction(alpha, lam_v, f, 0.8)
    assert shear == pytest.approx(lam_v**2 * (pyy - pxx), rel=1e-14)
    assert normal_row == pytest.approx(-2 * lam_v**2 * pxy - 0.8 * np.cos((alpha - 2) * np.pi), rel=1e-14)


def test_linearised_equilibrium_is_lapbar_u_equals_grad_p():
    """O(eps) of div sigma = 0 (current coordinates) is mu Lapbar u = grad p1 with Lapbar in reference coords."""
    x, y, eps, lam, mu, psi, u, v, H, sigma, p1 = _linearised_setup()
    # d/dx_current = (I + eps H)^-T d/dx0; sigma0 is uniform so only the O(eps) part of sigma contributes
    div = [sum(sp.diff(sigma[i, j], var) for j, var in enumerate((x, y))) for i in range(2)]
    lin = [sp.diff(div[i], eps).subs(eps, 0) for i in range(2)]
    lapbar = lambda w: sp.diff(w, x, 2) / lam**2 + lam**2 * sp.diff(w, y, 2)  # noqa: E731
    assert sp.simplify(lin[0] - (mu * lapbar(u) - sp.diff(p1, x))) == 0
    assert sp.simplify(lin[1] - (mu * lapbar(v) - sp.diff(p1, y))) == 0


# --- the modes ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("lam", [0.8, 1.5])
def test_half_integer_modes_open_the_cusp_and_integer_modes_do_not(lam):
    for a in ex.cusp_exponents(lam):
        mode = ex.cusp_mode(a, lam)
        residual = ex.boundary_matrix(a, lam, normalised=False) @ [mode.amplitude_a, mode.amplitude_b]
        assert np.max(np.abs(residual)) < 1e-10
        is_half = abs(2 * a - round(2 * a)) < 1e-8 and round(2 * a) % 2 == 1
        assert mode.opens == is_half, a


@pytest.mark.parametrize("lam", STRETCHES[:-1])
def test_signorini_selects_five_halves_first(lam):
    """Beyond the paper: gap opening with compressive contact traction (below the Biot stretch)."""
    admissible = ex.signorini_exponents(lam, alpha_max=4.0)
    np.testing.assert_allclose(admissible, [2.5], atol=1e-8)
