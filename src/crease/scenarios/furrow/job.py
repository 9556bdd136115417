"""The furrow job: deflate a liquid inclusion below a free surface and record the furrow branch.

config -> geometry (mesh) -> model (Lagrangian) -> branch (continuation, monitors) -> observables ->
run directory (``crease.job``) -> analysis (fits) and plots (figures, from the saved files only).
"""

from __future__ import annotations

import logging
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Callable

import numpy as np

from crease import io
from crease.errors import WriteError
from crease.job import Job, preload
from crease.scenarios.furrow.config import FurrowConfig

if TYPE_CHECKING:
    import xarray as xr

log = logging.getLogger(__name__)

KIND = "furrow"
#: what the end of a run imports (branch.nc, fits, figures), loaded while it computes (``preload``);
#: ``dask.array`` is what xarray imports to check its first variable
POSTPROCESSING = ("xarray", "dask.array", "xarray.backends", "h5netcdf", "crease.analysis.furrow",
                  "crease.plots.furrow")


@dataclass
class FurrowResult:
    """What a furrow run saved: the run directory, the branch, the summary."""

    path: Path
    branch: xr.Dataset
    summary: dict
    config: FurrowConfig = field(repr=False)

    @property
    def stop_reason(self) -> str:
        return self.summary["stop_reason"]


def records_to_dataset(records: list, cfg: FurrowConfig) -> xr.Dataset:
    """Step records (units of ell, mu) -> the ``branch.nc`` dataset in SI units (``crease.io.branch_dataset``)."""
    ell, mu = cfg.ell, cfg.modulus
    vol_dim = 3 if cfg.geometry == "axisym" else 2

    def col(name):
        return np.array([getattr(r, name) for r in records], dtype=float)

    variables = {
        "d": (col("d") * ell, "m", "deflection of the free surface on the axis, positive inward"),
        "kappa": (col("kappa") / ell, "1/m", "tip curvature in the image (meridional) plane"),
        "pressure": (col("pressure") * mu, "Pa", "inclusion pressure minus atmospheric"),
        "volume": (col("volume") * ell**vol_dim, f"m^{vol_dim}",
                   "whole inclusion volume" + (" per unit depth" if vol_dim == 2 else "")),
        "volume_fraction": (col("volume_fraction"), "1", "V / V0"),
        "energy": (col("energy") * mu * ell**vol_dim, "J/m" if vol_dim == 2 else "J",
                   "elastic + surface energy of the whole body" + (" per unit depth" if vol_dim == 2 else "")),
        "newton_iterations": (col("newton_iterations"), "1", "Newton iterations of the step"),
        "min_det_F": (col("min_det_F"), "1", "smallest element-mean det F (away from the inclusion foot)"),
        "foot_min_det_F": (col("foot_min_det_F"), "1", "smallest element-mean det F near the inclusion foot"),
        "tip_stretch": (col("tip_stretch"), "1", "stretch of the free surface at the tip (along it, dx/dX)"),
        "min_surface_stretch": (col("min_surface_stretch"), "1", "smallest stretch along the free surface"),
        "wall_min_stretch": (col("wall_min_stretch"), "1", "smallest stretch along the inclusion wall"),
        "min_eigenvalue": (col("min_eigenvalue"), "1",
                           "lowest eigenvalue of the constrained Hessian with the L2 mass of the "
                           "displacements, in units of mu/ell^2 (NaN: not computed at this step)"),
        "fold_length": (np.zeros(len(records)), "m", "fold length L (0: furrow, no self-contact)"),
        "step_wall_s": (col("wall_s"), "s", "wall time of the step"),
    }
    for name in ("surface_x", "surface_y"):
        arr = np.array([getattr(r, name) for r in records]) * ell
        variables[name] = ((("step", "node"), arr), "m", f"deformed free surface {name[-1]} (x from the "
                           "axis, y from the reference level, up positive)")
    flags = {
        "kappa_resolved": (col("kappa_resolved"), "1 if the tip fit window holds enough mesh nodes"),
        "past_volume_minimum": (col("past_volume_minimum"), "1 beyond the first minimum of V along the branch "
                                "(unstable under volume control; min_eigenvalue follows that mode)"),
        "converged": (np.ones(len(records)), "1 for a converged equilibrium"),
    }
    parameters = {"ell": (ell, "m", "length unit: the gap between inclusion and free surface"),
                  "mu": (mu, "Pa", "shear modulus"), "radius": (cfg.radius * 1e-3, "m", "inclusion radius R"),
                  "surface_tension": (cfg.surface_tension, "N/m", "surface tension of the free surface"),
                  "wall_tension": (cfg.wall_tension, "N/m", "tension of the inclusion wall")}
    return io.branch_dataset(KIND, [r.step for r in records], variables, flags=flags, parameters=parameters,
                             attrs={"geometry": cfg.geometry, "inclusion": cfg.inclusion,
                                    "material": cfg.material})


def _record_arrays(rec) -> dict:
    return {k: np.asarray(v) for k, v in asdict(rec).items()}


def run_furrow(config: FurrowConfig | None = None, out: str | Path = "runs/furrow", *,
               progress: bool = True, threads: int = 2, snapshots: int = 5, force: bool = False,
               on_step: Callable | None = None) -> FurrowResult:
    """Run (or resume) a furrow simulation and write its run directory; returns the saved result.

    A finished run of the same configuration in ``out`` is returned as it is (``force`` reruns it)."""
    from crease.fe.vtk import VtkSeries
    from crease.geometry.inclusion import inclusion_mesh
    from crease.scenarios.furrow.branch import FurrowBranch, _record
    from crease.scenarios.furrow.model import InclusionModel

    cfg = config or FurrowConfig.from_preset("fig2")
    t_start = time.perf_counter()
    loading = preload(POSTPROCESSING)
    job = Job.of(KIND, cfg, out, force=force, threads=threads)
    with job:
        if job.status == "done":
            log.info("%s holds this finished run (--force reruns it)", job.run.path)
            return FurrowResult(path=job.run.path, branch=io.read_dataset(job.run.branch),
                                summary=job.finished_summary(), config=cfg)
        t = time.perf_counter()
        domain = cfg.domain
        mesh = inclusion_mesh(domain, tip_size=cfg.tip_size, surface_size=cfg.surface_size,
                              refine_width=cfg.refine_width, order=cfg.order, surface_layer=cfg.surface_layer)
        t_mesh = time.perf_counter() - t
        model = InclusionModel(mesh=mesh, domain=domain, geometry=cfg.geometry,
                               surface_tension=cfg.surface_tension_nd, wall_tension=cfg.wall_tension_nd,
                               inclusion=cfg.inclusion, order=cfg.order, material=cfg.gel)
        branch = FurrowBranch(model, final_volume=cfg.final_volume, max_curvature=cfg.max_curvature,
                              initial_step=min(cfg.initial_step, cfg.max_step), max_step=cfg.max_step,
                              min_step=cfg.min_step, max_steps=cfg.max_steps, follow_unstable=cfg.follow_unstable,
                              control=cfg.control if cfg.inclusion == "liquid" else None)
        job.checkpoint.meta["ndof"] = model.space.ndof
        resumed = job.resume()
        if resumed is not None:
            records = [_record(r) for r in resumed.records]
            model.state.vec.FV().NumPy()[:] = resumed.state["vec"]
            branch.restore_state(resumed.controller, resumed.state)
            if branch.mode == "volume":
                branch.set_load(records[-1].volume_fraction)
            log.info("resumed from step %d (V/V0 = %.4g)", records[-1].step, records[-1].volume_fraction)
        else:
            records = [branch.observe(0, 1.0, 0)]
            job.checkpoint.save(0, _record_arrays(records[0]), _state(model, branch), branch.state())

        snapshot_every = max(1, int(round((1 - cfg.final_volume) / cfg.max_step / max(snapshots - 1, 1))))
        vtk = VtkSeries(model.body, job.run.fields, length_scale=cfg.ell, stress_scale=cfg.modulus)
        bar = _progress(progress)
        task = bar.add_task("furrow", total=None) if bar else None
        io_time = [0.0]

        def step_done(rec):
            records.append(rec)
            t = time.perf_counter()
            job.checkpoint.save(rec.step, _record_arrays(rec), _state(model, branch), branch.state())
            if rec.step % snapshot_every == 0:
                vtk.write(rec.step)
            io_time[0] += time.perf_counter() - t
            if bar:
                bar.update(task, advance=1, description=f"step {rec.step}  V/V0 {rec.volume_fraction:.3f}  "
                           f"d/ell {rec.d:.4f}  kappa*ell {rec.kappa:.4g}")
            if on_step is not None:
                on_step(rec)

        try:
            if bar:
                bar.start()
            stop = branch.run(prev=records[-1], on_step=step_done)
        finally:
            if bar:
                bar.stop()
        vtk.write(records[-1].step)

        t_post = time.perf_counter()
        loading.join()
        io.write_dataset_atomic(job.run.branch, records_to_dataset(records, cfg))
        # fits and figures are made from the saved branch, as any later analysis would make them
        ds = io.read_dataset(job.run.branch)
        t_fits = time.perf_counter()
        fits = _fits(ds)
        t_figures = time.perf_counter()
        _figures(job.run, ds, fits)
        t_end = time.perf_counter()
        post = {"branch_io_s": t_fits - t_post, "fits_s": t_figures - t_fits, "figures_s": t_end - t_figures}
        t_post = t_end - t_post
        last = records[-1]
        summary = {
            "kind": KIND,
            "stop_reason": stop.reason,
            "stop_message": stop.message,
            "stop_where_ell": list(stop.where) if stop.where else None,
            "stop_details": stop.details,
            "steps": len(records) - 1,
            "control": branch.control_kind,
            "limit_points": branch.limit_points,
            "instabilities": branch.instabilities,
            "control_turns": branch.control_turns,
            "final": {"volume_fraction": last.volume_fraction, "d_over_ell": last.d, "kappa_ell": last.kappa,
                      "pressure_over_mu": last.pressure},
            "fits": fits,
            "mesh": {"dofs": model.space.ndof, "elements": mesh.ne, "vertices": mesh.nv,
                     "tip_size_ell": cfg.tip_size, "surface_size_ell": cfg.surface_size, "order": cfg.order},
            "units": {"length": "ell", "ell_m": cfg.ell, "mu_Pa": cfg.modulus,
                      "gamma_over_mu_ell": cfg.surface_tension_nd},
            "timing": {"wall_s": time.perf_counter() - t_start, "mesh_s": t_mesh, **branch.solver.timing,
                       **branch.timing, "checkpoint_vtk_s": io_time[0], "fits_figures_s": t_post, **post,
                       "newton_iterations": int(sum(r.newton_iterations for r in records))},
            "resumed_from_step": resumed.step if resumed is not None else None,
            "versions": io.versions(),
        }
        job.finish(summary)
    return FurrowResult(path=job.run.path, branch=ds, summary=summary, config=cfg)


def _state(model, branch) -> dict:
    return {"vec": model.state.vec.FV().NumPy().copy(), **branch.state_arrays()}


def _fits(ds: xr.Dataset) -> dict:
    from crease.analysis.furrow import analyse_branch

    try:
        return analyse_branch(ds)
    except Exception as exc:  # a fit must not lose a finished run; the reason goes into the summary
        log.warning("fits failed: %s", exc)
        return {"error": str(exc)}


def _figures(rd: io.RunDirectory, ds: xr.Dataset, fits: dict) -> None:
    from crease.plots import furrow as plots

    rd.figures.mkdir(exist_ok=True)
    try:
        plots.write_figures(ds, fits, rd.figures)
    except WriteError:  # a full disk ends the run unfinished, as any other write does
        raise
    except Exception as exc:  # a figure that cannot be drawn must not lose a finished run
        log.warning("figures failed: %s", exc)


def _progress(enabled: bool):
    if not enabled:
        return None
    from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    return Progress(SpinnerColumn(), TextColumn("{task.description}"), TimeElapsedColumn(), transient=False)
