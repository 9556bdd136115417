"""An analysed image sequence -> a run directory, in the same format as a simulation's.

``branch.nc`` has one step per frame (``frame``, ``file`` say which), with ``d`` [m], ``kappa`` [1/m],
``fold_length`` [m] and the profile ``surface_x``, ``surface_y`` [m] (see docs/run-directory.md), NaN
for a rejected frame (``rejected`` = 1, ``reason`` says why), written with the CF attributes of every
scenario's (:func:`crease.io.branch_dataset`). The fits in ``summary.json`` are those of
:func:`crease.analysis.furrow.analyse_branch`, each value the data do not determine ``null`` with a reason
(:func:`crease.analysis.honest.honest_fits`); the figures those of :func:`crease.plots.furrow.make_figures`
and ``laws.png`` (:func:`laws_figure`: each law drawn where determined, "not determined (reason)"
where not): an experiment is fitted and plotted as a simulation, and :func:`overlay_figure` draws
several runs (experiment and simulation) together.

The run directory is a :class:`crease.job.Job`'s: one writer (``.lock``), another configuration in
``out`` refused unless ``force``, the same one finished reported done; ``config.toml`` first, then
``branch.nc`` (and ``tracks.nc``, ``displacement.nc`` for particles), the figures, and ``summary.json``
last. A failed run leaves no ``summary.json``.
"""

from __future__ import annotations

import logging
import math
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Callable

import numpy as np
import xarray as xr

from crease.errors import ConfigError, ImageError, WriteError
from crease.params import Spec
from crease.analysis.honest import describe, honest_fits
from crease.experiment import images
from crease.experiment.particles import ParticleOptions, displacement_grid, pairs, track_particles
from crease.experiment.shadowgraph import FrameResult, ShadowgraphOptions, analyse_frame, find_edge, \
    is_flat
from crease.io import CF_CONVENTIONS, RunDirectory, read_dataset, versions, write_dataset_atomic
from crease.job import Job

log = logging.getLogger(__name__)

DEFAULT_ELL_MM = 1.0
#: The options of an analysis that are not those of its options class (the command line's are declared
#: by them); WORKERS is an integer.
ELL_MM = Spec("inclusion gap ell, the length unit of the fits (not given: 1 mm, recorded as assumed)",
              unit="mm", gt=0, le=1e6)
WORKERS = Spec("processes analysing frames in parallel", ge=1, le=64)
REFERENCES = ("auto", "far-field", "first")
GEOMETRIES = ("plane", "axisym")
REFERENCE = Spec("reference level of d: far-field (each frame's flat edge at the sides), first (the edge "
                 "of --reference-frame) or auto (first if that frame is flat, else far-field)", choices=REFERENCES)
GEOMETRY = Spec("geometry of the experiment (recorded)", choices=GEOMETRIES)


@dataclass
class RunResult:
    """What an analysis wrote: the run directory, its branch and its summary."""

    run: RunDirectory
    branch: xr.Dataset
    summary: dict

    @property
    def rejected(self) -> list[dict]:
        return self.summary["frames"]["rejected"]


def _check_common(scale_um: float, down: str, ell_mm: float | None, geometry: str) -> tuple[float, float]:
    scale = images.check_scale(scale_um)
    images.check_direction(down)
    GEOMETRY.check("--geometry", geometry, str)
    ell = DEFAULT_ELL_MM * 1e-3 if ell_mm is None else float(ELL_MM.check("--ell", ell_mm)) * 1e-3
    return scale, ell


def _fits(ds: xr.Dataset) -> dict:
    """The fits of :func:`crease.analysis.furrow.analyse_branch`, every undetermined value null with a
    reason (:func:`crease.analysis.honest.honest_fits`)."""
    from crease.analysis.furrow import analyse_branch

    try:
        fits = analyse_branch(ds)
    except Exception as exc:  # a fit that cannot run must not lose the measured branch
        log.warning("fits failed: %s", exc)
        return {"error": f"{type(exc).__name__}: {exc}"}
    return honest_fits(fits, ds)


def _figures(run: RunDirectory, ds: xr.Dataset, fits: dict) -> list[str]:
    """The figures of an analysis (before its summary); a figure that cannot be drawn is a warning, one
    that cannot be written ends the run unfinished."""
    from crease.plots.furrow import write_figures

    made = []
    run.figures.mkdir(parents=True, exist_ok=True)
    for name, draw in (("the paper's figures", lambda: write_figures(ds, fits, run.figures)),
                       ("laws.png", lambda: [laws_figure(ds, fits, run.figures / "laws.png")])):
        try:
            made += [str(Path(p).relative_to(run.path)) for p in draw()]
        except WriteError:
            raise
        except Exception as exc:  # a figure that cannot be drawn must not lose the measured branch
            log.warning("figure %s failed: %s", name, exc)
    return made


def law_labels(fits: dict) -> dict[str, str]:
    """One line per law of an experiment's fits: its values, or ``not determined (reason)``."""
    c = fits.get("curvature") or {}
    out = {"curvature": describe(c, "kappa ell = k ((d_c - d)/ell)^-n", lambda f: (
               f"n = {f['exponent']:.3g} +- {f['exponent_err']:.2g}, k = {f['k']:.4g}, "
               f"d_c/ell = {f['d_c']:.4g} +- {f['d_c_err']:.2g}")),
           "curvature_n2": describe(c, "n = 2", lambda f: (
               f"k = {f['k_fixed_exponent']:.4g}, d_c/ell = {f['d_c_fixed_exponent']:.4g}"),
               reason_key="reason_fixed_exponent", needed="k_fixed_exponent"),
           "similarity": describe(fits.get("similarity"), "similarity shape", lambda f: (
               f"a = {f['a']:.3g} +- {f['a_err']:.2g}"))}
    if "fold_length" in fits:
        out["fold_length"] = describe(fits["fold_length"], "L = c sqrt(ell (d - d0))", lambda f: (
            f"c = {f['c']:.3g} +- {f['c_err']:.2g}, d0/ell = {f['d0']:.4g} +- {f['d0_err']:.2g}"))
    return out


def laws_figure(ds: xr.Dataset, fits: dict, path: Path) -> Path:
    """Save :func:`build_laws_figure` as a PNG (atomically) at ``path``."""
    from crease.plots.style import save

    return save(build_laws_figure(ds, fits), Path(path))


def build_laws_figure(ds: xr.Dataset, fits: dict):
    """The measured tip curvature (model-free, and the cusp-shape fit beside it) and, with particles,
    the fold length against ``d``, each law's fit drawn where it is determined and a legend entry
    "not determined (reason)" where it is not (a matplotlib Figure)."""
    from crease.plots.furrow import divergence_law, fold_law
    from crease.plots.style import legend_below, new_figure, not_determined, panel_title

    ell = float(ds.attrs.get("ell", DEFAULT_ELL_MM * 1e-3))
    d = ds["d"].values / ell
    labels = law_labels(fits)
    kap = ds["kappa"].values * ell
    ok = np.isfinite(d) & np.isfinite(kap)
    has_fold = "fold_length" in fits
    panels = (["curvature"] if ok.any() or not has_fold else []) + (["fold"] if has_fold else [])
    fig = new_figure((6.4 * len(panels), 4.8))
    axes = dict(zip(panels, fig.subplots(1, len(panels), squeeze=False)[0]))
    d_label = f"deflection d / ell (ell = {ell * 1e3:.3g} mm)"

    def law(ax, text: str, draw) -> None:
        """Draw a law with its values as the label, or say it is not determined."""
        head, _, rest = text.partition(": ")
        if rest.startswith("not determined"):
            reason = rest[len("not determined"):].strip()[1:-1] or None
            not_determined(ax, head, reason)
        else:
            draw(text)

    if "curvature" in axes:
        ax = axes["curvature"]
        err = ds["kappa_err"].values * ell if "kappa_err" in ds else np.zeros_like(kap)
        ax.errorbar(d[ok], kap[ok], yerr=np.nan_to_num(err[ok]), fmt="o", ms=3,
                    label="kappa (local fit at the tip)")
        if "kappa_cusp" in ds:
            kc = ds["kappa_cusp"].values * ell
            okc = np.isfinite(d) & np.isfinite(kc)
            ax.plot(d[okc], kc[okc], "x", ms=4, label="kappa of the cusp-shape fit")
        c = fits.get("curvature") or {}
        dd = np.linspace(np.min(d[ok]), np.max(d[ok]), 200) if ok.any() else np.zeros(0)
        law(ax, labels["curvature"], lambda text: ax.plot(
            dd, divergence_law(dd, c["k"], c["d_c"], c["exponent"]), "-", lw=1, gid="law-free", label=text))
        law(ax, labels["curvature_n2"], lambda text: ax.plot(
            dd, divergence_law(dd, c["k_fixed_exponent"], c["d_c_fixed_exponent"], 2.0), "--", lw=1,
            gid="law-n2", label=text))
        if ok.any():
            ax.set_yscale("log")
        ax.set_xlabel(d_label)
        ax.set_ylabel("tip curvature kappa ell")
        panel_title(ax, "a", "tip curvature")
    if "fold" in axes:
        ax = axes["fold"]
        L = ds["fold_length"].values / ell
        okL = np.isfinite(d) & np.isfinite(L) & (L > 0)
        ax.plot(d[okL], L[okL], "o", ms=3, label="fold length")
        f = fits.get("fold_length") or {}

        def draw_fold(text: str) -> None:
            dd = np.linspace(max(f["d0"], np.min(d[okL]) - 0.1), np.max(d[okL]), 200) if okL.any() else []
            ax.plot(dd, fold_law(np.asarray(dd), f["c"], f["d0"]), "-", lw=1, gid="law-fold", label=text)

        law(ax, labels["fold_length"], draw_fold)
        ax.set_xlabel(d_label)
        ax.set_ylabel("fold length L / ell")
        panel_title(ax, "b" if "curvature" in axes else "a", "fold length")
    legend_below(fig, ncols=1)
    return fig


# ----------------------------------------------------------------------------------------------------
# shadowgraph
# ----------------------------------------------------------------------------------------------------


def _frame_task(args) -> FrameResult:
    ref, down, scale, ell, opts, reference_edge = args
    where = ref.describe()
    try:
        img = images.orient(images.read_frame(ref), down)
        return analyse_frame(img, scale=scale, ell=ell, index=ref.index, where=where, opts=opts,
                             reference=reference_edge)
    except ImageError as exc:
        return FrameResult(index=ref.index, where=where, ok=False, reason=str(exc))


def shadowgraph_branch(results: list[FrameResult], *, files: list[str], scale: float, ell: float,
                       attrs: dict) -> xr.Dataset:
    """The ``branch.nc`` dataset of an analysed shadowgraph sequence (one step per frame)."""
    n = len(results)
    n_node = max([r.profile_x.size for r in results if r.ok and r.profile_x is not None] or [1])
    sx = np.full((n, n_node), np.nan)
    sy = np.full((n, n_node), np.nan)
    for i, r in enumerate(results):
        if r.ok and r.profile_x is not None:
            sx[i, :r.profile_x.size] = r.profile_x
            sy[i, :r.profile_y.size] = r.profile_y

    def col(name):
        return np.array([getattr(r, name) if r.ok else np.nan for r in results], dtype=float)

    variables = {
        "d": (col("d"), "m", "deflection of the tip below the reference level (positive inward)"),
        "kappa": (col("kappa"), "1/m", "tip curvature (model-free: local fit at the tip, blur-corrected; "
                  "NaN: not determined, see kappa_reason)"),
        "kappa_err": (col("kappa_err"), "1/m", "standard error of kappa"),
        "kappa_cusp": (col("kappa_cusp"), "1/m", "tip curvature of the similarity (cusp-curve, paper eq. 3) "
                       "shape fit (NaN: not determined, see kappa_cusp_reason)"),
        "kappa_cusp_err": (col("kappa_cusp_err"), "1/m", "standard error of kappa_cusp"),
        "a": (col("a"), "1", "cusp opening a of the shape fit (lengths in ell; NaN: not determined, see "
              "a_reason)"),
        "fold_length": (np.full(n, np.nan), "m", "fold length (not seen in a shadowgraph: NaN)"),
        "surface_x": ((("step", "node"), sx), "m", "traced edge: distance from the axis"),
        "surface_y": ((("step", "node"), sy), "m", "traced edge: height above the reference level"),
        "frame": (np.array([r.index for r in results], dtype=np.int64), "1", "frame index in the sequence"),
        "tip_col": (col("tip_col"), "px", "image column of the tip"),
        "tip_row": (col("tip_row"), "px", "image row of the tip (oriented image, gel below)"),
        "reference_row": (col("ref_row"), "px", "image row of the reference level at the tip"),
        "edge_width": (col("edge_width_px"), "px", "sigma of the edge blur (optics + pixel + smoothing)"),
        "fit_residual": (col("fit_residual_px"), "px", "rms residual of the cusp-shape fit"),
        "fit_window": (col("window_px"), "px", "window of the cusp-shape fit"),
    }
    texts = {
        "file": (files, "image file of the frame"),
        "reason": ([r.reason for r in results], "why the frame was rejected (empty: analysed)"),
        "kappa_reason": ([r.kappa_reason for r in results], "why kappa is not determined (empty: it is)"),
        "kappa_cusp_reason": ([r.kappa_cusp_reason for r in results],
                              "why kappa_cusp is not determined (empty: it is)"),
        "a_reason": ([r.a_reason for r in results], "why a is not determined (empty: it is)"),
    }
    flags = {"rejected": ([0 if r.ok else 1 for r in results], "1 for a frame rejected (see reason)")}
    return _experiment_dataset("shadowgraph", n, variables, flags, texts, scale, ell, attrs)


def _experiment_dataset(kind: str, n: int, variables: dict, flags: dict, texts: dict, scale: float, ell: float,
                        attrs: dict, parameters: dict | None = None) -> xr.Dataset:
    """``branch.nc`` of an analysed sequence through the common CF writer (:func:`crease.io.branch_dataset`)."""
    from crease.io import branch_dataset

    params = {"ell": (ell, "m", "length unit of the fits: the inclusion gap (1 mm if ell_assumed)"),
              "scale": (scale, "m/px", "image scale"), **(parameters or {})}
    return branch_dataset(kind, np.arange(n), variables, flags=flags, texts=texts, parameters=params,
                          attrs=attrs, step_name="analysed frame number")


def analyse_shadowgraph(path: Path | str, *, scale_um: float, out: Path | str, down: str = "down",
                        reference: str = "auto", reference_frame: int = 0,
                        ell_mm: float | None = None, geometry: str = "plane",
                        opts: ShadowgraphOptions | None = None, strict: bool = False, workers: int = 1,
                        progress: Callable[[int], None] | None = None, figures: bool = True,
                        frames: slice | None = None, force: bool = False) -> RunResult:
    """Analyse a shadowgraph sequence into the run directory ``out``.

    Parameters
    ----------
    path : path
        A TIFF stack, one image, or a folder of PNG/TIFF images (file-name order).
    scale_um : float
        Micrometre per pixel (> 0).
    down : str
        Image direction pointing into the gel (``down``, ``up``, ``left``, ``right``).
    reference : str
        ``"far-field"`` (the flat edge at the frame's sides, each frame), ``"first"`` (the edge of
        frame ``reference_frame``, before deformation), or ``"auto"`` (``first`` if that frame's edge is
        flat to 1.5 px, else ``far-field``).
    ell_mm : float, optional
        The length unit of the fits (the inclusion gap) in mm; default 1 mm (recorded as assumed).
    geometry : str
        ``plane`` or ``axisym`` (recorded only).
    strict : bool
        Stop at the first bad frame (ImageError) instead of rejecting it.
    workers : int
        Processes analysing frames in parallel.
    progress : callable, optional
        Called with the frame index after each frame.
    force : bool
        Replace a run of another configuration in ``out`` (or analyse a finished one again).

    Raises
    ------
    ConfigError, ImageError
        Bad parameters; an unreadable sequence; with ``strict``, any bad frame; without, a sequence
        whose every frame is rejected, or an unusable reference frame.
    """
    t0 = time.perf_counter()
    opts = opts or ShadowgraphOptions()
    scale, ell = _check_common(scale_um, down, ell_mm, geometry)
    REFERENCE.check("--reference", reference, str)
    WORKERS.check("--workers", workers, int)
    seq = images.open_sequence(path)
    images.check_frame_sizes(seq)
    refs = seq.refs if frames is None else seq.refs[frames]
    if not refs:
        raise ImageError(f"{seq.source}: no frames selected")
    ref_edge = None
    reference_used = reference
    if reference in ("first", "auto"):
        if not 0 <= reference_frame < len(seq):
            raise ConfigError(f"--reference-frame must be in [0, {len(seq) - 1}], the frames of "
                              f"{seq.source} (got {reference_frame})")
        rref = seq.ref(reference_frame)
        try:
            rimg = images.orient(images.read_frame(rref), down)
            ref_edge = find_edge(rimg, opts, rref.describe())
        except ImageError as exc:
            if reference == "first":
                raise ImageError(f"reference frame unusable: {exc}") from None
            ref_edge = None
        if reference == "auto":
            flat = ref_edge is not None and is_flat(ref_edge, rimg.shape[1], opts.far_field_fraction)
            reference_used = "first" if flat else "far-field"
            if not flat:
                ref_edge = None
    config = {
        "input": {"path": str(Path(path).resolve()), "n_frames": len(refs), "scale_um_per_px": scale * 1e6,
                  "down": down},
        "analysis": {"reference": reference, "reference_used": reference_used,
                     "reference_frame": reference_frame, "strict": strict,
                     "workers": workers, **{k: v for k, v in asdict(opts).items()}},
        "physics": {"ell_mm": ell * 1e3, "ell_assumed": ell_mm is None, "geometry": geometry},
        "figures": figures,
    }
    with Job("shadowgraph", config, out, force=force) as job:
        if job.status == "done":
            return _finished(job)
        return _shadowgraph_run(job, seq, refs, path, down, scale, ell, ell_mm, geometry, reference_used,
                                ref_edge, opts, strict, workers, progress, figures, t0)


def rerun(config: dict, out: Path | str, *, force: bool = False) -> RunResult:
    """Repeat the analysis a run directory's ``config.toml`` describes (``crease run DIR/config.toml``):
    the same analysis into its own directory is reported done, into another one it is made again."""
    try:
        kind, inp, phys = config["kind"], config["input"], config["physics"]
        analysis = dict(config["analysis"])
        common = {"scale_um": inp["scale_um_per_px"], "out": out, "down": inp["down"],
                  "ell_mm": None if phys["ell_assumed"] else phys["ell_mm"], "geometry": phys["geometry"],
                  "strict": analysis.pop("strict"), "figures": config.get("figures", True), "force": force}
        if kind == "shadowgraph":
            analysis.pop("reference_used", None)  # found again from the frames
            extra = {k: analysis.pop(k) for k in ("reference", "reference_frame", "workers")}
            options, cls = analysis, ShadowgraphOptions
        else:
            extra = {"shadowgraph_run": inp.get("shadowgraph_run"), "grid_step_px": config.get("grid_step_px")}
            options, cls = analysis, ParticleOptions
    except KeyError as exc:
        raise ConfigError(f"CONFIG: no {exc} in this {config.get('kind', 'analysis')} configuration") from None
    unknown = sorted(set(options) - {f.name for f in fields(cls)})
    if unknown:
        raise ConfigError(f"CONFIG: unknown parameter(s) {', '.join(unknown)} for {cls.__name__}")
    opts = cls(**options)
    if kind == "shadowgraph":
        return analyse_shadowgraph(inp["path"], opts=opts, **extra, **common)
    return analyse_particles(inp["path"], opts=opts, **extra, **common)


def _finished(job: Job) -> RunResult:
    log.info("%s holds this finished analysis (--force analyses it again)", job.run.path)
    return RunResult(run=job.run, branch=read_dataset(job.run.branch), summary=job.finished_summary())


def _shadowgraph_run(job, seq, refs, path, down, scale, ell, ell_mm, geometry, reference_used, ref_edge, opts,
                     strict, workers, progress, figures, t0) -> RunResult:
    run = job.run
    tasks = [(r, down, scale, ell, opts, ref_edge) for r in refs]
    results: list[FrameResult] = []
    t_an = time.perf_counter()
    if workers > 1 and len(tasks) > 1:
        with ProcessPoolExecutor(max_workers=workers) as ex:
            for res in ex.map(_frame_task, tasks, chunksize=max(1, len(tasks) // (8 * workers))):
                if strict and not res.ok:
                    ex.shutdown(cancel_futures=True)
                    raise ImageError(res.reason)
                results.append(res)
                if progress is not None:
                    progress(res.index)
    else:
        for task in tasks:
            res = _frame_task(task)
            if strict and not res.ok:
                raise ImageError(res.reason)
            results.append(res)
            if progress is not None:
                progress(res.index)
    t_frames = time.perf_counter() - t_an
    rejected = [r.record() for r in results if not r.ok]
    n_ok = len(results) - len(rejected)
    if n_ok == 0:
        first = rejected[0]["reason"] if rejected else "no frames"
        raise ImageError(f"{seq.source}: every frame was rejected (first: {first})")
    ds = shadowgraph_branch(results, files=[str(r.file) for r in refs], scale=scale, ell=ell, attrs={
        "geometry": geometry, "images": str(Path(path).resolve()), "down": down, "reference": reference_used,
        "ell_assumed": int(ell_mm is None)})
    write_dataset_atomic(run.branch, ds)
    fits = _fits(ds)
    ok = [r for r in results if r.ok]
    summary = {
        "kind": "shadowgraph",
        "stop_reason": "completed",
        "fits": fits,
        "frames": {"total": len(results), "analysed": n_ok, "rejected": rejected},
        "measurement": {
            "scale_m_per_px": scale, "ell_m": ell, "ell_assumed": ell_mm is None,
            "edge_width_px_median": float(np.nanmedian([r.edge_width_px for r in ok])),
            "fit_residual_px_median": float(np.nanmedian([r.fit_residual_px for r in ok]))
            if any(r.ok and math.isfinite(r.fit_residual_px) for r in ok) else None,
            "kappa_method": "model-free local fit at the tip (x = x0 + sum c_j s^j, y = y0 + s^2/2, "
                            "window from the tip radius), orthogonal distance, first-order blur "
                            "correction; kappa_cusp: the cusp-curve shape fit (paper eq. 3) beside it "
                            "(docs/experiment.md)",
            "kappa_not_determined": [{"frame": r.index, "reason": r.kappa_reason} for r in ok
                                     if r.kappa_reason],
            "reference": reference_used,
        },
        "mesh": None,
        "images": {"source": str(Path(path).resolve())},
        "timing": {"frames_s": t_frames, "total_s": time.perf_counter() - t0,
                   "frames_per_s": len(results) / max(t_frames, 1e-9), "workers": workers},
        "versions": versions(),
    }
    summary["figures"] = _figures(run, ds, fits) if figures else []
    job.finish(summary)
    return RunResult(run=run, branch=ds, summary=summary)


# ----------------------------------------------------------------------------------------------------
# particles
# ----------------------------------------------------------------------------------------------------


def analyse_particles(path: Path | str, *, scale_um: float, out: Path | str, down: str = "down",
                      ell_mm: float | None = None, geometry: str = "plane",
                      opts: ParticleOptions | None = None, shadowgraph_run: Path | str | None = None,
                      strict: bool = False, progress: Callable[[int], None] | None = None,
                      figures: bool = True, grid_step_px: float | None = None, force: bool = False) -> RunResult:
    """Track the particles of a fluorescence sequence and write a run directory.

    ``branch.nc`` holds per frame ``fold_length`` [m] (0 where there is no fold, NaN where it could not
    be measured), ``d`` (the depth of C, the end of the contact, below the reference surface; NaN
    without a fold), ``fold_tip_depth`` (of T), and ``kappa`` NaN — unless ``shadowgraph_run`` names an
    analysed shadowgraph of the same frames, whose ``d``, ``kappa`` and profiles are then taken
    (so that ``L`` is fitted against the shadowgraph's ``d``). ``tracks.nc`` has every trajectory,
    ``displacement.nc`` the displacement field on a grid of the reference frame.
    """
    t0 = time.perf_counter()
    opts = opts or ParticleOptions()
    scale, ell = _check_common(scale_um, down, ell_mm, geometry)
    seq = images.open_sequence(path)
    images.check_frame_sizes(seq)
    shadow = None
    if shadowgraph_run is not None:
        srd = RunDirectory(Path(shadowgraph_run))
        if not srd.is_complete():
            raise ConfigError(f"--shadowgraph: '{srd.path}' is not a finished run directory")
        shadow = read_dataset(srd.branch)
        if shadow.sizes["step"] != len(seq):
            raise ConfigError(f"--shadowgraph: '{srd.path}' has {shadow.sizes['step']} frames, the particle "
                              f"sequence {len(seq)}")
    config = {
        "input": {"path": str(Path(path).resolve()), "n_frames": len(seq), "scale_um_per_px": scale * 1e6,
                  "down": down, "shadowgraph_run": str(shadowgraph_run) if shadowgraph_run else None},
        "analysis": {"strict": strict, **asdict(opts)},
        "physics": {"ell_mm": ell * 1e3, "ell_assumed": ell_mm is None, "geometry": geometry},
        "figures": figures, "grid_step_px": grid_step_px,
    }
    with Job("particles", config, out, force=force) as job:
        if job.status == "done":
            return _finished(job)
        return _particles_run(job, seq, path, down, scale, ell, ell_mm, geometry, opts, shadow, shadowgraph_run,
                              strict, progress, figures, grid_step_px, t0)


def _particles_run(job, seq, path, down, scale, ell, ell_mm, geometry, opts, shadow, shadowgraph_run, strict,
                   progress, figures, grid_step_px, t0) -> RunResult:
    run = job.run
    t_an = time.perf_counter()
    res = track_particles(seq, down=down, opts=opts, strict=strict, progress=progress)
    t_frames = time.perf_counter() - t_an
    n = len(seq)
    folded = [m for m in res.folds if m is not None and m.folded]
    # the physical frame: axis and reference surface from the folds (else the frame's middle / top)
    if folded:
        x_axis = float(np.median([m.origin[0] for m in folded]))
        y_surf = float(np.median([m.origin[1] for m in folded]))
    else:
        ref = res.tracks[res.tracks["frame"] == opts.reference_frame]
        x_axis = opts.axis_col if opts.axis_col is not None else 0.5 * (res.shape[1] - 1)
        y_surf = -float(np.percentile(ref["y"], 0.5)) if len(ref) else 0.0
    L = np.full(n, np.nan)
    dC = np.full(n, np.nan)
    dT = np.full(n, np.nan)
    reason = np.array([""] * n, dtype=object)
    rejected = list(res.rejected)
    bad = {r["frame"] for r in rejected}
    for i, m in enumerate(res.folds):
        if m is None:
            reason[i] = next(r["reason"] for r in rejected if r["frame"] == i)
            continue
        reason[i] = m.reason
        if m.ok:
            L[i] = m.L_px * scale
            if m.folded:
                dC[i] = (y_surf - m.y_C) * scale
                dT[i] = (y_surf - m.tip[1]) * scale
    attrs = {"geometry": geometry, "images": str(Path(path).resolve()), "down": down,
             "ell_assumed": int(ell_mm is None)}
    parameters = {"axis_col": (x_axis, "px", "image column of the symmetry axis"),
                  "surface_row": (-y_surf, "px", "image row of the reference surface")}
    variables = {
        "fold_length": (L, "m", "fold length T-C from the particles"),
        "fold_tip_depth": (dT, "m", "depth of the fold tip T below the reference surface"),
        "frame": (np.arange(n, dtype=np.int64), "1", "frame index in the sequence"),
        "tracked": (np.array([int(np.count_nonzero(res.tracks["frame"] == i)) for i in range(n)], dtype=np.int64),
                    "1", "particles located and linked in the frame"),
    }
    if shadow is not None:
        for name in ("d", "kappa", "surface_x", "surface_y"):
            if name in shadow:
                v = shadow[name]
                values = v.values if v.dims == ("step",) else (v.dims, v.values)
                variables[name] = (values, v.attrs["units"], v.attrs["long_name"] + " (from the shadowgraph)")
        variables["d_particles"] = (dC, "m", "depth of C from the particles")
        attrs["shadowgraph_run"] = str(Path(shadowgraph_run).resolve())
    else:
        variables["d"] = (dC, "m", "depth of C (end of the contact) below the reference surface, from the "
                          "particles")
        variables["kappa"] = (np.full(n, np.nan), "1/m", "tip curvature (not measured by particles: NaN)")
    texts = {"file": (seq.files, "image file of the frame"),
             "reason": (reason, "why the frame was rejected, or why it shows no fold (empty: a fold measured)")}
    flags = {"rejected": ([1 if i in bad else 0 for i in range(n)], "1 for a frame rejected (see reason)")}
    ds = _experiment_dataset("particles", n, variables, flags, texts, scale, ell, attrs, parameters)
    write_dataset_atomic(run.branch, ds)

    # tracks and displacement field, in metres about (axis, reference surface), y up
    tr = res.tracks
    ids = np.unique(tr["particle"].to_numpy())
    index = {p: k for k, p in enumerate(ids)}
    xs = np.full((len(ids), n), np.nan)
    ys = np.full((len(ids), n), np.nan)
    k = np.array([index[p] for p in tr["particle"].to_numpy()])
    xs[k, tr["frame"].to_numpy()] = (tr["x"].to_numpy() - x_axis) * scale
    ys[k, tr["frame"].to_numpy()] = (-tr["y"].to_numpy() - y_surf) * scale
    tracks = xr.Dataset({"x": (("particle", "step"), xs, {"units": "m", "long_name": "particle position "
                                                           "from the axis"}),
                         "y": (("particle", "step"), ys, {"units": "m", "long_name": "particle position up "
                                                           "from the reference surface level"})},
                        coords={"particle": ("particle", ids.astype(np.int64), {"units": "1", "long_name":
                                                                                "trajectory number"}),
                                "step": ("step", np.arange(n), {"units": "1", "long_name": "analysed frame "
                                                                "number"})},
                        attrs={"Conventions": CF_CONVENTIONS, "title": "crease particle trajectories",
                               "reference_frame": opts.reference_frame})
    write_dataset_atomic(run.path / "tracks.nc", tracks)
    step = grid_step_px or max(2.0 * res.spacing_px, 4.0) if math.isfinite(res.spacing_px) else 8.0
    gc = np.arange(0, res.shape[1], step)
    gr = np.arange(0, res.shape[0], step)
    ux = np.full((n, gr.size, gc.size), np.nan, dtype=np.float32)
    uy = np.full((n, gr.size, gc.size), np.nan, dtype=np.float32)
    for i in range(n):
        if i in bad:
            continue
        _, P, p = pairs(tr, i, opts.reference_frame)
        u_c, u_r = displacement_grid(P, p, gc, gr)
        ux[i], uy[i] = u_c * scale, -u_r * scale
    disp = xr.Dataset({"ux": (("step", "Y", "X"), ux, {"units": "m", "long_name": "displacement along x"}),
                       "uy": (("step", "Y", "X"), uy, {"units": "m", "long_name": "displacement along y (up "
                                                       "positive)"})},
                      coords={"X": ("X", (gc - x_axis) * scale, {"units": "m", "long_name": "reference position "
                                                                 "from the axis"}),
                              "Y": ("Y", (-gr - y_surf) * scale, {"units": "m", "long_name": "reference "
                                                                  "position up from the reference surface"}),
                              "step": ("step", np.arange(n), {"units": "1", "long_name": "analysed frame "
                                                              "number"})},
                      attrs={"Conventions": CF_CONVENTIONS, "title": "crease displacement field: Lagrangian, "
                             "on a grid of the reference frame"})
    write_dataset_atomic(run.path / "displacement.nc", disp)
    fits = _fits(ds)
    measured = [m for m in res.folds if m is not None and m.ok]
    summary = {
        "kind": "particles",
        "stop_reason": "completed",
        "fits": fits,
        "frames": {"total": n, "analysed": n - len(rejected), "rejected": rejected,
                   "folded": len(folded),
                   "unmeasured": [{"frame": i, "reason": m.reason} for i, m in enumerate(res.folds)
                                  if m is not None and not m.ok]},
        "measurement": {"scale_m_per_px": scale, "ell_m": ell, "ell_assumed": ell_mm is None,
                        "spacing_px": res.spacing_px, "minmass": res.minmass,
                        "trajectories": int(len(ids)),
                        "fold_rms_px_median": float(np.median([m.fold_rms_px for m in folded]))
                        if folded else None,
                        "method": "fold solution (SP) near T + 3/2 cusp opening above C, fitted to the "
                                  "tracked particles (docs/experiment.md)",
                        "n_measured": len(measured)},
        "mesh": None,
        "timing": {"frames_s": t_frames, "total_s": time.perf_counter() - t0,
                   "frames_per_s": n / max(t_frames, 1e-9)},
        "versions": versions(),
    }
    summary["figures"] = _figures(run, ds, fits) if figures else []
    job.finish(summary)
    return RunResult(run=run, branch=ds, summary=summary)


# ----------------------------------------------------------------------------------------------------
# overlay of several runs
# ----------------------------------------------------------------------------------------------------


def overlay_figure(run_dirs: list[Path | str], path: Path | str, labels: list[str] | None = None) -> Path:
    """Save :func:`build_overlay_figure` as a PNG (atomically) at ``path``."""
    from crease.plots.style import save

    return save(build_overlay_figure(run_dirs, labels), Path(path))


def build_overlay_figure(run_dirs: list[Path | str], labels: list[str] | None = None):
    """Experiment and simulation together, from the saved files: (a) ``(kappa ell)^-1`` against
    ``d/ell``, (b) the rescaled profiles ``(x kappa^(3/4), (y - y_tip) kappa^(1/2))`` (ell = 1) of
    every run with Phi for the first run's determined ``a``, "not determined" if none has one."""
    from crease.analysis import furrow as analysis
    from crease.plots.style import legend_below, new_figure, not_determined, panel_title
    from crease.theory.similarity import rescale_profile, similarity_function

    fig = new_figure((9.6, 4.4))
    ax1, ax2 = fig.subplots(1, 2)
    a_values, xi_data, eta_data = [], [0.0], [0.0]
    for k, rd in enumerate(run_dirs):
        ds = read_dataset(RunDirectory(Path(rd)).branch)
        label = labels[k] if labels else f"{ds.attrs.get('kind', 'run')}: {Path(rd).name}"
        ell = analysis.branch_length_scale(ds)
        ok = analysis.usable_steps(ds)
        d = ds["d"].values / ell
        kap = ds["kappa"].values * ell
        line, = ax1.plot(d[ok], 1 / kap[ok], "o", ms=3, label=label)
        for step in analysis.profile_steps(ds, 6):
            x, y = analysis.tip_profile(ds, int(step))
            x, y = analysis.similarity_window(x, y, kap[step])
            xi, eta = rescale_profile(x, y, kap[step])
            ax2.plot(xi, eta, ".", ms=1.5, color=line.get_color())
            seen = np.isfinite(xi) & np.isfinite(eta)
            xi_data += list(np.abs(xi[seen]))
            eta_data += list(eta[seen])
        a_run = ds["a"].values[np.isfinite(ds["a"].values)] if "a" in ds else []
        if len(a_run):
            a_values.append(float(np.median(a_run)))
    # the axes are those of the rescaled data (they can sit at xi << XI_MAX), Phi drawn over them
    xi_view = 1.1 * max(xi_data) if max(xi_data) > 0 else analysis.XI_MAX
    for a in a_values[:1]:
        xi = np.linspace(-xi_view, xi_view, 401)
        ax2.plot(xi, similarity_function(xi, a), "r-", lw=1, gid="phi", label=f"Phi, a = {a:.3g}")
    if not a_values:
        not_determined(ax2, "Phi", "no run determines a")
    ax2.set_xlim(-xi_view, xi_view)
    ax2.set_ylim(0.0, 1.1 * max(max(eta_data), 1e-12))
    ax1.set_xlabel("deflection d / ell")
    ax1.set_ylabel("tip radius (kappa ell)^-1")
    panel_title(ax1, "a", "tip radius")
    ax2.set_xlabel("x kappa^(3/4) (ell = 1)")
    ax2.set_ylabel("(y - y_tip) kappa^(1/2) (ell = 1)")
    panel_title(ax2, "b", "rescaled profiles")
    legend_below(fig)
    return fig
