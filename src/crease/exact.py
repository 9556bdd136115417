"""Closed-form solutions used to verify the solver.

Cavity in an infinite incompressible neo-Hookean medium, deflated (or inflated) from radius A to a,
traction-free at infinity. Incompressibility fixes the deformation, r^n - a^n = R^n - A^n (n = 2 for a
cylindrical cavity in plane strain, n = 3 for a spherical one), with hoop stretch lambda = r / R; the
radial equilibrium d sigma_rr/dr + (n - 1)(sigma_rr - sigma_tt)/r = 0 integrated from a to infinity
gives the cavity pressure P = -sigma_rr(a):

plane strain:   P / mu = ln(a/A) + (1 - (A/a)^2) / 2
spherical:      P / mu = 5/2 - 2 A/a - (A/a)^4 / 2
"""

from __future__ import annotations

import numpy as np


def cavity_pressure(volume_fraction, geometry: str):
    """Cavity pressure P/mu (positive pushes outwards) at V/V0 = ``volume_fraction``."""
    v = np.asarray(volume_fraction, dtype=float)
    if geometry == "plane":
        s = np.sqrt(v)  # a / A
        return np.log(s) + 0.5 * (1.0 - s**-2)
    if geometry == "axisym":
        s = np.cbrt(v)
        return 2.5 - 2.0 / s - 0.5 / s**4
    raise ValueError(f"geometry must be 'plane' or 'axisym' (got {geometry!r})")
