"""Fits of the paper's scaling laws on a saved branch (``branch.nc``), simulation or experiment.

Everything here reads the dataset described in ``docs/run-directory.md`` and nothing else (no solver
internals), so a fit can be redone, or an experiment analysed, without re-solving. All results are
reported in units of the inclusion gap ``ell`` (``ds.attrs["ell"]``, metres in the file):

- tip-curvature divergence, paper eq. (1): ``kappa ell = k ((d_c - d)/ell)^-n``, fitted with ``n``
  free and with ``n = 2`` fixed (:func:`curvature_fits`);
- similarity collapse of the furrow profiles, paper eq. (4):
  ``y kappa^(1/2) = Phi(x kappa^(3/4); a)`` with one common opening parameter ``a``
  (:func:`similarity_fit`);
- fold length, paper eq. (2): ``L = c sqrt(ell (d - d0))`` on the creased steps
  (:func:`fold_length_vs_deflection_fit`);
- tip-stretch law (beyond the paper, ``docs/furrow.md``): ``(kappa ell)^(-1/2) = c (lambda_tip -
  lambda_*)``, the tip curvature against the stretch of the surface at the tip, and what it implies
  at the Biot stretch of that surface (:func:`tip_stretch_fit`; simulations, which know ``lambda_tip``).

Fit windows
-----------
Both the divergence law and the similarity form are asymptotic (valid as ``d -> d_c``, i.e. as the
tip sharpens), so by default only the sharp end of the branch is used:

- curvature: the usable steps whose ``kappa`` lies within the top ``kappa_decades`` (default 1)
  decade(s) of the largest measured ``kappa``; if that leaves fewer than ``MIN_WINDOW_POINTS``
  steps, the ``MIN_WINDOW_POINTS`` sharpest steps are used instead. A window in ``d/ell`` may be
  given explicitly.
- similarity: ``n_profiles`` steps spread evenly in ``log kappa`` over the same top decade; on each
  profile only the points with ``|xi| <= xi_max`` (default 5: the rounded tip and the crossover to
  the ``y = (a x)^(2/3)`` flanks, which is what constrains ``a``) **and** ``|x| <= x_max ell``
  (default 0.25: the local cusp expansion, paper eq. (3), is a Taylor expansion about the tip and
  holds only where ``x`` is small compared with the outer length ``ell``) enter the fit.

A step is *usable* if ``d`` and ``kappa`` are finite, ``kappa > 0``, it is not flagged unconverged
(variable ``converged``, if present) nor its curvature unresolved (``kappa_resolved``, if present),
it is not a crease (``fold_length > 0``, if present) and it does not lie beyond a minimum of V
(``past_volume_minimum``, if present: unstable under volume control, summarised apart by
:func:`beyond_volume_minimum_fit`).
"""

from __future__ import annotations

import logging
import math
from typing import Any

import numpy as np
import xarray as xr

from crease.errors import ConfigError
from crease.theory.exponents import biot_stretch, equibiaxial_biot_stretch
from crease.theory.fits import fit_curvature_divergence, fit_fold_length, fit_tip_stretch_law
from crease.theory.similarity import fit_similarity_family, rescale_profile, similarity_function

log = logging.getLogger(__name__)

#: The divergence law of paper eq. (1): kappa ell = k (d_c - d)^-2 (lengths in ell).
PAPER_EXPONENT = 2.0
#: Fewer usable points than this and a fit is not attempted (NaNs are returned).
MIN_FIT_POINTS = 4
#: The automatic curvature window is widened to at least this many of the sharpest steps.
MIN_WINDOW_POINTS = 6
#: Default width of the sharp end of the branch, in decades of kappa below the largest kappa.
KAPPA_DECADES = 1.0
#: Default similarity window: |xi| <= XI_MAX (xi = x kappa^(3/4), ell = 1) ...
XI_MAX = 5.0
#: ... and |x| <= X_MAX * ell (where the local cusp expansion about the tip holds).
X_MAX = 0.25
#: A profile with fewer points than this inside the similarity window is left out.
MIN_PROFILE_POINTS = 5
#: The tip-stretch law is asymptotic (a sharp tip): it is fitted on the steps with kappa ell >= this.
TIP_STRETCH_KAPPA_MIN = 1.0


# --------------------------------------------------------------------------------------------------
# selection of steps
# --------------------------------------------------------------------------------------------------


def branch_length_scale(ds: xr.Dataset) -> float:
    """The length unit ``ell`` [m] of a branch (dataset attribute ``ell``).

    Raises
    ------
    ConfigError
        If the attribute is missing or not a positive finite number.
    """
    try:
        ell = float(ds.attrs["ell"])
    except (KeyError, TypeError, ValueError):
        msg = "branch dataset: attribute 'ell' [m] (the length unit) is missing"
        raise ConfigError(msg) from None
    if not (math.isfinite(ell) and ell > 0):
        raise ConfigError(f"branch dataset: attribute 'ell' must be a positive length in m, "
                          f"got {ell}")
    return ell


def _step_values(ds: xr.Dataset, name: str) -> np.ndarray | None:
    """A per-step variable as a float array, or None if the dataset lacks it."""
    if name not in ds.variables:
        return None
    return np.asarray(ds[name].values, dtype=float).reshape(-1)


def _flag(ds: xr.Dataset, name: str) -> np.ndarray:
    """A per-step 0/1 flag as a boolean mask: True where set, all True if the variable is absent.

    Stored as bool or as a number (NaN counts as not set).
    """
    if name not in ds.variables:
        return np.ones(ds.sizes["step"], dtype=bool)
    flag = np.asarray(ds[name].values).reshape(-1)
    if flag.dtype == bool:
        return flag.copy()
    return np.nan_to_num(flag.astype(float), nan=0.0) != 0


def converged_steps(ds: xr.Dataset) -> np.ndarray:
    """Boolean mask over ``step``: False where the variable ``converged`` flags a failed step.

    All True if the dataset has no ``converged`` variable (an experiment). A missing (NaN) flag
    counts as unconverged.
    """
    return _flag(ds, "converged")


def beyond_volume_minimum(ds: xr.Dataset) -> np.ndarray:
    """Boolean mask over ``step``: the steps beyond the first minimum of V along the branch.

    Variable ``past_volume_minimum`` of the furrow solver (all False if absent: an experiment).
    Those states are unstable under volume control (the experiment jumps at the minimum of V).
    """
    if "past_volume_minimum" not in ds.variables:
        return np.zeros(ds.sizes["step"], dtype=bool)
    return _flag(ds, "past_volume_minimum")


def usable_steps(ds: xr.Dataset, *, include_unstable: bool = False) -> np.ndarray:
    """Boolean mask over ``step``: the furrow steps a fit of ``kappa`` may use.

    A step is usable if ``d`` and ``kappa`` are finite, ``kappa > 0``, the step is not flagged
    unconverged (variable ``converged``, when present), its curvature is not flagged unresolved
    (variable ``kappa_resolved`` of the furrow solver, when present: the tip-fit window held too
    few mesh nodes, so ``kappa`` is only a lower bound), it is not a crease (``fold_length > 0``,
    when present; a crease has no finite tip curvature) and, unless ``include_unstable``, it does
    not lie beyond a minimum of V (:func:`beyond_volume_minimum`): there ``d`` turns back while
    ``kappa`` keeps growing, so ``kappa(d)`` has two branches and the laws of the paper, fitted on
    both at once, would describe neither.
    """
    d = _step_values(ds, "d")
    kappa = _step_values(ds, "kappa")
    if d is None or kappa is None:
        raise ConfigError("branch dataset: variables 'd' and 'kappa' are required")
    ok = np.isfinite(d) & np.isfinite(kappa) & (kappa > 0)
    ok &= converged_steps(ds) & _flag(ds, "kappa_resolved")
    fold = _step_values(ds, "fold_length")
    if fold is not None:
        ok &= ~(np.nan_to_num(fold, nan=0.0) > 0)
    if not include_unstable:
        ok &= ~beyond_volume_minimum(ds)
    return ok


def unstable_usable_steps(ds: xr.Dataset) -> np.ndarray:
    """The steps beyond a minimum of V that would otherwise be usable (summarised apart, drawn apart)."""
    return usable_steps(ds, include_unstable=True) & beyond_volume_minimum(ds)


def sharp_end(kappa: np.ndarray, mask: np.ndarray, *, decades: float = KAPPA_DECADES,
              min_points: int = MIN_WINDOW_POINTS) -> np.ndarray:
    """Mask of the sharp end of a branch: ``kappa >= max(kappa) 10^-decades`` among ``mask``.

    If fewer than ``min_points`` steps qualify, the ``min_points`` steps with the largest ``kappa``
    (or all of ``mask``, if there are fewer) are taken instead.

    Parameters
    ----------
    kappa : ndarray
        Tip curvature per step (any unit).
    mask : ndarray of bool
        The usable steps (see :func:`usable_steps`).
    decades : float
        Width of the window in decades of ``kappa``.
    min_points : int
        Smallest number of steps in the window.
    """
    idx = np.flatnonzero(mask)
    out = np.zeros_like(mask, dtype=bool)
    if idx.size == 0:
        return out
    kmax = np.max(kappa[idx])
    top = idx[kappa[idx] >= kmax * 10.0 ** (-decades)]
    if top.size < min_points:
        top = idx[np.argsort(kappa[idx])[::-1][:min_points]]
    out[top] = True
    return out


def _window_mask(d_ell: np.ndarray, kappa: np.ndarray, usable: np.ndarray,
                 window: tuple[float, float] | None, decades: float) -> np.ndarray:
    """The steps of a curvature fit: an explicit ``window`` in ``d/ell``, or the sharp end."""
    if window is None:
        return sharp_end(kappa, usable, decades=decades)
    lo, hi = (float(w) for w in window)
    if not lo < hi:
        raise ConfigError(f"curvature window: need d_min/ell < d_max/ell, got [{lo}, {hi}]")
    return usable & (d_ell >= lo) & (d_ell <= hi)


def spread_in_log(values: np.ndarray, n: int) -> np.ndarray:
    """Indices of up to ``n`` distinct entries of ``values`` (> 0) spread evenly in ``log(values)``.

    The largest and smallest values are always included; each target ``log`` value on an even grid
    takes the nearest entry not yet taken. Returned sorted by increasing value.
    """
    values = np.asarray(values, dtype=float)
    if values.size <= n:
        return np.argsort(values)
    logv = np.log(values)
    free = np.ones(values.size, dtype=bool)
    picked = []
    for target in np.linspace(logv.min(), logv.max(), n):
        cand = np.flatnonzero(free)
        j = cand[np.argmin(np.abs(logv[cand] - target))]
        free[j] = False
        picked.append(j)
    picked = np.asarray(picked)
    return picked[np.argsort(values[picked])]


def profile_steps(ds: xr.Dataset, n_profiles: int = 8, *, decades: float = KAPPA_DECADES,
                  candidates: np.ndarray | None = None) -> np.ndarray:
    """Step indices of the profiles of the similarity collapse, sorted by increasing ``kappa``.

    Up to ``n_profiles`` usable steps (:func:`usable_steps`, or the mask ``candidates`` instead) that
    have a surface profile, spread evenly in ``log kappa`` over the sharp end of the branch
    (:func:`sharp_end` with ``decades``).
    """
    if "surface_x" not in ds.variables or "surface_y" not in ds.variables:
        return np.zeros(0, dtype=int)
    kappa = _step_values(ds, "kappa")
    sx = np.asarray(ds["surface_x"].transpose("step", ...).values, dtype=float)
    sy = np.asarray(ds["surface_y"].transpose("step", ...).values, dtype=float)
    has_profile = (np.sum(np.isfinite(sx) & np.isfinite(sy), axis=1) >= MIN_PROFILE_POINTS)
    ok = (usable_steps(ds) if candidates is None else np.asarray(candidates, dtype=bool)) & has_profile
    sharp = np.flatnonzero(sharp_end(kappa, ok, decades=decades, min_points=n_profiles))
    return sharp[spread_in_log(kappa[sharp], n_profiles)]


# --------------------------------------------------------------------------------------------------
# curvature divergence, paper eq. (1)
# --------------------------------------------------------------------------------------------------


def _nan_curvature(window: list[float], n_points: int) -> dict[str, Any]:
    keys = ("k", "k_err", "d_c", "d_c_err", "exponent", "exponent_err", "k_fixed_exponent",
            "d_c_fixed_exponent", "kappa_decades")
    out: dict[str, Any] = {k: math.nan for k in keys}
    out.update(n_points=0, n_window=n_points, window=window)
    return out


def curvature_fits(ds: xr.Dataset, *, window: tuple[float, float] | None = None,
                   kappa_decades: float = KAPPA_DECADES) -> dict[str, Any]:
    """Fit the divergence of the tip curvature, paper eq. (1), with ``n`` free and ``n = 2`` fixed.

    Model (lengths in units of ``ell``, so ``k`` is dimensionless whatever ``n``)::

        kappa ell = k ((d_c - d) / ell)^(-n)

    Parameters
    ----------
    ds : xarray.Dataset
        A branch (``d`` [m], ``kappa`` [1/m], attribute ``ell`` [m]; optional ``converged``,
        ``fold_length``).
    window : (float, float), optional
        ``(d_min/ell, d_max/ell)``: fit the usable steps with ``d`` in this range. By default the
        sharp end of the branch is fitted: the usable steps with ``kappa`` within ``kappa_decades``
        of the largest ``kappa`` (at least ``MIN_WINDOW_POINTS`` of the sharpest steps).
    kappa_decades : float
        Width of the automatic window in decades of ``kappa``.

    Returns
    -------
    dict
        ``k``, ``k_err``, ``d_c``, ``d_c_err`` (``d_c`` in units of ``ell``), ``exponent``,
        ``exponent_err`` (``n`` free); ``k_fixed_exponent``, ``d_c_fixed_exponent`` (``n = 2``);
        ``kappa_decades`` (``log10`` of the ``kappa`` range fitted), ``n_points`` (points the fit
        used: the theory fit drops > 4 sigma outliers), ``n_window`` (usable points in the window),
        ``window`` (``[d_min/ell, d_max/ell]`` of the window's points). All values are NaN if fewer
        than ``MIN_FIT_POINTS`` usable points lie in the window (the fit with ``n`` free needs one
        more: with exactly ``MIN_FIT_POINTS`` only the ``n = 2`` fit is made).
    """
    ell = branch_length_scale(ds)
    d_ell = _step_values(ds, "d") / ell
    kappa_ell = _step_values(ds, "kappa") * ell
    usable = usable_steps(ds)
    sel = _window_mask(d_ell, kappa_ell, usable, window, kappa_decades)
    n = int(np.count_nonzero(sel))
    if n == 0:
        span = [float(w) for w in window] if window is not None else [math.nan, math.nan]
    else:
        span = [float(np.min(d_ell[sel])), float(np.max(d_ell[sel]))]
    if n < MIN_FIT_POINTS:
        log.warning("curvature fit: only %d usable points in the window %s; need %d", n, span,
                    MIN_FIT_POINTS)
        return _nan_curvature(span, n)
    order = np.argsort(d_ell[sel])
    d_fit, k_fit = d_ell[sel][order], kappa_ell[sel][order]
    free = _divergence_fit(d_fit, k_fit, None)
    fixed = _divergence_fit(d_fit, k_fit, PAPER_EXPONENT)
    out = _nan_curvature(span, n)
    if free is not None:
        out.update(k=float(free.k), k_err=float(free.k_err), d_c=float(free.d_c),
                   d_c_err=float(free.d_c_err), exponent=float(free.exponent),
                   exponent_err=float(free.exponent_err), kappa_decades=float(free.kappa_range),
                   n_points=int(free.n_points))
    if fixed is not None:
        out.update(k_fixed_exponent=float(fixed.k), d_c_fixed_exponent=float(fixed.d_c))
        if free is None:
            out.update(kappa_decades=float(fixed.kappa_range), n_points=int(fixed.n_points))
    log.info("curvature fit on %d of %d points, d/ell in [%.4g, %.4g] (%.2f decades of kappa): "
             "n = %.3f +- %.3f, k = %.4g, d_c/ell = %.5g", out["n_points"], n, span[0], span[1],
             out["kappa_decades"], out["exponent"], out["exponent_err"], out["k"], out["d_c"])
    return out


def _divergence_fit(d_ell: np.ndarray, kappa_ell: np.ndarray, exponent: float | None):
    """:func:`crease.theory.fits.fit_curvature_divergence` in units of ell; None if it cannot fit.

    With ``ell = 1`` passed to the fit, ``k`` is dimensionless for any ``n`` and ``d_c`` is in units
    of ell. The theory fit needs ``n_parameters + 2`` points and rejects > 4 sigma outliers.
    """
    try:
        return fit_curvature_divergence(d_ell, kappa_ell, 1.0, exponent=exponent)
    except ConfigError as exc:
        log.warning("curvature fit (n %s): %s",
                    "free" if exponent is None else f"= {exponent}", exc)
        return None


# --------------------------------------------------------------------------------------------------
# similarity collapse, paper eqs. (3)-(4)
# --------------------------------------------------------------------------------------------------


def tip_profile(ds: xr.Dataset, step: int) -> tuple[np.ndarray, np.ndarray]:
    """The surface profile of one step measured from its tip, in units of ``ell``.

    ``x`` is the distance from the axis (the tip lies on it) and ``y - y_tip`` the height above the
    tip (positive away from it). The tip height is ``y_tip = -d`` (the contract of ``branch.nc``:
    ``d`` is the deflection at the axis); if ``d`` is not finite, the first finite node (the one
    closest to the axis) is used. Non-finite nodes are dropped.
    """
    ell = branch_length_scale(ds)
    x = np.asarray(ds["surface_x"].isel(step=step).values, dtype=float)
    y = np.asarray(ds["surface_y"].isel(step=step).values, dtype=float)
    keep = np.isfinite(x) & np.isfinite(y)
    x, y = x[keep], y[keep]
    d = float(ds["d"].values[step])
    y_tip = -d if math.isfinite(d) else (y[np.argmin(np.abs(x))] if x.size else math.nan)
    return x / ell, (y - y_tip) / ell


def similarity_window(x: np.ndarray, y: np.ndarray, kappa: float, *, xi_max: float = XI_MAX,
                      x_max: float = X_MAX) -> tuple[np.ndarray, np.ndarray]:
    """The part of a tip profile where the local cusp analysis applies.

    Keeps the points with ``|xi| = |x| kappa^(3/4) <= xi_max`` and ``|x| <= x_max`` (all lengths in
    units of ``ell``, ``kappa`` in ``1/ell``).
    """
    xi = np.abs(x) * kappa ** 0.75
    keep = (xi <= xi_max) & (np.abs(x) <= x_max)
    return x[keep], y[keep]


def collapse_residual(x: np.ndarray, y: np.ndarray, kappa: float, a: float) -> float:
    """Rms distance of a rescaled tip profile from the similarity solution, ``rms(eta - Phi)``.

    ``x``, ``y`` are measured from the tip in units of ``ell`` and ``kappa`` in ``1/ell``; the
    result is dimensionless (``eta = y kappa^(1/2)``).
    """
    xi, eta = rescale_profile(x, y, kappa)
    return float(np.sqrt(np.mean((np.asarray(eta) - similarity_function(xi, a)) ** 2)))


def _nan_similarity() -> dict[str, Any]:
    return {"a": math.nan, "a_err": math.nan, "a_err_profiles": math.nan, "residual": math.nan,
            "n_profiles": 0, "residual_by_profile": [], "kappa_ell_by_profile": [],
            "a_by_profile": [], "steps": [], "n_points": 0}


def similarity_fit(ds: xr.Dataset, *, n_profiles: int = 8, xi_max: float = XI_MAX,
                   x_max: float = X_MAX, kappa_decades: float = KAPPA_DECADES,
                   candidates: np.ndarray | None = None) -> dict[str, Any]:
    """Fit one opening parameter ``a`` to the rescaled furrow profiles, paper eqs. (3)-(4).

    Each selected profile (:func:`profile_steps`) is measured from its tip (:func:`tip_profile`),
    restricted to the cusp window (:func:`similarity_window`) and rescaled with its own tip
    curvature, in units where ``ell = 1``::

        xi = x kappa^(3/4),  eta = y kappa^(1/2),  eta = Phi(xi; a),
        xi^2 = 2 Phi (1 + Phi / (sqrt(2) a))^2.

    ``a`` minimises ``sum (eta - Phi(xi; a))^2`` over all points (least squares in the rescaled
    variables, so every profile counts alike in the collapse, whatever its ``kappa``; the tip
    curvatures are taken as measured, not refitted).

    Parameters
    ----------
    ds : xarray.Dataset
        A branch with ``surface_x``, ``surface_y`` [m] (dims ``step, node``), ``d``, ``kappa``,
        ``ell``.
    n_profiles : int
        Number of profiles, spread evenly in ``log kappa`` over the sharp end of the branch.
    xi_max : float
        Largest ``|xi|`` fitted (dimensionless, ``ell = 1``).
    x_max : float
        Largest ``|x|/ell`` fitted.
    kappa_decades : float
        Width of the sharp end of the branch, in decades of ``kappa``.
    candidates : ndarray of bool, optional
        The steps to choose the profiles from (default :func:`usable_steps`).

    Returns
    -------
    dict
        ``a``, ``a_err`` (in units where ``ell = 1``; the least-squares error with the tip
        curvatures taken as exact), ``a_err_profiles`` (standard error of the mean of
        ``a_by_profile``: it also carries the errors of the measured ``kappa``, which dominate in
        practice), ``residual`` (rms of ``eta - Phi`` over all points), ``n_profiles``,
        ``residual_by_profile`` (rms of ``eta - Phi(xi; a)`` of each profile, in the order of
        ``kappa_ell_by_profile``, increasing ``kappa``), ``kappa_ell_by_profile``, ``a_by_profile``
        (``a`` fitted to each profile alone), ``steps`` (the ``step`` labels used), ``n_points``,
        ``xi_max``, ``x_max``. NaNs if no profile has at least ``MIN_PROFILE_POINTS`` points in the
        window.

    Notes
    -----
    Pre-asymptotic corrections to the local cusp form (e.g. the next order ``s^4`` of the expansion
    about the tip, which in similarity variables fades as ``kappa^(-1/2)``) show up in two ways: the
    least sharp profiles lie furthest from the common ``Phi`` (``residual_by_profile``), and the
    opening fitted to each profile alone drifts towards its asymptotic value as ``kappa`` grows
    (``a_by_profile``). With one common ``a`` the residual of the sharpest profiles levels off at
    the bias of ``a`` that the blunter profiles cause, so ``a_by_profile`` is the cleaner
    convergence test.
    """
    ell = branch_length_scale(ds)
    profiles, kappas, steps = [], [], []
    for step in profile_steps(ds, n_profiles, decades=kappa_decades, candidates=candidates):
        kappa_ell = float(ds["kappa"].values[step]) * ell
        x, y = tip_profile(ds, int(step))
        x, y = similarity_window(x, y, kappa_ell, xi_max=xi_max, x_max=x_max)
        if x.size < MIN_PROFILE_POINTS:
            log.info("similarity fit: step %d has only %d points in the window; left out",
                     step, x.size)
            continue
        profiles.append((x, y))
        kappas.append(kappa_ell)
        steps.append(step)
    out = _nan_similarity()
    out.update(xi_max=float(xi_max), x_max=float(x_max))
    if not profiles:
        log.warning("similarity fit: no usable profile")
        return out
    fit = fit_similarity_family(profiles, kappas, cost_units="rescaled")
    a = float(fit.a)
    by_profile = [collapse_residual(x, y, k, a) for (x, y), k in zip(profiles, kappas)]
    a_by_profile = [float(fit_similarity_family([p], [k], a0=a, cost_units="rescaled").a)
                    for p, k in zip(profiles, kappas)]
    a_err_profiles = (float(np.std(a_by_profile, ddof=1) / math.sqrt(len(a_by_profile)))
                      if len(a_by_profile) > 1 else math.nan)
    out.update(a=a, a_err=float(fit.a_err), a_err_profiles=a_err_profiles,
               residual=float(fit.residual), n_profiles=len(profiles),
               residual_by_profile=by_profile, kappa_ell_by_profile=kappas,
               a_by_profile=a_by_profile, n_points=int(fit.n_points),
               steps=[int(v) for v in np.asarray(ds["step"].values)[steps]])
    log.info("similarity fit on %d profiles (kappa ell %.3g-%.3g): a = %.4g +- %.2g, rms %.3g",
             len(profiles), kappas[0], kappas[-1], a, out["a_err"], out["residual"])
    return out


# --------------------------------------------------------------------------------------------------
# fold length, paper eq. (2)
# --------------------------------------------------------------------------------------------------


def fold_length_vs_deflection_fit(ds: xr.Dataset) -> dict[str, Any] | None:
    """Fit ``L = c sqrt(ell (d - d0))``, paper eq. (2), on the creased steps (``fold_length > 0``).

    Unconverged steps (variable ``converged``) are skipped. Lengths in units of ``ell``, so ``c`` is
    dimensionless.

    Returns
    -------
    dict or None
        ``c``, ``c_err``, ``d0``, ``d0_err`` (``d0`` in units of ``ell``), ``residual`` (rms of
        ``L/ell``), ``n_points``, ``window`` (``[d_min/ell, d_max/ell]``); None if the dataset has
        no ``fold_length`` or fewer than ``MIN_FIT_POINTS`` creased steps.
    """
    fold = _step_values(ds, "fold_length")
    if fold is None:
        return None
    ell = branch_length_scale(ds)
    d_ell = _step_values(ds, "d") / ell
    L_ell = fold / ell
    sel = np.isfinite(d_ell) & np.isfinite(L_ell) & (L_ell > 0) & converged_steps(ds)
    n = int(np.count_nonzero(sel))
    if n < MIN_FIT_POINTS:
        return None
    fit = fit_fold_length(d_ell[sel], L_ell[sel], 1.0)
    return {"c": float(fit.c), "c_err": float(fit.c_err), "d0": float(fit.d0),
            "d0_err": float(fit.d0_err), "residual": float(fit.residual), "n_points": n,
            "window": [float(np.min(d_ell[sel])), float(np.max(d_ell[sel]))]}


# --------------------------------------------------------------------------------------------------
# tip-stretch law (beyond the paper)
# --------------------------------------------------------------------------------------------------


def surface_biot_stretch(geometry: str) -> float:
    """The Biot stretch of the surface at a furrow's tip (dimensionless).

    Plane strain: compressed along the surface only, 0.5437. Axisymmetric: the tip on the axis is
    compressed alike radially and around the axis (equibiaxially), 0.6661.
    """
    if geometry == "plane":
        return biot_stretch("map")
    if geometry == "axisym":
        return equibiaxial_biot_stretch()
    raise ConfigError(f"geometry must be 'plane' or 'axisym' (got {geometry!r})")


def tip_stretch_fit(ds: xr.Dataset, *,
                    kappa_ell_min: float = TIP_STRETCH_KAPPA_MIN) -> dict[str, Any] | None:
    """Fit ``(kappa ell)^(-1/2) = c (lambda_tip - lambda_*)`` on the sharp usable steps of a branch.

    The steps beyond a minimum of V, unstable under volume control, are left out
    (:func:`usable_steps`): the fit describes the furrow an experiment can reach.

    Where ``lambda_tip`` falls linearly with ``d``, this law is the paper's ``kappa ~ (d_c - d)^-2``;
    ``lambda_*`` is the tip stretch at which it would put the cusp. Evaluated at the Biot stretch of
    the tip surface (:func:`surface_biot_stretch`, geometry from ``ds.attrs["geometry"]``, plane if
    absent), below which a compressed surface is unstable at every wavelength, it gives the
    curvature a furrow can reach while its tip is still above that stretch.

    Returns
    -------
    dict or None
        ``c``, ``c_err``, ``lambda_star``, ``lambda_star_err``, ``residual`` (rms of
        ``(kappa ell)^(-1/2)``), ``n_points``, ``kappa_decades``, ``kappa_ell_min``,
        ``biot_stretch``, ``kappa_ell_at_biot`` (the law at the Biot stretch), ``tip_stretch_at_100``
        (the tip stretch the law needs for ``kappa ell = 100``), ``final_tip_stretch`` and
        ``final_kappa_ell`` (the sharpest usable step); None if the branch has no ``tip_stretch``
        (an experiment) or fewer than ``MIN_FIT_POINTS`` steps qualify.
    """
    lam = _step_values(ds, "tip_stretch")
    if lam is None:
        return None
    ell = branch_length_scale(ds)
    kappa_ell = _step_values(ds, "kappa") * ell
    sel = usable_steps(ds) & np.isfinite(lam) & (kappa_ell >= kappa_ell_min)
    if np.count_nonzero(sel) < MIN_FIT_POINTS:
        log.info("tip-stretch fit: only %d steps with kappa ell >= %g", np.count_nonzero(sel),
                 kappa_ell_min)
        return None
    fit = fit_tip_stretch_law(lam[sel], kappa_ell[sel], 1.0)
    lam_b = surface_biot_stretch(str(ds.attrs.get("geometry", "plane")))
    last = np.flatnonzero(sel)[np.argmax(kappa_ell[sel])]
    out = {"c": fit.c, "c_err": fit.c_err, "lambda_star": fit.lambda_star,
           "lambda_star_err": fit.lambda_star_err, "residual": fit.residual,
           "n_points": fit.n_points, "kappa_decades": fit.kappa_range,
           "kappa_ell_min": float(kappa_ell_min), "biot_stretch": lam_b,
           "kappa_ell_at_biot": float(fit.kappa_ell(lam_b)),
           "tip_stretch_at_100": float(fit.stretch_at(100.0)),
           "final_tip_stretch": float(lam[last]), "final_kappa_ell": float(kappa_ell[last])}
    log.info("tip-stretch law on %d steps: (kappa ell)^-1/2 = %.3f (lambda_tip - %.4f), rms %.2g; "
             "kappa ell = %.3g at the Biot stretch %.4f", fit.n_points, fit.c, fit.lambda_star,
             fit.residual, out["kappa_ell_at_biot"], lam_b)
    return out


def beyond_volume_minimum_fit(ds: xr.Dataset) -> dict[str, Any] | None:
    """The branch beyond the minimum of V (``--control tip``): how far it sharpens, and its collapse.

    These states are unstable under volume control, so the paper's fits leave them out
    (:func:`usable_steps`); here they are summarised apart. ``d`` turns back on them while ``kappa``
    grows (``docs/furrow.md``), so no divergence law in ``d`` is fitted; the similarity fit
    (:func:`similarity_fit`) on their sharp end tests whether the profiles approach a cusp of
    fixed opening (``a_by_profile`` settling, ``residual_by_profile`` falling).

    Returns
    -------
    dict or None
        ``n_steps``, ``kappa_ell_max``, ``d_over_ell_max`` and ``d_over_ell_final``,
        ``volume_fraction_min`` and ``volume_fraction_final``, ``similarity`` (as
        :func:`similarity_fit`); None with fewer than ``MIN_FIT_POINTS`` usable such steps.
    """
    sel = unstable_usable_steps(ds)
    idx = np.flatnonzero(sel)
    if idx.size < MIN_FIT_POINTS:
        return None
    ell = branch_length_scale(ds)
    d_ell = _step_values(ds, "d")[idx] / ell
    kappa_ell = _step_values(ds, "kappa")[idx] * ell
    v = _step_values(ds, "volume_fraction")
    out = {"n_steps": int(idx.size), "kappa_ell_max": float(np.max(kappa_ell)),
           "d_over_ell_max": float(np.max(d_ell)), "d_over_ell_final": float(d_ell[-1]),
           "volume_fraction_min": math.nan if v is None else float(np.min(v[idx])),
           "volume_fraction_final": math.nan if v is None else float(v[idx[-1]]),
           "similarity": similarity_fit(ds, candidates=sel)}
    log.info("beyond the minimum of V: %d steps to kappa ell = %.4g", idx.size, out["kappa_ell_max"])
    return out


def _not_ended(reason: str) -> dict[str, Any]:
    return {"criterion": None, "reason": reason, "step": None,
            **{k: math.nan for k in ("d_over_ell", "volume_fraction", "kappa_ell", "tip_stretch",
                                     "kappa_ell_before", "kappa_ell_after", "d_over_ell_vertex",
                                     "volume_fraction_vertex")}}


def stable_furrow_end(ds: xr.Dataset, stop_reason: str | None = None,
                      stop_where_x: float | None = None,
                      last_unfolded_step: int | None = None) -> dict[str, Any]:
    """Where the stable furrow of a deflation ends (d_b, V_b), read from its saved branch.

    The criterion of ``crease cycle`` (``CycleRun._furrow``), whichever comes first along the branch:

    - ``volume_minimum``: the first minimum of V/V0, the last step before V grows again (where a
      volume-controlled furrow jumps); also the vertex of the parabola V(lambda_tip) through that step
      and its two neighbours (``*_vertex``: d/ell and V/V0 there, d quadratic in lambda_tip too), an
      estimate between the steps;
    - ``loss_of_stability`` (the run's ``stop_reason``, no minimum of V before): the step before the
      last, the last stable one;
    - ``tip_fold``: the run stopped by ``surface_folding`` where ``crease cycle`` calls it the tip
      creasing (``crease.scenarios.cycle.config.tip_creased``: ``stop_where_x``, ell, is
      ``summary.json``'s ``stop_where_ell``, the tip stretch that of the step before the last): that step,
      or the last step itself where the fold was found by tip control stalling beyond it
      (``last_unfolded_step``, from ``summary.json``'s ``stop_details``, names it).

    Returns ``criterion``, ``step``, ``d_over_ell``, ``volume_fraction``, ``kappa_ell``,
    ``tip_stretch`` of that step, and ``kappa_ell_before``/``kappa_ell_after`` of the steps either side
    (the tip sharpens at an almost fixed load there: kappa changes by tens of per cent from one step to the
    next while V/V0 changes by 1e-4, so it is read at d_b far less sharply than d_b); otherwise
    ``criterion`` None and the ``reason``, the numbers NaN.
    """
    from crease.scenarios.block.config import VANISHING_STRETCH
    from crease.scenarios.cycle.config import TIP_FOLD, tip_creased

    ell = branch_length_scale(ds)
    d = _step_values(ds, "d") / ell
    v = _step_values(ds, "volume_fraction")
    kappa = _step_values(ds, "kappa") * ell
    lam = _step_values(ds, "tip_stretch")
    if lam is None:
        lam = np.full(d.size, math.nan)
    ok = np.flatnonzero(converged_steps(ds) & np.isfinite(v) & np.isfinite(d))
    if ok.size < 2:
        return _not_ended(f"{ok.size} converged step(s): no branch to end")

    def at(j: int, criterion: str) -> dict[str, Any]:
        i = int(ok[j])
        return {"criterion": criterion, "reason": None, "step": int(ds["step"].values[i]),
                "d_over_ell": float(d[i]), "volume_fraction": float(v[i]), "kappa_ell": float(kappa[i]),
                "tip_stretch": float(lam[i]),
                "kappa_ell_before": float(kappa[ok[j - 1]]) if j > 0 else math.nan,
                "kappa_ell_after": float(kappa[ok[j + 1]]) if j + 1 < ok.size else math.nan,
                "d_over_ell_vertex": math.nan, "volume_fraction_vertex": math.nan}

    rises = np.flatnonzero(np.diff(v[ok]) > 0)
    if rises.size:
        k = int(rises[0])
        out = at(k, "volume_minimum")
        if k > 0:
            out.update(_parabola_vertex(lam[ok[k - 1:k + 2]], v[ok[k - 1:k + 2]], d[ok[k - 1:k + 2]]))
        return out
    if stop_reason == "loss_of_stability":
        return at(ok.size - 2, "loss_of_stability")
    if stop_reason == "surface_folding":
        if stop_where_x is None or not math.isfinite(stop_where_x):
            return _not_ended("surface_folding at an unknown place (give stop_where_x): the tip fold is "
                              "not told from a fold elsewhere")
        steps = ds["step"].values
        j = ok.size - 1 if last_unfolded_step is not None and steps[ok[-1]] == last_unfolded_step \
            else ok.size - 2
        if tip_creased(stop_where_x, lam[ok[j]]):
            return at(j, "tip_fold")
        return _not_ended(f"the surface folds at X = {stop_where_x:.3g} ell with the tip stretch "
                          f"{lam[ok[j]]:.3f} before it: not the tip creasing (a fold within {TIP_FOLD:g} ell "
                          f"of the axis below the creasing stretch {VANISHING_STRETCH})")
    return _not_ended(f"no minimum of V before the run ended ({stop_reason or 'stop reason not given'})")


def saved_furrow_end(run_dir, branch: xr.Dataset | None = None) -> dict[str, Any]:
    """:func:`stable_furrow_end` of a saved furrow run (its ``branch.nc``, or ``branch`` where the caller
    has read it, and the stop reason, place and ``last_unfolded_step`` from its ``summary.json``)."""
    import json
    from pathlib import Path

    from crease.io import read_dataset

    run_dir = Path(run_dir)
    summary = json.loads((run_dir / "summary.json").read_text())
    where = summary.get("stop_where_ell")
    branch = read_dataset(run_dir / "branch.nc") if branch is None else branch
    return stable_furrow_end(branch, summary["stop_reason"],
                             where[0] if where else None,
                             (summary.get("stop_details") or {}).get("last_unfolded_step"))


def _parabola_vertex(lam: np.ndarray, v: np.ndarray, d: np.ndarray) -> dict[str, float]:
    """V/V0 and d/ell at the vertex of the parabola V(lambda) through three steps around a minimum of V
    (d(lambda) quadratic through the same steps); NaN where the three do not bracket a minimum."""
    nan = {"d_over_ell_vertex": math.nan, "volume_fraction_vertex": math.nan}
    if lam.size != 3 or not np.all(np.isfinite(lam)) or len(set(lam.tolist())) < 3:
        return nan
    pv, pd = np.polyfit(lam, v, 2), np.polyfit(lam, d, 2)
    if not pv[0] > 0:
        return nan
    x = -pv[1] / (2 * pv[0])
    if not min(lam) <= x <= max(lam):
        return nan
    return {"d_over_ell_vertex": float(np.polyval(pd, x)), "volume_fraction_vertex": float(np.polyval(pv, x))}


def analyse_branch(ds: xr.Dataset) -> dict[str, Any]:
    """All fits of one branch, with default windows: the ``fits`` entry of ``summary.json``.

    Returns
    -------
    dict
        ``{"curvature": curvature_fits(ds), "similarity": similarity_fit(ds)}``, plus
        ``"fold_length": fold_length_vs_deflection_fit(ds)`` when the branch has at least ``MIN_FIT_POINTS``
        creased steps, ``"tip_stretch": tip_stretch_fit(ds)`` when it records the tip stretch and
        ``"beyond_volume_minimum": beyond_volume_minimum_fit(ds)`` when it was followed past a
        minimum of V. A value the data do not determine is ``None``, with a ``reason`` in its fit
        (``crease.analysis.honest.honest_fits``).
    """
    from crease.analysis.honest import honest_fits

    out: dict[str, Any] = {"curvature": curvature_fits(ds), "similarity": similarity_fit(ds)}
    for name, fit in (("fold_length", fold_length_vs_deflection_fit(ds)), ("tip_stretch", tip_stretch_fit(ds)),
                      ("beyond_volume_minimum", beyond_volume_minimum_fit(ds))):
        if fit is not None:
            out[name] = fit
    return honest_fits(out, ds)
