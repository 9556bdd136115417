"""The layer across its thickness: a 1D mesh of the reference layer 0 <= Y <= 1 (units of H), graded
towards the free surface where a short-wavelength mode lives.

Boundaries: ``base`` (Y = 0, bonded to the rigid substrate) and ``surface`` (Y = 1, free).
"""

from __future__ import annotations

import numpy as np


def layer_nodes(kh: float, elements: int) -> np.ndarray:
    """Node heights Y (units of H), bottom to top: the depth 1 - Y = (e^(beta s) - 1)/(e^beta - 1) on a
    uniform s, with beta = ln(1 + 2 kH).

    The elements grow geometrically with the depth, from (1/(2k)) beta/n at the surface (a few per decay
    length lambda^2/k of the fast part of the mode) to about (1 + 1/(2kH)) beta/n H at the base; a thin
    layer (kH -> 0) gets a uniform mesh.
    """
    s = np.linspace(0.0, 1.0, elements + 1)
    beta = np.log1p(2.0 * kh)
    depth = np.expm1(beta * s) / np.expm1(beta)
    return np.clip(1.0 - depth[::-1], 0.0, 1.0)


def layer_mesh(kh: float, elements: int):
    """The NGSolve 1D mesh of :func:`layer_nodes`, boundaries ``base`` and ``surface``."""
    import ngsolve as ngs
    from netgen.meshing import Element0D, Element1D, MeshPoint, Pnt
    from netgen.meshing import Mesh as NetgenMesh

    m = NetgenMesh(dim=1)
    points = [m.Add(MeshPoint(Pnt(float(y), 0.0, 0.0))) for y in layer_nodes(kh, elements)]
    for a, b in zip(points[:-1], points[1:]):
        m.Add(Element1D([a, b], index=1))
    m.Add(Element0D(points[0], index=1))
    m.Add(Element0D(points[-1], index=2))
    m.SetBCName(0, "base")
    m.SetBCName(1, "surface")
    return ngs.Mesh(m)
