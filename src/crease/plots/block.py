"""Paper Fig. 4 from a saved ``crease fold`` run: the deformed block near the crease coloured by the solid
pressure (reference state inset), and the log-log profile above C with the 2/3 law (traction inset).

Reads only the run directory: ``branch.nc`` (profile, traction; the last step) and the last field
snapshot of ``fields/crease.pvd`` (deformed mesh and pressure), both converted to the units of the
computation (H, mu; ``crease.analysis.block.block_units``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from crease import io
from crease.analysis.block import block_units, cusp_fits, fold_length_vs_stretch_fit
from crease.plots.style import free_corner, legend_below, new_figure, not_determined, panel_title, save


def last_snapshot(run: Path, H: float, mu: float) -> dict:
    """Reference and deformed vertex positions, triangles and solid pressure of the last ``.vtu`` of
    ``fields/crease.pvd``, in H and mu."""
    import xml.etree.ElementTree as ET

    import meshio

    fields = run / "fields"
    files = [d.get("file") for d in ET.parse(fields / "crease.pvd").getroot().iter("DataSet")]
    m = meshio.read(fields / sorted(files)[-1])
    X, u = m.points[:, :2] / H, m.point_data["displacement"][:, :2] / H
    return {"X": X[:, 0], "Y": X[:, 1], "x": X[:, 0] + u[:, 0], "y": X[:, 1] + u[:, 1],
            "triangles": m.cells_dict["triangle"], "pressure": m.point_data["pressure"] / mu}


def crease_figure(run: Path | str, out: Path | str | None = None) -> Path:
    """Write ``figures/crease.png`` of the run directory ``run`` (or ``out``); returns the path."""
    return save(build_crease_figure(run), Path(out) if out is not None else Path(run) / "figures" / "crease.png")


def build_crease_figure(run: Path | str):
    """The figure of :func:`crease_figure` (a matplotlib Figure)."""
    import matplotlib.tri as mtri

    run = Path(run)
    saved = io.read_dataset(run / "branch.nc")
    ds = block_units(saved).isel(step=-1)
    mesh = last_snapshot(run, float(saved.attrs["H"]), float(saved.attrs["mu"]))
    L = float(ds.fold_length)
    y_t = float(ds.y_T)
    px, py = ds.profile_x.values, ds.profile_y.values
    s, t = ds.traction_distance.values, ds.traction.values
    ok_p, ok_t = np.isfinite(px) & np.isfinite(py), np.isfinite(s) & np.isfinite(t)
    fits = cusp_fits(ds)

    fig = new_figure((10, 4.5))
    ax_a, ax_b = fig.subplots(1, 2)
    # (a) deformed state near the crease, both halves (mirror), coloured by p
    x, y, tri, p = mesh["x"], mesh["y"], mesh["triangles"], mesh["pressure"]
    win = 2.5 * L
    keep = np.all((np.abs(x[tri]) < 1.2 * win) & (np.abs(y[tri] - y_t) < 1.2 * win), axis=1)
    lo, hi = np.percentile(p[np.unique(tri[keep])], [2, 98])
    for sign in (1, -1):
        tr = mtri.Triangulation(sign * x, y, tri[keep])
        im = ax_a.tripcolor(tr, p, shading="gouraud", cmap="viridis", vmin=lo, vmax=hi)
    ax_a.set_xlim(-win, win)
    ax_a.set_ylim(y_t - 0.6 * win, y_t + 1.4 * win)
    ax_a.set_aspect("equal")
    H_mm = float(saved.attrs["H"]) * 1e3
    ax_a.set_xlabel(f"x / H (H = {H_mm:g} mm)")
    ax_a.set_ylabel("y / H")
    panel_title(ax_a, "a", f"lambda = {float(ds.stretch):.4f}, L = {L:.3g} H")
    fig.colorbar(im, ax=ax_a, label="solid pressure p / mu")
    ins = ax_a.inset_axes([0.02, 0.62, 0.34, 0.36])
    X, Y = mesh["X"], mesh["Y"]
    rwin = 2.5 * float(ds.fold_reference_length)
    keep_r = np.all((X[tri] < 1.2 * rwin) & (Y[tri] > -1.2 * rwin), axis=1)
    for sign in (1, -1):
        ins.triplot(mtri.Triangulation(sign * X, Y, tri[keep_r]), lw=0.2, color="0.3")
    ins.set_xlim(-rwin, rwin)
    ins.set_ylim(-rwin, 0.1 * rwin)
    ins.set_aspect("equal")
    ins.set_xticks([])
    ins.set_yticks([])
    ins.set_title("reference", fontsize=7)

    # (b) profile above C, log-log, with the free fit
    above = ok_p & (px > 0) & (py > 0)
    cusp_panel(ax_b, px[above], py[above], fits["cusp"], "surface above C")
    panel_title(ax_b, "b", "cusp above C, y ~ (a x)^(2/3)")
    tr_ = fits["traction"]
    pos = ok_t & (s > 0) & (t > 0)
    ins2 = ax_b.inset_axes(free_corner(ax_b, px[above], py[above], size=(0.36, 0.36)))
    ins2.loglog(s[pos], t[pos], ".", ms=2, label="contact traction t / mu against s / H (inset)")
    if tr_["exponent"] is not None:
        sf = np.geomspace(tr_["s_min"], tr_["s_max"], 30)
        ins2.loglog(sf, tr_["prefactor"] * sf ** tr_["exponent"], "r-", gid="fit-traction",
                    label=f"t = B s^m: m = {tr_['exponent']:.3f} over {tr_['decades']:.1f} decades")
        ins2.set_title(f"traction, m = {tr_['exponent']:.3f}", fontsize=7)
    else:
        not_determined(ins2, "t = B s^m along T-C", tr_.get("reason"))
        ins2.set_title("traction, m not determined", fontsize=7)
    ins2.tick_params(labelsize=6)
    legend_below(fig)
    return fig


def cusp_panel(ax, px, py, cusp: dict, label: str) -> None:
    """The profile above C, log-log, with the free fit ``cusp`` (``cusp_fits``) or its reason."""
    ax.loglog(px, py, ".", ms=3, label=label)
    if cusp["exponent"] is not None:
        xf = np.geomspace(cusp["x_min"], cusp["x_max"], 50)
        ax.loglog(xf, cusp["prefactor"] * xf ** cusp["exponent"], "r-", gid="fit-cusp",
                  label=f"y = A x^n: n = {cusp['exponent']:.4f} over {cusp['decades']:.1f} decades")
    else:
        not_determined(ax, "y = A x^n above C", cusp.get("reason"))
    ax.set_xlabel("x / H (from C)")
    ax.set_ylabel("y / H (from C)")


def branch_figure(run: Path | str, out: Path | str | None = None) -> Path:
    """Write ``figures/branch.png`` of a ``--stretch-range`` run: (a) the fold length against the
    compression with the fit ``L = c sqrt(H (lambda_0 - lambda))`` (inset: L^2, a straight line ending at
    lambda_0), (b) the energy difference ``-Delta E`` against L, log-log, with the slope-4 guide of the
    Landau picture (docs/crease.md), (c) the first-order shift A of each crease by a small surface
    tension, lambda(gamma) = lambda - A gamma/(mu L) (docs/adhesion.md). Reads ``branch.nc``; the fit (4
    steps or more) is made again from it, as ``fits.fold_length`` of the summary was."""
    return save(build_branch_figure(run), Path(out) if out is not None else Path(run) / "figures" / "branch.png")


def build_branch_figure(run: Path | str):
    """The figure of :func:`branch_figure` (a matplotlib Figure)."""
    from matplotlib.ticker import MaxNLocator

    run = Path(run)
    saved = io.read_dataset(run / "branch.nc")
    ds = block_units(saved)
    lam, L, dE = ds.stretch.values, ds.fold_length.values, ds.energy_difference.values
    fit = fold_length_vs_stretch_fit(lam, L) if lam.size >= 4 else None
    fig = new_figure((14, 4.2))
    ax_a, ax_b, ax_c = fig.subplots(1, 3)
    ax_a.plot(lam, L, "o", label="equilibrium creases")
    determined = fit is not None and fit["c"] is not None
    if determined:
        lf = np.linspace(lam.min(), fit["stretch_0"], 100)
        Lf = fit["c"] * np.sqrt(np.clip(fit["stretch_0"] - lf, 0.0, None))
        ax_a.plot(lf, Lf, "r-", gid="fit-fold", label=f"L = c sqrt(H (lambda_0 - lambda)): c = {fit['c']:.3f}, "
                  f"lambda_0 = {fit['stretch_0']:.5f}")
    else:
        not_determined(ax_a, "L = c sqrt(H (lambda_0 - lambda))",
                       fit.get("reason") if fit else f"{lam.size} creases (need 4)")
    ax_a.set_ylim(bottom=0)
    # the corner free of the data and of the fitted curve, which runs down to L = 0 at lambda_0
    drawn_x, drawn_y = (np.r_[lam, lf], np.r_[L, Lf]) if determined else (lam, L)
    ins = ax_a.inset_axes(free_corner(ax_a, drawn_x, drawn_y, size=(0.4, 0.38)))
    ins.plot(lam, L**2, "o", ms=3)
    if determined:
        ins.plot(lf, Lf**2, "r-")
    ins.set_title("L^2", fontsize=7)
    ins.tick_params(labelsize=6)
    ins.xaxis.set_major_locator(MaxNLocator(3))
    ax_a.set_xlabel("compression lambda")
    ax_a.set_ylabel(f"fold length L / H (H = {float(saved.attrs['H']) * 1e3:g} mm)")
    panel_title(ax_a, "a", "fold length along the crease branch")
    neg = dE < 0
    ax_b.loglog(L[neg], -dE[neg], "o", label="-Delta E (creased - uncreased)")
    if neg.sum() >= 1:
        Lg = np.geomspace(L[neg].min(), L[neg].max(), 10)
        i = int(np.argmax(L[neg]))
        ax_b.loglog(Lg, -dE[neg][i] * (Lg / L[neg][i]) ** 4, "k--", lw=0.8, label="slope 4 (Landau)")
    ax_b.set_xlabel("fold length L / H")
    ax_b.set_ylabel("-Delta E / (mu H^2)")
    panel_title(ax_b, "b", "energy of the crease")
    _draw_tension_shift(ax_c, ds)
    legend_below(fig)
    return fig


def _draw_tension_shift(ax, ds) -> None:
    """(c) A of lambda(gamma) = lambda - A gamma/(mu L) against L (``tension_shift``; docs/adhesion.md)."""
    shift = ds["tension_shift"].values if "tension_shift" in ds else np.full(ds.sizes["step"], np.nan)
    ok = np.isfinite(shift)
    if ok.any():
        ax.plot(ds.fold_length.values[ok], shift[ok], "s", color="tab:green", gid="tension-shift",
                label="A of lambda(gamma) = lambda - A gamma / (mu L), first order in gamma")
        if not ok.all():
            not_determined(ax, f"A of {np.count_nonzero(~ok)} of {ok.size} creases",
                           "not linear in gamma on its mesh, or its solve failed")
    else:
        not_determined(ax, "A of lambda(gamma) = lambda - A gamma / (mu L)",
                       "not in this branch" if "tension_shift" not in ds
                       else "with adhesion, or not linear in gamma, or its solve failed")
    ax.set_xlabel("fold length L / H")
    ax.set_ylabel("A")
    panel_title(ax, "c", "a small surface tension")


