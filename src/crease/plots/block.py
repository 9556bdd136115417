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
from crease.plots.style import new_figure, panel_title, save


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
    ax_a.set_xlabel("x / H")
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
    c = fits["cusp"]
    ax_b.loglog(px[ok_p], py[ok_p], ".", ms=3, label="surface above C")
    xf = np.geomspace(c["x_min"], c["x_max"], 50)
    ax_b.loglog(xf, c["prefactor"] * xf ** c["exponent"], "r-",
                label=f"fit n = {c['exponent']:.4f} over {c['decades']:.1f} decades")
    ax_b.set_xlabel("x / H (from C)")
    ax_b.set_ylabel("y / H (from C)")
    panel_title(ax_b, "b", "cusp above C, y ~ (a x)^(2/3)")
    ax_b.legend(loc="lower right", fontsize=8)
    tr_ = fits["traction"]
    ins2 = ax_b.inset_axes([0.1, 0.58, 0.36, 0.36])
    pos = ok_t & (s > 0) & (t > 0)
    ins2.loglog(s[pos], t[pos], ".", ms=2)
    sf = np.geomspace(tr_["s_min"], tr_["s_max"], 30)
    ins2.loglog(sf, tr_["prefactor"] * sf ** tr_["exponent"], "r-")
    ins2.set_title(f"traction, m = {tr_['exponent']:.3f}", fontsize=7)
    ins2.tick_params(labelsize=6)
    return save(fig, Path(out) if out is not None else run / "figures" / "crease.png")


def branch_figure(run: Path | str, out: Path | str | None = None) -> Path:
    """Write ``figures/branch.png`` of a ``--stretch-range`` run: (a) the fold length against the
    compression with the fit ``L = c sqrt(H (lambda_0 - lambda))`` (inset: L^2, a straight line ending at
    lambda_0), (b) the energy difference ``-Delta E`` against L, log-log, with the slope-4 guide of the
    Landau picture (docs/crease.md). Reads ``branch.nc``; the fit (4 steps or more) is made again from
    it, as ``fits.fold_length`` of the summary was."""
    from matplotlib.ticker import MaxNLocator

    run = Path(run)
    ds = block_units(io.read_dataset(run / "branch.nc"))
    lam, L, dE = ds.stretch.values, ds.fold_length.values, ds.energy_difference.values
    fit = fold_length_vs_stretch_fit(lam, L) if lam.size >= 4 else None
    fig = new_figure((10, 4.2))
    ax_a, ax_b = fig.subplots(1, 2)
    ax_a.plot(lam, L, "o", label="equilibrium creases")
    ins = ax_a.inset_axes([0.1, 0.12, 0.4, 0.38])
    ins.plot(lam, L**2, "o", ms=3)
    if fit is not None:
        lf = np.linspace(lam.min(), fit["stretch_0"], 100)
        Lf = fit["c"] * np.sqrt(np.clip(fit["stretch_0"] - lf, 0.0, None))
        ax_a.plot(lf, Lf, "r-", label=f"c = {fit['c']:.3f}, lambda_0 = {fit['stretch_0']:.5f}")
        ins.plot(lf, Lf**2, "r-")
    ins.set_title("L^2", fontsize=7)
    ins.tick_params(labelsize=6)
    ins.xaxis.set_major_locator(MaxNLocator(3))
    ax_a.set_xlabel("compression lambda")
    ax_a.set_ylabel("fold length L / H")
    ax_a.legend(loc="upper right", fontsize=8)
    panel_title(ax_a, "a", "fold length along the crease branch")
    neg = dE < 0
    ax_b.loglog(L[neg], -dE[neg], "o", label="-Delta E (creased - uncreased)")
    if neg.sum() >= 1:
        Lg = np.geomspace(L[neg].min(), L[neg].max(), 10)
        i = int(np.argmax(L[neg]))
        ax_b.loglog(Lg, -dE[neg][i] * (Lg / L[neg][i]) ** 4, "k--", lw=0.8, label="slope 4 (Landau)")
    ax_b.set_xlabel("fold length L / H")
    ax_b.set_ylabel("-Delta E / (mu H^2)")
    ax_b.legend(fontsize=8)
    panel_title(ax_b, "b", "energy of the crease")
    return save(fig, Path(out) if out is not None else run / "figures" / "branch.png")


