r"""The flat state's linear instability (Biot 1963): the half-space and the layer bonded to a rigid base.

An incompressible neo-Hookean solid is stretched homogeneously by :math:`\lambda_1` along its free
surface (x), :math:`\lambda_n` normal to it (y) and :math:`\lambda_3` out of the plane of the mode. An
incremental plane displacement :math:`\mathbf u = (\psi_y, -\psi_x)` (stream function, so that
:math:`\nabla\cdot\mathbf u = 0`) and pressure :math:`p_1` obey, in the deformed configuration,

.. math::
    \mu(\lambda_1^2\partial_{xx} + \lambda_n^2\partial_{yy})\,\mathbf u = \nabla p_1,

and the incremental nominal traction on the face :math:`y` = const is
:math:`\mu\lambda_n^2(\psi_{yy} - \psi_{xx})` (shear) and :math:`-2\mu\lambda_n^2\psi_{xy} - p_1`
(normal; the base pressure :math:`p_0 = \mu\lambda_n^2` makes the face traction free). For
:math:`\psi = \phi(y)e^{ikx}` the equation is :math:`(D^2 - k^2)(D^2 - \zeta^2k^2)\phi = 0` with

.. math::
    \zeta = \lambda_1/\lambda_n ,

the only combination of the stretches that enters: a plane-strain compression (:math:`\lambda_n =
1/\lambda`) has :math:`\zeta = \lambda^2`, an equibiaxial one (:math:`\lambda_3 = \lambda`,
:math:`\lambda_n = \lambda^{-2}`) :math:`\zeta = \lambda^3`. The free face gives
:math:`\phi'' + k^2\phi = 0` and :math:`\phi''' - (2 + \zeta^2)k^2\phi' = 0`.

Half-space (:math:`\phi = Ae^{ky} + Be^{\zeta ky}`): :math:`(1+\zeta^2)^2 - 4\zeta = (\zeta - 1)(\zeta^3
+ \zeta^2 + 3\zeta - 1) = 0`, for every k at once (Biot's cubic, :math:`\zeta_B = 0.29559`).
Layer of reference thickness H on a rigid base (:math:`\phi = \phi' = 0` at the base): a 4x4
determinant in :math:`\zeta` and :math:`q = k_c h_c = kH/\zeta`, the deformed wavenumber times the
deformed thickness, with k the reference wavenumber. Derivation: ``docs/stability.md``.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from scipy.optimize import brentq

Base = Literal["plane", "equibiaxial"]
BASES: tuple[str, ...] = ("plane", "equibiaxial")

#: the largest stretch searched (lambda = 1 is the trivial root zeta = 1 of every determinant)
SEARCH_TOP = 0.999
#: the smallest stretch searched: lambda_c(kH) ~ (kH / q_*)^(1/2) falls below it only for kH < 2e-6
SEARCH_BOTTOM = 1e-3


def stretch_ratio(stretch, base: Base = "plane"):
    """zeta = lambda_1/lambda_n of the compression ``stretch`` lambda along the surface (1)."""
    return np.asarray(stretch, dtype=float) ** {"plane": 2.0, "equibiaxial": 3.0}[_base(base)]


def stretch_of_ratio(zeta, base: Base = "plane"):
    """The compression lambda whose ``stretch_ratio`` is ``zeta`` (1)."""
    return np.asarray(zeta, dtype=float) ** {"plane": 0.5, "equibiaxial": 1.0 / 3.0}[_base(base)]


def normal_stretch(stretch, base: Base = "plane"):
    """lambda_n, the stretch normal to the surface: 1/lambda (plane strain) or 1/lambda^2 (equibiaxial)."""
    return 1.0 / (np.asarray(stretch, dtype=float) * out_of_plane_stretch(stretch, base))


def out_of_plane_stretch(stretch, base: Base = "plane"):
    """lambda_3, normal to the plane of the mode: 1 (plane strain) or lambda (equibiaxial)."""
    lam = np.asarray(stretch, dtype=float)
    return np.ones_like(lam) if _base(base) == "plane" else lam


def _base(base: str) -> str:
    if base not in BASES:
        raise ValueError(f"base must be one of {', '.join(BASES)} (got {base!r})")
    return base


def half_space_determinant(zeta):
    """(1 + zeta^2)^2 - 4 zeta: the free face's 2x2 determinant for phi = A e^(ky) + B e^(zeta k y)."""
    z = np.asarray(zeta, dtype=float)
    return (1.0 + z * z) ** 2 - 4.0 * z


def biot_ratio() -> float:
    """zeta_B = 0.29559, the root in (0, 1) of :func:`half_space_determinant` (Biot's cubic
    zeta^3 + zeta^2 + 3 zeta - 1 = 0 once the trivial root zeta = 1 is divided out)."""
    # the determinant is 1 at zeta = 0 and -7/16 at 1/2; the cubic increases for zeta > 0 (one root)
    return float(brentq(half_space_determinant, 0.0, 0.5, xtol=1e-16, rtol=4 * np.finfo(float).eps))


def half_space_stretch(base: Base = "plane") -> float:
    """The half-space's critical compression: sqrt(zeta_B) = 0.54369 in plane strain, zeta_B^(1/3) =
    0.66614 equibiaxially (1)."""
    return float(stretch_of_ratio(biot_ratio(), base))


def layer_matrix(zeta: float, kh: float) -> np.ndarray:
    r"""The 4x4 matrix of the bonded layer's conditions (rows: :math:`\phi(0)`, :math:`\phi'(0)`, shear and
    normal traction at the top) on :math:`\phi = A e^{s-q} + B e^{-s} + C e^{\zeta(s-q)} + D e^{-\zeta s}`,
    :math:`s = k_c y`, :math:`q = kH/\zeta`: each function at most 1 on the layer, so that the matrix stays
    well scaled for a thick layer (it tends to the half-space's blocks, top and bottom apart)."""
    q = kh / zeta
    rates = np.array([1.0, -1.0, zeta, -zeta])
    # each function at the base (s = 0) and at the top (s = q)
    bottom = np.exp(np.where(rates > 0, -rates * q, 0.0))
    top = np.exp(np.where(rates > 0, 0.0, rates * q))
    return np.array([bottom, rates * bottom, (rates**2 + 1.0) * top, (rates**3 - (2.0 + zeta**2) * rates) * top])


def layer_determinant(zeta: float, kh: float) -> float:
    """det :func:`layer_matrix`: zero where the layer of reference wavenumber ``kh`` (k H) is marginal."""
    return float(np.linalg.det(layer_matrix(zeta, kh)))


def layer_stretch(kh: float, base: Base = "plane", *, steps: int = 400) -> float:
    """lambda_c(kH): the largest lambda < 1 where the bonded layer's determinant vanishes (1).

    The determinant is scanned from ``SEARCH_TOP`` down (``steps`` points in ln lambda) to its first sign
    change, which brentq refines to round-off.
    """
    if not (np.isfinite(kh) and kh > 0):
        raise ValueError(f"kh must be a finite number > 0 (got {kh!r})")
    lams = np.exp(np.linspace(np.log(SEARCH_TOP), np.log(SEARCH_BOTTOM), steps))

    def f(lam):
        return layer_determinant(float(stretch_ratio(lam, base)), kh)

    prev, f_prev = lams[0], f(lams[0])
    for lam in lams[1:]:
        f_lam = f(lam)
        if np.sign(f_lam) != np.sign(f_prev):
            return float(brentq(f, lam, prev, xtol=1e-15, rtol=4 * np.finfo(float).eps))
        prev, f_prev = lam, f_lam
    raise ValueError(f"no marginal stretch of the layer in [{SEARCH_BOTTOM}, {SEARCH_TOP}] at kh = {kh}")


def thin_layer_determinant(q):
    """q sinh q - 5 cosh q + 4: the layer's determinant as zeta -> 0 at fixed q (phi = A cosh s + B sinh s
    + C + D s, the thin-layer limit kH = zeta q -> 0)."""
    q = np.asarray(q, dtype=float)
    return q * np.sinh(q) - 5.0 * np.cosh(q) + 4.0


def thin_layer_wavenumber() -> float:
    """q_* = 4.9435, the root of :func:`thin_layer_determinant`: a thin layer (kH -> 0) wrinkles at
    zeta_c = kH / q_*, i.e. lambda_c = (kH/q_*)^(1/2) in plane strain (deformed wavelength 2 pi h_c / q_*)."""
    return float(brentq(thin_layer_determinant, 1.0, 10.0, xtol=1e-15, rtol=4 * np.finfo(float).eps))


def thin_layer_stretch(kh, base: Base = "plane"):
    """The thin-layer law lambda_c = stretch_of_ratio(kH / q_*), its leading order as kH -> 0 (1)."""
    return stretch_of_ratio(np.asarray(kh, dtype=float) / thin_layer_wavenumber(), base)


def layer_mode(zeta: float, kh: float, Y) -> tuple[np.ndarray, np.ndarray]:
    """The marginal mode (a(Y), b(Y)) of the layer at a zero ``zeta`` of its determinant: the displacement
    a sin kX along the surface and b cos kX across it at the reference height Y (units of H), normalised
    to max |(a, b)| = 1 with b(1) > 0.

    With psi = phi(y) sin k_c x, u_x = phi'(y) sin k_c x and u_y = -k_c phi cos k_c x, with phi the null
    vector of :func:`layer_matrix`, s = k_c y = k Y / zeta and k_c x = k X.
    """
    q = kh / zeta
    rates = np.array([1.0, -1.0, zeta, -zeta])
    coef = np.linalg.svd(layer_matrix(zeta, kh))[2][-1]
    s = np.asarray(Y, dtype=float)[:, None] * q
    f = np.exp(np.where(rates > 0, rates * (s - q), rates * s))
    a, b = (f * rates) @ coef, -(f @ coef)
    scale = max(np.abs(a).max(), np.abs(b).max()) * (1.0 if b[-1] >= 0 else -1.0)
    return a / scale, b / scale
