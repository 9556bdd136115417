"""The crease with adhesion of its faces, from a saved fold study over ``adhesion`` and ``fold-length``
(``examples/adhesion_map.toml``): (a) the fold length against the compression for each work of
adhesion w, beside the fold-length law of the crease without adhesion; (b) the compression that
adhesion saves at each fold length, lambda_w(L) - lambda_0(L), against L; (c) the free surface above C
of the creases of one fold length: the 2/3 cusp without adhesion, the faces opening as a crack's,
y ~ x^2, with it.

Reads only ``study.nc`` (the points' summaries; units H and mu, as ``crease fold`` writes them) and, for
(c), the points' ``branch.nc``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from crease import io
from crease.plots.style import legend_below, new_figure, panel_title, save


def adhesion_figure(study: Path | str, out: Path | str | None = None) -> Path:
    """Write ``figures/adhesion.png`` of the study directory ``study`` (or ``out``); returns the path."""
    study = Path(study)
    return save(build_adhesion_figure(study), Path(out) if out is not None else study / "figures" / "adhesion.png")


def build_adhesion_figure(study: Path | str):
    from crease.theory.fits import fit_fold_length

    ds = io.read_dataset(Path(study) / "study.nc")
    done = ds["status"] == "done"
    lam = ds["stretch"].where(done)
    length = ds["summary_fold_length"].where(done)
    fig = new_figure((11.0, 3.6))
    ax, bx, cx = fig.subplots(1, 3)
    panel_title(ax, "a", "fold length against compression")
    panel_title(bx, "b", "compression saved by adhesion")
    ws = [float(w) for w in ds["adhesion"].values]
    bare = ws.index(0.0) if 0.0 in ws else None
    for i, w in enumerate(ws):
        x, y = lam.isel(adhesion=i).values, length.isel(adhesion=i).values
        ok = np.isfinite(x) & np.isfinite(y)
        label = "no adhesion" if w == 0 else f"w = {w:g} mu H"
        line = ax.plot(x[ok], y[ok], "o-", ms=4, label=label)[0]
        if bare is not None and w > 0:
            shift = x - lam.isel(adhesion=bare).values
            keep = ok & np.isfinite(shift) & (shift > 0)
            bx.loglog(y[keep], shift[keep], "o-", ms=4, color=line.get_color())
    if bare is not None:
        x, y = lam.isel(adhesion=bare).values, length.isel(adhesion=bare).values
        ok = np.isfinite(x) & np.isfinite(y)
        if ok.sum() >= 3:
            fit = fit_fold_length(-x[ok], y[ok], 1.0)
            s = np.linspace(x[ok].min(), -fit.d0, 200)
            ax.plot(s, fit.c * np.sqrt(np.clip(-fit.d0 - s, 0, None)), "k--", lw=0.8,
                    label=f"L = {fit.c:.3f} sqrt(H (lambda_0 - lambda)), lambda_0 = {-fit.d0:.4f}")
            ax.axvline(-fit.d0, color="0.6", lw=0.6)
    _profiles(cx, Path(study), ds)
    ax.set_xlabel("compression lambda")
    ax.set_ylabel("fold length L / H")
    from matplotlib.ticker import NullFormatter

    bx.xaxis.set_minor_formatter(NullFormatter())
    bx.set_xlabel("fold length L / H")
    bx.set_ylabel("lambda_w(L) - lambda_0(L)")
    legend_below(fig)
    return fig


def _profiles(ax, study: Path, ds) -> None:
    """(c): y - y_C against x above C, log-log, in units of X_C, for the middle fold length."""
    from crease.analysis.block import block_units

    lengths = ds["fold_length"].values
    j = len(lengths) // 2
    panel_title(ax, "c", f"surface above C, L = {lengths[j]:g} H")
    for i, w in enumerate(float(v) for v in ds["adhesion"].values):
        if ds["status"].values[i, j] != "done":
            continue
        branch = study / "points" / str(ds["point_name"].values[i, j]) / "branch.nc"
        step = block_units(io.read_dataset(branch)).isel(step=-1)
        xc = float(step.fold_reference_length)
        x, y = step.profile_x.values / xc, step.profile_y.values / xc
        ok = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0) & (x < 1.0)
        ax.loglog(x[ok], y[ok], ".", ms=2, color=f"C{i}")
    # guides through the first point of the outer half decade: the cusp and the crack-like opening
    for power, style in ((2 / 3, ":"), (2.0, "-.")):
        s = np.array([0.03, 0.3])
        ax.loglog(s, 0.4 * (s / 0.3) ** power, style, color="0.4", lw=0.8, label=f"slope {power:.3g}")
    ax.set_xlabel("x / X_C (from the symmetry line)")
    ax.set_ylabel("(y - y_C) / X_C")
