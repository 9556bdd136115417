"""The figure of a saved ``crease bend`` run: (a) the face strain of the bent branch against the fold
length, with the fit to L -> 0 (the crease strain) and the compressed block's law for comparison;
(b) the cusp above C of the refined crease, log-log, with its free power-law fit.

Reads only the run directory's ``branch.nc`` (the branch, then the refined crease as the last step).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from crease import io
from crease.analysis.bend import crease_strain_fit
from crease.analysis.block import block_units, cusp_fits
from crease.plots.block import cusp_panel
from crease.plots.style import legend_below, new_figure, not_determined, panel_title, save
from crease.scenarios.block.config import VANISHING_STRETCH

#: the compressed block's fold-length law L = c sqrt(H (lambda_0 - lambda)) (docs/crease.md)
BLOCK_LAW_C = 0.2908


def bend_figure(run: Path | str, out: Path | str | None = None) -> Path:
    """Write ``figures/bend.png`` of the run directory ``run`` (or ``out``); returns the path."""
    return save(build_bend_figure(run), Path(out) if out is not None else Path(run) / "figures" / "bend.png")


def build_bend_figure(run: Path | str):
    """The figure of :func:`bend_figure` (a matplotlib Figure)."""
    run = Path(run)
    ds = block_units(io.read_dataset(run / "branch.nc"))
    branch, last = ds.isel(step=slice(0, -1)), ds.isel(step=-1)
    L, eps = branch.fold_length.values, branch.face_strain.values
    fit = crease_strain_fit(L, eps)
    fig = new_figure((10, 4.2))
    ax_a, ax_b = fig.subplots(1, 2)
    ax_a.plot(L, eps, "o", label="bent branch: face strain where the crease of L is in equilibrium")
    Lf = np.linspace(0.0, 1.05 * L.max(), 100)
    if fit["crease_strain"] is not None:
        ax_a.plot(Lf, fit["crease_strain"] + Lf**2 / fit["c"] ** 2, "r-", gid="fit-strain",
                  label=f"fold-length law 1 - lambda_0 + L^2 / (c^2 H): crease strain {fit['crease_strain']:.5f}, "
                        f"c = {fit['c']:.3f}")
    else:
        not_determined(ax_a, "fold-length law", fit.get("reason"))
    g = fit["gradient"]
    if g.get("eps_0") is not None and not g.get("reason"):
        ax_a.plot(Lf, g["eps_0"] + g["linear"] * Lf + g["quadratic"] * Lf**2, "r:", gid="fit-gradient",
                  label=f"eps_0 + a L + b L^2: eps_0 = {g['eps_0']:.5f}, a = {g['linear']:.3f} / H")
    ax_a.plot(Lf, 1.0 - VANISHING_STRETCH + Lf**2 / BLOCK_LAW_C**2, "k--", lw=0.8,
              label=f"compressed block: 1 - lambda_0 + L^2 / (c^2 H), c = {BLOCK_LAW_C}")
    ax_a.set_xlabel("fold length L / H")
    ax_a.set_ylabel("face strain 1 - l / W")
    panel_title(ax_a, "a", "the bent branch and the crease strain")
    px, py = last.profile_x.values, last.profile_y.values
    above = np.isfinite(px) & np.isfinite(py) & (px > 0) & (py > 0)
    cusp_panel(ax_b, px[above], py[above], cusp_fits(last)["cusp"], "surface above C (refined crease)")
    panel_title(ax_b, "b", f"cusp of the bent crease, L = {float(last.fold_length):.3g} H")
    legend_below(fig)
    return fig
