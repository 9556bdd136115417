"""``crease furrow``: the liquid-inclusion simulation from the command line."""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Optional

import typer

from crease.errors import ConfigError

app = typer.Typer()


@app.command()
def furrow(
    preset: str = typer.Option("fig2", help="Named configuration: fig2, fig2-plane, sharpening."),
    geometry: Optional[str] = typer.Option(None, help="plane | axisym"),
    inclusion: Optional[str] = typer.Option(None, help="liquid (uniform pressure) | contracting (driven wall)"),
    material: Optional[str] = typer.Option(None, help="Gel: neo-hookean (the paper) | gent (strain-stiffening)."),
    gent_jm: Optional[float] = typer.Option(None, help="Gent locking value J_m of I1 - 3 (with --material gent)."),
    radius: Optional[float] = typer.Option(None, help="Inclusion radius R (mm)."),
    gap: Optional[float] = typer.Option(None, help="Gap ell between inclusion top and free surface (mm)."),
    modulus: Optional[float] = typer.Option(None, help="Shear modulus mu (Pa)."),
    surface_tension: Optional[float] = typer.Option(None, help="Surface tension gamma (N/m)."),
    wall_tension: Optional[float] = typer.Option(None, help="Gel-liquid tension on the inclusion wall (N/m)."),
    half_width: Optional[float] = typer.Option(None, help="Container half-width (mm)."),
    center_height: Optional[float] = typer.Option(None, help="Inclusion centre above the bottom (mm)."),
    tip_size: Optional[float] = typer.Option(None, help="Element size at the tip (units of ell)."),
    surface_size: Optional[float] = typer.Option(None, help="Element size along the surface near the axis (ell)."),
    max_curvature: Optional[float] = typer.Option(None, help="Stop when kappa*ell reaches this."),
    final_volume: Optional[float] = typer.Option(None, help="Stop when V/V0 reaches this fraction."),
    max_steps: Optional[int] = typer.Option(None, help="Step budget."),
    max_step: Optional[float] = typer.Option(None, help="Largest decrement of V/V0 per step."),
    refine_width: Optional[float] = typer.Option(None, help="Width of the refined surface band (ell)."),
    surface_layer: Optional[float] = typer.Option(None, help="Depth of an isotropic layer under that band (ell)."),
    control: Optional[str] = typer.Option(None, help="Liquid inclusion: follow the branch in the tip deflection "
                                          "(deflection) or in the surface stretch next to the tip (tip)."),
    follow_unstable: Optional[bool] = typer.Option(None, "--follow-unstable/--stop-on-instability",
                                                  help="Go on along the branch past a loss of stability."),
    out: Path = typer.Option(Path("runs/furrow"), help="Run directory."),
    progress: bool = typer.Option(True, help="Show a progress bar."),
) -> None:
    """Deflate the inclusion and follow the furrow; writes config.toml, branch.nc, summary.json, figures/."""
    from crease.scenarios.furrow.config import FurrowConfig

    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    try:
        cfg = FurrowConfig.from_preset(
            preset, geometry=geometry, inclusion=inclusion, material=material, gent_jm=gent_jm,
            radius=radius, gap=gap, modulus=modulus,
            surface_tension=surface_tension, wall_tension=wall_tension, half_width=half_width, center_height=center_height,
            tip_size=tip_size, surface_size=surface_size, max_curvature=max_curvature,
            final_volume=final_volume, max_steps=max_steps, max_step=max_step, refine_width=refine_width,
            surface_layer=surface_layer, control=control,
            follow_unstable=follow_unstable)
        from crease.scenarios.furrow.job import run_furrow

        result = run_furrow(cfg, out, progress=progress)
    except ConfigError as exc:
        typer.echo(f"error: {exc}", err=True)
        raise typer.Exit(2)
    s = result.summary
    typer.echo(f"stop: {s['stop_reason']} ({s['stop_message']})")
    typer.echo(f"final: V/V0 = {s['final']['volume_fraction']:.4g}, d/ell = {s['final']['d_over_ell']:.4g}, "
               f"kappa*ell = {s['final']['kappa_ell']:.4g}; {s['steps']} steps, {s['mesh']['dofs']} DOFs, "
               f"{s['timing']['wall_s']:.1f} s")
    typer.echo(f"results: {result.path}/ (summary.json, branch.nc, fields/, figures/)")
