r"""Cusp exponents: the linearised analysis near the cusp tip C (Karpitschka et al. 2017, eqs. (bi)-(integral)).

Near C the crease is slender, so the deformation is a small perturbation of a uniformly stretched
state. With C at the origin and the reference state rotated so that the fold lies along the x axis,
the domain of the half-model is the upper half-plane ``0 <= theta <= pi``: the self-contact (the
symmetry line, where ``v = 0`` and the shear vanishes because the stream function is odd) is the ray
``theta = 0``, the free face of the cusp is the ray ``theta = pi``.

Convention (fixed here, used everywhere in this module)
------------------------------------------------------
``stretch`` is the paper's :math:`\lambda` *as it appears in* :math:`g` and in the angle map,

.. math::
    g(\theta) = R/r = \left(\lambda^2\cos^2\theta + \lambda^{-2}\sin^2\theta\right)^{1/2},
    \qquad \lambda^2 \tan\Theta = \tan\theta ,

which belong to the base map :math:`X = \lambda x,\ Y = y/\lambda`, i.e. ``x = X/lambda``: the
material is stretched by :math:`1/\lambda` *along* the cusp line and by :math:`\lambda` across it.
(The paper's eq. (compression_map_lin) writes ``x = lambda X``; with that reading its ``g`` and its
angle map would need ``1/lambda``. The identity for :math:`I_1(\pi)` holds in the convention above.)
Pass ``convention="map"`` to give instead the stretch along the cusp line, ``x = lambda X``; it is
converted with ``lambda_paper = 1 / lambda_map``.

Linearised elasticity (Biot 1963) about the base state ``B0 = diag(lambda_1^2, lambda_2^2)`` with
``lambda_1 = 1/lambda`` (along x) and ``lambda_2 = lambda`` (across), base pressure ``p0 = mu lambda_2^2``
(so that the faces ``y = 0`` are traction free), stream function ``u = psi_y, v = -psi_x``:

* equilibrium: :math:`\mu \bar\triangle \mathbf u = \nabla p_1`, so :math:`p_1/\mu + i\Psi` is analytic,
  :math:`\Psi = \bar\triangle\psi`, and :math:`\triangle\bar\triangle\psi = 0`;
* traction on the face ``y = 0`` with the true (perturbed) normal ``n = (-v_x, 1)``:
  :math:`t_x = \mu\lambda_2^2(\psi_{yy}-\psi_{xx})` (shear), :math:`t_y = -2\mu\lambda_2^2\psi_{xy} - p_1`
  (normal).

With :math:`\psi = r^\alpha f(\theta)`, :math:`\Psi = A r^{\alpha-2}\sin(\alpha-2)\theta`,
:math:`p_1 = A\mu r^{\alpha-2}\cos(\alpha-2)\theta` and :math:`f = A f_p + B f_1`, the two conditions at
``theta = pi`` form a 2x2 linear system for ``(A, B)``. The derivation is written out in
``docs/theory-cusp-exponents.md``.

Normalisation of the determinant: the column of :math:`f_1 = \sin(\alpha\Theta)g^\alpha` carries the
factor :math:`\alpha(\alpha-1)` (at ``alpha = 0`` the mode is zero, at ``alpha = 1`` it is
:math:`\psi \propto Y`, a rigid translation with no stress); that column is divided by it, in factored
form, so that ``alpha = 1`` is a simple zero. ``alpha = 2`` is the trivial mode (a uniform change of the
pre-stretch with a uniform pressure change). At the Biot stretch the determinant vanishes for every
``alpha`` (the flat, stretched state is itself unstable there).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from scipy.optimize import brentq

from crease.errors import ConfigError
from crease.theory.layer import half_space_stretch

Convention = Literal["paper", "map"]

#: Exponents that solve the boundary conditions for every stretch but describe no cusp:
#: ``alpha = 2`` is a uniform change of the pre-stretch (psi quadratic, uniform strain and pressure).
TRIVIAL_EXPONENTS: tuple[float, ...] = (2.0,)


def paper_stretch(stretch: float, convention: Convention = "paper") -> float:
    r"""Convert a stretch to the paper's :math:`\lambda` (the one in :math:`g`).

    Parameters
    ----------
    stretch
        ``"paper"``: :math:`\lambda` of :math:`g^2 = \lambda^2\cos^2\theta + \lambda^{-2}\sin^2\theta`
        (stretch across the cusp line). ``"map"``: the stretch along the cusp line, ``x = lambda X``.
    convention
        ``"paper"`` or ``"map"``.

    Returns
    -------
    float
        :math:`\lambda_\mathrm{paper}` (``= 1/stretch`` for ``"map"``). Dimensionless.
    """
    lam = float(stretch)
    if not np.isfinite(lam) or lam <= 0.0:
        raise ConfigError(f"stretch must be a finite number > 0, got {stretch!r}")
    if convention == "paper":
        return lam
    if convention == "map":
        return 1.0 / lam
    raise ConfigError(f"convention must be 'paper' or 'map', got {convention!r}")


def biot_stretch(convention: Convention = "paper") -> float:
    r"""The Biot (1963) surface-instability stretch of the cusp faces, in the chosen convention.

    A free surface of an incompressible neo-Hookean solid in plane strain, compressed along the
    surface by :math:`\lambda_1` with :math:`\lambda_2 = 1/\lambda_1` across, is unstable when
    :math:`\zeta = \lambda_1/\lambda_2 = \lambda_1^2` solves :math:`\zeta^3 + \zeta^2 + 3\zeta - 1 = 0`
    (:math:`\lambda_1 \approx 0.5437`; derived in :mod:`crease.theory.layer`). In the paper convention
    :math:`\lambda = 1/\lambda_1`, i.e. :math:`t = \lambda^2` solves :math:`t^3 - 3t^2 - t - 1 = 0`
    (:math:`\lambda \approx 1.839`).

    Returns
    -------
    float
        The critical stretch (``"paper"``: about 1.839; ``"map"``: about 0.5437).
    """
    return float(1.0 / paper_stretch(half_space_stretch("plane"), convention))


def equibiaxial_biot_stretch() -> float:
    r"""The Biot stretch of a free surface compressed equally in both of its directions (about 0.6661).

    For an incompressible neo-Hookean solid the surface mode in the plane of :math:`\lambda_1` and the
    normal stretch :math:`\lambda_3` goes unstable at the same ratio :math:`\lambda_1/\lambda_3 = \zeta`
    as in plane strain (:func:`biot_stretch`); with :math:`\lambda_1 = \lambda_2 = \lambda`,
    :math:`\lambda_3 = \lambda^{-2}`, so :math:`\lambda = \zeta^{1/3}` (:mod:`crease.theory.layer`).
    This is the tip of an axisymmetric furrow, whose surface is compressed alike radially and around the
    axis.
    """
    return half_space_stretch("equibiaxial")


def reference_angle(theta, stretch: float, convention: Convention = "paper"):
    r"""Reference polar angle :math:`\Theta(\theta)`, continuous branch.

    :math:`\lambda^2\tan\Theta = \tan\theta` solved as ``atan2(sin theta, lambda^2 cos theta)``, so that
    :math:`\Theta` runs continuously from 0 to :math:`\pi` as :math:`\theta` does (a principal-value
    ``arctan`` jumps by :math:`\pi` at :math:`\theta = \pi/2` and gives wrong zeros).

    Parameters
    ----------
    theta
        Deformed polar angle(s) in radians, in :math:`(-\pi, \pi]`.
    stretch, convention
        See :func:`paper_stretch`.
    """
    lam = paper_stretch(stretch, convention)
    theta = np.asarray(theta, dtype=float)
    return np.arctan2(np.sin(theta), lam * lam * np.cos(theta))


def radius_ratio(theta, stretch: float, convention: Convention = "paper"):
    r""":math:`g(\theta) = R/r = (\lambda^2\cos^2\theta + \lambda^{-2}\sin^2\theta)^{1/2}`."""
    lam = paper_stretch(stretch, convention)
    theta = np.asarray(theta, dtype=float)
    return np.sqrt(lam * lam * np.cos(theta) ** 2 + np.sin(theta) ** 2 / (lam * lam))


_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(24)


def _integrands(t: np.ndarray, alpha: float, lam: float) -> tuple[np.ndarray, np.ndarray]:
    big_theta = np.arctan2(np.sin(t), lam * lam * np.cos(t))
    g = np.sqrt(lam * lam * np.cos(t) ** 2 + np.sin(t) ** 2 / (lam * lam))
    common = np.sin((alpha - 2.0) * t) / (alpha * g**alpha)
    return np.sin(alpha * big_theta) * common, np.cos(alpha * big_theta) * common


def _composite_gauss(alpha: float, lam: float, theta: float, panels: int) -> np.ndarray:
    edges = np.linspace(0.0, theta, panels + 1)
    half = 0.5 * np.diff(edges)
    mid = 0.5 * (edges[1:] + edges[:-1])
    t = (mid[:, None] + half[:, None] * _GL_NODES[None, :]).ravel()
    w = (half[:, None] * _GL_WEIGHTS[None, :]).ravel()
    h1, h2 = _integrands(t, alpha, lam)
    return np.array([w @ h1, w @ h2, w @ np.abs(h1) + w @ np.abs(h2)])


def integrals(alpha: float, stretch: float, theta: float = np.pi,
              convention: Convention = "paper") -> tuple[float, float]:
    r"""The integrals of the particular solution, paper eq. (integral).

    .. math::
        I_{1,2}(\theta) = \int_0^\theta
        \frac{\{\sin,\cos\}(\alpha\Theta)\,\sin(\alpha-2)\theta'}{\alpha\, g^\alpha}\,d\theta'

    with :math:`\Theta` the continuous branch. Composite 24-point Gauss-Legendre quadrature; the number
    of panels is doubled until two successive results agree to 1e-15 of the integral of the absolute
    integrand (the integrands are analytic on the real axis, with complex singularities where
    :math:`g = 0`, at :math:`\tan\theta = \pm i\lambda^2`, so the convergence is exponential).

    Returns
    -------
    (I1, I2)
        Dimensionless.

    Raises
    ------
    ConfigError
        If ``alpha == 0`` or the quadrature does not converge (extreme stretch).
    """
    lam = paper_stretch(stretch, convention)
    alpha = float(alpha)
    theta = float(theta)
    if alpha == 0.0:
        raise ConfigError("alpha must be non-zero (the integrals carry 1/alpha)")
    if theta == 0.0:
        return 0.0, 0.0
    panels = 4
    previous = _composite_gauss(alpha, lam, theta, panels)
    while panels < 1 << 14:
        panels *= 2
        current = _composite_gauss(alpha, lam, theta, panels)
        if np.max(np.abs(current[:2] - previous[:2])) <= 1e-15 * max(current[2], 1e-300):
            return float(current[0]), float(current[1])
        previous = current
    raise ConfigError(f"quadrature of I_1, I_2 did not converge for alpha={alpha}, stretch={lam}")


def i1_identity_residual(alpha: float, stretch: float) -> float:
    r"""Residual of the paper's identity (paper convention only).

    .. math::
        2\alpha(\alpha-1) I_1(\pi) + \lambda^{2-\alpha}\sin(2\pi\alpha)/(\lambda^2+1)

    which vanishes for every :math:`\alpha, \lambda` when :math:`g` and :math:`\Theta` are those of
    the paper (see the module docstring). Dimensionless.
    """
    lam = paper_stretch(stretch, "paper")
    i1, _ = integrals(alpha, lam)
    return 2.0 * alpha * (alpha - 1.0) * i1 + lam ** (2.0 - alpha) * np.sin(2.0 * np.pi * alpha) / (
        lam * lam + 1.0
    )


@dataclass(frozen=True)
class AngularFunction:
    """Values of an angular function ``f`` and its first two theta-derivatives at one angle."""

    f: float
    df: float
    d2f: float


def homogeneous_solutions(alpha: float, stretch: float, theta: float,
                          convention: Convention = "paper") -> tuple[AngularFunction, AngularFunction]:
    r"""The homogeneous solutions of :math:`\bar\triangle\psi = 0`, eq. (hom_sol), at one angle.

    :math:`f_{1,2} = \{\sin,\cos\}(\alpha\Theta)\,g^\alpha`, so that
    :math:`r^\alpha f_{1,2}(\theta) = R^\alpha\{\sin,\cos\}(\alpha\Theta)`. Derivatives by the chain
    rule with :math:`d\Theta/d\theta = g^{-2}` and
    :math:`g' = (\lambda^{-2}-\lambda^2)\sin\theta\cos\theta/g`.
    """
    lam = paper_stretch(stretch, convention)
    t = float(theta)
    s2, c2 = np.sin(t), np.cos(t)
    g = np.sqrt(lam * lam * c2 * c2 + s2 * s2 / (lam * lam))
    k = 1.0 / (lam * lam) - lam * lam
    dg = k * s2 * c2 / g
    d2g = (k * (c2 * c2 - s2 * s2) - dg * dg) / g
    big = np.arctan2(s2, lam * lam * c2)
    dbig = 1.0 / (g * g)
    d2big = -2.0 * dg / g**3
    ga, dga = g**alpha, alpha * g ** (alpha - 1.0) * dg
    d2ga = alpha * (alpha - 1.0) * g ** (alpha - 2.0) * dg * dg + alpha * g ** (alpha - 1.0) * d2g
    out = []
    for trig, dtrig, d2trig in (
        (np.sin, np.cos, lambda z: -np.sin(z)),
        (np.cos, lambda z: -np.sin(z), lambda z: -np.cos(z)),
    ):
        h = trig(alpha * big)
        dh = alpha * dbig * dtrig(alpha * big)
        d2h = alpha * d2big * dtrig(alpha * big) + (alpha * dbig) ** 2 * d2trig(alpha * big)
        out.append(AngularFunction(h * ga, dh * ga + h * dga, d2h * ga + 2.0 * dh * dga + h * d2ga))
    return out[0], out[1]


def particular_solution(alpha: float, stretch: float, theta: float,
                        convention: Convention = "paper") -> AngularFunction:
    r"""The odd particular solution :math:`f_p = f_1 I_2 - f_2 I_1` (for ``A = 1``), at one angle.

    It solves :math:`\bar\triangle(r^\alpha f_p) = r^{\alpha-2}\sin(\alpha-2)\theta` (variation of
    parameters in reference coordinates). Since :math:`f_1 I_2' - f_2 I_1' = 0` and
    :math:`f_1' I_2' - f_2' I_1' = \sin((\alpha-2)\theta)/g^2`,
    :math:`f_p' = f_1' I_2 - f_2' I_1` and :math:`f_p'' = f_1'' I_2 - f_2'' I_1 + \sin((\alpha-2)\theta)/g^2`.
    """
    lam = paper_stretch(stretch, convention)
    f1, f2 = homogeneous_solutions(alpha, lam, theta)
    i1, i2 = integrals(alpha, lam, theta)
    g2 = lam * lam * np.cos(theta) ** 2 + np.sin(theta) ** 2 / (lam * lam)
    return AngularFunction(
        f1.f * i2 - f2.f * i1,
        f1.df * i2 - f2.df * i1,
        f1.d2f * i2 - f2.d2f * i1 + np.sin((alpha - 2.0) * theta) / g2,
    )


def polar_hessian(alpha: float, f: AngularFunction, theta: float) -> tuple[float, float, float]:
    r"""Cartesian second derivatives of :math:`\psi = r^\alpha f(\theta)`, per :math:`r^{\alpha-2}`.

    From :math:`\psi_{rr} = \alpha(\alpha-1)r^{\alpha-2}f`,
    :math:`\psi_r/r + \psi_{\theta\theta}/r^2 = r^{\alpha-2}(\alpha f + f'')`,
    :math:`\psi_{r\theta}/r - \psi_\theta/r^2 = r^{\alpha-2}(\alpha-1)f'`, rotated to Cartesian axes.

    Returns
    -------
    (psi_xx, psi_yy, psi_xy)
        Dimensionless coefficients of :math:`r^{\alpha-2}`.
    """
    a_rr = alpha * (alpha - 1.0) * f.f                 # psi_rr
    a_tt = alpha * f.f + f.d2f                         # psi_r/r + psi_tt/r^2
    a_rt = (alpha - 1.0) * f.df                        # psi_rt/r - psi_t/r^2
    s, c = np.sin(theta), np.cos(theta)
    pxx = c * c * a_rr + s * s * a_tt - 2.0 * s * c * a_rt
    pyy = s * s * a_rr + c * c * a_tt + 2.0 * s * c * a_rt
    pxy = s * c * (a_rr - a_tt) + (c * c - s * s) * a_rt
    return pxx, pyy, pxy


def face_traction(alpha: float, stretch: float, f: AngularFunction, pressure_amplitude: float, *,
                  true_normal: bool = True, convention: Convention = "paper") -> tuple[float, float]:
    r"""Linearised traction on the cusp face ``theta = pi`` (``y = 0``), per :math:`\mu r^{\alpha-2}`.

    .. math::
        t_x/\mu = \lambda_2^2\psi_{yy} - \lambda_1^2\psi_{xx}
                  + \underbrace{(\lambda_1^2-\lambda_2^2)\psi_{xx}}_{\sigma^0_{xx} n^1_x}
                = \lambda_2^2(\psi_{yy}-\psi_{xx}),\qquad
        t_y/\mu = -2\lambda_2^2\psi_{xy} - p_1/\mu,

    with :math:`\lambda_1 = 1/\lambda`, :math:`\lambda_2 = \lambda`, :math:`p_1/\mu =
    A r^{\alpha-2}\cos(\alpha-2)\theta`. ``true_normal=False`` drops the term from the rotation of the
    normal (wrong; kept to show that it matters).

    Returns
    -------
    (shear, normal)
        Dimensionless coefficients of :math:`\mu r^{\alpha-2}`.
    """
    lam = paper_stretch(stretch, convention)
    l1sq, l2sq = 1.0 / (lam * lam), lam * lam
    pxx, pyy, pxy = polar_hessian(alpha, f, np.pi)
    shear = l2sq * pyy - l1sq * pxx
    if true_normal:
        shear += (l1sq - l2sq) * pxx
    normal = -2.0 * l2sq * pxy - pressure_amplitude * np.cos((alpha - 2.0) * np.pi)
    return float(shear), float(normal)


def _f1_column_normalised(alpha: float, lam: float) -> np.ndarray:
    r"""Traction of the f_1 mode at theta = pi divided by alpha (alpha - 1), in factored form.

    At theta = pi: f_1 = s lam^a, f_1' = a c lam^(a-2), f_1'' = a s lam^(a-4) (1 - a - lam^4), with
    s = sin(pi a), c = cos(pi a); hence
    shear = lam^2 (f'' + a (2 - a) f) = -a (a - 1) s lam^(a-2) (1 + lam^4),
    normal = -2 lam^2 (a - 1) f' = -2 a (a - 1) c lam^a.
    (Checked against the chain-rule values of :func:`homogeneous_solutions` in the tests.)
    """
    s, c = np.sin(np.pi * alpha), np.cos(np.pi * alpha)
    return np.array([-s * lam ** (alpha - 2.0) * (1.0 + lam**4), -2.0 * c * lam**alpha])


def boundary_matrix(alpha: float, stretch: float, *, normalised: bool = True, true_normal: bool = True,
                    convention: Convention = "paper") -> np.ndarray:
    r"""The 2x2 matrix of the conditions at ``theta = pi`` acting on ``(A, B)``.

    Rows: zero shear, zero normal traction (true normal). Columns: the particular solution with its
    pressure (amplitude ``A``), and the homogeneous solution :math:`f_1` (amplitude ``B``). With
    ``normalised=True`` the :math:`f_1` column is divided by :math:`\alpha(\alpha-1)` (exactly, in
    factored form; requires ``true_normal``).
    """
    lam = paper_stretch(stretch, convention)
    alpha = float(alpha)
    fp = particular_solution(alpha, lam, np.pi)
    col_p = face_traction(alpha, lam, fp, 1.0, true_normal=true_normal)
    if normalised:
        if not true_normal:
            raise ConfigError("normalised=True is only available with true_normal=True")
        col_1 = _f1_column_normalised(alpha, lam)
    else:
        f1, _ = homogeneous_solutions(alpha, lam, np.pi)
        col_1 = np.array(face_traction(alpha, lam, f1, 0.0, true_normal=true_normal))
    return np.column_stack([np.array(col_p), col_1])


def closed_form_determinant(alpha, stretch: float, *, true_normal: bool = True):
    r"""The algebraic value of :func:`determinant` (for checks; the solver of zeros never uses it).

    With the identity :math:`2\alpha(\alpha-1)I_1(\pi) = -\lambda^{2-\alpha}\sin(2\pi\alpha)/(\lambda^2+1)`,

    .. math::
        D = \sin(2\pi\alpha)\,\lambda^{\alpha-2}\,\frac{\lambda^6-3\lambda^4-\lambda^2-1}{2(1+\lambda^2)}
        \quad(\text{true normal}),\qquad
        D = -\sin(2\pi\alpha)\,\lambda^{\alpha-2}\,\frac{1+\lambda^4}{1+\lambda^2}
        \quad(\text{normal of the flat face}).

    The first factor vanishes at the Biot stretch; the second never does. Paper convention.
    """
    lam = paper_stretch(stretch, "paper")
    alpha = np.asarray(alpha, dtype=float)
    if true_normal:
        factor = (lam**6 - 3.0 * lam**4 - lam**2 - 1.0) / (2.0 * (1.0 + lam**2))
    else:
        factor = -(1.0 + lam**4) / (1.0 + lam**2)
    return np.sin(2.0 * np.pi * alpha) * lam ** (alpha - 2.0) * factor


def determinant(alpha: float, stretch: float, *, convention: Convention = "paper") -> float:
    r"""Normalised determinant :math:`D(\alpha,\lambda)` of the cusp boundary conditions.

    :math:`D = \det M/(\alpha(\alpha-1))`, with :math:`M` from :func:`boundary_matrix` (rows: shear and
    normal traction per :math:`\mu r^{\alpha-2}` at ``theta = pi``; columns: ``A`` and ``B``), built
    numerically from the quadratures :math:`I_{1,2}(\pi)`. Its zeros in ``alpha`` are the cusp
    exponents. Algebra (see the docs) gives
    :math:`D = \sin(2\pi\alpha)\lambda^{\alpha-2}(\lambda^6-3\lambda^4-\lambda^2-1)/(2(1+\lambda^2))`;
    that closed form is *not* used here, only in the tests. Dimensionless.
    """
    return float(np.linalg.det(boundary_matrix(alpha, stretch, convention=convention)))


def raw_determinant(alpha: float, stretch: float, *, true_normal: bool = True,
                    convention: Convention = "paper") -> float:
    r"""Determinant without the normalisation (carries the factor :math:`\alpha(\alpha-1)`)."""
    m = boundary_matrix(alpha, stretch, normalised=False, true_normal=true_normal,
                        convention=convention)
    return float(np.linalg.det(m))


def _check_not_biot(lam: float) -> None:
    lam_b = biot_stretch("paper")
    if abs(lam / lam_b - 1.0) < 1e-9:
        raise ConfigError(
            f"stretch {lam!r} (paper convention) is the Biot stretch {lam_b:.10g}: the determinant "
            "vanishes for every alpha there"
        )


def _zeros(fun, alpha_max: float, step: float) -> np.ndarray:
    """Zeros of fun in (0, alpha_max] by a sign-change scan and brentq."""
    n = int(np.ceil((alpha_max + step) / step)) + 1
    # offset grid (irrational shift) so that no grid point sits on a zero; extends past alpha_max
    grid = np.linspace(step * (np.sqrt(2.0) - 1.0), alpha_max + step, n)
    values = np.array([fun(a) for a in grid])
    roots = []
    for a0, a1, v0, v1 in zip(grid[:-1], grid[1:], values[:-1], values[1:]):
        if v0 == 0.0:
            roots.append(a0)
        elif v0 * v1 < 0.0:
            roots.append(brentq(fun, a0, a1, xtol=1e-13, maxiter=200))
    roots = np.array(roots)
    return np.sort(roots[(roots > 0.0) & (roots <= alpha_max * (1.0 + 1e-12))])


def cusp_exponents(stretch: float, alpha_max: float = 4.0, *, step: float = 0.05,
                   convention: Convention = "paper") -> np.ndarray:
    r"""Zeros of :math:`D(\alpha, \lambda)` in :math:`(0, \alpha_\mathrm{max}]`, sorted.

    A sign-change scan on a grid of spacing ``step`` (smaller than the spacing of the zeros, 1/2)
    followed by Brent's method to ``xtol = 1e-13``. All zeros of the normalised determinant are simple,
    so none is missed. The list includes the trivial mode ``alpha = 2`` (see ``TRIVIAL_EXPONENTS``).

    Raises
    ------
    ConfigError
        If ``alpha_max <= 0`` or the stretch is the Biot stretch (D vanishes identically).
    """
    lam = paper_stretch(stretch, convention)
    if not np.isfinite(alpha_max) or alpha_max <= 0.0:
        raise ConfigError(f"alpha_max must be a finite number > 0, got {alpha_max!r}")
    if not 0.0 < step < 0.25:
        raise ConfigError(f"step must be in (0, 0.25), got {step!r}")
    _check_not_biot(lam)
    return _zeros(lambda a: determinant(a, lam), float(alpha_max), float(step))


def dominant_regular_exponent(stretch: float, *, convention: Convention = "paper") -> float:
    r"""The exponent selected by pressure regularity (the paper's argument): 5/2.

    The pressure perturbation is :math:`p_1 = A\mu r^{\alpha-2}\cos(\alpha-2)\theta`, bounded at the
    tip only for :math:`\alpha \ge 2`. Among the zeros of :math:`D` with :math:`\alpha \ge 2` the
    trivial ``alpha = 2`` (uniform change of the pre-stretch) and every mode that does not open the
    cusp faces (the integer exponents: their displacement is smooth across the cut, see
    :func:`cusp_mode`) are skipped; the dominant exponent (leading as :math:`r \to 0`) is the smallest
    one left.
    """
    lam = paper_stretch(stretch, convention)
    zeros = cusp_exponents(lam, alpha_max=6.0)
    trivial = np.array(TRIVIAL_EXPONENTS)
    for a in zeros:
        if a < 2.0 - 1e-9 or np.min(np.abs(a - trivial)) < 1e-6:
            continue
        if cusp_mode(a, lam).opens:
            return float(a)
    raise ConfigError(f"no regular cusp exponent found for stretch {stretch!r}")  # pragma: no cover


@dataclass(frozen=True)
class CuspMode:
    r"""The null vector of the boundary conditions at a cusp exponent and what it predicts.

    Attributes
    ----------
    alpha, stretch
        Exponent and paper-convention stretch.
    amplitude_a, amplitude_b
        ``(A, B)`` of :math:`f = A f_p + B f_1` (``B`` in raw units), a unit vector with the sign
        chosen so that the face opens (``opening >= 0``) where it opens at all.
    opening
        Upward displacement of the face ``theta = pi`` per :math:`r^{\alpha-1}`:
        :math:`v(\pi) = \alpha f(\pi)`; the gap between the faces is twice this.
    contact_traction
        Normal stress :math:`\sigma_{yy}/\mu` on the contact line ``theta = 0`` per :math:`r^{\alpha-2}`
        (negative: compressive).
    opens
        The mode separates the faces (``opening`` non-zero). False for the integer exponents.
    pressure_regular
        :math:`\alpha \ge 2`, the pressure :math:`\propto r^{\alpha-2}` is bounded at the tip.
    signorini
        The gap opens and the contact traction is compressive for the same sign of the mode.
    """

    alpha: float
    stretch: float
    amplitude_a: float
    amplitude_b: float
    opening: float
    contact_traction: float
    opens: bool
    pressure_regular: bool
    signorini: bool

    def to_dict(self) -> dict:
        """JSON-serialisable dictionary."""
        return {k: (bool(v) if isinstance(v, (bool, np.bool_)) else float(v))
                for k, v in self.__dict__.items()}


def cusp_mode(alpha: float, stretch: float, *, convention: Convention = "paper") -> CuspMode:
    r"""The mode at a zero ``alpha`` of :math:`D`: null vector, opening of the cusp and contact traction.

    Opening at ``theta = pi``: :math:`v = -\psi_x = \psi_r = \alpha r^{\alpha-1} f(\pi)`. Traction at
    ``theta = 0``: :math:`\sigma_{yy}/\mu = -2\lambda^2\psi_{xy} - p_1/\mu` with
    :math:`\psi_{xy}(\theta=0) = (\alpha-1) r^{\alpha-2} f'(0)` and :math:`f'(0) = B f_1'(0)`
    (:math:`f_p'(0) = 0`). Values below 1e-8 of the size of their terms count as zero.

    At ``alpha = 1`` the null vector of the raw matrix is the rigid translation ``B`` (no opening); the
    zero of the normalised :math:`D` there belongs to the limit of :math:`A f_p + B f_1/(\alpha(\alpha-1))`,
    a mode with a logarithm outside the power-law ansatz (and a pressure :math:`\propto 1/r`).
    """
    lam = paper_stretch(stretch, convention)
    alpha = float(alpha)
    m = boundary_matrix(alpha, lam, normalised=False)
    _, _, vt = np.linalg.svd(m)
    a_amp, b_amp = vt[-1]
    fp = particular_solution(alpha, lam, np.pi)
    f1_pi, _ = homogeneous_solutions(alpha, lam, np.pi)
    f1_0, _ = homogeneous_solutions(alpha, lam, 0.0)
    i1, i2 = integrals(alpha, lam)
    opening = alpha * (a_amp * fp.f + b_amp * f1_pi.f)
    traction = -2.0 * lam * lam * (alpha - 1.0) * b_amp * f1_0.df - a_amp
    # natural scales: the sizes of the terms without their (possibly vanishing) trigonometric factors
    open_scale = alpha * lam**alpha * (abs(a_amp) * (abs(i1) + abs(i2)) + abs(b_amp))
    traction_scale = abs(2.0 * lam * lam * (alpha - 1.0) * b_amp * f1_0.df) + abs(a_amp)
    opening = 0.0 if abs(opening) <= 1e-8 * open_scale else float(opening)
    traction = 0.0 if abs(traction) <= 1e-8 * traction_scale else float(traction)
    if opening < 0.0 or (opening == 0.0 and traction > 0.0):
        a_amp, b_amp, opening, traction = -a_amp, -b_amp, -opening, -traction
    opens = opening != 0.0
    return CuspMode(alpha, lam, float(a_amp), float(b_amp), opening + 0.0, traction + 0.0, opens,
                    alpha >= 2.0 - 1e-9, bool(opens and traction < 0.0))


def signorini_exponents(stretch: float, alpha_max: float = 4.0, *,
                        convention: Convention = "paper") -> np.ndarray:
    """Zeros of D whose mode opens the gap with a compressive contact traction (beyond the paper)."""
    zeros = cusp_exponents(stretch, alpha_max, convention=convention)
    return np.array([a for a in zeros if cusp_mode(a, stretch, convention=convention).signorini])
