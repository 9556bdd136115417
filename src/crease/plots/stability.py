"""``figures/stability.png`` from a saved ``crease stability`` run: (a) lambda_c(kH), finite elements on the
exact curve, with the half-space value and the thin-layer law; (b) the modes across the layer, on the
exact ones.

Reads only ``branch.nc`` of the run directory.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from crease import io
from crease.plots.style import legend_below, new_figure, panel_title, save


def stability_figure(run: Path | str, out: Path | str | None = None) -> Path:
    """Write ``figures/stability.png`` of the run directory ``run`` (or ``out``); returns the path."""
    return save(build_stability_figure(run), Path(out) if out is not None else Path(run) / "figures" / "stability.png")


def build_stability_figure(run: Path | str):
    """The figure of :func:`stability_figure` (a matplotlib Figure)."""
    ds = io.read_dataset(Path(run) / "branch.nc")
    kh, lam = ds.wavenumber.values, ds.critical_stretch.values
    lam_b, q_star = float(ds.attrs["half_space_stretch"]), float(ds.attrs["thin_layer_wavenumber"])
    power = 0.5 if ds.attrs.get("base", "plane") == "plane" else 1.0 / 3.0

    fig = new_figure((10, 4.6))
    ax_a, ax_b = fig.subplots(1, 2)
    k_curve = ds.exact_wavenumber.values
    ax_a.plot(k_curve, ds.exact_curve.values, "-", color="0.3", lw=1, label="exact determinant")
    ax_a.plot(kh, lam, "o", ms=5, mfc="none", color="C0", label="finite elements (P2/P1)")
    ax_a.axhline(lam_b, ls="--", color="C3", lw=1, label=rf"half-space $\lambda_c = {lam_b:.4f}$")
    thin = k_curve[k_curve <= 1.0]
    if thin.size:
        ax_a.plot(thin, (thin / q_star) ** power, ":", color="C4",
                  label=rf"thin layer $\zeta_c = kH/q_*$, $q_* = {q_star:.4f}$")
    ax_a.set_xscale("log")
    ax_a.set_xlabel(r"$kH$ (reference wavenumber $\times$ thickness)")
    ax_a.set_ylabel(r"critical stretch $\lambda_c$")
    panel_title(ax_a, "a", f"bonded layer, {ds.attrs.get('base', 'plane')} compression")

    picks = sorted(set(np.linspace(0, kh.size - 1, min(3, kh.size)).round().astype(int)))
    for n, i in enumerate(picks):
        Y = ds.mode_Y.values[i]
        ok = np.isfinite(Y)
        color = f"C{n}"
        ax_b.plot(ds.mode_a.values[i][ok], Y[ok], "-", color=color, label=rf"$a(Y)$, $kH = {kh[i]:.3g}$")
        ax_b.plot(ds.mode_b.values[i][ok], Y[ok], "--", color=color, label=rf"$b(Y)$, $kH = {kh[i]:.3g}$")
        for name in ("exact_mode_a", "exact_mode_b"):
            ax_b.plot(ds[name].values[i][ok], Y[ok], ":", color="k", lw=0.8, label="exact determinant's mode")
    ax_b.axvline(0.0, color="0.7", lw=0.8)
    ax_b.set_xlabel(r"mode $u_x = a\,\sin kX$, $u_y = b\,\cos kX$")
    ax_b.set_ylabel(r"$Y/H$ (base at 0, free surface at 1)")
    panel_title(ax_b, "b", r"marginal modes at $\lambda_c$")
    legend_below(fig)
    return fig
