"""The figures of the report, drawn from the saved stage runs only (``summary.json``, ``branch.nc``).

Each figure is written to ``DIR/figures/NAME.png`` and ``.pdf``; a panel whose stage gave nothing says
why instead of drawing. Lengths of the furrow and the cycle in ell, of the block in H; stresses in mu.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Callable

import numpy as np

from crease.plots.style import legend_below, new_figure, panel_title, save
from crease.reproduce.laws import SP_WINDOW, Saved, fold_solution_at_T, furrow_end, opening_drift

log = logging.getLogger(__name__)

FORMATS = ("png", "pdf")
FURROW, CREASE, FIT = "C0", "C3", "k"


def _say_missing(ax, text: str) -> None:
    ax.text(0.5, 0.5, f"not determined:\n{text}", ha="center", va="center", transform=ax.transAxes,
            fontsize=8, wrap=True)
    ax.set_xticks([])
    ax.set_yticks([])


def _why(saved: Saved, stage: str, what: str) -> str:
    return saved.failure(stage) or f"no saved {what}"


# --- panels ----------------------------------------------------------------------------------------
def draw_collapse(ax, ds, sim: dict, *, profiles_ax=None) -> None:
    """Paper Fig. 3: the furrow's profiles (``profiles_ax``) and their collapse onto Phi(xi; a)."""
    from crease.analysis import furrow as fa
    from crease.theory.similarity import similarity_function

    ell = fa.branch_length_scale(ds)
    steps = fa.profile_steps(ds, 8)
    kappas = ds["kappa"].values[steps] * ell
    colors = [f"C{i % 10}" for i in range(len(steps))]
    for step, k, c in zip(steps, kappas, colors):
        x, y = fa.tip_profile(ds, int(step))
        if profiles_ax is not None:
            keep = np.abs(x) <= 2 * fa.X_MAX
            profiles_ax.plot(x[keep], y[keep], "-", lw=0.9, color=c, label=f"κℓ = {k:.3g}")
        x, y = fa.similarity_window(x, y, k)
        for sign in (1, -1):  # both halves of the symmetric furrow
            ax.plot(sign * x * k**0.75, y * k**0.5, "o", ms=2.5, mew=0, alpha=0.8, color=c)
    a = sim.get("a")
    if a is not None:
        xi = np.linspace(-fa.XI_MAX, fa.XI_MAX, 401)
        ax.plot(xi, similarity_function(xi, a), "-", color=FIT, lw=1.2, label=f"Φ(ξ; a), a = {a:.3g}")
    ax.set_xlabel("ξ = x κ^(3/4)  (ℓ = 1)")
    ax.set_ylabel("η = (y − y_tip) κ^(1/2)")
    if profiles_ax is not None:
        profiles_ax.set_xlabel("x / ℓ (from the axis)")
        profiles_ax.set_ylabel("(y − y_tip) / ℓ")


def draw_opening(ax, sim: dict) -> None:
    """The opening a fitted to each profile alone against kappa ell (the drift), and the common a."""
    drift = opening_drift(sim)
    ax.semilogx(sim["kappa_ell_by_profile"], sim["a_by_profile"], "o-", color=FURROW, label="a of each profile")
    ax.axhline(sim["a"], color=FIT, lw=0.9, ls="--", label=f"common a = {sim['a']:.3g}")
    ax.set_xlabel("tip curvature κℓ")
    ax.set_ylabel("opening a")
    if drift:
        ax.set_title(f"drift {100 * drift['slope_per_decade']:.0f} ± {100 * drift['slope_err']:.0f} % of a per decade",
                     fontsize=8, loc="right")


def draw_synthetic(ax, ds, fits: dict, truth: dict | None) -> None:
    """The synthetic shadowgraph's (kappa ell)^(-1/2) against d/ell: a straight line for n = 2."""
    ell = float(ds.attrs.get("ell", 1.0))
    d, k = ds["d"].values / ell, ds["kappa"].values * ell
    ok = np.isfinite(d) & np.isfinite(k) & (k > 0)
    ax.plot(d[ok], k[ok] ** -0.5, "o", ms=3, color=FURROW, label="analysed frames")
    cur = fits.get("curvature") or {}
    if cur.get("k_fixed_exponent") is not None and cur.get("d_c_fixed_exponent") is not None:
        dd = np.linspace(d[ok].min(), cur["d_c_fixed_exponent"], 50)
        ax.plot(dd, (cur["d_c_fixed_exponent"] - dd) / np.sqrt(cur["k_fixed_exponent"]), "-", color=FIT, lw=1,
                label=f"eq. (1), n = 2: d_c/ℓ = {cur['d_c_fixed_exponent']:.4f}")
    if truth:
        ax.axvline(truth["d_c"], color="0.5", ls=":", label=f"truth d_c/ℓ = {truth['d_c']:g}")
    ax.set_xlabel("d / ℓ")
    ax.set_ylabel("(κℓ)^(−1/2)")
    ax.text(0.03, 0.05, "SYNTHETIC images", transform=ax.transAxes, fontsize=8, color="0.3")


def _block(ds):
    from crease.analysis.block import block_units

    return block_units(ds)


def _power_law_panel(ax, x, y, fit: dict, lo: str, hi: str, *, letter: str, data: str, xlabel: str,
                     ylabel: str) -> None:
    ok = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    ax.loglog(x[ok], y[ok], ".", ms=2, color=CREASE, label=data)
    if fit.get("exponent") is None:
        ax.plot([], [], " ", label=f"{letter}: not determined ({fit.get('reason')})")
    else:
        xf = np.geomspace(fit[lo], fit[hi], 50)
        ax.loglog(xf, fit["prefactor"] * xf ** fit["exponent"], "-", color=FIT, lw=1,
                  label=f"{letter} = {fit['exponent']:.4f} over {fit['decades']:.1f} decades")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)


def draw_cusp(ax, ds, fits: dict) -> None:
    """The free surface above C, log-log, with the free fit y ∝ x^n (paper: n = 2/3)."""
    last = _block(ds).isel(step=-1)
    _power_law_panel(ax, last.profile_x.values, last.profile_y.values, fits["cusp"], "x_min", "x_max", letter="n",
                     data="surface above C", xlabel="x / H (from the symmetry line)", ylabel="y / H (from C)")


def draw_traction(ax, ds, fits: dict) -> None:
    """The contact traction along T-C against the distance to C, with the free fit t ∝ s^m (paper: 1/2)."""
    last = _block(ds).isel(step=-1)
    _power_law_panel(ax, last.traction_distance.values, last.traction.values, fits["traction"], "s_min", "s_max",
                     letter="m", data="contact traction", xlabel="distance to C along the fold, s / H",
                     ylabel="normal traction / μ")


def draw_fold_tip(ax, ds) -> None:
    """(SP) near T: theta/(2 Theta), sqrt2 r/R and sqrt2 x the larger stretch against R, three rays."""
    last = ds.isel(step=-1)
    H = float(ds.attrs["H"])
    xc = float(last["fold_reference_length"]) / H
    R, Th = last["tip_R"].values / H, last["tip_Theta"].values
    sp = fold_solution_at_T(ds)
    for i, angle in enumerate(np.unique(Th[np.isfinite(Th)])):
        m = np.isclose(Th, angle)
        lab = f"Θ = {angle / np.pi:.3g}π"
        ax.semilogx(R[m] / xc, last["tip_theta"].values[m] / (2 * angle), "-", color=f"C{i}", label=f"θ/2Θ, {lab}")
        ax.semilogx(R[m] / xc, np.sqrt(2) * last["tip_r"].values[m] / R[m] / H, "--", color=f"C{i}", label=f"√2 r/R, {lab}")
        ax.semilogx(R[m] / xc, last["tip_stretch_major"].values[m] / np.sqrt(2), ":", color=f"C{i}")
    if sp:
        ax.axvspan(sp["window_R"][0] / xc, sp["window_R"][1] / xc, color="0.9", zorder=0, label="compared")
    ax.axhline(1.0, color="k", lw=0.6)
    ax.set_ylim(0.8, 1.2)
    ax.set_xlabel("reference distance from T, R / X_C")
    ax.set_ylabel("computed / fold solution (SP)")


def draw_pressure(ax, ds) -> None:
    last = ds.isel(step=-1)
    H, mu = float(ds.attrs["H"]), float(ds.attrs["mu"])
    m = np.isclose(last["tip_Theta"].values, np.pi / 4)
    r, p = last["tip_r"].values[m] / H, last["tip_pressure"].values[m] / mu
    ok = np.isfinite(r) & np.isfinite(p) & (r > 0)
    ax.semilogx(r[ok], p[ok], "o", ms=3, color=CREASE, label="p on the ray Θ = π/4")
    sp = fold_solution_at_T(ds) or {}
    if "pressure_slope" in sp:
        rr = np.geomspace(r[ok].min(), r[ok].max(), 30)
        i = int(np.argmax(r[ok]))
        ax.semilogx(rr, p[ok][i] - 1.5 * np.log(rr / r[ok][i]), "-", color=FIT, lw=1,
                    label=f"−(3/2) μ ln r; fitted slope {sp['pressure_slope']:.4f} μ "
                          f"(from {SP_WINDOW[0]:g} tip elements)")
    ax.set_xlabel("deformed distance from T, r / H")
    ax.set_ylabel("solid pressure p / μ")


def draw_fold_length(ax, ds, fits: dict) -> None:
    b = _block(ds)
    lam, L = b.stretch.values, b.fold_length.values
    ax.plot(lam, L, "o", color=CREASE, label="equilibrium creases")
    fl = fits.get("fold_length") or {}
    if fl.get("stretch_0") is None:
        ax.plot([], [], " ", label=f"fold-length law: not determined ({fl.get('reason')})")
    else:
        lf = np.linspace(lam.min(), fl["stretch_0"], 100)
        ax.plot(lf, fl["c"] * np.sqrt(np.clip(fl["stretch_0"] - lf, 0, None)), "-", color=FIT, lw=1,
                label=f"L = c √(H(λ0 − λ)): c = {fl['c']:.3f}, λ0 = {fl['stretch_0']:.5f}")
        ax.axvline(fl["stretch_0"], color="0.5", ls=":", lw=0.8)
    ax.set_xlabel("compression λ")
    ax.set_ylabel("fold length L / H")


def draw_cycle_fold(ax, ds, summary: dict) -> None:
    """Paper Fig. 2b: L/ell against d/ell on both branches."""
    ell = float(ds.attrs["ell"])
    d, L = ds["d"].values / ell, ds["fold_length"].values / ell
    br, dr = ds["branch"].values, ds["direction"].values
    for b, color, name in ((0, FURROW, "furrow"), (1, CREASE, "crease")):
        for direc, fill, verb in ((0, True, "deflation"), (1, False, "re-inflation")):
            m = (br == b) & (dr == direc)
            if m.any():
                ax.plot(d[m], L[m], "o", ms=3, color=color, mfc=color if fill else "none", label=f"{name}, {verb}")
    tr = summary.get("transition") or {}
    for key, ls, lab in (("d_b", "--", "d_b"), ("d0", "-.", "d0")):
        if tr.get(key) is not None:
            ax.axvline(tr[key], color="0.4", ls=ls, lw=0.8, label=f"{lab}/ℓ = {tr[key]:.4f}")
    fold = (summary.get("fits") or {}).get("fold") or {}
    if fold.get("c") is not None:
        dd = np.linspace(fold["d0"], fold["window"][1], 100)
        ax.plot(dd, fold["c"] * np.sqrt(np.clip(dd - fold["d0"], 0, None)), "-", color=FIT, lw=1,
                label=f"eq. (2): c = {fold['c']:.3g}")
    d_b = tr.get("d_b")
    if d_b is not None:
        ax.set_xlim(0.6 * d_b, 1.05 * np.nanmax(d))
    ax.set_xlabel("deflection d / ℓ")
    ax.set_ylabel("fold length L / ℓ")


def draw_furrow_end(ax_v, ax_law, ds, fits: dict) -> None:
    """The stable furrow ends at a minimum of V: V/V0 against kappa ell, and the tip-stretch law."""
    from crease.analysis.furrow import beyond_volume_minimum, branch_length_scale

    ell = branch_length_scale(ds)
    k, V = ds["kappa"].values * ell, ds["volume_fraction"].values
    past = beyond_volume_minimum(ds)
    ok = np.isfinite(k) & (k > 0)
    ax_v.semilogx(k[ok & ~past], V[ok & ~past], "o", ms=3, color=FURROW, label="stable (volume control)")
    ax_v.semilogx(k[ok & past], V[ok & past], "o", ms=3, mfc="none", color=FURROW, label="beyond the minimum of V")
    end = furrow_end(ds, fits.get("stop_reason"))
    if end:
        ax_v.axvline(end["kappa_ell"], color=CREASE, ls="--", lw=0.9,
                     label=f"minimum of V: κℓ = {end['kappa_ell']:.3g}")
    ax_v.set_xlabel("tip curvature κℓ")
    ax_v.set_ylabel("V / V0")
    lam = ds["tip_stretch"].values
    ax_law.plot(lam[ok & ~past], k[ok & ~past] ** -0.5, "o", ms=3, color=FURROW)
    ax_law.plot(lam[ok & past], k[ok & past] ** -0.5, "o", ms=3, mfc="none", color=FURROW)
    tip = fits.get("tip_stretch") or {}
    if tip.get("c") is not None:
        ll = np.linspace(tip["lambda_star"], np.nanmax(lam[ok]), 50)
        ax_law.plot(ll, tip["c"] * (ll - tip["lambda_star"]), "-", color=FIT, lw=1,
                    label=f"(κℓ)^(−1/2) = {tip['c']:.3g} (λ_tip − {tip['lambda_star']:.3f})")
        ax_law.axvline(tip["biot_stretch"], color="0.5", ls=":", label=f"Biot stretch {tip['biot_stretch']:.4f}")
    ax_law.set_ylim(0, 1.2)  # the sharp furrow, kappa ell > 0.7
    ax_law.set_xlabel("surface stretch at the tip λ_tip")
    ax_law.set_ylabel("(κℓ)^(−1/2)")


def draw_maxwell(ax, ds, transition: dict | None = None) -> None:
    """E_furrow − E_crease at equal V, on the crease states inside the stable furrow's range of V."""
    from scipy.interpolate import CubicSpline

    ell, mu = float(ds.attrs["ell"]), float(ds.attrs["mu"])
    br, dr = ds["branch"].values, ds["direction"].values
    V, E = ds["volume_fraction"].values, ds["energy"].values / (mu * ell**2)
    fur = (br == 0) & (dr == 0)
    Vf, Ef = V[fur], E[fur]
    k = int(np.argmin(Vf))
    Vf, Ef = Vf[: k + 1][::-1], Ef[: k + 1][::-1]
    cr = br == 1
    inside = cr & (V >= Vf.min()) & (V <= Vf.max())
    if inside.sum() < 2:
        _say_missing(ax, "no crease state inside the stable furrow's range of V")
        return
    dE = CubicSpline(Vf, Ef)(V[inside]) - E[inside]
    ax.plot(V[inside], dE, "o", ms=3, color=CREASE, label="E_furrow − E_crease at equal V")
    ax.axhline(0, color="k", lw=0.6)
    v0 = (transition or {}).get("volume_fraction_0")
    if v0 is not None:
        ax.axvline(v0, color="0.4", ls="-.", lw=0.8, label=f"the fold vanishes (d0): V/V0 = {v0:.4f}")
    ax.set_xlabel("V / V0")
    ax.set_ylabel("energy difference / (μ ℓ²)")


def draw_fold_law(ax_d, ax_v, ds, fits: dict) -> None:
    """Eq. (2) on the cycle: L against d - d0 (log-log, slope 1/2 beside it) and V against L^2 (the volume
    law V = V0 - s L^2 on the shortest folds)."""
    ell = float(ds.attrs["ell"])
    cr = ds["branch"].values == 1
    d, L, V = ds["d"].values[cr] / ell, ds["fold_length"].values[cr] / ell, ds["volume_fraction"].values[cr]
    fold = fits.get("fold") or {}
    if fold.get("d0") is not None:
        u = d - fold["d0"]
        ok = u > 0
        ax_d.loglog(u[ok], L[ok], "o", ms=3, color=CREASE, label="crease states")
        uu = np.geomspace(u[ok].min(), u[ok].max(), 20)
        ax_d.loglog(uu, fold["c"] * np.sqrt(uu), "-", color=FIT, lw=1, label="slope 1/2 (eq. 2)")
        ax_d.set_xlabel(f"(d − d0)/ℓ, d0/ℓ = {fold['d0']:.4f} (fit with β = 1/2)")
        ax_d.set_ylabel("fold length L / ℓ")
    else:
        _say_missing(ax_d, fold.get("reason") or "no fold-length fit")
    law = fold.get("volume_law") or {}
    ax_v.plot(L**2, V, "o", ms=3, color=CREASE, label="crease states")
    if law.get("volume_fraction_0") is not None:
        w = law["fold_length_window"][1] ** 2
        LL = np.linspace(0, 1.5 * w, 20)
        ax_v.plot(LL, law["volume_fraction_0"] - law["slope"] * LL, "-", color=FIT, lw=1,
                  label=f"V/V0 = {law['volume_fraction_0']:.4f} − {law['slope']:.3g} L²")
        ax_v.set_xlim(0, 4 * w)
        sel = L**2 <= 4 * w
        if sel.any():
            ax_v.set_ylim(V[sel].min() - 0.002, law["volume_fraction_0"] + 0.002)
    ax_v.ticklabel_format(axis="x", style="sci", scilimits=(0, 0))
    ax_v.set_xlabel("L² / ℓ²")
    ax_v.set_ylabel("V / V0")


def draw_theory(ax_z, ax_phi, saved: Saved) -> None:
    from crease.reproduce.stages import SIMILARITY_OPENING, THEORY_STRETCHES
    from crease.theory.similarity import similarity_far_limit, similarity_function, similarity_tip_limit

    for i, lam in enumerate(THEORY_STRETCHES):
        s = saved.summary(f"theory/exponents-{lam:g}")
        if s is None:
            continue
        z = np.asarray(s["exponents"], float)
        ax_z.plot(np.full(z.size, lam), z, "o", ms=5, color=f"C{i}", label=f"zeros of D, λ = {lam:g}")
        ax_z.plot([lam], [s["dominant_regular"]], "*", ms=12, color=CREASE, mec="k",
                  label="selected (regular pressure)" if i == 0 else None)
    if not ax_z.lines:
        _say_missing(ax_z, saved.failure("theory") or "no saved theory run")
    for j in range(1, 9):
        ax_z.axhline(j / 2, color="0.85", lw=0.6, zorder=0)
    ax_z.set_xlabel("stretch λ (paper's convention)")
    ax_z.set_ylabel("cusp exponent α")
    xi = np.geomspace(1e-3, 1e4, 300)
    a = SIMILARITY_OPENING
    ax_phi.loglog(xi, similarity_function(xi, a), "-", color=CREASE, lw=2, label=f"Φ(ξ; a = {a:g})")
    ax_phi.loglog(xi, similarity_tip_limit(xi), "k:", label="ξ²/2 (tip)")
    ax_phi.loglog(xi, similarity_far_limit(xi, a), "k--", label="(a ξ)^(2/3) (cusp)")
    ax_phi.set_ylim(1e-7, None)
    ax_phi.set_xlabel("|ξ|")
    ax_phi.set_ylabel("Φ")


# --- figures ---------------------------------------------------------------------------------------
def _figure(path: Path, size, shape, draw: Callable) -> Path:
    fig = new_figure(size)
    axes = np.atleast_1d(fig.subplots(*shape)).ravel()
    draw(axes)
    legend_below(fig, ncols=3)
    return save(fig, path, formats=FORMATS)


def write_figures(root: Path, stages: dict[str, dict]) -> dict[str, Path]:
    """Every figure of the report into ``root/figures``; returns {name: PNG path}."""
    saved = Saved(root, stages)
    out = Path(root) / "figures"
    out.mkdir(parents=True, exist_ok=True)
    fur_s, fur = saved.summary("furrow"), saved.branch("furrow")
    fold_s, fold = saved.summary("fold"), saved.branch("fold")
    br_s, br = saved.summary("fold-branch"), saved.branch("fold-branch")
    cyc_s, cyc = saved.summary("cycle"), saved.branch("cycle")
    syn_s, syn = saved.summary("synthetic/analysis"), saved.branch("synthetic/analysis")
    figures: dict[str, Path] = {}

    def fig2_missing(axes):
        for ax in axes:
            _say_missing(ax, _why(saved, "cycle", "cycle run"))

    def fig3(axes):
        a, b, c, d = axes
        if fur is None or fur_s is None:
            for ax in (a, b, c):
                _say_missing(ax, _why(saved, "furrow", "furrow run"))
        else:
            sim = fur_s["fits"].get("similarity") or {}
            draw_collapse(b, fur, sim, profiles_ax=a)
            panel_title(a, "a", "simulated profiles")
            panel_title(b, "b", "collapse onto Φ")
            if sim.get("a_by_profile"):
                draw_opening(c, sim)
            else:
                _say_missing(c, sim.get("reason") or "no profile fitted alone")
            panel_title(c, "c", "opening a per profile")
        if syn is None or syn_s is None:
            _say_missing(d, _why(saved, "synthetic", "synthetic analysis"))
        else:
            from crease.reproduce.stages import SYNTHETIC

            draw_synthetic(d, syn, syn_s["fits"], {"d_c": SYNTHETIC["d_c"]})
        panel_title(d, "d", "synthetic shadowgraph, analysed")

    def fig4(axes):
        a, b, c, d, e, f = axes
        if fold is None or fold_s is None:
            for ax in (a, b, c, d):
                _say_missing(ax, _why(saved, "fold", "fold run"))
        else:
            draw_cusp(a, fold, fold_s["fits"])
            draw_traction(b, fold, fold_s["fits"])
            if "tip_R" in fold:
                draw_fold_tip(c, fold)
                draw_pressure(d, fold)
            else:
                for ax in (c, d):
                    _say_missing(ax, "the fold run has no fields near T")
        for ax, letter, text in ((a, "a", "cusp above C"), (b, "b", "traction along T-C"),
                                 (c, "c", "fold solution at T"), (d, "d", "pressure at T")):
            panel_title(ax, letter, text)
        if br is None or br_s is None:
            for ax in (e, f):
                _say_missing(ax, _why(saved, "fold-branch", "fold branch"))
        else:
            draw_fold_length(e, br, br_s["fits"])
            b_ = _block(br)
            lam, L = b_.stretch.values, b_.fold_length.values
            f.plot(lam, L**2, "o", color=CREASE)
            fl = br_s["fits"].get("fold_length") or {}
            if fl.get("stretch_0") is not None:
                lf = np.linspace(lam.min(), fl["stretch_0"], 50)
                f.plot(lf, fl["c"] ** 2 * (fl["stretch_0"] - lf), "-", color=FIT, lw=1)
            f.set_xlabel("compression λ")
            f.set_ylabel("L² / H²")
        panel_title(e, "e", "fold-length law")
        panel_title(f, "f", "L², linear in λ")

    def theory(axes):
        draw_theory(axes[0], axes[1], saved)
        panel_title(axes[0], "a", "zeros of D(α, λ)")
        panel_title(axes[1], "b", "similarity function")

    def furrow_end_fig(axes):
        if fur is None or fur_s is None:
            for ax in axes:
                _say_missing(ax, _why(saved, "furrow", "furrow run"))
            return
        draw_furrow_end(axes[0], axes[1], fur, {**fur_s["fits"], "stop_reason": fur_s.get("stop_reason")})
        panel_title(axes[0], "a", "volume against tip curvature")
        panel_title(axes[1], "b", "tip-stretch law")

    def fold_law(axes):
        if cyc is None or cyc_s is None or not (cyc["branch"].values == 1).any():
            for ax in axes:
                _say_missing(ax, _why(saved, "cycle", "crease state on the cycle"))
            return
        draw_fold_law(axes[0], axes[1], cyc, cyc_s.get("fits") or {})
        panel_title(axes[0], "a", "fold length against d − d0")
        panel_title(axes[1], "b", "the volume law")

    def opening(axes):
        sim = (fur_s or {}).get("fits", {}).get("similarity") or {}
        if sim.get("a_by_profile"):
            draw_opening(axes[0], sim)
        else:
            _say_missing(axes[0], _why(saved, "furrow", "similarity fit") if fur_s is None
                         else sim.get("reason") or "no profile fitted alone")
        panel_title(axes[0], "a", "opening of each profile")

    def maxwell(axes):
        if cyc is None or cyc_s is None or not (cyc["branch"].values == 1).any():
            _say_missing(axes[0], _why(saved, "cycle", "crease state on the cycle")
                         if cyc_s is None or cyc_s.get("stop_reason") == "complete"
                         else f"the cycle stopped: {cyc_s.get('stop_reason')}")
            return
        draw_maxwell(axes[0], cyc, cyc_s.get("transition"))
        panel_title(axes[0], "a", "crease against furrow energy")

    def headline(axes):
        a, b, c = axes
        if cyc is not None and cyc_s is not None and (cyc["branch"].values == 1).any():
            draw_cycle_fold(a, cyc, cyc_s)
            panel_title(a, "a", "Fig. 2: furrow and crease")
        elif br is not None and br_s is not None:
            draw_fold_length(a, br, br_s["fits"])
            panel_title(a, "a", "Fig. 4: fold-length law")
        else:
            _say_missing(a, _why(saved, "cycle", "cycle run"))
        if fur is not None and fur_s is not None:
            draw_collapse(b, fur, fur_s["fits"].get("similarity") or {})
        else:
            _say_missing(b, _why(saved, "furrow", "furrow run"))
        panel_title(b, "b", "Fig. 3: collapse onto Φ")
        if fold is not None and fold_s is not None:
            draw_cusp(c, fold, fold_s["fits"])
        else:
            _say_missing(c, _why(saved, "fold", "fold run"))
        panel_title(c, "c", "Fig. 4: cusp y ∝ x^(2/3)")

    if cyc is not None and cyc_s is not None:
        from crease.plots.cycle import cycle_figure

        try:
            figures["fig2"] = cycle_figure(cyc, cyc_s.get("fits") or {}, cyc_s.get("transition") or {}, out / "fig2.png")
        except Exception as exc:  # noqa: BLE001 - as below
            log.warning("figure fig2 failed: %s", exc)
    drawn = [("fig2", (10, 4), (1, 2), fig2_missing)] if "fig2" not in figures else []
    for name, size, shape, draw in (("headline", (13, 4), (1, 3), headline), *drawn,
                                    ("fig3", (10, 8), (2, 2), fig3), ("fig4", (13, 8), (2, 3), fig4),
                                    ("theory", (10, 4), (1, 2), theory),
                                    ("finding-furrow-end", (10, 4), (1, 2), furrow_end_fig),
                                    ("finding-opening", (5.5, 4), (1, 1), opening),
                                    ("finding-fold-law", (10, 4), (1, 2), fold_law),
                                    ("finding-maxwell", (5.5, 4), (1, 1), maxwell)):
        try:
            figures[name] = _figure(out / f"{name}.png", size, shape, draw)
        except Exception as exc:  # noqa: BLE001 - one broken figure must not lose the report
            log.warning("figure %s failed: %s", name, exc)
            figures[name] = _figure(out / f"{name}.png", (6, 3), (1, 1),
                                    lambda axes, exc=exc: _say_missing(axes[0], f"the figure failed ({exc})"))
    return figures
