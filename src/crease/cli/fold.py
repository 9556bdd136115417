"""``crease fold``: the compressed block with an equilibrium crease (paper Fig. 4) from the command line."""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Optional

import typer

from crease.errors import ConfigError, ConvergenceError

app = typer.Typer()


@app.command()
def fold(
    stretch: Optional[float] = typer.Option(None, help="Compression lambda in (0, 1]; the fold length follows."),
    fold_length: Optional[float] = typer.Option(None, help="Fold length L in units of H, in (0, 0.1]."),
    stretch_range: Optional[tuple[float, float, int]] = typer.Option(
        None, help="START STOP N: sweep lambda along the crease branch."),
    tip_size: float = typer.Option(1e-6, help="Element size at the fold tip T (units of the reference fold length)."),
    cusp_size: float = typer.Option(1e-6, help="Element size at C (units of the reference fold length)."),
    out: Path = typer.Option(Path("runs/fold"), help="Run directory."),
    threads: int = typer.Option(2, help="NGSolve threads."),
) -> None:
    """Crease in a compressed block: writes config.toml, branch.nc, summary.json (see docs/crease.md)."""
    from crease.scenarios.block.config import CreaseConfig
    from crease.scenarios.block.job import run_fold

    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    # progress: the stages and the secant iterates of the job (a default run takes ~100 s)
    logging.getLogger("crease.scenarios.block.job").setLevel(logging.INFO)
    try:
        cfg = CreaseConfig(stretch=stretch, fold_length=fold_length,
                           stretch_range=tuple(stretch_range) if stretch_range else None,
                           tip_size=tip_size, cusp_size=cusp_size)
        cfg.validate()
        summary = run_fold(cfg, out, threads=threads)
    except ConfigError as exc:
        typer.echo(f"error: {exc}", err=True)
        raise typer.Exit(2)
    except ConvergenceError as exc:
        typer.echo(f"error: the crease solve did not converge ({exc}); see docs/crease.md", err=True)
        raise typer.Exit(1)
    cusp = summary["fits"]["cusp"]
    typer.echo(f"lambda = {summary['stretch']:.5f}, L = {summary['fold_length']:.4g} H, Delta E = "
               f"{summary['energy_difference']:.3e} mu H^2; cusp exponent {cusp['exponent']:.4f} over "
               f"{cusp['decades']:.2f} decades; max penetration {summary['contact']['max_penetration']:.2e}")
    typer.echo(f"results: {out}/ (summary.json, branch.nc, fields/, figures/)")
