"""The liquid-inclusion slab, half-model with the symmetry axis at X = 0.

Reference domain, in units of ell: the rectangle [0, W] x [0, H] minus the disk of radius R centred on
the axis at height c, with H = 1 + c + R so that the top of the inclusion lies a distance 1 (= ell) below
the free surface. Boundary names: ``top`` (free surface), ``axis`` (symmetry line), ``bottom`` and
``wall`` (bonded), ``inclusion`` (the cavity wall). The mesh is graded towards the tip, the point
(0, H) where the furrow forms: element size ``tip_size`` there, ``surface_size`` along the top within
``refine_width`` of the axis, and netgen's grading in between; and towards the foot of the inclusion
on the bottom (a stress singularity) with ``corner_size``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import netgen.occ as occ
import numpy as np
import ngsolve as ngs

from crease.errors import ConfigError
from crease.geometry.grading import FoldGrading, surface_layer


@dataclass(frozen=True, kw_only=True)
class InclusionDomain:
    """Reference geometry in units of ell: radius R, centre height c, half-width W."""

    radius: float
    center_height: float = 0.0
    half_width: float = 6.25

    @property
    def thickness(self) -> float:
        """Gel thickness H = ell + c + R (in units of ell)."""
        return 1.0 + self.center_height + self.radius

    @property
    def tip(self) -> tuple[float, float]:
        """Reference position of the furrow tip, on the axis at the free surface."""
        return (0.0, self.thickness)

    def inclusion_volume(self, axisymmetric: bool) -> float:
        """Reference volume of the whole inclusion (area per unit depth in plane strain), in ell^2 or
        ell^3; the part of the disk below the container bottom is cut off."""
        r, c = self.radius, self.center_height
        if axisymmetric:
            # sphere minus the cap below y = 0 (cap height r - c when c < r)
            full = 4.0 / 3.0 * math.pi * r**3
            if c >= r:
                return full
            hc = r - c
            return full - math.pi * hc**2 * (3 * r - hc) / 3.0
        full = math.pi * r**2
        if c >= r:
            return full
        # circle minus the segment below y = 0
        theta = 2.0 * math.acos(c / r)
        return full - 0.5 * r**2 * (theta - math.sin(theta))

    def wall_midpoints(self, a, b, mids):
        """The chord midpoints ``mids`` of the edges a-b, with those of the inclusion wall's edges (both ends
        on the circle) moved onto the circle (where the curved mesh has them)."""
        c = np.array([0.0, self.center_height])
        on = (np.abs(np.hypot(*(a - c).T) - self.radius) < 1e-9 * self.radius) & \
             (np.abs(np.hypot(*(b - c).T) - self.radius) < 1e-9 * self.radius)
        out = mids.copy()
        d = mids[on] - c
        out[on] = c + d * (self.radius / np.hypot(d[:, 0], d[:, 1]))[:, None]
        return out

    def validate(self) -> None:
        if not self.radius > 0:
            raise ConfigError(f"radius must be > 0 (got {self.radius})")
        if not self.center_height > -self.radius:
            raise ConfigError(
                f"center height must be > -radius so that the inclusion is inside the gel "
                f"(got c/ell = {self.center_height}, R/ell = {self.radius})"
            )
        if not self.half_width > 1.2 * self.radius:
            raise ConfigError(
                f"half-width must exceed 1.2 x radius so that the inclusion is clear of the side "
                f"wall (got W/ell = {self.half_width}, R/ell = {self.radius})"
            )


def inclusion_mesh(
    domain: InclusionDomain,
    *,
    tip_size: float = 1e-3,
    surface_size: float = 0.02,
    refine_width: float = 0.5,
    inclusion_size: float | None = None,
    corner_size: float | None = None,
    max_size: float | None = None,
    grading: float = 0.25,
    order: int = 2,
    surface_layer: float = 0.0,
) -> ngs.Mesh:
    """Mesh of the reference domain, curved to ``order`` on the inclusion wall (all sizes in ell).

    With ``surface_layer > 0`` the refined band is an isotropic layer of that depth (elements of
    ``surface_size`` all through it) instead of a refined edge whose elements grow into the gel."""
    domain.validate()
    w, h, r, c = domain.half_width, domain.thickness, domain.radius, domain.center_height
    xs = min(refine_width, 0.5 * w)
    wp = occ.WorkPlane()
    wp.MoveTo(0, 0).LineTo(w, 0, "bottom").LineTo(w, h, "wall").LineTo(xs, h, "top")
    wp.LineTo(0, h, "top").LineTo(0, 0, "axis")
    face = wp.Face()
    disk = occ.Circle((0, c), r).Face()
    disk.edges.name = "inclusion"
    shape = face - disk
    if surface_layer > 0:
        if not surface_layer < 0.5 * (h - (c + r)):
            raise ConfigError(f"surface layer depth {surface_layer:g} must be below half the gap above the inclusion")
        wl = occ.WorkPlane().MoveTo(0, h - surface_layer).LineTo(xs, h - surface_layer).LineTo(xs, h)
        layer = wl.LineTo(0, h, "top").LineTo(0, h - surface_layer, "axis").Face()
        layer.maxh = surface_size
        shape = occ.Glue([shape - layer, layer])
    if inclusion_size is None:
        inclusion_size = min(0.05, 0.05 * r * math.pi)
    for edge in shape.edges:
        if edge.name == "top" and edge.center.x < xs:
            edge.maxh = surface_size
        elif edge.name == "inclusion":
            edge.maxh = inclusion_size
    shape.vertices.Nearest((0.0, h, 0.0)).maxh = tip_size
    if c < r and corner_size is not None:
        # The foot of the inclusion on the bonded bottom is a corner with singular stresses. Grading
        # towards it is optional: under suction the elements at the foot invert, and the finer they
        # are the earlier (docs/furrow.md), so by default the foot keeps the wall's element size.
        foot = math.sqrt(r * r - c * c)
        shape.vertices.Nearest((foot, 0.0, 0.0)).maxh = corner_size
    if max_size is None:
        max_size = min(0.5, 0.25 * h)
    geo = occ.OCCGeometry(shape, dim=2)
    mesh = ngs.Mesh(geo.GenerateMesh(maxh=max_size, grading=grading))
    mesh.Curve(order)
    return mesh


def inclusion_crease_mesh(domain: InclusionDomain, fold_reference_length: float, grading: FoldGrading, *,
                          layer_extent: float = 3.0, inclusion_size: float | None = None,
                          order: int = 2) -> ngs.Mesh:
    """Mesh of the slab for a crease on the axis: the free surface split at X_C into ``fold`` and
    ``top``, graded towards T (the surface point on the axis) and C, with the surface layer of
    ``crease.geometry.grading`` out to ``layer_extent`` from the axis (sizes in units of X_C; ``max_size``
    and ``layer_extent`` in ell): beyond a few ell the furrow no longer compresses the surface."""
    domain.validate()
    w, h, r, c = domain.half_width, domain.thickness, domain.radius, domain.center_height
    layer = surface_layer(fold_reference_length, top=h, width=w, options=grading,
                          max_depth=0.5 * (h - (c + r)), extent=layer_extent)
    wp = occ.WorkPlane()
    wp.MoveTo(0, 0).LineTo(w, 0, "bottom")
    for x, y, name in layer.body_top():
        wp.LineTo(x, y, name)
    wp.LineTo(0, 0, "axis")
    disk = occ.Circle((0, c), r).Face()
    disk.edges.name = "inclusion"
    shape = occ.Glue([wp.Face() - disk, *layer.faces])
    if inclusion_size is None:
        inclusion_size = min(0.05, 0.05 * r * math.pi)
    for edge in shape.edges:
        if edge.name == "inclusion":
            edge.maxh = inclusion_size
    layer.grade(shape)
    mesh = ngs.Mesh(occ.OCCGeometry(shape, dim=2).GenerateMesh(mp=layer.meshing_parameters()))
    mesh.Curve(order)
    return mesh
