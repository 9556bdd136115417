"""Closed-form solutions used to verify the solver.

Cavity in an infinite incompressible medium W(I1, I2), deflated (or inflated) from radius A to a,
traction-free at infinity. Incompressibility fixes the deformation, r^n - a^n = R^n - A^n (n = 2 for a
cylindrical cavity in plane strain, n = 3 for a spherical one), with hoop stretch lambda = r / R; the
radial equilibrium d sigma_rr/dr + (n - 1)(sigma_rr - sigma_tt)/r = 0 integrated from a to infinity,
with d ln r = -d lambda / (lambda (lambda^n - 1)), gives the cavity pressure P = -sigma_rr(a):

    P = -int_{lambda_a}^{1} w'(lambda) / (lambda^n - 1) d lambda,

w(lambda) = W(I1(lambda), I2(lambda)) the energy of the local state, I1 = I2 = lambda^2 + lambda^-2 + 1
(plane strain) or I1 = 2 lambda^2 + lambda^-4, I2 = lambda^4 + 2 lambda^-2 (spherical). For the neo-Hookean solid this is

plane strain:   P / mu = ln(a/A) + (1 - (A/a)^2) / 2
spherical:      P / mu = 5/2 - 2 A/a - (A/a)^4 / 2

and any other material (Gent, ...) is integrated by quadrature.
"""

from __future__ import annotations

import numpy as np

from crease.fe.materials import Incompressible, Material, NeoHookean


def cavity_pressure(volume_fraction, geometry: str, material: Material | None = None):
    """Cavity pressure P/mu (positive pushes outwards) at V/V0 = ``volume_fraction``."""
    if geometry not in ("plane", "axisym"):
        raise ValueError(f"geometry must be 'plane' or 'axisym' (got {geometry!r})")
    v = np.asarray(volume_fraction, dtype=float)
    n = 2 if geometry == "plane" else 3
    s = v ** (1.0 / n)  # a / A, the hoop stretch of the wall
    if material is None or isinstance(material, NeoHookean):
        mu = 1.0 if material is None else material.mu
        if n == 2:
            return mu * (np.log(s) + 0.5 * (1.0 - s**-2))
        return mu * (2.5 - 2.0 / s - 0.5 / s**4)
    return np.vectorize(lambda la: _cavity_pressure_quadrature(la, n, material))(s)


def _cavity_pressure_quadrature(lam_a: float, n: int, material: Material) -> float:
    from scipy.integrate import quad

    if not isinstance(material, Incompressible):
        raise ValueError(f"the cavity pressure is that of an incompressible solid (got {material!r})")

    def integrand(lam):
        # w'(lambda) = W_1 dI1/dlambda + W_2 dI2/dlambda; (lambda^n - 1) cancels analytically against both
        if n == 2:
            i1 = i2 = lam**2 + lam**-2 + 1.0
            di1_over = di2_over = 2.0 * (lam**2 + 1.0) / lam**3  # (dI/dlam) / (lam^2 - 1)
        else:
            i1, i2 = 2.0 * lam**2 + lam**-4, lam**4 + 2.0 * lam**-2
            di1_over = 4.0 * (lam**3 + 1.0) / lam**5  # (dI1/dlam) / (lam^3 - 1)
            di2_over = 4.0 * (lam**3 + 1.0) / lam**3  # (dI2/dlam) / (lam^3 - 1)
        return material.dW_dI1(i1, i2, 1.0) * di1_over + material.dW_dI2(i1, i2, 1.0) * di2_over

    value, _ = quad(integrand, lam_a, 1.0, epsabs=1e-13, epsrel=1e-12)
    return -value
