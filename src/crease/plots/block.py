"""Paper Fig. 4 from a saved ``crease fold`` run: the deformed block near the crease coloured by the solid
pressure (reference state inset), and the log-log profile above C with the 2/3 law (traction inset).

Reads only the run directory: ``branch.nc`` (profile, traction; the last step) and
``fields/crease_mesh.npz`` (deformed mesh and pressure).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from crease import io


def crease_figure(run: Path | str, out: Path | str | None = None) -> Path:
    """Write ``figures/crease.png`` of the run directory ``run`` (or ``out``); returns the path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.tri as mtri

    from crease.scenarios.block.job import cusp_fits

    run = Path(run)
    ds = io.read_dataset(run / "branch.nc").isel(step=-1)
    mesh = np.load(run / "fields" / "crease_mesh.npz")
    L = float(ds.fold_length)
    y_t = float(ds.y_T)
    px, py = ds.profile_x.values, ds.profile_y.values
    s, t = ds.traction_distance.values, ds.traction.values
    ok_p, ok_t = np.isfinite(px) & np.isfinite(py), np.isfinite(s) & np.isfinite(t)
    fits = cusp_fits(ds)

    fig, (ax_a, ax_b) = plt.subplots(1, 2, figsize=(10, 4.5))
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
    ax_a.set_title(f"(a) lambda = {float(ds.stretch):.4f}, L = {L:.3g} H")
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
    ax_b.set_title("(b) cusp above C, y ~ (a x)^(2/3)")
    ax_b.legend(loc="lower right", fontsize=8)
    tr_ = fits["traction"]
    ins2 = ax_b.inset_axes([0.1, 0.58, 0.36, 0.36])
    pos = ok_t & (s > 0) & (t > 0)
    ins2.loglog(s[pos], t[pos], ".", ms=2)
    sf = np.geomspace(tr_["s_min"], tr_["s_max"], 30)
    ins2.loglog(sf, tr_["prefactor"] * sf ** tr_["exponent"], "r-")
    ins2.set_title(f"traction, m = {tr_['exponent']:.3f}", fontsize=7)
    ins2.tick_params(labelsize=6)
    return _save(fig, Path(out) if out is not None else run / "figures" / "crease.png")


def branch_figure(run: Path | str, out: Path | str | None = None) -> Path:
    """Write ``figures/branch.png`` of a ``--stretch-range`` run: (a) the fold length against the
    compression with the fit ``L = c sqrt(H (lambda_0 - lambda))`` (inset: L^2, a straight line ending at
    lambda_0), (b) the energy difference ``-Delta E`` against L, log-log, with the slope-4 guide of the
    Landau picture (docs/crease.md). Reads ``branch.nc``; the fit (4 steps or more) is made again from
    it, as ``fits.fold_length`` of the summary was."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from crease.scenarios.block.job import fold_length_fit

    run = Path(run)
    ds = io.read_dataset(run / "branch.nc")
    lam, L, dE = ds.stretch.values, ds.fold_length.values, ds.energy_difference.values
    fit = fold_length_fit(lam, L) if lam.size >= 4 else None
    fig, (ax_a, ax_b) = plt.subplots(1, 2, figsize=(10, 4.2))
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
    ins.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(3))
    ax_a.set_xlabel("compression lambda")
    ax_a.set_ylabel("fold length L / H")
    ax_a.legend(loc="upper right", fontsize=8)
    ax_a.set_title("(a) fold length along the crease branch")
    neg = dE < 0
    ax_b.loglog(L[neg], -dE[neg], "o", label="-Delta E (creased - uncreased)")
    if neg.sum() >= 1:
        Lg = np.geomspace(L[neg].min(), L[neg].max(), 10)
        i = int(np.argmax(L[neg]))
        ax_b.loglog(Lg, -dE[neg][i] * (Lg / L[neg][i]) ** 4, "k--", lw=0.8, label="slope 4 (Landau)")
    ax_b.set_xlabel("fold length L / H")
    ax_b.set_ylabel("-Delta E / (mu H^2)")
    ax_b.legend(fontsize=8)
    ax_b.set_title("(b) energy of the crease")
    return _save(fig, Path(out) if out is not None else run / "figures" / "branch.png")



def _save(fig, path: Path) -> Path:
    import matplotlib.pyplot as plt

    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=150)
    plt.close(fig)
    return path
