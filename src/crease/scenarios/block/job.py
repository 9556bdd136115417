"""The ``crease fold`` job: equilibrium creases of the compressed block, their observables and fits, and
the run directory (config.toml, branch.nc, fields/, figures/crease.png, summary.json last).

Lengths in units of the block size H, stresses in mu, energies in mu H^2 (whole block, both halves).
The natural parameter of the crease branch is the reference fold length X_C (``solve_crease``); a
requested fold length L or compression lambda is reached by a secant iteration on X_C, each iterate
carried from the previous one by the similarity map (``rescaled_crease``).
"""

from __future__ import annotations

import logging
import math
import time

import numpy as np
import xarray as xr

from crease import io
from crease.errors import ConvergenceError
from crease.fold.observables import edge_intensity, fold_observables
from crease.scenarios.block.config import VANISHING_STRETCH, CreaseConfig
from crease.scenarios.block.model import (COARSE_CUSP, COARSE_TIP, CreaseModel, refine_crease, rescaled_crease,
                                          solve_crease)
from crease.theory.fits import fit_fold_length, fit_power_law

log = logging.getLogger(__name__)

# Every branch starts from the crease of this reference fold length (units of H): seeding and
# following lambda to K = 0 work there; at some other X_C they fail (X_C = 0.0467 H: the fold could not
# be followed below lambda = 0.680, docs/crease.md), while rescaling a solved crease in small steps works.
SEED_REFERENCE_LENGTH = 0.05
# The default is the paper's Fig. 4 block, H = 320 L (lambda = 0.6473, cusp over 5.2 decades,
# ~100 s on 2 cores, docs/crease.md).
DEFAULT_FOLD_LENGTH = 1.0 / 320.0


def crease_state(model: CreaseModel) -> dict:
    """Observables of one solved crease (docs/crease.md): scalars and the profile/traction arrays."""
    ob = fold_observables(model)
    metrics = model.contact_metrics()
    o = np.argsort(ob.profile_x)
    t = np.argsort(ob.traction_distance)
    return {
        "stretch": model.stretch, "fold_length": ob.fold_length,
        "fold_reference_length": model.domain.fold_reference_length,
        "energy": model.energy(), "energy_difference": model.energy_difference(),
        "y_T": ob.y_T, "y_C": ob.y_C, "edge_intensity": edge_intensity(model),
        "max_penetration": metrics.max_penetration, "max_tension": metrics.max_tension,
        "complementarity": metrics.complementarity, "active_vertices": metrics.active_vertices,
        "dofs": model.ndof,
        "profile_x": ob.profile_x[o], "profile_y": ob.profile_y[o],
        "traction_distance": ob.traction_distance[t], "traction": ob.traction[t],
    }


def cusp_fits(step: xr.Dataset) -> dict:
    """Free power laws y = A x^n above C (``fits.cusp``, a from y = (a x)^n) and t = B s^m along T-C
    (``fits.traction``) of one step of a saved branch, each with the decades over which it holds within
    1 % (3 % for the traction).

    The profile is fitted for x <= L: the 2/3 cusp is the inner solution at C; the surface out to the
    wall (thousands of points on the graded layer) would otherwise swamp the search for the window.
    """
    px, py = step.profile_x.values, step.profile_y.values
    near = np.isfinite(px) & np.isfinite(py) & (px <= float(step.fold_length))
    cusp = fit_power_law(px[near], py[near], rtol=0.01)
    s, t = step.traction_distance.values, step.traction.values
    ok = np.isfinite(s) & (s > 0) & np.isfinite(t) & (t > 0)
    trac = fit_power_law(s[ok], t[ok], rtol=0.03)
    return {
        "cusp": {"exponent": cusp.exponent, "exponent_err": cusp.exponent_err, "decades": cusp.decades,
                 "a": cusp.prefactor ** (1.0 / cusp.exponent), "prefactor": cusp.prefactor,
                 "x_min": cusp.fit_x_min, "x_max": cusp.fit_x_max, "rtol": 0.01},
        "traction": {"exponent": trac.exponent, "exponent_err": trac.exponent_err, "decades": trac.decades,
                     "prefactor": trac.prefactor, "s_min": trac.fit_x_min, "s_max": trac.fit_x_max,
                     "rtol": 0.03},
    }


def _secant(model: CreaseModel, value, target: float, *, tol: float, max_iter: int = 8) -> CreaseModel:
    """Rescale the crease (X_C) until ``value(model) = target`` (secant in ln X_C)."""
    x0, f0 = math.log(model.domain.fold_reference_length), value(model) - target
    if abs(f0) <= tol:
        return model
    if value is _fold_length:
        # L is nearly proportional to X_C (L/X_C = 0.856)
        x1 = x0 + math.log(target / (f0 + target))
    else:
        # the fold-length law: X_C^2 ~ lambda_0 - lambda
        gap = (VANISHING_STRETCH - target) / max(VANISHING_STRETCH - (f0 + target), 1e-6)
        x1 = x0 + 0.5 * math.log(min(max(gap, 0.25), 4.0))
    for _ in range(max_iter):
        model = rescaled_crease(model, math.exp(x1))
        x1 = math.log(model.domain.fold_reference_length)  # as meshed (quantized_length)
        f1 = value(model) - target
        log.info("secant: X_C = %.6g, residual %.3e", math.exp(x1), f1)
        if abs(f1) <= tol:
            return model
        if f1 == f0:
            break
        # at most 20 % in X_C per iteration: a long secant step lands off the branch
        x0, f0, x1 = x1, f1, x1 + float(np.clip(-f1 * (x1 - x0) / (f1 - f0), -0.2, 0.2))
    raise ConvergenceError(f"crease: no crease found for the target {target:g} (last residual {f1:.3e})",
                           reason="fold secant")


def fold_length_fit(stretch, fold_length) -> dict:
    """``L = c sqrt(H (lambda_0 - lambda))`` fitted to a branch (``fits.fold_length`` of the summary):
    the paper's law ``L = c sqrt(ell (d - d0))`` with ``lambda_0 - lambda`` for ``d - d0``, H = 1."""
    fl = fit_fold_length(-np.asarray(stretch), np.asarray(fold_length), 1.0)
    return {"c": fl.c, "c_err": fl.c_err, "stretch_0": -fl.d0, "stretch_0_err": fl.d0_err, "residual": fl.residual}


class _SweepCheckpoint:
    """Resume data of a job (a ``--stretch-range`` sweep, or its one step): one npz per finished step (its
    record), the coarse crease it was refined from (``CreaseModel.save_state``), and ``meta.json`` last."""

    def __init__(self, path, config: CreaseConfig):
        self.dir = path
        self.config = config

    def save(self, coarse: CreaseModel, records: list[dict]) -> None:
        self.dir.mkdir(parents=True, exist_ok=True)
        k = len(records) - 1
        rec = {key: np.asarray(v) for key, v in records[-1].items()}
        io.write_npz_atomic(self.dir / f"step{k:04d}.npz", **rec)
        coarse.save_state(self.dir / "coarse.npz")
        io.write_json_atomic(self.dir / "meta.json", {"config": self.config.to_dict(), "steps": k + 1})

    def load(self) -> tuple[CreaseModel | None, list[dict]]:
        """(coarse crease, finished records), or (None, []) if there is no checkpoint of this config."""
        import json

        meta = self.dir / "meta.json"
        if not meta.exists():
            return None, []
        m = json.loads(meta.read_text())
        if m["config"] != json.loads(json.dumps(io._jsonable(self.config.to_dict()))):
            log.warning("checkpoint in %s is from another configuration: starting afresh", self.dir)
            return None, []
        records = []
        for k in range(m["steps"]):
            with np.load(self.dir / f"step{k:04d}.npz") as f:
                records.append({key: (f[key] if f[key].ndim else f[key].item()) for key in f.files})
        log.info("resuming the sweep after %d finished step(s)", len(records))
        return CreaseModel.load_state(self.dir / "coarse.npz"), records


def _fold_length(model: CreaseModel) -> float:
    return fold_observables(model).fold_length


def _stretch(model: CreaseModel) -> float:
    return model.stretch


def _dataset(records: list[dict]) -> xr.Dataset:
    units = {"stretch": "1", "fold_length": "H", "fold_reference_length": "H", "energy": "mu H^2",
             "energy_difference": "mu H^2", "y_T": "H", "y_C": "H", "edge_intensity": "mu H^1/2",
             "max_penetration": "H", "max_tension": "mu", "complementarity": "1", "active_vertices": "1",
             "dofs": "1"}
    arrays = {"profile_x": ("profile", "H"), "profile_y": ("profile", "H"),
              "traction_distance": ("contact", "H"), "traction": ("contact", "mu")}
    data = {k: ("step", np.array([r[k] for r in records], dtype=float), {"units": u}) for k, u in units.items()}
    for k, (dim, u) in arrays.items():
        n = max(len(r[k]) for r in records)
        a = np.full((len(records), n), np.nan)
        for i, r in enumerate(records):
            a[i, :len(r[k])] = r[k]
        data[k] = (("step", dim), a, {"units": u})
    ds = xr.Dataset(data, coords={"step": np.arange(len(records))})
    ds["profile_x"].attrs["description"] = "free surface above C: x from the symmetry line"
    ds["profile_y"].attrs["description"] = "free surface above C: y from C, up positive"
    ds["traction_distance"].attrs["description"] = "distance to C along the fold (deformed)"
    ds["traction"].attrs["description"] = "normal contact traction, Cauchy, compressive positive"
    ds.attrs.update(kind="fold", geometry="plane", length_unit="H", stress_unit="mu")
    return ds


def _save_fields(model: CreaseModel, fields) -> None:
    """The deformed mesh with the solid pressure (for figures: npz; for ParaView: vtu)."""
    import ngsolve as ngs

    fields.mkdir(exist_ok=True)
    mesh = model.mesh
    ux, uy, p = model.state.components
    X = np.array([v.point for v in mesh.vertices])
    pts = mesh(X[:, 0], X[:, 1])
    x = X[:, 0] + np.array(ux(pts)).ravel()
    y = X[:, 1] + np.array(uy(pts)).ravel()
    tris = np.array([[v.nr for v in el.vertices] for el in mesh.Elements(ngs.VOL)], dtype=int)
    io.write_npz_atomic(fields / "crease_mesh.npz", X=X[:, 0], Y=X[:, 1], x=x, y=y, triangles=tris,
                        pressure=np.array(p(pts)).ravel())
    vtk = ngs.VTKOutput(mesh, coefs=[ngs.CF((ux, uy)), p], names=["displacement", "pressure"],
                        filename=str(fields / "crease"), subdivision=0)
    vtk.Do()


def run_fold(config: CreaseConfig, out, *, threads: int = 2) -> dict:
    """Solve the crease(s) of ``config`` and write the run directory ``out``; returns the summary."""
    from crease.fe.parallel import check_threads, set_threads

    config.validate()
    check_threads(threads)
    rd = io.RunDirectory.prepare(out)
    set_threads(threads)
    io.write_toml_atomic(rd.config, config.to_dict())
    t0 = time.perf_counter()
    # the branch is followed on the coarse mesh at C; each reported state is refined from there
    kw = {"cusp_size": COARSE_CUSP, "tip_size": COARSE_TIP, "seed_stretch": config.seed_stretch}
    # each X_C is a new mesh: lambda* carries a remeshing noise of ~1e-5, so 1e-4 is its tolerance
    if config.stretch_range is not None:
        a, b, n = config.stretch_range
        targets = [("lambda", _stretch, float(lam), 1e-4) for lam in np.linspace(a, b, n)]
    elif config.stretch is not None:
        targets = [("lambda", _stretch, config.stretch, 1e-4)]
    else:
        L = config.fold_length if config.fold_length is not None else DEFAULT_FOLD_LENGTH
        targets = [("L", _fold_length, L, 1e-3 * L)]
    ckpt = _SweepCheckpoint(rd.checkpoint, config)
    coarse, records = ckpt.load()
    if coarse is None:
        log.info("seeding the crease of X_C = %g H", SEED_REFERENCE_LENGTH)
        coarse = solve_crease(SEED_REFERENCE_LENGTH, **kw)
    model = None
    for k, (name, value, target, tol) in enumerate(targets[len(records):], start=len(records) + 1):
        log.info("step %d/%d: the crease at %s = %.5g", k, len(targets), name, target)
        coarse = _secant(coarse, value, target, tol=tol)
        log.info("refining C and T to %g and %g X_C", config.cusp_size, config.tip_size)
        model = refine_crease(coarse, config.cusp_size, config.tip_size)
        records.append(crease_state(model))
        ckpt.save(coarse, records)
    if model is None:
        # every step was finished before a restart: the last refined state is rebuilt for the fields
        model = refine_crease(coarse, config.cusp_size, config.tip_size)
    _save_fields(model, rd.fields)
    ds = _dataset(records)
    io.write_dataset_atomic(rd.branch, ds)
    # fits and the figure read the saved branch, as any later analysis would
    ds = io.read_dataset(rd.branch)
    last = ds.isel(step=-1)
    fits = cusp_fits(last)
    from crease.plots.block import branch_figure, crease_figure

    if ds.sizes["step"] >= 4:
        fits["fold_length"] = fold_length_fit(ds.stretch.values, ds.fold_length.values)
    rd.figures.mkdir(exist_ok=True)
    crease_figure(rd.path)
    if ds.sizes["step"] >= 2:
        branch_figure(rd.path)
    summary = {
        "kind": "fold",
        "stretch": float(last.stretch), "fold_length": float(last.fold_length),
        "energy_difference": float(last.energy_difference),
        "fits": fits,
        "contact": {"max_penetration": float(ds.max_penetration.max()),
                    "max_tension": float(ds.max_tension.max()),
                    "complementarity": float(ds.complementarity.max()),
                    "active_vertices": int(last.active_vertices)},
        "mesh": {"dofs": int(last.dofs), "tip_size": config.tip_size, "cusp_size": config.cusp_size,
                 "layer_width": model.mesh_options.layer_width},
        "units": {"length": "H", "stress": "mu", "energy": "mu H^2"},
        "timing": {"wall_s": time.perf_counter() - t0},
        "last_solve": model.last_solve,
        "versions": io.versions(),
    }
    io.write_json_atomic(rd.summary, summary)  # last: its presence marks a finished run
    if rd.checkpoint.exists():
        import shutil

        shutil.rmtree(rd.checkpoint)
    return summary
