"""``crease analyze shadowgraph|particles`` and ``crease synth shadowgraph|particles``.

Thin: options are parsed here, the work is done by :mod:`crease.experiment.sequence` and
:mod:`crease.experiment.synthetic`. Each numeric option is declared once, as a
:class:`crease.params.Spec` (the analyses' options classes as :class:`crease.params.Config` fields, as
the simulations' are): its help, its check (the library's own) and its range come from there.
``--out`` is checked for being a writable folder, all before any work. Any :class:`crease.errors.CreaseError` (bad option, unreadable
file, a frame without edge under ``--strict``, ...) and any usage error is printed on one line to
stderr as ``error: ...`` and exits with code 2, before any ``summary.json`` is written.
"""

from __future__ import annotations

import inspect
import logging
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path
from typing import Iterator, Optional

import numpy as np
import typer

from crease.errors import ConfigError, CreaseError
from crease.experiment import images
from crease.experiment import particles as P
from crease.experiment import sequence as S
from crease.experiment import shadowgraph as G
from crease.experiment import synthetic as Y
from crease import params
from crease.experiment.cli_options import OneLineCommand, OneLineGroup, option, output_folder
from crease.experiment.cli_options import fail as _fail
from crease.experiment.images import SCALE_UM
from crease.params import Spec

analyze_app = typer.Typer(help="Analyse experimental image sequences into run directories.", cls=OneLineGroup,
                          no_args_is_help=True)
synth_app = typer.Typer(help="Make synthetic experiments (images with ground truth) for testing.", cls=OneLineGroup,
                        no_args_is_help=True)

#: --down is checked by the library (in any letter case: "Down" is "down"), before any work
_DOWN = typer.Option("down", "--down", help=params.help_text(images.DOWN, str, "down"), show_default=False)
# the options every analysis command has
_STRICT = typer.Option(False, help="Stop at the first bad frame instead of skipping it.")
_FIGURES = typer.Option(True, help="Write figures/.")
_PROGRESS = typer.Option(True, help="Show a progress bar.")
_FORCE = typer.Option(False, "--force", help="Replace an analysis of another configuration (or repeat a "
                      "finished one) in --out.")

#: The synthetic experiments' physical parameters (lengths in ell).
K = Spec("prefactor k of kappa ell = k ((d_c - d)/ell)^-2", gt=0, le=1e3)
D_C = Spec("critical deflection d_c/ell", gt=0, le=1e3)
D_MIN = Spec("first deflection d/ell", gt=0, le=1e3)
D_MAX = Spec("last deflection d/ell", gt=0, le=1e3)
OPENING = Spec("cusp opening a (lengths in ell)", gt=0, le=1e3)
RAMP = Spec("frames folding the surface before contact", ge=0, le=10000)
L_MIN = Spec("first fold length", unit="px", gt=0, le=8192)
L_MAX = Spec("last fold length", unit="px", gt=0, le=8192)


@contextmanager
def _progress(total: int, label: str, enabled: bool) -> Iterator:
    """A rich progress bar over frames (on stderr); yields the per-frame callback. The bar starts with
    the first frame done, so that an error found before it (a bad reference frame, mixed frame sizes)
    is the only line on stderr."""
    if not enabled:
        yield None
        return
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    bar = Progress(TextColumn(label), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn(),
                   console=Console(stderr=True), transient=False)
    task = bar.add_task(label, total=total)

    def advance(_i) -> None:
        if not bar.live.is_started:
            bar.start()
        bar.advance(task)

    try:
        yield advance
    finally:
        if bar.live.is_started:
            bar.stop()


def _echo_laws(fits: dict, which: tuple[str, ...]) -> None:
    """The fitted laws, each its values or "not determined (reason)"."""
    from crease.experiment.sequence import law_labels

    if "error" in fits:
        typer.echo(f"fits: not made ({fits['error']})")
        return
    labels = law_labels(fits)
    for key in which:
        if key in labels:
            typer.echo(labels[key])


def _count(path: Path) -> int:
    from crease.experiment.images import open_sequence

    return len(open_sequence(path))


def _analyze_shadowgraph(
    options: dict,
    path: Path = typer.Argument(..., help="TIFF stack, image, or folder of PNG/TIFF frames (file-name order)."),
    scale: float = option(..., SCALE_UM, "--scale"),
    out: Path = typer.Option(..., help="Run directory to write.", callback=output_folder()),
    down: str = _DOWN,
    reference: str = option("auto", S.REFERENCE, "--reference", tp=str),
    reference_frame: int = option(0, replace(P.FRAME_INDEX, help="frame giving the reference level with "
                                             "--reference first"), "--reference-frame", tp=int),
    ell: Optional[float] = option(None, S.ELL_MM, "--ell"),
    geometry: str = option("plane", S.GEOMETRY, "--geometry", tp=str),
    workers: int = option(1, S.WORKERS, "--workers", tp=int),
    strict: bool = _STRICT,
    figures: bool = _FIGURES,
    progress: bool = _PROGRESS,
    force: bool = _FORCE,
) -> None:
    from crease.experiment.sequence import analyse_shadowgraph

    logging.basicConfig(level=logging.ERROR, format="%(levelname)s %(name)s: %(message)s")
    try:
        opts = G.ShadowgraphOptions(**options)
        images.check_direction(down)  # before the progress bar starts
        n = _count(path)
        with _progress(n, "shadowgraph", progress) as cb:
            res = analyse_shadowgraph(path, scale_um=scale, out=out, down=down, reference=reference,
                                      reference_frame=reference_frame, ell_mm=ell, geometry=geometry,
                                      opts=opts, strict=strict, workers=workers, progress=cb,
                                      figures=figures, force=force)
    except CreaseError as exc:
        _fail(exc)
    s = res.summary
    fr = s["frames"]
    typer.echo(f"{fr['analysed']} of {fr['total']} frames analysed; {len(fr['rejected'])} rejected")
    for r in fr["rejected"]:
        typer.echo(f"  rejected: {r['reason']}")
    _echo_laws(s["fits"], ("curvature", "curvature_n2", "similarity"))
    typer.echo(f"results: {res.run.path}/ (branch.nc, summary.json, figures/)")


def _analyze_particles(
    options: dict,
    path: Path = typer.Argument(..., help="TIFF stack, image, or folder of fluorescence frames."),
    scale: float = option(..., SCALE_UM, "--scale"),
    out: Path = typer.Option(..., help="Run directory to write.", callback=output_folder()),
    down: str = _DOWN,
    ell: Optional[float] = option(None, S.ELL_MM, "--ell"),
    geometry: str = option("plane", S.GEOMETRY, "--geometry", tp=str),
    shadowgraph: Optional[Path] = typer.Option(None, help="Analysed shadowgraph run of the same frames "
                                               "(its d, kappa and profiles go into the branch)."),
    strict: bool = _STRICT,
    figures: bool = _FIGURES,
    progress: bool = _PROGRESS,
    force: bool = _FORCE,
) -> None:
    from crease.experiment.sequence import analyse_particles

    logging.basicConfig(level=logging.ERROR, format="%(levelname)s %(name)s: %(message)s")
    try:
        opts = P.ParticleOptions(**options)
        images.check_direction(down)  # before the progress bar starts
        n = _count(path)
        with _progress(n, "particles", progress) as cb:
            res = analyse_particles(path, scale_um=scale, out=out, down=down, ell_mm=ell,
                                    geometry=geometry, opts=opts, shadowgraph_run=shadowgraph,
                                    strict=strict, progress=cb, figures=figures, force=force)
    except CreaseError as exc:
        _fail(exc)
    s = res.summary
    fr = s["frames"]
    typer.echo(f"{fr['analysed']} of {fr['total']} frames analysed ({fr['folded']} with a fold); "
               f"{len(fr['rejected'])} rejected")
    for r in fr["rejected"]:
        typer.echo(f"  rejected: {r['reason']}")
    _echo_laws(s["fits"], ("fold_length",))
    typer.echo(f"results: {res.run.path}/ (branch.nc, tracks.nc, displacement.nc, summary.json)")


def _command(cls, body, name: str, doc: str):
    """``body``'s own options (those after its first parameter) and those declared in ``cls``, given
    to ``body`` as its first argument: ``params.command``."""
    extra = list(inspect.signature(body, eval_str=True).parameters.values())[1:]
    return params.command(cls, body, extra, name=name, doc=doc)


analyze_app.command("shadowgraph", cls=OneLineCommand)(_command(
    G.ShadowgraphOptions, _analyze_shadowgraph, "shadowgraph",
    "Edge, tip, d and kappa of every frame -> branch.nc, summary.json (fits), figures/."))
analyze_app.command("particles", cls=OneLineCommand)(_command(
    P.ParticleOptions, _analyze_particles, "particles",
    "Locate and link particles, displacement field, fold length L -> branch.nc, tracks.nc, summary.json."))


@synth_app.command("shadowgraph", cls=OneLineCommand)
def synth_shadowgraph(
    out: Path = typer.Option(..., help="Folder to write (images + truth.json, truth.nc).",
                          callback=output_folder()),
    frames: int = option(20, Y.FRAMES, "--frames", tp=int),
    size: int = option(384, Y.SIZE, "--size", tp=int),
    scale: float = option(10.0, SCALE_UM, "--scale"),
    ell: float = option(2.4, replace(S.ELL_MM, help="inclusion gap ell"), "--ell"),
    k: float = option(0.05, K, "--k"),
    d_c: float = option(0.6, D_C, "--d-c"),
    d_min: float = option(0.45, D_MIN, "--d-min"),
    d_max: float = option(0.55, D_MAX, "--d-max"),
    a: float = option(1.2, OPENING, "--a"),
    blur: float = option(1.5, Y.BLUR, "--blur"),
    snr: float = option(20.0, replace(Y.SNR, help="|I_air - I_gel| / noise sigma"), "--snr"),
    bits: int = option(16, Y.BITS, "--bits", tp=int),
    fmt: str = option("tiff-stack", Y.FORMAT, "--format", tp=str),
    flat_first: bool = typer.Option(True, help="Start with a flat (undeformed) reference frame."),
    seed: int = option(0, Y.SEED, "--seed", tp=int),
) -> None:
    """Synthetic shadowgraphs of furrows on the divergence law, with the ground truth beside them."""
    from crease.experiment.synthetic import cusp_law_shapes, write_shadowgraph_sequence

    try:
        s = scale * 1e-6
        if not (d_min <= d_max < d_c):
            raise ConfigError(f"--d-min, --d-max, --d-c: need d-min <= d-max < d-c, got {d_min:g}, "
                              f"{d_max:g}, {d_c:g}")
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


@synth_app.command("particles", cls=OneLineCommand)
def synth_particles(
    out: Path = typer.Option(..., help="Folder to write (images + truth.json, truth.nc).",
                          callback=output_folder()),
    size: int = option(256, Y.SIZE, "--size", tp=int),
    scale: float = option(10.0, SCALE_UM, "--scale"),
    ramp: int = option(40, RAMP, "--ramp", tp=int),
    L_min: float = option(20.0, L_MIN, "--L-min"),
    L_max: float = option(40.0, L_MAX, "--L-max"),
    steps: int = option(5, replace(Y.FRAMES, help="frames with a fold, L from --L-min to --L-max"), "--steps",
                        tp=int),
    spacing: float = option(7.0, Y.SPACING, "--spacing"),
    snr: float = option(20.0, replace(Y.SNR, help="spot peak / noise sigma"), "--snr"),
    fmt: str = option("tiff-stack", Y.FORMAT, "--format", tp=str),
    seed: int = option(0, Y.SEED, "--seed", tp=int),
) -> None:
    """Synthetic particle images of an analytic crease (fold solution + cusp), with the ground truth."""
    from crease.experiment.synthetic import crease_sequence, write_particle_sequence

    try:
        if not L_min <= L_max <= 0.5 * size:
            raise ConfigError(f"--L-min, --L-max: need L-min <= L-max <= size/2 = {0.5 * size:g} px, got "
                              f"{L_min:g}, {L_max:g}")
        fields = crease_sequence(np.linspace(L_min, L_max, steps), n_ramp=ramp, depth=0.25 * size,
                                 rho1=max(2.5 * L_max, 0.4 * size), rho2=max(6 * L_max, 1.2 * size))
        target = write_particle_sequence(out, fields, shape=(size, size), scale=scale * 1e-6,
                                         spacing=spacing, snr=snr, fmt=fmt, seed=seed)
    except CreaseError as exc:
        _fail(exc)
    typer.echo(f"{len(fields)} frames -> {target}; truth in {Path(out) / 'truth.json'}")
    typer.echo(f"analyse: crease analyze particles {target} --scale {scale:g} --out RUN")
