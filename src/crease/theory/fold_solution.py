r"""The exact fold solution at the fold tip T (Karpitschka et al. 2017, eq. (SP), after their ref. SP65).

.. math::
    \theta = 2\Theta, \qquad r = R/\sqrt 2, \qquad p = -\tfrac{3\mu}{2}\ln r + p_0 ,

an exact solution of incompressible neo-Hookean elasticity, :math:`\sigma = \mu F F^T - p I`, that maps
a half-space onto the whole plane folded along a ray.

Coordinates (fixed here; Fig. 4 of the paper, origin at T):

* Reference: the material is the half-plane ``Y <= 0`` below the flat free surface ``Y = 0``; T is
  the surface point at the origin. Polar angle :math:`\Theta` is measured from the downward vertical
  (the symmetry axis), counter-clockwise: :math:`(X, Y) = R(\sin\Theta, -\cos\Theta)`,
  :math:`\Theta \in [-\pi/2, \pi/2]`.
* Deformed: :math:`(x, y) = r(\sin\theta, -\cos\theta)`, :math:`\theta = 2\Theta \in [-\pi, \pi]`. The
  two halves of the free surface (:math:`\Theta = \pm\pi/2`) both go to :math:`\theta = \pm\pi`: the
  ray ``x = 0, y > 0`` above T, which is the fold T-C (self-contact). The half-model ``X >= 0`` maps to
  ``x >= 0``, and the symmetry axis ``X = 0`` to ``x = 0, y < 0``.

In Cartesian form, :math:`x = -\sqrt2 XY/R`, :math:`y = (X^2 - Y^2)/(\sqrt2 R)`, i.e.
:math:`z = i Z^2/(\sqrt2|Z|)`. The principal stretches are :math:`\sqrt2` (hoop) and :math:`1/\sqrt2`
(radial) everywhere; on the fold ``x = 0`` this is :math:`\lambda_x = \sqrt2` across and
:math:`\lambda_y = 1/\sqrt2` along it. Lengths in any unit (the pressure's constant ``p0`` refers to
``r = 1`` in that unit); stresses in the unit of ``mu``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crease.errors import ConfigError

_SQRT2 = np.sqrt(2.0)


@dataclass(frozen=True)
class FoldSolution:
    r"""Fields of the fold solution at the given reference points (arrays broadcast like ``X, Y``).

    Attributes
    ----------
    x, y
        Deformed positions.
    F
        Deformation gradient :math:`\partial x_i/\partial X_J`, shape ``(..., 2, 2)``.
    stretches
        Principal stretches, shape ``(..., 2)``, descending: :math:`(\sqrt2, 1/\sqrt2)`.
    pressure
        :math:`p = -\tfrac{3\mu}{2}\ln r + p_0` (``r`` the deformed distance from T).
    cauchy_stress
        :math:`\sigma = \mu F F^T - p I`, shape ``(..., 2, 2)``.
    energy_density
        Plane-strain neo-Hookean energy *above the reference state*,
        :math:`W = \tfrac{\mu}{2}(\operatorname{tr} FF^T - 2) = \mu/4`.
    energy_density_paper
        The paper's :math:`W = \tfrac{\mu}{2}\operatorname{tr} FF^T = 5\mu/4` (2x2 trace, not shifted).
    nominal_stress
        First Piola-Kirchhoff stress :math:`P = \mu F - p F^{-T}` (``det F = 1``), shape ``(..., 2, 2)``.

    At ``R = 0`` (T itself) ``x = y = 0`` and the gradients and stresses are NaN.
    """

    x: np.ndarray
    y: np.ndarray
    F: np.ndarray
    stretches: np.ndarray
    pressure: np.ndarray
    cauchy_stress: np.ndarray
    energy_density: np.ndarray
    energy_density_paper: np.ndarray
    nominal_stress: np.ndarray


def fold_map(X, Y):
    r"""Deformed position of the reference point ``(X, Y)``, ``Y <= 0``: :math:`x = -\sqrt2XY/R`,
    :math:`y = (X^2 - Y^2)/(\sqrt2R)` (zero at ``R = 0``)."""
    X, Y = np.broadcast_arrays(np.asarray(X, dtype=float), np.asarray(Y, dtype=float))
    R = np.hypot(X, Y)
    safe = np.where(R > 0.0, R, 1.0)
    x = np.where(R > 0.0, -_SQRT2 * X * Y / safe, 0.0)
    y = np.where(R > 0.0, (X * X - Y * Y) / (_SQRT2 * safe), 0.0)
    return x, y


def fold_deformation_gradient(X, Y):
    r"""Deformation gradient of :func:`fold_map`, shape ``(..., 2, 2)``.

    .. math::
        F = \frac{1}{R^3}\begin{pmatrix} -\sqrt2 Y^3 & -\sqrt2 X^3 \\
        X(X^2 + 3Y^2)/\sqrt2 & -Y(3X^2 + Y^2)/\sqrt2 \end{pmatrix},\qquad \det F = 1 .
    """
    X, Y = np.broadcast_arrays(np.asarray(X, dtype=float), np.asarray(Y, dtype=float))
    R = np.hypot(X, Y)
    with np.errstate(divide="ignore", invalid="ignore"):
        r3 = np.where(R > 0.0, R**3, np.nan)
        F = np.empty(X.shape + (2, 2))
        F[..., 0, 0] = -_SQRT2 * Y**3 / r3
        F[..., 0, 1] = -_SQRT2 * X**3 / r3
        F[..., 1, 0] = X * (X * X + 3.0 * Y * Y) / (_SQRT2 * r3)
        F[..., 1, 1] = -Y * (3.0 * X * X + Y * Y) / (_SQRT2 * r3)
    return F


def fold_solution(X, Y, mu: float = 1.0, *, p0: float = 0.0, check_domain: bool = True) -> FoldSolution:
    r"""The fold solution, eq. (SP), at reference points ``(X, Y)`` of the half-plane ``Y <= 0``.

    Parameters
    ----------
    X, Y
        Reference coordinates relative to the fold tip T (array-like, broadcast together), ``Y <= 0``.
    mu
        Shear modulus (> 0); stresses and energies come in its unit.
    p0
        Pressure constant (the paper defines ``p`` up to a constant): ``p = p0`` at ``r = 1``.
    check_domain
        Raise if a point lies above the reference surface (``Y > 0``), where the map overlaps itself.

    Returns
    -------
    FoldSolution
    """
    mu = float(mu)
    if not np.isfinite(mu) or mu <= 0.0:
        raise ConfigError(f"mu must be a finite number > 0, got {mu!r}")
    X, Y = np.broadcast_arrays(np.asarray(X, dtype=float), np.asarray(Y, dtype=float))
    if check_domain and np.any(Y > 0.0):
        raise ConfigError("fold_solution: reference points must satisfy Y <= 0 (material below the surface)")
    x, y = fold_map(X, Y)
    F = fold_deformation_gradient(X, Y)          # NaN at R = 0
    r = np.hypot(x, y)
    with np.errstate(invalid="ignore", divide="ignore"):
        pressure = np.where(r > 0.0, -1.5 * mu * np.log(np.where(r > 0.0, r, 1.0)) + p0, np.nan)
        eye = np.eye(2)
        B = F @ np.swapaxes(F, -1, -2)
        sigma = mu * B - pressure[..., None, None] * eye
        # F^{-T} by the adjugate, det F = 1 analytically
        finv_t = np.stack([np.stack([F[..., 1, 1], -F[..., 1, 0]], -1),
                           np.stack([-F[..., 0, 1], F[..., 0, 0]], -1)], -2)
        nominal = mu * F - pressure[..., None, None] * finv_t
        tr_b = np.trace(B, axis1=-2, axis2=-1)
        det = np.abs(F[..., 0, 0] * F[..., 1, 1] - F[..., 0, 1] * F[..., 1, 0])
        # singular values of a 2x2 matrix: (s1 +- s2)^2 = tr(F F^T) +- 2 |det F|
        s_sum = np.sqrt(tr_b + 2.0 * det)
        s_diff = np.sqrt(np.maximum(tr_b - 2.0 * det, 0.0))
        stretches = np.stack([0.5 * (s_sum + s_diff), 0.5 * (s_sum - s_diff)], -1)
    return FoldSolution(
        x=x, y=y, F=F, stretches=stretches, pressure=pressure, cauchy_stress=sigma,
        energy_density=0.5 * mu * (tr_b - 2.0), energy_density_paper=0.5 * mu * tr_b,
        nominal_stress=nominal,
    )


def fold_contact_traction(y, mu: float = 1.0, *, p0: float = 0.0):
    r"""Normal traction on the fold (``x = 0``, height ``y > 0`` above T), :math:`\sigma_{xx}`.

    On the fold the hoop direction is ``x``: :math:`\sigma_{xx} = 2\mu - p = 2\mu + \tfrac{3\mu}{2}\ln y - p_0`
    (negative = compressive; the constant ``p0`` is set by the far field)."""
    y = np.asarray(y, dtype=float)
    return 2.0 * mu + 1.5 * mu * np.log(y) - p0
