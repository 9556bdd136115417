"""Fits on a saved ``crease bend`` run: the crease strain, the face strain of the bent branch extrapolated
to a vanishing fold.

Along the bent branch the inner face's stretch ``lambda = 1 - eps`` (eps the face strain) at which the
crease of fold length L is in equilibrium follows the block's fold-length law,
``L = c sqrt(H (lambda_0 - lambda))`` (``crease.analysis.block.fold_length_vs_stretch_fit``); the crease
strain is ``1 - lambda_0``. A second fit, ``eps = eps_0 + a L + b L^2``, measures a term linear in L, the
first effect a gradient of the stretch across the fold could have (a crease of depth ~L samples material
less compressed than the face). A value the data do not determine is ``None`` with a ``reason``.
"""

from __future__ import annotations

import numpy as np

from crease.analysis.block import fold_length_vs_stretch_fit
from crease.theory.fits import undetermined_reason


def crease_strain_fit(fold_length, face_strain) -> dict:
    """The fold-length law on the bent branch (L in H, at least 4 creases): ``crease_strain`` = 1 - lambda_0
    and ``c``, or ``None`` with a ``reason``; ``gradient``: the fit ``eps_0 + a L + b L^2``."""
    L = np.asarray(fold_length, dtype=float)
    e = np.asarray(face_strain, dtype=float)
    ok = np.isfinite(L) & np.isfinite(e) & (L > 0)
    out = {"crease_strain": None, "crease_strain_err": None, "c": None, "c_err": None, "residual": None,
           "n_points": int(ok.sum()), "L_min": float(L[ok].min()) if ok.any() else None,
           "L_max": float(L[ok].max()) if ok.any() else None, "gradient": polynomial_fit(L[ok], e[ok])}
    if ok.sum() < 4:
        out["reason"] = f"crease strain not determined: {int(ok.sum())} creases on the bent branch (need 4)"
        return out
    law = fold_length_vs_stretch_fit(1.0 - e[ok], L[ok])
    out["residual"] = law["residual"]
    if law["stretch_0"] is None:
        out["reason"] = f"crease strain not determined: {law['reason']}"
        return out
    out.update(crease_strain=1.0 - law["stretch_0"], crease_strain_err=law["stretch_0_err"], c=law["c"],
               c_err=law["c_err"])
    return out


def polynomial_fit(L: np.ndarray, eps: np.ndarray) -> dict:
    """``eps = eps_0 + a L + b L^2`` by least squares with standard errors (``None`` below 4 points)."""
    keys = ("eps_0", "eps_0_err", "linear", "linear_err", "quadratic", "quadratic_err")
    if L.size < 4:
        return {**dict.fromkeys(keys), "reason": f"{L.size} creases (need 4)"}
    A = np.column_stack([np.ones(L.size), L, L**2])
    coef, *_ = np.linalg.lstsq(A, eps, rcond=None)
    r = eps - A @ coef
    cov = float(r @ r) / max(L.size - 3, 1) * np.linalg.inv(A.T @ A)
    err = np.sqrt(np.maximum(np.diag(cov), 0.0))
    out = dict(zip(keys, (float(coef[0]), float(err[0]), float(coef[1]), float(err[1]), float(coef[2]),
                          float(err[2]))))
    reason = undetermined_reason("eps_0", coef[0], err[0])
    if reason:
        out["reason"] = reason
    return out
