"""``crease analyze shadowgraph|particles`` and ``crease synth shadowgraph|particles``.

Thin: options are parsed here, the work is done by :mod:`crease.experiment.sequence` and
:mod:`crease.experiment.synthetic`. Any :class:`crease.errors.CreaseError` (bad option, unreadable file,
a frame without edge under ``--strict``, ...) is printed on one line to stderr and exits with code 2,
before any ``summary.json`` is written.
"""

from __future__ import annotations

import logging
import math
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator, Optional

import numpy as np
import typer

from crease.errors import ConfigError, CreaseError

analyze_app = typer.Typer(help="Analyse experimental image sequences into run directories.",
                          no_args_is_help=True)
synth_app = typer.Typer(help="Make synthetic experiments (images with ground truth) for testing.",
                        no_args_is_help=True)


def _fail(exc: Exception) -> None:
    typer.echo(f"error: {exc}", err=True)
    raise typer.Exit(2)


@contextmanager
def _progress(total: int, label: str, enabled: bool) -> Iterator:
    """A rich progress bar over frames (on stderr); yields the per-frame callback."""
    if not enabled:
        yield None
        return
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    with Progress(TextColumn(label), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn(),
                  console=Console(stderr=True), transient=False) as bar:
        task = bar.add_task(label, total=total)
        yield lambda _i: bar.advance(task)


def _count(path: Path) -> int:
    from crease.experiment.images import open_sequence

    return len(open_sequence(path))


@analyze_app.command("shadowgraph")
def analyze_shadowgraph(
    path: Path = typer.Argument(..., help="TIFF stack, image, or folder of PNG/TIFF frames (file-name order)."),
    scale: float = typer.Option(..., help="Image scale (micrometre per pixel)."),
    out: Path = typer.Option(..., help="Run directory to write."),
    down: str = typer.Option("down", help="Image direction into the gel: down | up | left | right."),
    reference: str = typer.Option("auto", help="Reference level of d: far-field (each frame's flat "
                                  "edge at the sides) | first (the edge of --reference-frame) | auto "
                                  "(first if that frame is flat, else far-field)."),
    reference_frame: int = typer.Option(0, help="Frame giving the reference level with --reference first."),
    ell: Optional[float] = typer.Option(None, help="Length unit of the fits, the inclusion gap ell (mm) "
                                        "(default 1 mm, recorded as assumed)."),
    geometry: str = typer.Option("plane", help="plane | axisym (recorded)."),
    smooth: float = typer.Option(1.0, help="Gaussian smoothing before tracing the edge (px)."),
    blur: Optional[float] = typer.Option(None, help="Optical blur sigma (px) (default: measured)."),
    window: float = typer.Option(6.0, help="kappa fit window, in tip radii above the tip."),
    tilt: bool = typer.Option(False, help="Also fit a tilt of the furrow axis."),
    workers: int = typer.Option(1, help="Processes analysing frames in parallel."),
    strict: bool = typer.Option(False, help="Stop at the first bad frame instead of skipping it."),
    figures: bool = typer.Option(True, help="Write figures/."),
    progress: bool = typer.Option(True, help="Show a progress bar."),
) -> None:
    """Edge, tip, d and kappa of every frame -> branch.nc, summary.json (fits), figures/."""
    from crease.experiment.sequence import analyse_shadowgraph
    from crease.experiment.shadowgraph import ShadowgraphOptions

    logging.basicConfig(level=logging.ERROR, format="%(levelname)s %(name)s: %(message)s")
    try:
        opts = ShadowgraphOptions(smooth_px=smooth, blur_px=blur, window_radii=window, fit_tilt=tilt)
        from crease.experiment.images import check_scale

        check_scale(scale)
        n = _count(path)
        with _progress(n, "shadowgraph", progress) as cb:
            res = analyse_shadowgraph(path, scale_um=scale, out=out, down=down, reference=reference,
                                      reference_frame=reference_frame, ell_mm=ell, geometry=geometry,
                                      opts=opts, strict=strict, workers=workers, progress=cb,
                                      figures=figures)
    except CreaseError as exc:
        _fail(exc)
    s = res.summary
    fr = s["frames"]
    typer.echo(f"{fr['analysed']} of {fr['total']} frames analysed; {len(fr['rejected'])} rejected")
    for r in fr["rejected"]:
        typer.echo(f"  rejected: {r['reason']}")
    c = s["fits"].get("curvature", {})
    if c and c.get("k") is not None and math.isfinite(float(c.get("k") or math.nan)):
        typer.echo(f"kappa ell = k ((d_c - d)/ell)^-n: n = {c['exponent']:.3g}, k = {c['k']:.4g}, "
                   f"d_c/ell = {c['d_c']:.4g}")
    typer.echo(f"results: {res.run.path}/ (branch.nc, summary.json, figures/)")


@analyze_app.command("particles")
def analyze_particles(
    path: Path = typer.Argument(..., help="TIFF stack, image, or folder of fluorescence frames."),
    scale: float = typer.Option(..., help="Image scale (micrometre per pixel)."),
    out: Path = typer.Option(..., help="Run directory to write."),
    down: str = typer.Option("down", help="Image direction into the gel: down | up | left | right."),
    ell: Optional[float] = typer.Option(None, help="Length unit of the fits, ell (mm) (default 1 mm)."),
    geometry: str = typer.Option("plane", help="plane | axisym (recorded)."),
    diameter: int = typer.Option(5, help="trackpy feature diameter (px, odd)."),
    separation: float = typer.Option(3.0, help="Minimum separation of particles (px)."),
    minmass: Optional[float] = typer.Option(None, help="Minimum integrated brightness (default: automatic)."),
    search_range: float = typer.Option(5.0, help="Largest displacement between frames (px)."),
    memory: int = typer.Option(2, help="Frames a particle may vanish and still be linked."),
    reference_frame: int = typer.Option(0, help="Undeformed reference frame."),
    axis: Optional[float] = typer.Option(None, help="Column of the symmetry axis (default: found)."),
    shadowgraph: Optional[Path] = typer.Option(None, help="Analysed shadowgraph run of the same frames "
                                               "(its d, kappa and profiles go into the branch)."),
    strict: bool = typer.Option(False, help="Stop at the first bad frame instead of skipping it."),
    figures: bool = typer.Option(True, help="Write figures/."),
    progress: bool = typer.Option(True, help="Show a progress bar."),
) -> None:
    """Locate and link particles, displacement field, fold length L -> branch.nc, tracks.nc, summary.json."""
    from crease.experiment.particles import ParticleOptions
    from crease.experiment.sequence import analyse_particles

    logging.basicConfig(level=logging.ERROR, format="%(levelname)s %(name)s: %(message)s")
    try:
        from crease.experiment.images import check_scale

        check_scale(scale)
        opts = ParticleOptions(diameter=diameter, separation=separation, minmass=minmass,
                               search_range=search_range, memory=memory,
                               reference_frame=reference_frame, axis_col=axis)
        n = _count(path)
        with _progress(n, "particles", progress) as cb:
            res = analyse_particles(path, scale_um=scale, out=out, down=down, ell_mm=ell,
                                    geometry=geometry, opts=opts, shadowgraph_run=shadowgraph,
                                    strict=strict, progress=cb, figures=figures)
    except CreaseError as exc:
        _fail(exc)
    s = res.summary
    fr = s["frames"]
    typer.echo(f"{fr['analysed']} of {fr['total']} frames analysed ({fr['folded']} with a fold); "
               f"{len(fr['rejected'])} rejected")
    for r in fr["rejected"]:
        typer.echo(f"  rejected: {r['reason']}")
    typer.echo(f"results: {res.run.path}/ (branch.nc, tracks.nc, displacement.nc, summary.json)")


@synth_app.command("shadowgraph")
def synth_shadowgraph(
    out: Path = typer.Option(..., help="Folder to write (images + truth.json, truth.nc)."),
    frames: int = typer.Option(20, help="Number of frames."),
    size: int = typer.Option(384, help="Image size (px) (square)."),
    scale: float = typer.Option(10.0, help="Scale (micrometre per pixel)."),
    ell: float = typer.Option(2.4, help="Inclusion gap ell (mm)."),
    k: float = typer.Option(0.05, help="Prefactor of kappa ell = k ((d_c - d)/ell)^-2."),
    d_c: float = typer.Option(0.6, help="Critical deflection d_c/ell."),
    d_min: float = typer.Option(0.45, help="First deflection d/ell."),
    d_max: float = typer.Option(0.55, help="Last deflection d/ell."),
    a: float = typer.Option(1.2, help="Cusp opening a (lengths in ell)."),
    blur: float = typer.Option(1.5, help="Gaussian blur sigma (px)."),
    snr: float = typer.Option(20.0, help="|I_air - I_gel| / noise sigma."),
    bits: int = typer.Option(16, help="Bit depth: 8 or 16."),
    fmt: str = typer.Option("tiff-stack", "--format", help="tiff-stack | png | tiff."),
    flat_first: bool = typer.Option(True, help="Start with a flat (undeformed) reference frame."),
    seed: int = typer.Option(0, help="Random seed."),
) -> None:
    """Synthetic shadowgraphs of furrows on the divergence law, with the ground truth beside them."""
    from crease.experiment.synthetic import cusp_law_shapes, write_shadowgraph_sequence

    try:
        s = scale * 1e-6
        if not (s > 0 and math.isfinite(s)):
            raise ConfigError(f"--scale: must be > 0, got {scale}")
        if frames < 1:
            raise ConfigError(f"--frames: must be >= 1, got {frames}")
        if not (0 < d_min <= d_max < d_c):
            raise ConfigError("need 0 < --d-min <= --d-max < --d-c")
        L = ell * 1e-3
        shapes = cusp_law_shapes(np.linspace(d_min, d_max, frames) * L, k=k, d_c=d_c * L, a=a, ell=L)
        target = write_shadowgraph_sequence(out, ([None] if flat_first else []) + shapes, shape=(size, size), scale=s, blur_px=blur,
                                            snr=snr, bit_depth=bits, fmt=fmt, seed=seed)
    except CreaseError as exc:
        _fail(exc)
    r = [1 / (sh.kappa * s) for sh in shapes]
    typer.echo(f"{frames} frames -> {target}; tip radius {max(r):.3g} to {min(r):.3g} px; "
               f"truth in {Path(out) / 'truth.json'}")
    typer.echo(f"analyse: crease analyze shadowgraph {target} --scale {scale:g} --ell {ell:g} --out RUN")


@synth_app.command("particles")
def synth_particles(
    out: Path = typer.Option(..., help="Folder to write (images + truth.json, truth.nc)."),
    size: int = typer.Option(256, help="Image size (px) (square)."),
    scale: float = typer.Option(10.0, help="Scale (micrometre per pixel)."),
    ramp: int = typer.Option(40, help="Frames folding the surface before contact."),
    L_min: float = typer.Option(20.0, "--L-min", help="First fold length (px)."),
    L_max: float = typer.Option(40.0, "--L-max", help="Last fold length (px)."),
    steps: int = typer.Option(5, help="Frames with a fold, L from --L-min to --L-max."),
    spacing: float = typer.Option(7.0, help="Mean particle spacing (px)."),
    snr: float = typer.Option(20.0, help="Spot peak / noise sigma."),
    fmt: str = typer.Option("tiff-stack", "--format", help="tiff-stack | png | tiff."),
    seed: int = typer.Option(0, help="Random seed."),
) -> None:
    """Synthetic particle images of an analytic crease (fold solution + cusp), with the ground truth."""
    from crease.experiment.synthetic import crease_sequence, write_particle_sequence

    try:
        if not (0 < L_min <= L_max):
            raise ConfigError("need 0 < --L-min <= --L-max")
        if steps < 1 or ramp < 0:
            raise ConfigError("need --steps >= 1 and --ramp >= 0")
        fields = crease_sequence(np.linspace(L_min, L_max, steps), n_ramp=ramp, depth=0.25 * size,
                                 rho1=max(2.5 * L_max, 0.4 * size), rho2=max(6 * L_max, 1.2 * size))
        target = write_particle_sequence(out, fields, shape=(size, size), scale=scale * 1e-6,
                                         spacing=spacing, snr=snr, fmt=fmt, seed=seed)
    except CreaseError as exc:
        _fail(exc)
    typer.echo(f"{len(fields)} frames -> {target}; truth in {Path(out) / 'truth.json'}")
    typer.echo(f"analyse: crease analyze particles {target} --scale {scale:g} --out RUN")
