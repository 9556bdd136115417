"""Energy terms of the Lagrangian, as NGSolve coefficient functions of the trial functions.

Every term is per unit reference area (or length) of the half-model and already carries the weight that
turns it into a whole-body quantity (``crease.fe.kinematics.measure_weight``): 2 in plane strain (both
halves, per unit depth), 2 pi X in axisymmetry. Units: lengths in the scenario's unit, stresses in mu.
"""

from __future__ import annotations

import math

import ngsolve as ngs

from crease.fe.kinematics import (Geometry, cofactor, in_plane_gradient, invariants, measure_weight,
                                  out_of_plane_stretch, surface_weight)
from crease.fe.materials import Material, mixed_energy_density


def bulk_density(geometry: Geometry, material: Material, ux, uy, p):
    """The material's mixed density (e.g. W(I1, I2) - p (J - 1)) times the whole-body weight, p the solid
    pressure."""
    F = in_plane_gradient(ux, uy)
    return mixed_energy_density(material, *invariants(F, out_of_plane_stretch(geometry, ux)), p) \
        * measure_weight(geometry)


def boundary_gradient(ux, uy):
    """F = I + grad u evaluated on a boundary (``Trace`` of the gradients)."""
    gx, gy = ngs.grad(ux).Trace(), ngs.grad(uy).Trace()
    return ngs.CF((1 + gx[0], gx[1], gy[0], 1 + gy[1]), dims=(2, 2))


def deformed_line_element(ux, uy):
    """|F t| on a boundary: deformed length per reference length along it."""
    t = ngs.specialcf.tangential(2)
    ft = boundary_gradient(ux, uy) * t
    return ngs.sqrt(ft * ft)


def surface_energy_density(geometry: Geometry, gamma, ux, uy):
    """gamma times the deformed area of a boundary, whole body (gamma a number or an ``ngs.Parameter``)."""
    return gamma * deformed_line_element(ux, uy) * surface_weight(geometry, ux)


def enclosed_volume_density(geometry: Geometry, ux, uy, normal):
    """Boundary density whose integral over a closed wall is the volume it encloses (whole body).

    Plane: V = -int phi . cof(F) N dS (twice the half-model area, 1/2 oint phi . n);
    axisymmetric: V = -(2 pi / 3) int r phi . cof(F) N dS, with phi = X + u the deformed position and N
    the body's outward normal on the wall (pointing into the enclosed region). Lines on the axis or a
    symmetry plane contribute nothing (phi . n = 0 there).
    """
    phi = ngs.CF((ngs.x + ux, ngs.y + uy))
    flux = phi * (cofactor(boundary_gradient(ux, uy)) * normal)
    if geometry == "plane":
        return -flux
    return -(2 * math.pi / 3) * (ngs.x + ux) * flux
