"""Plane-strain and axisymmetric kinematics: deformation gradient, invariants and measures.

Reference coordinates (X, Y) are (x, y) in plane strain and (r, z) in axisymmetry, with the symmetry
axis at X = 0. Lengths are in units of ell. The out-of-plane stretch is 1 in plane strain and the hoop
stretch (X + u_x)/X in axisymmetry.
"""

from __future__ import annotations

import math
from typing import Literal

import ngsolve as ngs

Geometry = Literal["plane", "axisym"]


def in_plane_gradient(ux, uy):
    """The 2x2 in-plane deformation gradient F = I + grad u as an NGSolve matrix coefficient."""
    gx, gy = ngs.grad(ux), ngs.grad(uy)
    return ngs.CF((1 + gx[0], gx[1], gy[0], 1 + gy[1]), dims=(2, 2))


def out_of_plane_stretch(geometry: Geometry, ux):
    """lambda_3: 1 in plane strain, the hoop stretch (X + u_x)/X in axisymmetry."""
    if geometry == "plane":
        return ngs.CF(1.0)
    return 1 + ux / ngs.x


def invariants(F, lam3):
    """(I1, I2, J) of the 3D deformation gradient diag(F, lambda_3): I2 = det(F)^2 + lambda_3^2 |F|^2."""
    ff = ngs.InnerProduct(F, F)
    det = ngs.Det(F)
    return ff + lam3 * lam3, det * det + lam3 * lam3 * ff, det * lam3


def measure_weight(geometry: Geometry):
    """Weight that turns an integral over the half-model into one over the whole body.

    2 in plane strain (both halves, per unit depth), 2 pi X in axisymmetry (the body of revolution).
    """
    if geometry == "plane":
        return ngs.CF(2.0)
    return 2 * math.pi * ngs.x


def surface_weight(geometry: Geometry, ux):
    """The same for a boundary line: 2 (both halves) or 2 pi r with r = X + u_x the deformed radius."""
    if geometry == "plane":
        return ngs.CF(2.0)
    return 2 * math.pi * (ngs.x + ux)


def cofactor(F):
    """cof F = J F^-T of a 2x2 matrix, written without an inverse (Nanson: n da = cof F N dA)."""
    return ngs.CF((F[1, 1], -F[1, 0], -F[0, 1], F[0, 0]), dims=(2, 2))
