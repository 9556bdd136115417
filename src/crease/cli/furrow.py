"""``crease furrow``: the liquid-inclusion simulation from the command line (options from FurrowConfig)."""

from __future__ import annotations

import inspect

import typer

from crease import params
from crease.cli.common import job_options, reporting
from crease.scenarios.furrow.config import PRESETS, FurrowConfig

app = typer.Typer()


def report(result) -> None:
    s = result.summary
    typer.echo(f"stop: {s['stop_reason']} ({s['stop_message']})")
    typer.echo(f"final: V/V0 = {s['final']['volume_fraction']:.4g}, d/ell = {s['final']['d_over_ell']:.4g}, "
               f"kappa*ell = {s['final']['kappa_ell']:.4g}; {s['steps']} steps, {s['mesh']['dofs']} DOFs, "
               f"{s['timing']['wall_s']:.1f} s")
    typer.echo(f"results: {result.path}/ (summary.json, branch.nc, fields/, figures/)")


def run(cfg: FurrowConfig, *, out, force: bool, threads: int, progress: bool) -> None:
    from crease.scenarios.furrow.job import run_furrow

    report(run_furrow(cfg, out, progress=progress, threads=threads, force=force))


def _furrow(values: dict, *, preset: str, out, force: bool, threads: int, progress: bool) -> None:
    with reporting():
        run(FurrowConfig.from_preset(preset, **values), out=out, force=force, threads=threads, progress=progress)


_preset = inspect.Parameter("preset", inspect.Parameter.KEYWORD_ONLY, annotation=str, default=typer.Option(
    "fig2", "--preset", help=f"Named configuration ({', '.join(PRESETS)}); options override it."))
app.command("furrow")(params.command(
    FurrowConfig, _furrow, [_preset, *job_options("runs/furrow")], name="furrow",
    doc="Deflate the inclusion and follow the furrow; writes config.toml, branch.nc, summary.json, fields/, "
        "figures/."))
