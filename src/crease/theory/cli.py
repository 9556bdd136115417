"""``crease theory ...``: the cusp exponents and the similarity function from the command line.

Thin: options are checked where they are declared, before any work (one line ``error: ...`` on stderr
naming the option and its range, exit code 2; ``--out`` must be a writable folder whose parent
exists), the work is done by :mod:`crease.theory`. Outputs follow the run-directory contract:
``summary.json`` and ``figures/*.png``, written atomically with the user's umask (:mod:`crease.io`),
the figures lettered, labelled and with their legend under the panels (:mod:`crease.plots.style`).
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import typer

from crease.experiment.cli_options import OneLineCommand, OneLineGroup, option, output_folder
from crease.experiment.cli_options import fail as _fail
from crease.io import versions, write_json_atomic
from crease.params import Spec
from crease.plots.style import legend_below, new_figure, panel_title, save

app = typer.Typer(help="Theory: cusp exponents (linearised analysis near C) and the similarity function.",
                  cls=OneLineGroup,
                  no_args_is_help=True)

_FIGURE_STRETCHES = (0.6, 1.0, 1.5, 2.0)

#: Stretches where the cusp determinant is computed to round-off: outside it the quadrature of I_1,
#: I_2 fails (below 0.2 and above 5, measured) or takes minutes, and zeros go missing (at 8). The
#: range is the same in both conventions (one is the inverse of the other).
STRETCH = Spec("stretch lambda near C (see --convention)", ge=0.2, le=5.0)
#: The search for zeros of D costs about 0.1 s per unit of alpha.
ALPHA_MAX = Spec("search zeros of D in (0, alpha-max]", gt=0, le=20.0)
OPENING = Spec("opening parameter a of the cusp y = (a x)^(2/3)", gt=0, le=1e3)
CONVENTION = Spec("paper: lambda as in the paper's g (stretch 1/lambda along the cusp line); map: lambda is the "
                  "stretch along the cusp line (x = lambda X)", choices=("paper", "map"))
EPS = Spec("values of eps for the parametric curves (repeatable)", ge=0, le=100.0)


@app.command("exponents", cls=OneLineCommand)
def exponents_command(
    stretch: float = option(..., STRETCH, "--stretch"),
    alpha_max: float = option(4.0, ALPHA_MAX, "--alpha-max"),
    out: Path = typer.Option(..., "--out", help="Output directory (summary.json, figures/).",
                             callback=output_folder()),
    convention: str = option("paper", CONVENTION, "--convention", tp=str),
) -> None:
    """Zeros of the cusp determinant D(alpha, lambda), the exponent selected by pressure regularity,
    and a figure of D(alpha) for a few stretches."""
    from crease.errors import ConfigError
    from crease.theory import exponents as ex

    lam = ex.paper_stretch(stretch, convention)  # type: ignore[arg-type]
    lam_biot = ex.biot_stretch("paper")
    if abs(lam / lam_biot - 1.0) < 1e-9:
        _fail(f"--stretch is the Biot stretch ({ex.biot_stretch(convention):.10g} in the "  # type: ignore[arg-type]
              f"'{convention}' convention), where D vanishes for every alpha; choose another value")

    t0 = time.perf_counter()
    try:
        zeros = ex.cusp_exponents(lam, alpha_max=alpha_max)
        dominant = ex.dominant_regular_exponent(lam)
    except ConfigError as exc:
        _fail(str(exc))
    modes = [ex.cusp_mode(a, lam).to_dict() for a in zeros]
    identity = [abs(ex.i1_identity_residual(a, lam)) for a in np.linspace(0.13, alpha_max, 17)]
    elapsed = time.perf_counter() - t0

    out.mkdir(exist_ok=True)
    fig_dir = out / "figures"
    fig_dir.mkdir(exist_ok=True)
    figure = save(build_determinant_figure(lam, alpha_max), fig_dir / "determinant.png")

    summary = {
        "kind": "theory-exponents",
        "stretch": float(stretch),
        "convention": convention,
        "stretch_paper": lam,
        "stretch_along_cusp_line": 1.0 / lam,
        "biot_stretch": ex.biot_stretch(convention),  # type: ignore[arg-type]
        "alpha_max": float(alpha_max),
        "exponents": [float(a) for a in zeros],
        "dominant_regular": dominant,
        "trivial_exponents": [float(a) for a in ex.TRIVIAL_EXPONENTS if a <= alpha_max],
        "signorini_exponents": [m["alpha"] for m in modes if m["signorini"]],
        "modes": modes,
        "i1_identity_max_residual": float(max(identity)),
        "determinant": "D = det(M) / (alpha (alpha - 1)); rows: zero shear and zero normal traction "
                       "(true normal) at theta = pi; columns: particular solution (A), f_1 (B)",
        "figures": [str(figure.relative_to(out))],
        "timing": {"total_s": elapsed},
        "versions": versions(),
    }
    write_json_atomic(out / "summary.json", summary)
    typer.echo(f"exponents in (0, {alpha_max:g}]: " + ", ".join(f"{a:.10g}" for a in zeros))
    typer.echo(f"dominant regular exponent: {dominant:.10g}")


def build_determinant_figure(lam: float, alpha_max: float):
    """D(alpha) for a few stretches and the one asked (a matplotlib Figure)."""
    from crease.theory import exponents as ex

    alphas = np.linspace(1e-3, alpha_max, 400)
    fig = new_figure((6.0, 4.4))
    ax = fig.subplots()
    stretches = sorted({*_FIGURE_STRETCHES, lam})
    for s in stretches:
        values = np.array([ex.determinant(a, s) for a in alphas])
        scale = np.max(np.abs(values)) or 1.0
        ax.plot(alphas, values / scale, lw=2.0 if s == lam else 1.0,
                label=rf"$\lambda = {s:.3g}$" + (" (asked)" if s == lam else ""))
    for i in range(1, int(2 * alpha_max) + 1):
        ax.axvline(i / 2, color="0.85", lw=0.6, zorder=0)
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xlabel(r"cusp exponent $\alpha$")
    ax.set_ylabel(r"$D(\alpha,\lambda)/\max_\alpha|D|$ (dimensionless)")
    panel_title(ax, "a", "cusp determinant (paper convention)")
    legend_below(fig, ncols=3)
    return fig


def build_similarity_figure(a: float, eps: list[float]):
    """Phi(xi; a) with its limits, on linear and logarithmic axes, and the parametric curves of the
    cusp regularised by each eps (a matplotlib Figure)."""
    from crease.theory import similarity as sim

    fig = new_figure((14.0, 4.8))
    ax1, ax2, ax3 = fig.subplots(1, 3)
    xi = np.linspace(-6.0, 6.0, 601)
    phi = sim.similarity_function(xi, a)
    ax1.plot(xi, phi, "r", lw=2, label=r"$\Phi(\xi; a)$")
    ax1.plot(xi, sim.similarity_tip_limit(xi), "k:", label=r"tip: $\xi^2/2$")
    ax1.plot(xi, sim.similarity_far_limit(xi, a), "k--", label=r"far field: $(a|\xi|)^{2/3}$")
    ax1.set_ylim(0.0, 1.2 * phi.max())
    ax1.set_xlabel(r"$\xi = x\kappa^{3/4}$ (ell = 1)")
    ax1.set_ylabel(r"$\eta = y\kappa^{1/2}$ (ell = 1)")
    panel_title(ax1, "a", f"similarity function, a = {a:g}")
    xi_log = np.geomspace(1e-3, 1e5, 400)
    ax2.loglog(xi_log, sim.similarity_function(xi_log, a), "r", lw=2)
    ax2.loglog(xi_log, sim.similarity_tip_limit(xi_log), "k:")
    ax2.loglog(xi_log, sim.similarity_far_limit(xi_log, a), "k--")
    ax2.set_ylim(1e-7, 10 * sim.similarity_function(xi_log[-1], a))
    ax2.set_xlabel(r"$|\xi|$ (ell = 1)")
    ax2.set_ylabel(r"$\Phi$ (ell = 1)")
    panel_title(ax2, "b", "tip parabola and far-field cusp")
    s = np.linspace(-3.0, 3.0, 601)
    for e in sorted({0.0, *eps}):
        x, y = sim.cusp_curve(s, e, a)
        ax3.plot(x, y, "k--" if e == 0.0 else "-", lw=1.0, label=rf"$\epsilon = {e:g}$"
                 + (" (cusp)" if e == 0.0 else rf", $\kappa = {e**-2:.3g}$"))
    ax3.set_xlabel("x / ell")
    ax3.set_ylabel("y / ell")
    panel_title(ax3, "c", r"$x = \epsilon s + s^3/(2^{3/2}a),\ y = s^2/2$")
    legend_below(fig, ncols=4)
    return fig


@app.command("similarity", cls=OneLineCommand)
def similarity_command(
    a: float = option(..., OPENING, "--a"),
    out: Path = typer.Option(Path("theory-similarity"), "--out", help="Output directory.",
                             callback=output_folder()),
    eps: list[float] = option([0.25, 0.5, 1.0], EPS, "--eps"),
) -> None:
    """Draw the similarity function Phi(xi; a) with its limits and the parametric curves for several eps."""
    from crease.theory import similarity as sim

    out.mkdir(exist_ok=True)
    fig_dir = out / "figures"
    fig_dir.mkdir(exist_ok=True)
    figure = save(build_similarity_figure(a, eps), fig_dir / "similarity.png")


    check_xi = np.geomspace(1e-6, 1e6, 61)
    summary = {
        "kind": "theory-similarity",
        "a": float(a),
        "eps": [float(e) for e in eps],
        "kappa": [float(e**-2) if e > 0 else float("inf") for e in eps],
        "max_relative_residual": float(np.max(np.abs(sim.similarity_residual(
            check_xi, sim.similarity_function(check_xi, a), a)))),
        "figures": [str(figure.relative_to(out))],
        "versions": versions(),
    }
    summary["kappa"] = [k if np.isfinite(k) else None for k in summary["kappa"]]
    write_json_atomic(out / "summary.json", summary)
    typer.echo(f"wrote {figure}")
