"""Fits on a saved ``crease fold`` run: the cusp above C, the contact traction, the fold-length law L(lambda).

The branch is stored in SI units (``branch.nc``: lengths in m, stresses in Pa, with the block size ``H``
and the modulus ``mu`` as attributes); :func:`block_units` turns it back into the units of the
computation (lengths in H, stresses in mu), in which every fit here is made and reported.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from crease.theory.fits import fit_fold_length, fit_power_law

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
    return out


def cusp_fits(step: xr.Dataset) -> dict:
    """Free power laws y = A x^n above C (``fits.cusp``, a from y = (a x)^n) and t = B s^m along T-C
    (``fits.traction``) of one step (in :func:`block_units`), each with the decades over which it holds
    within 1 % (3 % for the traction).

    The profile is fitted for x <= L: the 2/3 cusp is the inner solution at C; the surface out to the
    wall (thousands of points on the graded layer) would otherwise swamp the search for the window.
    """
    px, py = step.profile_x.values, step.profile_y.values
    near = np.isfinite(px) & np.isfinite(py) & (px <= float(step.fold_length))
    cusp = fit_power_law(px[near], py[near], rtol=0.01)
    s, t = step.traction_distance.values, step.traction.values
    ok = np.isfinite(s) & (s > 0) & np.isfinite(t) & (t > 0)
    trac = fit_power_law(s[ok], t[ok], rtol=0.03)
    return {
        "cusp": {"exponent": cusp.exponent, "exponent_err": cusp.exponent_err, "decades": cusp.decades,
                 "a": cusp.prefactor ** (1.0 / cusp.exponent), "prefactor": cusp.prefactor,
                 "x_min": cusp.fit_x_min, "x_max": cusp.fit_x_max, "rtol": 0.01},
        "traction": {"exponent": trac.exponent, "exponent_err": trac.exponent_err, "decades": trac.decades,
                     "prefactor": trac.prefactor, "s_min": trac.fit_x_min, "s_max": trac.fit_x_max,
                     "rtol": 0.03},
    }


def fold_length_vs_stretch_fit(stretch, fold_length) -> dict:
    """``L = c sqrt(H (lambda_0 - lambda))`` on a branch (``fits.fold_length`` of a sweep, L in H): the
    paper's law ``L = c sqrt(ell (d - d0))`` with the compression for the load, ``lambda_0 - lambda`` for
    ``d - d0``."""
    fl = fit_fold_length(-np.asarray(stretch), np.asarray(fold_length), 1.0)
    return {"c": fl.c, "c_err": fl.c_err, "stretch_0": -fl.d0, "stretch_0_err": fl.d0_err, "residual": fl.residual}
