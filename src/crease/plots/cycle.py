"""Paper Fig. 2 from a saved ``crease cycle`` run: (a) the furrow's tip radius (kappa ell)^-1 and (b) the
fold length L/ell against the deflection d/ell, both branches: filled symbols on deflation, open on
re-inflation, arrows along the path, the fits as lines (``crease.analysis.cycle``), d_b, d_M and d0
marked. A fit that is not determined is said so in the legend, not drawn.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from crease.plots.style import legend_below, new_figure, not_determined, panel_title, save

FURROW, CREASE = "C0", "C3"


def _arrows(ax, x, y, color) -> None:
    for i in range(0, len(x) - 1, max(1, len(x) // 4)):
        if np.all(np.isfinite([x[i], y[i], x[i + 1], y[i + 1]])):
            ax.annotate("", xy=(x[i + 1], y[i + 1]), xytext=(x[i], y[i]),
                        arrowprops={"arrowstyle": "->", "color": color, "lw": 0.8})


def cycle_figure(ds: xr.Dataset, fits: dict, transition: dict, path: Path | str) -> Path:
    """Write paper Fig. 2 of a cycle (:func:`build_cycle_figure`) to ``path`` (PNG and PDF); returns the
    PNG path."""
    return save(build_cycle_figure(ds, fits, transition), path, formats=("png", "pdf"))


def build_cycle_figure(ds: xr.Dataset, fits: dict, transition: dict):
    """Paper Fig. 2 of a cycle: (a) the tip radius, (b) the fold length against d, both branches and
    directions, with the transition points and the laws where determined (a matplotlib Figure)."""
    ell = float(ds.attrs["ell"])
    d = ds["d"].values / ell
    br, dr = ds["branch"].values, ds["direction"].values
    radius = np.where(br == 0, 1.0 / (ds["kappa"].values * ell), 0.0)
    L = ds["fold_length"].values / ell
    d_b = transition.get("d_b")
    # the part of the branch around the transition: from half of d_b on
    d_lo = 0.5 * d_b if d_b is not None else float(np.nanmin(d))
    shown = d >= d_lo
    fig = new_figure((10.0, 5.0))
    ax_a, ax_b = fig.subplots(1, 2)
    for ax, y in ((ax_a, radius), (ax_b, L)):
        for b, color, name in ((0, FURROW, "furrow"), (1, CREASE, "crease")):
            for direc, fill, verb in ((0, True, "deflation"), (1, False, "re-inflation")):
                m = (br == b) & (dr == direc) & shown
                if m.any():
                    ax.plot(d[m], y[m], "o", ms=4 if b else 3, color=color, mfc=color if fill else "none",
                            label=f"{name}, {verb}" if ax is ax_a else None)
                    _arrows(ax, d[m], y[m], color)
        for key, style, label in (("d_b", "--", "d_b"), ("d_maxwell", ":", "d_M"), ("d0", "-.", "d_0")):
            v = transition.get(key)
            if v is not None:
                ax.axvline(v, color="0.4", ls=style, lw=0.9, label=f"{label} = {v:.4g} ell" if ax is ax_b else None)
            elif ax is ax_b:
                not_determined(ax, label, transition.get(f"{key}_reason"))
        ax.set_xlabel("deflection d / ell")
        ax.set_xlim(d_lo, 1.03 * float(np.nanmax(d)))
    cur = fits.get("curvature") or {}
    if cur.get("k_fixed_exponent") is not None and cur.get("d_c_fixed_exponent") is not None:
        lo, hi = cur["window"]
        dd = np.linspace(max(lo, d_lo), hi, 200)
        ax_a.plot(dd, (cur["d_c_fixed_exponent"] - dd) ** 2 / cur["k_fixed_exponent"], "k-", lw=1,
                  label=f"eq. (1), n = 2: k = {cur['k_fixed_exponent']:.3g}, d_c = {cur['d_c_fixed_exponent']:.4g} ell")
    else:
        not_determined(ax_a, "eq. (1), n = 2", cur.get("reason_fixed_exponent") or cur.get("reason"))
    fold = fits.get("fold") or {}
    if fold.get("c") is not None and fold.get("d0") is not None:
        dd = np.linspace(fold["d0"], fold["window"][1], 200)
        ax_b.plot(dd, fold["c"] * np.sqrt(np.clip(dd - fold["d0"], 0, None)), "k-", lw=1,
                  label=f"eq. (2) near d_0: c = {fold['c']:.3g}, d_0 = {fold['d0']:.4g} ell")
    else:
        not_determined(ax_b, "eq. (2)", fold.get("reason"))
    ax_a.set_ylabel(f"tip radius (kappa ell)^-1 (0: crease); ell = {ell * 1e3:g} mm")
    ax_b.set_ylabel(f"fold length L / ell; ell = {ell * 1e3:g} mm")
    top = radius[shown & np.isfinite(radius)]
    if top.size:
        ax_a.set_ylim(-0.04 * top.max(), 1.1 * top.max())
    panel_title(ax_a, "a", "tip radius against deflection")
    panel_title(ax_b, "b", "fold length against deflection")
    legend_below(fig)
    return fig
