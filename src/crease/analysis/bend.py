"""Fits on a saved ``crease bend`` run: the crease strain, the face strain of the bent branch extrapolated
to a vanishing fold.

Along the bent branch the face strain ``eps(L)`` (units: L in H) of the inner face where the crease of
fold length L is in equilibrium is fitted by ``eps = eps_0 + a L + b L^2``: ``b L^2`` is the block's
fold-length law (``lambda_0 - lambda = L^2 / (c^2 H)``), ``a L`` the first effect of the bending gradient
across the fold (a crease of depth ~L samples material less compressed than the face). ``eps_0`` is the
crease strain. A value the data do not determine is ``None`` with a ``reason``.
"""

from __future__ import annotations

import numpy as np

from crease.theory.fits import undetermined_reason


def crease_strain_fit(fold_length, face_strain) -> dict:
    """``eps = eps_0 + a L + b L^2`` by least squares (at least 4 creases), with the standard errors;
    ``crease_strain`` = eps_0, or ``None`` with a ``reason``."""
    L = np.asarray(fold_length, dtype=float)
    e = np.asarray(face_strain, dtype=float)
    ok = np.isfinite(L) & np.isfinite(e) & (L > 0)
    out = {"crease_strain": None, "crease_strain_err": None, "linear": None, "linear_err": None,
           "quadratic": None, "quadratic_err": None, "residual": None, "n_points": int(ok.sum()),
           "L_min": float(L[ok].min()) if ok.any() else None, "L_max": float(L[ok].max()) if ok.any() else None}
    if ok.sum() < 4:
        out["reason"] = f"crease strain not determined: {int(ok.sum())} creases on the bent branch (need 4)"
        return out
    A = np.column_stack([np.ones(ok.sum()), L[ok], L[ok] ** 2])
    coef, *_ = np.linalg.lstsq(A, e[ok], rcond=None)
    r = e[ok] - A @ coef
    dof = max(ok.sum() - 3, 1)
    s2 = float(r @ r) / dof
    cov = s2 * np.linalg.inv(A.T @ A)
    err = np.sqrt(np.maximum(np.diag(cov), 0.0))
    out.update(crease_strain=float(coef[0]), crease_strain_err=float(err[0]), linear=float(coef[1]),
               linear_err=float(err[1]), quadratic=float(coef[2]), quadratic_err=float(err[2]),
               residual=float(np.sqrt(np.mean(r**2))))
    reason = undetermined_reason("crease strain", coef[0], err[0])
    if reason:
        out.update(crease_strain=None, crease_strain_err=None, reason=f"crease strain not determined: {reason}")
    return out
