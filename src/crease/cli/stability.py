"""``crease stability``: the flat compressed layer's linear instability (options from StabilityConfig)."""

from __future__ import annotations

import typer

from crease import params
from crease.cli.common import job_options, reporting
from crease.scenarios.stability.config import StabilityConfig

app = typer.Typer()

PROGRESS = ("crease.scenarios.stability.job",)


def report(summary: dict, out) -> None:
    kh = summary["critical_wavenumber"]
    where = (f"at kH = {kh:.5g}" if kh is not None
             else f"at kH = {summary['critical_at_wavenumber']:.4g}; critical wavenumber not determined "
                  f"({summary['critical_wavenumber_reason']})")
    hs = summary["half_space"]
    typer.echo(f"lambda_c = {summary['critical_stretch']:.7f} {where}")
    typer.echo(f"half-space (Biot): lambda_c = {hs['stretch']:.7f}; largest |FE - exact| over the sweep "
               f"{summary['exact']['max_abs_error']:.2e}")
    typer.echo(f"results: {out}/ (summary.json, branch.nc, figures/stability.png)")


def run(cfg: StabilityConfig, *, out, force: bool, threads: int, progress: bool) -> None:
    from crease.scenarios.stability.job import run_stability

    with reporting(PROGRESS if progress else ()):
        summary = run_stability(cfg, out, threads=threads, force=force)
    report(summary, out)


def _stability(values: dict, **job) -> None:
    with reporting():
        cfg = StabilityConfig.from_dict(values)
    run(cfg, **job)


app.command("stability")(params.command(
    StabilityConfig, _stability, job_options("runs/stability"), name="stability",
    doc="Linear instability of a compressed layer bonded to a rigid base: lambda_c(kH) and its modes; writes "
        "config.toml, branch.nc, summary.json, figures/stability.png."))
