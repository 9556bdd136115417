"""The furrow job: deflate a liquid inclusion below a free surface and record the furrow branch.

config -> geometry (mesh) -> model (Lagrangian) -> continuation (steps, monitors) -> observables -> io
(run directory) -> analysis (fits) and plots (figures, from the saved files only).
"""

from __future__ import annotations

import json
import logging
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np
import xarray as xr

from crease import io
from crease.scenarios.furrow.config import FurrowConfig

log = logging.getLogger(__name__)

_PROFILE_VARS = ("surface_x", "surface_y")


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
    """Step records (units of ell, mu) -> the ``branch.nc`` dataset in SI units."""
    ell, mu = cfg.ell, cfg.modulus
    vol_dim = 3 if cfg.geometry == "axisym" else 2
    steps = np.array([r.step for r in records], dtype=int)

    def col(name):
        return np.array([getattr(r, name) for r in records], dtype=float)

    spec = {
        "d": (col("d") * ell, "m", "deflection of the free surface on the axis, positive inward"),
        "kappa": (col("kappa") / ell, "1/m", "tip curvature in the image (meridional) plane"),
        "pressure": (col("pressure") * mu, "Pa", "inclusion pressure minus atmospheric"),
        "volume": (col("volume") * ell**vol_dim, f"m^{vol_dim}",
                   "whole inclusion volume" + (" per unit depth" if vol_dim == 2 else "")),
        "volume_fraction": (col("volume_fraction"), "1", "V / V0"),
        "energy": (col("energy") * mu * ell**vol_dim, "J/m" if vol_dim == 2 else "J",
                   "elastic + surface energy of the whole body"),
        "newton_iterations": (col("newton_iterations"), "1", "Newton iterations of the step"),
        "min_det_F": (col("min_det_F"), "1", "smallest element-mean det F (away from the inclusion foot)"),
        "foot_min_det_F": (col("foot_min_det_F"), "1", "smallest element-mean det F near the inclusion foot"),
        "tip_stretch": (col("tip_stretch"), "1", "stretch of the free surface at the tip (along it, dx/dX)"),
        "min_surface_stretch": (col("min_surface_stretch"), "1", "smallest stretch along the free surface"),
        "wall_min_stretch": (col("wall_min_stretch"), "1", "smallest stretch along the inclusion wall"),
        "min_eigenvalue": (col("min_eigenvalue"), "mu/ell^2",
                           "lowest eigenvalue of the constrained Hessian (NaN: not computed at this step)"),
        "kappa_resolved": (col("kappa_resolved"), "1", "1 if the tip fit window holds enough mesh nodes"),
        "past_volume_minimum": (col("past_volume_minimum"), "1", "1 beyond the first minimum of V along the "
                                "branch (unstable under volume control; min_eigenvalue follows that mode)"),
        "fold_length": (np.zeros(len(records)), "m", "fold length L (0: furrow, no self-contact)"),
        "converged": (np.ones(len(records)), "1", "1 for a converged equilibrium"),
        "step_wall_s": (col("wall_s"), "s", "wall time of the step"),
    }
    data = {k: ("step", v, {"units": u, "long_name": n}) for k, (v, u, n) in spec.items()}
    for name in _PROFILE_VARS:
        arr = np.array([getattr(r, name) for r in records]) * ell
        data[name] = (("step", "node"), arr, {"units": "m", "long_name": f"deformed free surface {name[-1]}"
                      " (x from the axis, y from the reference level, up positive)"})
    ds = xr.Dataset(data, coords={"step": steps})
    ds.attrs.update(kind="furrow", geometry=cfg.geometry, inclusion=cfg.inclusion, ell=ell, mu=mu,
                    radius=cfg.radius * 1e-3, surface_tension=cfg.surface_tension)
    return ds


class _Checkpoint:
    """Per-step resume data: one small file per finished step, the state vector, and ``meta.json``.

    Each step adds its own record file (the branch is never rewritten, so a long run does not slow
    down); ``meta.json`` is written last and names the last complete step.
    """

    def __init__(self, rd: io.RunDirectory, cfg: FurrowConfig, ndof: int):
        self.dir = rd.checkpoint
        self.steps = rd.checkpoint / "steps"
        self.cfg = cfg
        self.ndof = ndof

    def add_record(self, rec) -> None:
        self.steps.mkdir(parents=True, exist_ok=True)
        fields = {k: np.asarray(v) for k, v in asdict(rec).items()}
        io.write_npz_atomic(self.steps / f"step{rec.step:06d}.npz", **fields)

    def save(self, vec: np.ndarray, rec, continuation: dict) -> None:
        self.add_record(rec)
        io.write_npz_atomic(self.dir / "state.npz", vec=vec)
        io.write_json_atomic(self.dir / "meta.json", {
            "config": self.cfg.to_dict(), "ndof": self.ndof, "fraction": rec.volume_fraction,
            "step": rec.step, "continuation": continuation})

    def load(self):
        """(vec, records, fraction, continuation state) or None if absent or from another configuration."""
        from crease.scenarios.furrow.deflation import StepRecord

        meta_path = self.dir / "meta.json"
        if not meta_path.exists():
            return None
        meta = json.loads(meta_path.read_text())
        if meta["config"] != json.loads(json.dumps(io._jsonable(self.cfg.to_dict()))) or meta["ndof"] != self.ndof:
            log.warning("checkpoint in %s is from another configuration: starting afresh", self.dir)
            return None
        records = []
        for step in range(meta["step"] + 1):
            with np.load(self.steps / f"step{step:06d}.npz") as f:
                records.append(StepRecord(**{k: (f[k] if f[k].ndim else f[k].item()) for k in f.files}))
        with np.load(self.dir / "state.npz") as f:
            vec = f["vec"]
        return vec, records, meta["fraction"], meta["continuation"]


def run_furrow(config: FurrowConfig | None = None, out: str | Path = "runs/furrow", *,
               progress: bool = True, threads: int = 2, snapshots: int = 5,
               on_step: Callable | None = None) -> FurrowResult:
    """Run (or resume) a furrow simulation and write its run directory; returns the saved result."""
    from crease.scenarios.furrow.deflation import Deflation
    from crease.fe.parallel import check_threads, set_threads
    from crease.geometry.inclusion import inclusion_mesh
    from crease.scenarios.furrow.model import InclusionModel

    cfg = config or FurrowConfig.from_preset("fig2")
    cfg.validate()
    check_threads(threads)
    rd = io.RunDirectory.prepare(out)
    t_start = time.perf_counter()
    set_threads(threads)
    io.write_toml_atomic(rd.config, cfg.to_dict())

    t = time.perf_counter()
    domain = cfg.domain
    mesh = inclusion_mesh(domain, tip_size=cfg.tip_size, surface_size=cfg.surface_size,
                          refine_width=cfg.refine_width, order=cfg.order, surface_layer=cfg.surface_layer)
    t_mesh = time.perf_counter() - t
    model = InclusionModel(mesh=mesh, domain=domain, geometry=cfg.geometry,
                           surface_tension=cfg.surface_tension_nd, wall_tension=cfg.wall_tension_nd,
                           inclusion=cfg.inclusion, order=cfg.order, material=cfg.gel)
    deflation = Deflation(model, final_volume=cfg.final_volume, max_curvature=cfg.max_curvature,
                          initial_step=min(cfg.initial_step, cfg.max_step), max_step=cfg.max_step, min_step=cfg.min_step,
                          max_steps=cfg.max_steps, follow_unstable=cfg.follow_unstable,
                          control=cfg.control if cfg.inclusion == "liquid" else None)
    ckpt = _Checkpoint(rd, cfg, model.space.ndof)
    resumed = ckpt.load()
    records: list = []
    fraction, start_step = 1.0, 0
    if resumed is not None:
        vec, records, fraction, cont = resumed
        model.state.vec.FV().NumPy()[:] = vec
        deflation.restore(cont)
        if cont["mode"] == "volume":
            deflation.set_load(fraction)
        start_step = records[-1].step
        log.info("resumed from step %d (V/V0 = %.4g)", start_step, fraction)
    else:
        records.append(deflation.observe(0, 1.0, 0))
        ckpt.add_record(records[0])

    snapshot_every = max(1, int(round((1 - cfg.final_volume) / cfg.max_step / max(snapshots - 1, 1))))
    rd.fields.mkdir(exist_ok=True)
    vtk = _VtkWriter(model, rd.fields)

    bar = _progress(progress)
    task = bar.add_task("furrow", total=None) if bar else None

    io_time = [0.0]

    def step_done(rec):
        records.append(rec)
        t = time.perf_counter()
        ckpt.save(model.state.vec.FV().NumPy(), rec, deflation.state())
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
        stop = deflation.run(fraction, start_step, prev=records[-1], on_step=step_done)
    finally:
        if bar:
            bar.stop()
    vtk.write(records[-1].step, final=True)

    t_post = time.perf_counter()
    io.write_dataset_atomic(rd.branch, records_to_dataset(records, cfg))
    # fits and figures are made from the saved branch, as any later analysis would make them
    ds = io.read_dataset(rd.branch)
    fits = _fits(ds)
    _figures(rd, ds, fits)
    t_post = time.perf_counter() - t_post
    wall = time.perf_counter() - t_start
    last = records[-1]
    summary = {
        "kind": "furrow",
        "stop_reason": stop.reason,
        "stop_message": stop.message,
        "stop_where_ell": list(stop.where) if stop.where else None,
        "stop_details": stop.details,
        "steps": len(records) - 1,
        "control": deflation.control,
        "limit_points": deflation.limit_points,
        "instabilities": deflation.instabilities,
        "final": {"volume_fraction": last.volume_fraction, "d_over_ell": last.d, "kappa_ell": last.kappa,
                  "pressure_over_mu": last.pressure},
        "fits": fits,
        "mesh": {"dofs": model.space.ndof, "elements": mesh.ne, "vertices": mesh.nv,
                 "tip_size_ell": cfg.tip_size, "surface_size_ell": cfg.surface_size, "order": cfg.order},
        "units": {"length": "ell", "ell_m": cfg.ell, "mu_Pa": cfg.modulus,
                  "gamma_over_mu_ell": cfg.surface_tension_nd},
        "timing": {"wall_s": wall, "mesh_s": t_mesh, **deflation.solver.timing, **deflation.timing,
                   "checkpoint_vtk_s": io_time[0], "fits_figures_s": t_post,
                   "newton_iterations": int(sum(r.newton_iterations for r in records))},
        "resumed_from_step": start_step if resumed is not None else None,
        "versions": io.versions(),
    }
    io.write_json_atomic(rd.summary, summary)  # last: its presence marks a finished run
    if rd.checkpoint.exists():
        import shutil

        shutil.rmtree(rd.checkpoint)
    return FurrowResult(path=rd.path, branch=ds, summary=summary, config=cfg)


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
    except Exception as exc:
        log.warning("figures failed: %s", exc)


class _VtkWriter:
    """Field snapshots for ParaView: displacement, solid pressure, det F (warp by 'displacement')."""

    def __init__(self, model, folder: Path):
        import ngsolve as ngs

        self.model = model
        self.folder = folder
        self._ngs = ngs

    def write(self, step: int, final: bool = False) -> None:
        ngs = self._ngs
        m = self.model
        name = str(self.folder / ("final" if final else f"step{step:05d}"))
        ngs.VTKOutput(m.mesh, coefs=[m.displacement, m.solid_pressure, m.det_F()],
                      names=["displacement", "pressure", "detF"], filename=name, subdivision=1).Do()


def _progress(enabled: bool):
    if not enabled:
        return None
    from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    return Progress(SpinnerColumn(), TextColumn("{task.description}"), TimeElapsedColumn(), transient=False)
