"""Observables of a solved state: d, kappa, the free-surface profile, monitors (det F, stretches).

All in units of ell (lengths) and mu (stresses). The tip curvature kappa is measured by a local fit of
the deformed surface parametrised by the reference coordinate X along the top boundary: by symmetry
x(X) = a1 X + a3 X^3 is odd and y(X) = y0 + b2 X^2 + b4 X^4 even, so the curvature at the axis is
kappa = 2 b2 / a1^2; a1 = dx/dX at the axis is the stretch of the surface at the tip. The window is
X <= X_w with x(X_w) = min(w_fit / kappa, 0.1 ell) (iterated to consistency, w_fit = 0.25), small
enough that the truncation error of the quartic is below 1e-4 relative (it scales as (kappa w)^4),
and the fit is declared unresolved if fewer than ``min_nodes`` surface nodes fall inside it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import ngsolve as ngs

FIT_WINDOW = 0.25  # window half-width, in units of the tip radius 1/kappa
MAX_WINDOW = 0.1  # ... but never wider than this (units of ell): a broad dimple is fitted locally
MIN_NODES = 6


def boundary_vertices(mesh: ngs.Mesh, name: str) -> np.ndarray:
    """Reference coordinates (n, 2) of the mesh vertices on boundary ``name``, sorted by X then Y."""
    idx = set()
    for el in mesh.Elements(ngs.BND):
        if el.mat == name:
            idx.update(v.nr for v in el.vertices)
    pts = np.array([mesh.vertices[i].point for i in sorted(idx)])
    order = np.lexsort((pts[:, 1], pts[:, 0]))
    return pts[order]


@dataclass(frozen=True)
class SurfaceSampler:
    """Evaluates the deformed free surface at fixed reference points X along y = H."""

    X: np.ndarray  # reference abscissae (vertices and edge midpoints), increasing from 0
    height: float
    vertex_X: np.ndarray  # reference abscissae of the mesh vertices on the top, for resolution checks

    @classmethod
    def for_mesh(cls, mesh: ngs.Mesh, height: float) -> "SurfaceSampler":
        xv = boundary_vertices(mesh, "top")[:, 0]
        mids = 0.5 * (xv[1:] + xv[:-1])
        quarter = np.concatenate([0.75 * xv[:-1] + 0.25 * xv[1:], 0.25 * xv[:-1] + 0.75 * xv[1:]])
        X = np.unique(np.concatenate([xv, mids, quarter]))
        return cls(X=X, height=height, vertex_X=xv)

    def deformed(self, mesh: ngs.Mesh, ux, uy) -> tuple[np.ndarray, np.ndarray]:
        """Deformed surface points (x, y) with y measured from the reference surface level."""
        pts = mesh(self.X, np.full_like(self.X, self.height))
        return self.X + ux(pts).ravel(), uy(pts).ravel()


def deflection(y_surface: np.ndarray) -> float:
    """d = -(displacement of the surface point on the axis), positive inward (down)."""
    return float(-y_surface[0])


class TipFit(NamedTuple):
    """The local fit at the tip: curvature kappa [1/ell], surface stretch lambda_tip = a1, resolution."""

    kappa: float
    stretch: float
    resolved: bool


def tip_curvature(X: np.ndarray, x: np.ndarray, y: np.ndarray, vertices: np.ndarray,
                  *, window: float = FIT_WINDOW, min_nodes: int = MIN_NODES) -> TipFit:
    """Tip curvature kappa = 2 b2 / a1^2 and tip stretch a1 from odd/even fits of x(X), y(X).

    ``resolved`` is False if the window holds fewer than ``min_nodes`` mesh vertices (the tip is then
    not resolved by the mesh and kappa is a lower bound).
    """
    # Start from the widest window and shrink it to the tip radius: a window of a few mesh nodes
    # would measure mesh-scale ripples at the tip, not the furrow's curvature.
    kappa = None
    n_win = max(8, min_nodes)
    for _ in range(30):
        width = MAX_WINDOW if kappa is None else min(window / kappa, MAX_WINDOW)
        sel = np.nonzero(x <= width)[0]
        if sel.size < n_win:
            sel = np.arange(min(n_win, X.size))
        Xs, xs, ys = X[sel], x[sel], y[sel]
        A = np.column_stack([Xs, Xs**3])
        a1, _ = np.linalg.lstsq(A, xs, rcond=None)[0]
        B = np.column_stack([np.ones_like(Xs), Xs**2, Xs**4])
        _, b2, _ = np.linalg.lstsq(B, ys, rcond=None)[0]
        new = 2.0 * b2 / a1**2
        if not np.isfinite(new) or new <= 0:
            return TipFit(float("nan"), float(a1), False)
        if kappa is not None and abs(new - kappa) <= 1e-10 * abs(new):
            kappa = new
            break
        kappa = new
    w_ref = X[np.nonzero(x <= min(window / kappa, MAX_WINDOW))[0]].max(initial=0.0)
    resolved = int(np.count_nonzero(vertices <= w_ref)) >= min_nodes
    return TipFit(float(kappa), float(a1), resolved)


def surface_stretch(X: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Stretch of the free surface along itself between consecutive sample points, ds / dS."""
    return np.hypot(np.diff(x), np.diff(y)) / np.diff(X)
