"""The compressed block with a crease at X = 0 (paper Fig. 4), half-model.

Reference domain, in units of the block size H: the rectangle ``0 <= X <= W, -D <= Y <= 0`` with
``W = H/2`` (the whole block, both halves, is ``H`` wide) and ``D = H`` deep. The top surface ``Y = 0``
is split at ``X_C`` (the reference length of the fold):

* ``fold``: ``0 <= X <= X_C``, the part of the free surface that lies on the symmetry line x = 0 in
  the creased state (the self-contact T-C). T is the corner ``(0, 0)``, C the vertex ``(X_C, 0)``;
* ``top``: ``X_C <= X <= W``, the free surface beyond C;
* ``axis``: ``X = 0``, the symmetry line below T (u_x = 0);
* ``wall``: ``X = W``, the side wall that imposes the compression (u_x = (lambda - 1) W, frictionless);
* ``bottom``: ``Y = -D`` (u_y = 0, frictionless).

The fold solution (SP) maps the reference corner T (90 degrees) onto a straight line (180 degrees):
the ``fold`` edge goes onto the symmetry line above T, the ``axis`` stays below it. The mesh is graded
towards both singular points: element size ``tip_size * X_C`` at T (bounded F, logarithmic pressure)
and ``cusp_size * X_C`` at C (the cusp, ``y ~ x^(2/3)``); ``fold_size * X_C`` along T-C; an isotropic
layer under the whole top surface, of elements of size ``layer_size * X_C`` out to ``layer_width * X_C``
and graded beyond (size and depth growing in proportion to X); netgen's ``grading`` in between.
"""

from __future__ import annotations

from dataclasses import dataclass

import netgen.occ as occ
import ngsolve as ngs

from crease.errors import ConfigError
from crease.geometry.grading import FoldGrading, surface_layer


@dataclass(frozen=True, kw_only=True)
class BlockDomain:
    """Reference half-block in units of H: half-width W, depth D, reference fold length X_C."""

    fold_reference_length: float = 0.0044
    half_width: float = 0.5
    depth: float = 1.0

    @property
    def tip(self) -> tuple[float, float]:
        """Reference position of the fold tip T (the corner of the half-model)."""
        return (0.0, 0.0)

    @property
    def cusp(self) -> tuple[float, float]:
        """Reference position of C, the end of the self-contact."""
        return (self.fold_reference_length, 0.0)

    @property
    def area(self) -> float:
        """Reference area of the whole block (both halves), in H^2."""
        return 2.0 * self.half_width * self.depth

    def validate(self) -> None:
        xc, w, d = self.fold_reference_length, self.half_width, self.depth
        if not (xc > 0 and w > 0 and d > 0):
            raise ConfigError(f"block: X_C, W and D must be > 0 (got {xc}, {w}, {d})")
        if not xc < 0.5 * w:
            raise ConfigError(f"block: the fold reference length {xc:g} must be below half the half-width {w:g}")


def block_mesh(domain: BlockDomain, grading: FoldGrading) -> ngs.Mesh:
    """Mesh of the half-block, graded towards T and C and under the surface (``crease.geometry.grading``;
    sizes in units of X_C, ``max_size`` in H)."""
    domain.validate()
    w, d = domain.half_width, domain.depth
    layer = surface_layer(domain.fold_reference_length, top=0.0, width=w, options=grading, max_depth=0.5 * d)
    wp = occ.WorkPlane()
    wp.MoveTo(0, -d).LineTo(w, -d, "bottom")
    for x, y, name in layer.body_top():
        wp.LineTo(x, y, name)
    wp.LineTo(0, -d, "axis")
    shape = occ.Glue([wp.Face(), *layer.faces])
    layer.grade(shape)
    geo = occ.OCCGeometry(shape, dim=2)
    return ngs.Mesh(geo.GenerateMesh(mp=layer.meshing_parameters()))
