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
from crease.job import Job
from crease.fold.observables import edge_intensity, edge_release_rate, fold_observables, tip_fields
from crease.scenarios.block.config import VANISHING_STRETCH, CreaseConfig
from crease.scenarios.block.model import (COARSE_CUSP, COARSE_TIP, CreaseModel, refine_crease, rescaled_crease,
                                          solve_crease)

log = logging.getLogger(__name__)

KIND = "fold"

# Every branch starts from the crease of this reference fold length (units of H): seeding and
# following lambda to K = 0 work there; at some other X_C they fail (X_C = 0.0467 H: the fold could not
# be followed below lambda = 0.680, docs/crease.md), while rescaling a solved crease in small steps works.
SEED_REFERENCE_LENGTH = 0.05
# The default is the paper's Fig. 4 block, H = 320 L (lambda = 0.6473, cusp over 5.3 decades,
# ~40 s of CPU, docs/crease.md).
DEFAULT_FOLD_LENGTH = 1.0 / 320.0
#: the rays from T (reference angle Theta from the downward vertical) on which the state is compared
#: with the fold solution (SP), and the points per ray, from 10 tip elements to X_C/10
TIP_RAYS = (np.pi / 8, np.pi / 4, 3 * np.pi / 8)
TIP_POINTS = 25


def tip_rays(model: CreaseModel) -> dict:
    """The computed stretches, angle, distance and pressure near T on ``TIP_RAYS`` (flattened, ray after
    ray): what a fit of (SP) (theta = 2 Theta, r = R/sqrt2, p = -(3/2) mu ln r + const) reads."""
    xc = model.domain.fold_reference_length
    R = xc * np.logspace(np.log10(10 * model.mesh_options.tip_size), -1, TIP_POINTS)
    out: dict[str, list] = {k: [] for k in ("tip_Theta", "tip_R", "tip_r", "tip_theta", "tip_stretch_major",
                                             "tip_stretch_minor", "tip_pressure")}
    for angle in TIP_RAYS:
        tf = tip_fields(model, R, angle=angle)
        for key, v in (("tip_Theta", np.full(R.size, angle)), ("tip_R", R), ("tip_r", tf.r),
                       ("tip_theta", tf.theta), ("tip_stretch_major", tf.stretches[:, 0]),
                       ("tip_stretch_minor", tf.stretches[:, 1]), ("tip_pressure", tf.pressure)):
            out[key].append(v)
    return {k: np.concatenate(v) for k, v in out.items()}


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
        "release_rate": edge_release_rate(model),
        "max_penetration": metrics.max_penetration, "max_tension": metrics.max_tension,
        "complementarity": metrics.complementarity, "active_vertices": metrics.active_vertices,
        "dofs": model.ndof,
        "profile_x": ob.profile_x[o], "profile_y": ob.profile_y[o],
        "traction_distance": ob.traction_distance[t], "traction": ob.traction[t],
        **tip_rays(model),
    }


#: the surface tensions (mu H) of the first-order response ``tension_shift``: linear to 4e-5 relative
#: at L = 0.011 H, and below the about 0.15 mu h_T at which the line force on T stalls Newton, with
#: h_T = COARSE_TIP X_C, for X_C >= 0.002 H (docs/adhesion.md)
SHIFT_TENSIONS = (1e-7, 3e-7)
#: the two slopes agree to this, or A is not determined (measured: 4e-5 to 1.3e-4 on the creases of a
#: branch; 4e-2 on one mesh of X_C = 0.0391 H, whose neighbours at X_C (1 +- 1.5 %) agree to 1e-4 and give
#: an A 13 % lower)
SHIFT_LINEARITY = 2e-3
#: why ``tension_shift`` has no value without adhesion
SHIFT_NOT_DETERMINED = (f"lambda(gamma) is not linear between {SHIFT_TENSIONS[0]:g} and {SHIFT_TENSIONS[1]:g} "
                        f"mu H on this mesh (slopes {SHIFT_LINEARITY:g} apart or more), or the solve with the "
                        "tension did not converge")
#: why ``tension_shift`` has no value with adhesion
SHIFT_WITH_ADHESION = ("the first-order response is of the Signorini end (K = 0 at C); with adhesion the end "
                       "of contact is the adhesive balance, whose response to a tension is not computed")


def tension_shift(model: CreaseModel, adhesion: float = 0.0) -> float:
    """A of lambda(gamma) = lambda - A gamma / (mu L): the first-order shift of the crease's compression by a
    surface tension gamma on the whole surface (the faces in contact keeping theirs), at fixed X_C, from
    ``CreaseModel.tension_response`` on ``model``'s mesh (the branch's: COARSE_CUSP and COARSE_TIP); NaN
    with adhesion (``SHIFT_WITH_ADHESION``), if a solve fails, or if the slopes at ``SHIFT_TENSIONS`` differ
    by more than ``SHIFT_LINEARITY`` (``SHIFT_NOT_DETERMINED``)."""
    if adhesion:
        return math.nan
    try:
        slopes = model.tension_response(SHIFT_TENSIONS)
    except ConvergenceError as exc:
        log.warning("no tension shift: %s", exc)
        return math.nan
    if abs(slopes[1] / slopes[0] - 1.0) > SHIFT_LINEARITY:
        log.warning("no tension shift: the slopes %.6g and %.6g are not linear", *slopes)
        return math.nan
    return -slopes[0] * fold_observables(model).fold_length


def _secant(model: CreaseModel, value, target: float, *, tol: float, max_iter: int = 8) -> CreaseModel:
    """Rescale the crease (X_C) until ``value(model) = target`` (secant in ln X_C; for the fold length,
    ``_aim_fold_length``)."""
    if value is _fold_length:
        return _aim_fold_length(model, target, tol=tol, max_iter=max_iter)
    x0, f0 = math.log(model.domain.fold_reference_length), value(model) - target
    if abs(f0) <= tol:
        return model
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


def _aim_fold_length(model: CreaseModel, target: float, *, tol: float, max_iter: int = 8) -> CreaseModel:
    """Rescale the crease until its fold length is ``target``: L is proportional to X_C (L/X_C = 0.856
    from X_C = 0.0029 to 0.05 H, to 0.1 %), so each iterate aims at ``X_C target / L`` of the crease at
    hand, one rescaling step (``rescaled_crease``) at a time: a long way is aimed again after each step
    with the ratio of the crease reached, and near the target an iterate lands within the remeshing
    noise of L (about 4e-4 L, against a tolerance of 1e-3 L)."""
    f = _fold_length(model) - target
    for _ in range(max_iter):
        if abs(f) <= tol:
            return model
        model = rescaled_crease(model, model.domain.fold_reference_length * target / (f + target), max_steps=1)
        f = _fold_length(model) - target
        log.info("fold length: X_C = %.6g H, L - target = %.3e H", model.domain.fold_reference_length, f)
    if abs(f) <= tol:
        return model
    raise ConvergenceError(f"crease: no crease found for the fold length {target:g} (last residual {f:.3e})",
                           reason="fold secant")


def _fold_length(model: CreaseModel) -> float:
    return fold_observables(model).fold_length


def _stretch(model: CreaseModel) -> float:
    return model.stretch


def records_to_dataset(records: list[dict], cfg: CreaseConfig) -> xr.Dataset:
    """Crease records (units H, mu) -> the ``branch.nc`` dataset in SI units (H = ``block_size``)."""
    H, mu = cfg.block_size * 1e-3, cfg.modulus

    def col(name, scale=1.0):
        return np.array([r[name] for r in records], dtype=float) * scale

    def ragged(name, scale):
        n = max(len(r[name]) for r in records)
        a = np.full((len(records), n), np.nan)
        for i, r in enumerate(records):
            a[i, :len(r[name])] = np.asarray(r[name]) * scale
        return a

    variables = {
        "stretch": (col("stretch"), "1", "compression lambda imposed by the side walls"),
        "fold_length": (col("fold_length", H), "m", "fold length L = y_C - y_T"),
        "fold_reference_length": (col("fold_reference_length", H), "m", "reference length X_C of the fold"),
        "energy": (col("energy", mu * H**2), "J/m", "elastic energy of the whole block per unit depth"),
        "energy_difference": (col("energy_difference", mu * H**2), "J/m",
                              "E - E_homogeneous at the same lambda, per unit depth"),
        "y_T": (col("y_T", H), "m", "deformed height of the fold tip T on the symmetry line"),
        "y_C": (col("y_C", H), "m", "deformed height of C (the end of the contact) on the symmetry line"),
        "edge_intensity": (col("edge_intensity", mu * np.sqrt(H)), "Pa m^(1/2)",
                           "intensity K of the s^-1/2 traction at C (0 at the equilibrium crease)"),
        "release_rate": (col("release_rate", mu * H), "J/m^2",
                         "G_C = -dE/dX_C: energy released per unit reference advance of C (-w with adhesion w)"),
        "max_penetration": (col("max_penetration", H), "m", "largest penetration of the symmetry line"),
        "max_tension": (col("max_tension", mu), "Pa", "largest tensile contact traction"),
        "complementarity": (col("complementarity"), "1", "max |min(gap / X_C, traction / mu)|"),
        "active_vertices": (col("active_vertices"), "1", "surface vertices in contact"),
        "dofs": (col("dofs"), "1", "degrees of freedom of the refined mesh"),
        "profile_x": ((("step", "profile"), ragged("profile_x", H)), "m",
                      "free surface above C: x from the symmetry line"),
        "profile_y": ((("step", "profile"), ragged("profile_y", H)), "m", "free surface above C: y from C, up"),
        "traction_distance": ((("step", "contact"), ragged("traction_distance", H)), "m",
                              "distance to C along the fold (deformed)"),
        "traction": ((("step", "contact"), ragged("traction", mu)), "Pa",
                     "normal contact traction along T-C, Cauchy, compressive positive"),
    }
    if any("tension_shift" in r for r in records):  # not in a bend's branch
        variables["tension_shift"] = (np.array([r.get("tension_shift", np.nan) for r in records], dtype=float),
                                      "1", "A of lambda(gamma) = lambda - A gamma / (mu L), first order in a "
                                      "surface tension gamma on the whole surface (NaN: not determined, "
                                      "summary.json says why)")
    if all("tip_R" in r for r in records):
        for name, scale, unit, text in (
                ("tip_Theta", 1.0, "rad", "reference polar angle Theta of the ray from T (from the downward vertical)"),
                ("tip_R", H, "m", "reference distance R from T on the ray"),
                ("tip_r", H, "m", "deformed distance r from T (fold solution: R/sqrt2)"),
                ("tip_theta", 1.0, "rad", "deformed polar angle theta from T (fold solution: 2 Theta)"),
                ("tip_stretch_major", 1.0, "1", "larger principal stretch (fold solution: sqrt2)"),
                ("tip_stretch_minor", 1.0, "1", "smaller principal stretch (fold solution: 1/sqrt2)"),
                ("tip_pressure", mu, "Pa", "solid pressure p (fold solution: -(3/2) mu ln r + const)")):
            variables[name] = ((("step", "tip"), ragged(name, scale)), unit, text)
    parameters = {"H": (H, "m", "block size (length unit of the computation)"),
                  "mu": (mu, "Pa", "shear modulus (stress unit of the computation)")}
    return io.branch_dataset(KIND, np.arange(len(records)), variables, parameters=parameters,
                             attrs={"geometry": "plane", "material": cfg.material}, step_name="crease state of the sweep")


def _tension_summary(shift: float, fold_length: float, config: CreaseConfig) -> dict:
    """The summary's first-order response of the last crease to a surface tension (``tension_shift``)."""
    out = {"law": "lambda(gamma) = lambda - A gamma / (mu L), to first order in gamma / (mu L)",
           "surfaces": "the whole surface, the faces in contact keeping their tension (no adhesion)",
           "mesh": f"the branch's: C at {COARSE_CUSP:g} X_C, T at {COARSE_TIP:g} X_C"}
    if math.isfinite(shift):
        # d lambda / d gamma = -A / (mu L), gamma in N/m
        return {**out, "A": shift, "dlambda_dgamma_m_per_N": -shift / (config.modulus * fold_length
                                                                      * config.block_size * 1e-3)}
    reason = SHIFT_WITH_ADHESION if config.adhesion else SHIFT_NOT_DETERMINED
    return {**out, "A": None, "dlambda_dgamma_m_per_N": None, "reason": reason}


def run_fold(config: CreaseConfig, out, *, threads: int = 2, force: bool = False) -> dict:
    """Solve the crease(s) of ``config`` and write the run directory ``out``; returns the summary.

    A finished run of the same configuration in ``out`` is returned as it is (``force`` reruns it)."""
    from crease.analysis.block import block_units, cusp_fits, fold_length_vs_stretch_fit
    from crease.fe.vtk import VtkSeries
    from crease.plots.block import branch_figure, crease_figure

    t0 = time.perf_counter()
    job = Job.of(KIND, config, out, force=force, threads=threads)
    with job:
        if (summary := job.done()) is not None:
            return summary
        # the branch is followed on the coarse mesh at C; each reported state is refined from there
        # each X_C is a new mesh: lambda* carries a remeshing noise of ~1e-5, so 1e-4 is its tolerance
        if config.stretch_range is not None:
            a, b, n = config.stretch_range
            targets = [("lambda", _stretch, float(lam), 1e-4) for lam in np.linspace(a, b, int(n))]
        elif config.stretch is not None:
            targets = [("lambda", _stretch, config.stretch, 1e-4)]
        else:
            L = config.fold_length if config.fold_length is not None else DEFAULT_FOLD_LENGTH
            targets = [("L", _fold_length, L, 1e-3 * L)]
        resumed = job.resume()
        if resumed is not None:
            records, coarse = resumed.records, CreaseModel.from_arrays(resumed.state, material=config.solid)
            coarse.adhesion = config.adhesion
            log.info("resuming the sweep after %d finished step(s)", len(records))
        else:
            records = []
            log.info("seeding the crease of X_C = %g H", SEED_REFERENCE_LENGTH)
            coarse = solve_crease(SEED_REFERENCE_LENGTH, seed_stretch=config.seed_stretch, material=config.solid)
            if config.adhesion:
                log.info("the adhesive end of contact: w = %g mu H", config.adhesion)
                coarse.adhesion = config.adhesion
                coarse.solve_contact_end()
        model = None
        for k, (name, value, target, tol) in enumerate(targets[len(records):], start=len(records) + 1):
            log.info("step %d/%d: the crease at %s = %.5g", k, len(targets), name, target)
            coarse = _secant(coarse, value, target, tol=tol)
            shift = tension_shift(coarse, config.adhesion)
            log.info("refining C and T to %g and %g X_C", config.cusp_size, config.tip_size)
            model = refine_crease(coarse, config.cusp_size, config.tip_size)
            records.append({**crease_state(model), "tension_shift": shift})
            job.checkpoint.save(len(records) - 1, records[-1], coarse.state_arrays(), {"steps": len(records)})
        if model is None:
            # every step was finished before a restart: the last refined state is rebuilt for the fields
            model = refine_crease(coarse, config.cusp_size, config.tip_size)
        VtkSeries(model.body, job.run.fields, name="crease", length_scale=config.block_size * 1e-3,
                  stress_scale=config.modulus).write(len(records) - 1)
        io.write_dataset_atomic(job.run.branch, records_to_dataset(records, config))
        # fits and the figures read the saved branch, as any later analysis would
        ds = block_units(io.read_dataset(job.run.branch))
        last = ds.isel(step=-1)
        fits = cusp_fits(last)
        if ds.sizes["step"] >= 4:
            fits["fold_length"] = fold_length_vs_stretch_fit(ds.stretch.values, ds.fold_length.values)
        job.run.figures.mkdir(exist_ok=True)
        crease_figure(job.run.path)
        if ds.sizes["step"] >= 2:
            branch_figure(job.run.path)
        summary = {
            "kind": KIND,
            "material": config.material_summary(),
            "adhesion": config.adhesion,
            "edge": {"intensity": float(last.edge_intensity), "release_rate": float(last.release_rate)},
            "stretch": float(last.stretch), "fold_length": float(last.fold_length),
            "energy_difference": float(last.energy_difference),
            "surface_tension": _tension_summary(float(last.tension_shift), float(last.fold_length), config),
            "fits": fits,
            "contact": {"max_penetration": float(ds.max_penetration.max()),
                        "max_tension": float(ds.max_tension.max()),
                        "complementarity": float(ds.complementarity.max()),
                        "active_vertices": int(last.active_vertices)},
            "mesh": {"dofs": int(last.dofs), "tip_size": config.tip_size, "cusp_size": config.cusp_size,
                     "layer_width": model.mesh_options.layer_width},
            "units": {"length": "H", "stress": "mu", "energy": "mu H^2", "H_m": config.block_size * 1e-3,
                      "mu_Pa": config.modulus},
            "timing": {"wall_s": time.perf_counter() - t0},
            "last_solve": model.last_solve,
            "versions": io.versions(),
        }
        return job.finish(summary)
