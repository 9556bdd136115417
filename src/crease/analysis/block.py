"""Fits on a saved ``crease fold`` run: the cusp above C, the contact traction, the fold-length law L(lambda).

The branch is stored in SI units (``branch.nc``: lengths in m, stresses in Pa, with the block size ``H``
and the modulus ``mu`` as attributes); :func:`block_units` turns it back into the units of the
computation (lengths in H, stresses in mu), in which every fit here is made and reported.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from crease.errors import ConfigError
from crease.theory.fits import fit_fold_length, fit_power_law, undetermined_reason

LENGTHS = ("fold_length", "fold_reference_length", "y_T", "y_C", "max_penetration", "profile_x", "profile_y",
           "traction_distance")
STRESSES = ("max_tension", "traction")


def block_units(ds: xr.Dataset) -> xr.Dataset:
    """The branch with lengths in H, stresses in mu, energies (per unit depth) in mu H^2."""
    H, mu = float(ds.attrs["H"]), float(ds.attrs["mu"])
    out = ds.copy()
    for name in LENGTHS:
        out[name] = ds[name] / H
    for name in STRESSES:
        out[name] = ds[name] / mu
    for name in ("energy", "energy_difference"):
        out[name] = ds[name] / (mu * H**2)
    out["edge_intensity"] = ds["edge_intensity"] / (mu * np.sqrt(H))
    if "release_rate" in ds:
        out["release_rate"] = ds["release_rate"] / (mu * H)
    return out


def cusp_fits(step: xr.Dataset) -> dict:
    """Free power laws y = A x^n above C (``fits.cusp``, a from y = (a x)^n) and t = B s^m along T-C
    (``fits.traction``) of one step (in :func:`block_units`), each with the decades over which it holds
    within 1 % (3 % for the traction); a law the data do not determine has its values ``None`` and a
    ``reason``.

    The profile is fitted for x <= L: the 2/3 cusp is the inner solution at C; the surface out to the
    wall (thousands of points on the graded layer) would otherwise swamp the search for the window.
    """
    px, py = step.profile_x.values, step.profile_y.values
    near = np.isfinite(px) & np.isfinite(py) & (px <= float(step.fold_length))
    s, t = step.traction_distance.values, step.traction.values
    ok = np.isfinite(s) & (s > 0) & np.isfinite(t) & (t > 0)
    cusp = _power_law(px[near], py[near], 0.01, "cusp exponent")
    cusp["a"] = None if cusp["exponent"] is None else cusp["prefactor"] ** (1.0 / cusp["exponent"])
    trac = _power_law(s[ok], t[ok], 0.03, "traction exponent")
    trac["s_min"], trac["s_max"] = trac.pop("x_min"), trac.pop("x_max")
    return {"cusp": cusp, "traction": trac}


def _power_law(x: np.ndarray, y: np.ndarray, rtol: float, name: str) -> dict:
    """:func:`crease.theory.fits.fit_power_law` as JSON values, ``None`` with a ``reason`` where the
    exponent is not determined (too few points, or an error above its value)."""
    keys = ("exponent", "exponent_err", "decades", "prefactor", "x_min", "x_max")
    try:
        f = fit_power_law(x, y, rtol=rtol)
    except ConfigError as exc:
        return {**dict.fromkeys(keys), "rtol": rtol, "reason": f"{name}: {exc}"}
    reason = undetermined_reason(name, f.exponent, f.exponent_err)
    if reason:
        return {**dict.fromkeys(keys), "rtol": rtol, "reason": reason}
    return {"exponent": f.exponent, "exponent_err": f.exponent_err, "decades": f.decades, "prefactor": f.prefactor,
            "x_min": f.fit_x_min, "x_max": f.fit_x_max, "rtol": rtol}


def fold_length_vs_stretch_fit(stretch, fold_length) -> dict:
    """``L = c sqrt(H (lambda_0 - lambda))`` on a branch (``fits.fold_length`` of a sweep, L in H): the
    paper's law ``L = c sqrt(ell (d - d0))`` with the compression for the load, ``lambda_0 - lambda`` for
    ``d - d0``. ``c`` and ``lambda_0`` are ``None`` with a ``reason`` where the data do not determine
    them (``lambda_0`` must lie above the compressions fitted, within 3 times their range)."""
    stretch = np.asarray(stretch, dtype=float)
    fl = fit_fold_length(-stretch, np.asarray(fold_length), 1.0)
    out = {"c": fl.c, "c_err": fl.c_err, "stretch_0": -fl.d0, "stretch_0_err": fl.d0_err, "residual": fl.residual}
    reason = (undetermined_reason("c", fl.c, fl.c_err)
              or undetermined_reason("lambda_0", -fl.d0, fl.d0_err, data_range=(float(stretch.min()),
                                                                               float(stretch.max())), side="above"))
    if reason:
        out.update(c=None, c_err=None, stretch_0=None, stretch_0_err=None, reason=f"fold-length fit not "
                   f"determined: {reason}")
    return out
