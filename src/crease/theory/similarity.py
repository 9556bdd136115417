r"""Similarity theory of the furrow (Karpitschka et al. 2017, eqs. (map) and (collapse)).

The furrow profile near its tip is the lowest-order unfolding of a cusp of a smooth parametric curve,

.. math::
    x = \epsilon s + \frac{s^3}{2^{3/2} a}, \qquad y = \frac{s^2}{2}, \qquad \kappa = \epsilon^{-2},

so that, with :math:`\xi = x\kappa^{3/4}` and :math:`\eta = y\kappa^{1/2}`,

.. math::
    \eta = \Phi(\xi; a), \qquad \xi^2 = 2\Phi\left(1 + \frac{\Phi}{\sqrt 2 a}\right)^2 .

Conventions: ``x`` is measured from the tip along the surface direction (either sign), ``y`` from the
tip, positive away from the tip (into the air, up). Both in the same length unit; ``kappa`` in its
inverse. ``a > 0`` is dimensionless: far from the tip :math:`\Phi \to (a|\xi|)^{2/3}`, i.e.
:math:`y = (a|x|)^{2/3}`, and near it :math:`\Phi \to \xi^2/2` (the osculating parabola).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from crease.errors import ConfigError

_SQRT2 = np.sqrt(2.0)


def _check_a(a: float) -> float:
    a = float(a)
    if not np.isfinite(a) or a <= 0.0:
        raise ConfigError(f"a must be a finite number > 0, got {a!r}")
    return a


def cusp_curve(s, eps: float, a: float):
    r"""The parametric cusp curve, paper eq. (map).

    .. math::
        x(s) = \epsilon s + s^3/(2^{3/2} a), \qquad y(s) = s^2/2 .

    Parameters
    ----------
    s
        Curve parameter (array-like). In rescaled (dimensionless) units; for a profile of length unit
        ``ell``, ``s`` carries ``ell^(1/2)`` and ``eps`` likewise.
    eps
        Unfolding parameter; ``eps = 0`` is the cusp :math:`y = (a|x|)^{2/3}`, ``eps > 0`` a smooth tip
        of curvature :math:`\kappa = \epsilon^{-2}`.
    a
        Opening of the cusp, > 0.

    Returns
    -------
    (x, y)
        Arrays of the shape of ``s``.
    """
    a = _check_a(a)
    s = np.asarray(s, dtype=float)
    return eps * s + s**3 / (2.0**1.5 * a), 0.5 * s * s


def cusp_curve_curvature(s, eps: float, a: float):
    r"""Signed curvature :math:`(x'y'' - y'x'')/(x'^2+y'^2)^{3/2}` of :func:`cusp_curve`; at ``s = 0`` it is
    :math:`\epsilon^{-2}` (for ``eps > 0``)."""
    a = _check_a(a)
    s = np.asarray(s, dtype=float)
    dx = eps + 3.0 * s * s / (2.0**1.5 * a)
    d2x = 6.0 * s / (2.0**1.5 * a)
    dy, d2y = s, np.ones_like(s)
    return (dx * d2y - dy * d2x) / (dx * dx + dy * dy) ** 1.5


def similarity_function(xi, a: float):
    r"""The similarity function :math:`\Phi(\xi; a)` of eq. (collapse), for every real :math:`\xi`.

    :math:`\Phi \ge 0` is the root of :math:`\xi^2 = 2\Phi(1 + \Phi/(\sqrt 2 a))^2`. With
    :math:`u = \sqrt{2\Phi}` this is the depressed cubic :math:`u^3 + p u - p|\xi| = 0`,
    :math:`p = 2^{3/2} a > 0`, monotone in :math:`u`, whose single real root is (Cardano, hyperbolic form)

    .. math::
        u = 2\sqrt{p/3}\,\sinh\!\left(\tfrac13\,\mathrm{asinh}\!\left(\tfrac{3|\xi|}{2}\sqrt{3/p}\right)\right),
        \qquad \Phi = u^2/2 .

    Both ``sinh`` and ``asinh`` are accurate to round-off for small and large arguments; one Newton step
    on the cubic polishes the root, so the result is relatively accurate to about an ulp for any
    :math:`|\xi|` (tested to 1e8). Even in
    :math:`\xi`. Limits: :math:`\Phi = \xi^2/2 - \xi^4/(2^{3/2}a) + O(\xi^6)` near the tip,
    :math:`\Phi = (a|\xi|)^{2/3} - \tfrac{2\sqrt2}{3} a + O(|\xi|^{-2/3})` far away.

    Parameters
    ----------
    xi
        Rescaled abscissa :math:`x\kappa^{3/4}` (array-like, dimensionless).
    a
        Opening parameter, > 0.

    Returns
    -------
    numpy.ndarray
        :math:`\Phi`, same shape as ``xi``, dimensionless.
    """
    a = _check_a(a)
    xi = np.abs(np.asarray(xi, dtype=float))
    p = 2.0**1.5 * a
    q = np.sqrt(p / 3.0)
    u = 2.0 * q * np.sinh(np.arcsinh(1.5 * xi / q) / 3.0)
    # one Newton step on u (u^2 + p) = p |xi| removes the few ulp left by sinh/asinh
    u = u - (u * (u * u + p) - p * xi) / (3.0 * u * u + p)
    return 0.5 * u * u


def similarity_tip_limit(xi):
    r"""Near-tip limit :math:`\Phi \approx \xi^2/2` (unit curvature in rescaled units)."""
    xi = np.asarray(xi, dtype=float)
    return 0.5 * xi * xi


def similarity_far_limit(xi, a: float):
    r"""Far-field limit :math:`\Phi \approx (a|\xi|)^{2/3}`, the cusp :math:`y = (a|x|)^{2/3}`."""
    a = _check_a(a)
    return np.cbrt((a * np.abs(np.asarray(xi, dtype=float))) ** 2)


def similarity_residual(xi, phi, a: float):
    r"""Relative residual of the defining equation, :math:`(\xi^2 - 2\Phi(1+\Phi/(\sqrt2 a))^2)/\max(\xi^2, \cdot)`.

    Normalised by the larger of the two sides, so that it measures round-off."""
    a = _check_a(a)
    xi = np.asarray(xi, dtype=float)
    phi = np.asarray(phi, dtype=float)
    rhs = 2.0 * phi * (1.0 + phi / (_SQRT2 * a)) ** 2
    scale = np.maximum(np.maximum(xi * xi, rhs), np.finfo(float).tiny)
    return (xi * xi - rhs) / scale


def rescale_profile(x, y, kappa: float):
    r"""Rescale a profile measured from its tip to similarity variables, eq. (collapse).

    .. math::
        \xi = x\,\kappa^{3/4}, \qquad \eta = y\,\kappa^{1/2}.

    Parameters
    ----------
    x, y
        Profile coordinates measured from the tip (``y`` positive away from the tip, into the air),
        in a length unit.
    kappa
        Tip curvature in the inverse of that unit, > 0.

    Returns
    -------
    (xi, eta)
        Dimensionless arrays.
    """
    kappa = float(kappa)
    if not np.isfinite(kappa) or kappa <= 0.0:
        raise ConfigError(f"kappa must be a finite number > 0, got {kappa!r}")
    return np.asarray(x, dtype=float) * kappa**0.75, np.asarray(y, dtype=float) * kappa**0.5


@dataclass(frozen=True)
class SimilarityFit:
    r"""Result of fitting :math:`y - y_0 = \kappa^{-1/2}\Phi((x - x_0)\kappa^{3/4}; a)`.

    Attributes
    ----------
    a, a_err
        Opening parameter and its standard error (dimensionless).
    kappa, kappa_err
        Tip curvature(s) in the inverse length unit of the data (float for one profile, array for a
        family); the error is 0 where kappa was held fixed.
    x0, x0_err, y0, y0_err
        Tip position(s) (0 with error 0 unless fitted), in the data's length unit.
    residual
        RMS of :math:`\eta - \Phi(\xi)` over the fitted points, in rescaled units.
    n_points, n_profiles
        Number of fitted points and profiles.
    cost_units
        ``"physical"`` (residuals in y) or ``"rescaled"`` (in eta) for the least squares.
    """

    a: float
    a_err: float
    kappa: float | np.ndarray
    kappa_err: float | np.ndarray
    x0: float | np.ndarray
    x0_err: float | np.ndarray
    y0: float | np.ndarray
    y0_err: float | np.ndarray
    residual: float
    n_points: int
    n_profiles: int
    cost_units: str

    def to_dict(self) -> dict:
        """JSON-serialisable dictionary (floats and lists of floats)."""
        out: dict = {}
        for key, value in self.__dict__.items():
            if isinstance(value, str):
                out[key] = value
            elif isinstance(value, (int, np.integer)) and not isinstance(value, bool):
                out[key] = int(value)
            elif np.ndim(value) == 0:
                out[key] = float(value)
            else:
                out[key] = [float(v) for v in np.asarray(value).ravel()]
        return out


def _tip_curvature_guess(x: np.ndarray, y: np.ndarray) -> float:
    """Curvature from a parabola y = c0 + c1 x + c2 x^2 through the innermost quarter of the points."""
    order = np.argsort(np.abs(x))
    n = max(5, len(x) // 4)
    idx = order[:n]
    c2 = np.polyfit(x[idx], y[idx], 2)[0]
    if not np.isfinite(c2) or c2 <= 0.0:
        c2 = np.max(np.abs(y)) / max(np.max(x * x), np.finfo(float).tiny)
    return 2.0 * abs(c2)


def _covariance(result) -> tuple[np.ndarray, float]:
    """Parameter covariance s^2 (J^T J)^-1 from a least_squares result, s^2 = SSR / (m - n)."""
    jac = result.jac
    m, n = jac.shape
    dof = max(m - n, 1)
    s2 = 2.0 * result.cost / dof
    _, sv, vt = np.linalg.svd(jac, full_matrices=False)
    threshold = np.finfo(float).eps * max(jac.shape) * sv[0]
    sv_inv = np.where(sv > threshold, 1.0 / np.where(sv > threshold, sv, 1.0), 0.0)
    cov = (vt.T * sv_inv**2) @ vt * s2
    return cov, s2


def _prepare(profiles, kappas):
    out = []
    for i, (x, y) in enumerate(profiles):
        x = np.asarray(x, dtype=float).ravel()
        y = np.asarray(y, dtype=float).ravel()
        if x.shape != y.shape:
            raise ConfigError(f"profile {i}: x and y have different lengths ({x.size}, {y.size})")
        keep = np.isfinite(x) & np.isfinite(y)
        if keep.sum() < 3:
            raise ConfigError(f"profile {i}: fewer than 3 finite points")
        out.append((x[keep], y[keep]))
    if kappas is not None:
        kappas = np.asarray(kappas, dtype=float).ravel()
        if kappas.size != len(out):
            raise ConfigError(f"kappas has {kappas.size} entries for {len(out)} profiles")
        if np.any(~np.isfinite(kappas)) or np.any(kappas <= 0.0):
            raise ConfigError("kappas must be finite and > 0")
    return out, kappas


def fit_similarity_family(profiles: Sequence[tuple[np.ndarray, np.ndarray]], kappas=None, *,
                          a0: float = 1.0, fit_kappa: bool = False, fit_tip: bool = False,
                          xi_max: float | None = None, cost_units: str = "physical") -> SimilarityFit:
    r"""Fit one common ``a`` to a family of furrow profiles, eq. (collapse).

    Model for profile ``i``: :math:`y = y_{0,i} + \kappa_i^{-1/2}\Phi((x - x_{0,i})\kappa_i^{3/4}; a)`.
    Nonlinear least squares (``scipy.optimize.least_squares``, trust-region reflective) in
    :math:`\ln a`, :math:`\ln\kappa_i` (when fitted) and the tip offsets (when ``fit_tip``). Standard
    errors from :math:`s^2 (J^TJ)^{-1}` with :math:`s^2` the residual variance; they assume independent
    noise of equal variance in ``y`` (``cost_units="physical"``) or in :math:`\eta`
    (``"rescaled"``). Errors of ``a`` and ``kappa`` by the delta method from the log parameters.

    Parameters
    ----------
    profiles
        ``[(x, y), ...]``, each measured from its own tip, ``y`` positive away from the tip.
    kappas
        Tip curvatures (required unless ``fit_kappa``; initial guesses when ``fit_kappa``).
    a0
        Initial guess of ``a`` (> 0).
    fit_kappa, fit_tip
        Also fit each profile's curvature / tip position.
    xi_max
        Use only points with :math:`|x\kappa^{3/4}| \le` ``xi_max`` (with the given or initial kappa):
        the similarity form holds near the tip, not in the outer geometry.
    cost_units
        ``"physical"`` or ``"rescaled"``, see above.

    Returns
    -------
    SimilarityFit
    """
    a0 = _check_a(a0)
    if cost_units not in ("physical", "rescaled"):
        raise ConfigError(f"cost_units must be 'physical' or 'rescaled', got {cost_units!r}")
    data, kappas = _prepare(profiles, kappas)
    n_prof = len(data)
    if n_prof == 0:
        raise ConfigError("no profiles given")
    if kappas is None:
        if not fit_kappa:
            raise ConfigError("kappas are required when fit_kappa is False")
        kappas = np.array([_tip_curvature_guess(x, y) for x, y in data])
    if xi_max is not None:
        cropped = []
        for i, (x, y) in enumerate(data):
            keep = np.abs(x) * kappas[i] ** 0.75 <= xi_max
            if keep.sum() < 3:
                raise ConfigError(f"profile {i}: fewer than 3 points with |xi| <= xi_max = {xi_max}")
            cropped.append((x[keep], y[keep]))
        data = cropped

    n_k = n_prof if fit_kappa else 0
    n_t = n_prof if fit_tip else 0

    def unpack(q):
        a = np.exp(q[0])
        kap = np.exp(q[1:1 + n_k]) if fit_kappa else kappas
        x0 = q[1 + n_k:1 + n_k + n_t] if fit_tip else np.zeros(n_prof)
        y0 = q[1 + n_k + n_t:] if fit_tip else np.zeros(n_prof)
        return a, kap, x0, y0

    def residuals(q, rescaled_units):
        a, kap, x0, y0 = unpack(q)
        res = []
        for i, (x, y) in enumerate(data):
            eta = (y - y0[i]) * np.sqrt(kap[i])
            phi = similarity_function((x - x0[i]) * kap[i] ** 0.75, a)
            res.append(eta - phi if rescaled_units else (eta - phi) / np.sqrt(kap[i]))
        return np.concatenate(res)

    q0 = [np.log(a0)]
    if fit_kappa:
        q0 += list(np.log(kappas))
    if fit_tip:
        q0 += [0.0] * (2 * n_prof)
    q0 = np.array(q0)
    rescaled = cost_units == "rescaled"
    result = least_squares(residuals, q0, args=(rescaled,), method="trf", x_scale="jac",
                           xtol=1e-14, ftol=1e-14, gtol=1e-14, max_nfev=200 * len(q0))
    cov, _ = _covariance(result)
    err = np.sqrt(np.maximum(np.diag(cov), 0.0))
    a, kap, x0, y0 = unpack(result.x)
    kap_err = kap * err[1:1 + n_k] if fit_kappa else np.zeros(n_prof)
    x0_err = err[1 + n_k:1 + n_k + n_t] if fit_tip else np.zeros(n_prof)
    y0_err = err[1 + n_k + n_t:] if fit_tip else np.zeros(n_prof)
    rescaled_res = residuals(result.x, True)
    return SimilarityFit(
        a=float(a), a_err=float(a * err[0]), kappa=np.asarray(kap, dtype=float),
        kappa_err=np.asarray(kap_err, dtype=float), x0=np.asarray(x0), x0_err=np.asarray(x0_err),
        y0=np.asarray(y0), y0_err=np.asarray(y0_err),
        residual=float(np.sqrt(np.mean(rescaled_res**2))), n_points=int(rescaled_res.size),
        n_profiles=n_prof, cost_units=cost_units,
    )


def fit_similarity_profile(x, y, *, a0: float = 1.0, fit_kappa: bool = True, kappa: float | None = None,
                           fit_tip: bool = False, xi_max: float | None = None) -> SimilarityFit:
    r"""Fit ``a`` (and ``kappa``, and the tip position if asked) to one furrow profile.

    Model :math:`y - y_0 = \kappa^{-1/2}\Phi((x - x_0)\kappa^{3/4}; a)`, least squares in ``y``
    (see :func:`fit_similarity_family`, of which this is the one-profile case with scalar fields).

    Parameters
    ----------
    x, y
        Profile measured from the tip (``y`` positive away from it), one length unit.
    a0
        Initial ``a``.
    fit_kappa
        Fit the curvature (initial value ``kappa`` if given, else from a parabola through the innermost
        points). If False, ``kappa`` is required and held fixed.
    kappa
        Tip curvature in the inverse length unit.
    fit_tip
        Also fit the tip position ``(x0, y0)``.
    xi_max
        Restrict to :math:`|x|\kappa^{3/4} \le` ``xi_max`` (with the given or initial kappa).
    """
    if not fit_kappa and kappa is None:
        raise ConfigError("kappa is required when fit_kappa is False")
    kappas = None if kappa is None else [kappa]
    fam = fit_similarity_family([(x, y)], kappas, a0=a0, fit_kappa=fit_kappa, fit_tip=fit_tip,
                                xi_max=xi_max)
    return SimilarityFit(
        a=fam.a, a_err=fam.a_err, kappa=float(fam.kappa[0]), kappa_err=float(fam.kappa_err[0]),
        x0=float(fam.x0[0]), x0_err=float(fam.x0_err[0]), y0=float(fam.y0[0]),
        y0_err=float(fam.y0_err[0]), residual=fam.residual, n_points=fam.n_points, n_profiles=1,
        cost_units=fam.cost_units,
    )
