r"""The fold T-C of a crease: where it is, how long it is, and how the solution behaves at its two ends.

Conventions (paper Fig. 4): half-model ``x >= 0``; the reference fold is the segment
``0 <= X <= X_C`` of the top surface ``Y = 0``; T is the corner ``(0, 0)`` and goes to ``(0, y_T)``; C
goes to ``(0, y_C)`` on the symmetry line; the fold length is ``L = y_C - y_T``. Above C the free surface
leaves the line as a cusp, ``y - y_C = (a x)^{2/3}`` (x from the symmetry line, y from C, up positive).

Near T the solution must approach the exact fold solution (SP), ``theta = 2 Theta, r = R/sqrt2,
p = -(3 mu/2) ln r + const`` (``crease.theory.fold_solution``): principal stretches ``sqrt2, 1/sqrt2``
everywhere in a neighbourhood of T, and along the fold ``dy/dX = 1/sqrt2``. In this package the
formulation does *not* impose (SP): the reference corner T with the fold pinned to the symmetry line
(bilateral, frictionless) is resolved by a mesh graded towards T, and :func:`tip_fields` measures how
the computed stretches and pressure approach (SP) as R -> 0 (docs/crease.md, "The fold tip T").

Everything here reads a solved creased model (the block's ``CreaseModel``, the inclusion's
``InclusionCrease``): its ``mesh``, ``state``, ``residual()``, the contact surfaces ``contact`` (u_x) and
``contact_y`` on ``fold|top``, ``fold_reference_length`` X_C, ``surface_height`` (the reference height
of the surface) and ``mesh_options.cusp_size``; lengths are in the model's unit, tractions in mu.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class FoldObservables:
    """T, C, L, the profile above C and the contact traction along T-C of one state (units H, mu).

    ``profile_x, profile_y``: free-surface nodes beyond C, x from the symmetry line, y from C (up).
    ``traction_y``: height of fold nodes above T (deformed); ``traction_distance``: ``y_C - y`` (distance
    to C along the fold); ``traction``: normal contact pressure (Cauchy, per deformed length, compressive
    positive); ``traction_nominal``: the same per reference length. Sorted from T to C.
    """

    y_T: float
    y_C: float
    x_C: float
    fold_length: float
    profile_x: np.ndarray
    profile_y: np.ndarray
    traction_y: np.ndarray
    traction_distance: np.ndarray
    traction: np.ndarray
    traction_nominal: np.ndarray


def surface_nodes(model, vec=None):
    """Reference X and deformed (x, y) of every node (vertices and edge midpoints) of fold + top, sorted."""
    c = model.contact
    vec = model.state.vec.FV().NumPy() if vec is None else vec
    ux_v = vec[c.vertex_dofs + c.offset]
    cy = model.contact_y
    uy_v = vec[cy.vertex_dofs + cy.offset]
    ea, eb = c.edge_vertices[:, 0], c.edge_vertices[:, 1]
    bx = np.where(c.edge_bubbles >= 0, vec[np.maximum(c.edge_bubbles, 0) + c.offset], 0.0)
    by = np.where(cy.edge_bubbles >= 0, vec[np.maximum(cy.edge_bubbles, 0) + cy.offset], 0.0)
    ux_m = 0.5 * (ux_v[ea] + ux_v[eb]) - bx / 8.0
    uy_m = 0.5 * (uy_v[ea] + uy_v[eb]) - by / 8.0
    X = np.concatenate([c.vertex_X, c.mid_X])
    x = X + np.concatenate([ux_v, ux_m])
    y = model.surface_height + np.concatenate([uy_v, uy_m])
    o = np.argsort(X, kind="stable")
    return X[o], x[o], y[o]


def fold_observables(model, residual=None) -> FoldObservables:
    """Positions of T and C, L, the profile above C and the normal traction along T-C."""
    xc = model.fold_reference_length
    X, x, y = surface_nodes(model)
    tol = 1e-12 * max(xc, 1e-300)
    iT = int(np.argmin(np.abs(X)))
    iC = int(np.argmin(np.abs(X - xc)))
    y_T, y_C, x_C = float(y[iT]), float(y[iC]), float(x[iC])
    beyond = X > xc + tol
    px, py = x[beyond], y[beyond] - y_C
    # traction: nominal (per reference length) nodal values of the multiplier field, then per deformed length
    res = model.residual() if residual is None else residual
    tv, tm = model.contact.nodal_tractions(res)
    c = model.contact
    Xn = np.concatenate([c.vertex_X, c.mid_X])
    tn = np.concatenate([tv, tm])
    on = Xn <= xc + tol
    o = np.argsort(Xn[on])
    Xf, tf = Xn[on][o], tn[on][o]
    yf = np.interp(Xf, X, y)
    dydX = np.gradient(yf, Xf)
    t_cauchy = tf / np.where(dydX > 0, dydX, np.nan)
    return FoldObservables(
        y_T=y_T, y_C=y_C, x_C=x_C, fold_length=y_C - y_T, profile_x=px, profile_y=py,
        traction_y=yf - y_T, traction_distance=y_C - yf, traction=t_cauchy, traction_nominal=tf)


def edge_intensity_fit(s, t, s_min: float, s_max: float) -> tuple[float, float, float]:
    r"""Least-squares fit of the traction next to the end C of a bilateral contact zone,
    :math:`t(s) = K s^{-1/2} + A s^{1/2} + B s^{3/2}` over ``s_min < s < s_max`` (s the distance to C).

    ``K`` is the edge-singularity intensity (stress times length^1/2): ``K = 0`` is the Signorini
    (equilibrium) end of contact, ``K > 0`` a contact that would extend (penetration beyond C),
    ``K < 0`` one that would recede (tension at C). Returns ``(K, A, B)``.
    """
    s = np.asarray(s, dtype=float)
    t = np.asarray(t, dtype=float)
    w = (s > s_min) & (s < s_max)
    if w.sum() < 4:
        raise ValueError(f"edge_intensity_fit: {int(w.sum())} points in ({s_min:g}, {s_max:g}), need >= 4")
    a = np.column_stack([s[w] ** -0.5, s[w] ** 0.5, s[w] ** 1.5])
    coef, *_ = np.linalg.lstsq(a, t[w], rcond=None)
    return float(coef[0]), float(coef[1]), float(coef[2])


def _edge_window(model, window):
    """Distances to C of the fold's contact nodes (vertices, midpoints) and the mask of the fit window."""
    xc = model.fold_reference_length
    c = model.contact
    s = xc - np.concatenate([c.vertex_X, c.mid_X])
    h_c = model.mesh_options.cusp_size * xc
    w = (s > window[0] * h_c) & (s < window[1] * xc)
    if w.sum() < 4:
        raise ValueError(f"edge intensity: {int(w.sum())} fold nodes in the fit window, need >= 4")
    return s, w


def edge_intensity(model, *, window: tuple[float, float] = (3.0, 0.2)) -> float:
    """K at C of a solved bilateral fold (units mu H^1/2): :func:`edge_intensity_fit` of the nominal
    traction at the fold's vertices and midpoints, from ``window[0]`` elements at C to ``window[1] X_C``."""
    s, w = _edge_window(model, window)
    tv, tm = model.contact.nodal_tractions(model.residual())
    t = np.concatenate([tv, tm])
    return edge_intensity_fit(s[w], t[w], -np.inf, np.inf)[0]


def edge_intensity_functional(model, *, window: tuple[float, float] = (3.0, 0.2)) -> np.ndarray:
    """The vector ``a`` (over the u_x DOFs) with ``K = a . R``, R the residual: K of
    :func:`edge_intensity` is linear in the residual, which is what a bordered Newton solve for
    ``K = 0`` needs."""
    s, w = _edge_window(model, window)
    a = np.column_stack([s[w] ** -0.5, s[w] ** 0.5, s[w] ** 1.5])
    weights = np.zeros(s.size)
    weights[w] = np.linalg.pinv(a)[0]
    return model.contact.traction_functional_of_nodes(weights)


def edge_release_rate(model, *, inner: float = 0.05, outer: float = 0.4) -> float:
    r"""G_C = -dE/dX_C at fixed load: the energy released per unit reference advance of C along the
    surface (the contact grown), whole body, units mu H (energy per unit depth and reference length).

    The equivalent domain integral of the configurational (Eshelby) stress Sigma = W I - F^T P of the
    mixed density W (P = dW/dF, NGSolve's symbolic derivative),
    :math:`G_C = -\int \Sigma_{1J}\, \partial_J q \, dA`, with q = 1 within ``inner`` X_C of C, 0 beyond
    ``outer`` X_C (a cosine between, interpolated in P2). The faces add nothing: the free one is
    traction-free, and on the frictionless fold the traction is normal to the symmetry line while
    F e_X runs along it. Bilateral contact grown can only raise the energy, so G_C <= 0; G_C = -c K^2
    with K the edge intensity, 0 at the Signorini end (K = 0). Plane strain only.
    """
    import math

    import ngsolve as ngs

    from crease.fe.kinematics import in_plane_gradient, invariants, measure_weight
    from crease.fe.materials import mixed_energy_density

    body = model.body
    if body.geometry != "plane":
        raise ValueError("edge_release_rate: plane strain only")
    if not 0 < inner < outer < 1:
        raise ValueError(f"edge_release_rate: need 0 < inner < outer < 1 (got {inner:g}, {outer:g})")
    ux, uy, p = model.state.components[:3]
    F = in_plane_gradient(ux, uy)
    W = mixed_energy_density(body.material, *invariants(F, ngs.CF(1.0)), p)
    P = W.Diff(F)
    xc = model.fold_reference_length
    r1, r2 = inner * xc, outer * xc
    r = ngs.sqrt((ngs.x - xc) ** 2 + (ngs.y - model.surface_height) ** 2)
    q = ngs.IfPos(r1 - r, 1.0, ngs.IfPos(r - r2, 0.0, 0.5 * (1.0 + ngs.cos(math.pi * (r - r1) / (r2 - r1)))))
    qh = ngs.GridFunction(ngs.H1(model.mesh, order=2))
    qh.Set(q)
    gq = ngs.grad(qh)
    FtP = F.trans * P
    sigma_1 = (W - FtP[0, 0], -FtP[0, 1])  # the first row of Sigma
    integrand = -(sigma_1[0] * gq[0] + sigma_1[1] * gq[1]) * measure_weight("plane")
    return float(ngs.Integrate(integrand, model.mesh, order=8))


@dataclass
class TipFields:
    """Stretches and pressure of the computed state along a ray from T, against (SP).

    ``R``: reference distance from T; ``r``: deformed distance ((SP): R/sqrt2); ``theta``: deformed polar
    angle from the downward vertical ((SP): 2 Theta); ``stretches``: (n, 2) principal stretches
    (descending; (SP): sqrt2, 1/sqrt2); ``pressure``: solid pressure p; ``log_offset``: ``p + (3/2) ln r``
    (constant for (SP)); ``fold_stretch``: ``dy/dX`` along the fold at the same R (SP: 1/sqrt2).
    """

    R: np.ndarray
    r: np.ndarray
    theta: np.ndarray
    stretches: np.ndarray
    pressure: np.ndarray
    log_offset: np.ndarray
    fold_stretch: np.ndarray


def tip_fields(model, R, *, angle: float = np.pi / 4) -> TipFields:
    """Evaluate F (principal stretches) and p on the ray at polar ``angle`` (Theta from the downward
    vertical, as in ``crease.theory.fold_solution``) at reference distances ``R`` from T."""
    import ngsolve as ngs

    R = np.asarray(R, dtype=float)
    X, Y = R * np.sin(angle), model.surface_height - R * np.cos(angle)
    ux, uy, p = (model.state.components[i] for i in range(3))
    mesh = model.mesh
    pts = mesh(X, Y)
    gx = np.array(ngs.grad(ux)(pts)).reshape(-1, 2)
    gy = np.array(ngs.grad(uy)(pts)).reshape(-1, 2)
    F = np.empty((R.size, 2, 2))
    F[:, 0, 0], F[:, 0, 1] = 1 + gx[:, 0], gx[:, 1]
    F[:, 1, 0], F[:, 1, 1] = gy[:, 0], 1 + gy[:, 1]
    s = np.linalg.svd(F, compute_uv=False)
    pv = np.array(p(pts)).ravel()
    xd = X + np.array(ux(pts)).ravel()
    yd = Y + np.array(uy(pts)).ravel()
    y_T = fold_observables(model).y_T
    r = np.hypot(xd, yd - y_T)
    theta = np.arctan2(xd, y_T - yd)
    Xs, _, ys = surface_nodes(model)
    fold_stretch = np.interp(R, Xs[1:], np.diff(ys) / np.diff(Xs)) if Xs.size > 1 else np.full(R.size, np.nan)
    return TipFields(R=R, r=r, theta=theta, stretches=s, pressure=pv, log_offset=pv + 1.5 * np.log(r),
                     fold_stretch=fold_stretch)
