"""The compressed block with a crease at X = 0 (DESIGN.md section 2, paper Fig. 4), half-model.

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
from netgen.meshing import MeshingParameters, Pnt

from crease.errors import ConfigError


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


def block_mesh(domain: BlockDomain, *, tip_size: float = 1e-3, cusp_size: float = 1e-6,
               fold_size: float = 0.05, layer_size: float = 0.05, layer_depth: float = 0.2,
               layer_width: float = 10.0, max_size: float = 0.1, grading: float = 0.25) -> ngs.Mesh:
    """Mesh of the half-block; ``tip_size``, ``cusp_size``, ``fold_size``, ``layer_size``, ``layer_depth``
    and ``layer_width`` in units of X_C, ``max_size`` in units of H.

    The top is covered out to ``layer_width * X_C`` (at most the half-width) by a layer
    ``layer_depth * X_C`` deep meshed isotropically at ``layer_size * X_C``, and from there to the wall by
    a graded layer whose element size and depth grow in proportion to X. Why (docs/crease.md, items 5-12):
    next to the crease the free surface is compressed, and where the surface elements grow abruptly (the
    end of a refined band along the edge, or of a uniform layer) it creased at the mesh scale and every
    solve stopped there.
    """
    domain.validate()
    xc, w, d = domain.fold_reference_length, domain.half_width, domain.depth
    h0 = layer_size * xc
    dl = layer_depth * xc
    xl = min(layer_width * xc, w)
    # beyond xl the layer goes on to the wall, graded: element size h0 X / xl, depth dl X / xl
    dw = dl * w / xl
    if not 0.0 < dw < 0.5 * d:
        raise ConfigError(f"block: the surface layer depth {dw:g} at the wall must be in (0, D/2)")
    if not xl > xc:
        raise ConfigError(f"block: the surface layer must reach beyond C (layer width {xl:g} <= X_C {xc:g})")
    wp = occ.WorkPlane()
    wp.MoveTo(0, -d).LineTo(w, -d, "bottom").LineTo(w, -dw, "wall")
    if xl < w:
        wp.LineTo(xl, -dl)
    wp.LineTo(0, -dl).LineTo(0, -d, "axis")
    faces = [wp.Face()]
    wp = occ.WorkPlane()
    wp.MoveTo(0, -dl).LineTo(xl, -dl)
    if xl < w:
        wp.LineTo(xl, 0)
    else:
        wp.LineTo(w, 0, "wall")
    wp.LineTo(xc, 0, "top").LineTo(0, 0, "fold").LineTo(0, -dl, "axis")
    inner = wp.Face()
    inner.maxh = h0
    faces.append(inner)
    if xl < w:
        wp = occ.WorkPlane()
        wp.MoveTo(xl, -dl).LineTo(w, -dw).LineTo(w, 0, "wall").LineTo(xl, 0, "top").LineTo(xl, -dl)
        faces.append(wp.Face())
    shape = occ.Glue(faces)
    for edge in shape.edges:
        if edge.name == "fold":
            edge.maxh = fold_size * xc
    shape.vertices.Nearest((0.0, 0.0, 0.0)).maxh = tip_size * xc
    shape.vertices.Nearest((xc, 0.0, 0.0)).maxh = cusp_size * xc
    geo = occ.OCCGeometry(shape, dim=2)
    mp = MeshingParameters(maxh=max_size, grading=grading)
    # the graded part of the layer: element size h0 X / xl, on lines through its depth
    n_lines = max(2, int(round(layer_depth / layer_size)))
    x = xl
    while x < w * (1 - 1e-12):
        x1 = min(x * 1.25, w)
        for k in range(n_lines + 1):
            f = k / n_lines
            mp.RestrictHLine(Pnt(x, -f * dl * x / xl, 0.0), Pnt(x1, -f * dl * x1 / xl, 0.0), h0 * x / xl)
        x = x1
    return ngs.Mesh(geo.GenerateMesh(mp=mp))
