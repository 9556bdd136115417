"""The ``crease stability`` job: lambda_c(kH) of the bonded layer by finite elements, against the exact
determinant, and the run directory (config.toml, branch.nc, figures/stability.png, summary.json last).

Lengths in H (the layer's reference thickness), wavenumbers in 1/H, stresses in mu. Each wavenumber of
the sweep is one checkpointed step, so a killed sweep resumes where it stopped.
"""

from __future__ import annotations

import logging
import time

import numpy as np
from scipy.optimize import minimize_scalar

from crease import io
from crease.job import Job
from crease.scenarios.stability.config import StabilityConfig
from crease.scenarios.stability.model import LayerModel, Marginal
from crease.theory import layer

log = logging.getLogger(__name__)

KIND = "stability"
#: points of the exact curve lambda_c(kH) saved for the figure
EXACT_POINTS = 120


def marginal_record(m: Marginal, base: str, dofs: int) -> dict:
    """One wavenumber's record: lambda_c by FE and exactly, the deformed wavenumber, the mode (FE and exact)."""
    zeta = float(layer.stretch_ratio(m.stretch, base))
    exact = layer.layer_stretch(m.kh, base)
    a, b = layer.layer_mode(float(layer.stretch_ratio(exact, base)), m.kh, m.Y)
    return {"wavenumber": m.kh, "critical_stretch": m.stretch, "exact_stretch": exact,
            "current_wavenumber": m.kh / zeta, "unloaded_eigenvalue": m.unloaded_eigenvalue, "dofs": dofs,
            "mode_Y": m.Y, "mode_a": m.a, "mode_b": m.b, "mode_c": m.c, "exact_mode_a": a, "exact_mode_b": b}


def solve_wavenumber(kh: float, config: StabilityConfig) -> dict:
    model = LayerModel(kh, base=config.base, elements=config.elements)
    return marginal_record(model.marginal(), config.base, model.ndof)


def critical_over_wavenumbers(records: list[dict], config: StabilityConfig) -> dict:
    """The least compression over the wavenumbers: the largest lambda_c of the sweep, refined by a bounded
    minimisation of -lambda_c(kH) between its neighbours when it lies inside the sweep; at an end of the
    sweep the wavenumber is not determined (null, with the reason)."""
    kh = np.array([r["wavenumber"] for r in records])
    lam = np.array([r["critical_stretch"] for r in records])
    i = int(np.argmax(lam))
    out = {"critical_stretch": float(lam[i]), "critical_wavenumber": None, "at_wavenumber": float(kh[i])}
    if i == kh.size - 1:
        out["reason"] = (f"lambda_c increases up to the largest kH of the sweep ({kh[i]:g}): the least "
                         "compression is reached only as kH -> infinity, the half-space, whose surface "
                         "instability has no wavelength of its own")
        return out
    if i == 0:
        out["reason"] = f"lambda_c is largest at the smallest kH of the sweep ({kh[0]:g})"
        return out
    best = minimize_scalar(lambda k: -solve_wavenumber(k, config)["critical_stretch"], bounds=(kh[i - 1], kh[i + 1]),
                           method="bounded", options={"xatol": 1e-6 * kh[i]})
    out.update(critical_stretch=float(-best.fun), critical_wavenumber=float(best.x), at_wavenumber=float(best.x))
    return out


def records_to_dataset(records: list[dict], config: StabilityConfig):
    """The sweep -> ``branch.nc`` (one step per wavenumber; the modes along ``node``; the exact curve)."""
    def col(name):
        return np.array([r[name] for r in records], dtype=float)

    def ragged(name):
        n = max(len(r[name]) for r in records)
        a = np.full((len(records), n), np.nan)
        for i, r in enumerate(records):
            a[i, :len(r[name])] = r[name]
        return a

    start, stop, _ = config.wavenumbers
    kh_exact = np.geomspace(start, stop, EXACT_POINTS)
    lam_exact = np.array([layer.layer_stretch(k, config.base) for k in kh_exact])
    variables = {
        "wavenumber": (col("wavenumber"), "1/H", "reference wavenumber k times the reference thickness H"),
        "critical_stretch": (col("critical_stretch"), "1", "lambda_c: the compression where the constrained "
                             "Hessian of the flat state loses positive-definiteness (finite elements)"),
        "exact_stretch": (col("exact_stretch"), "1", "lambda_c from the exact 4x4 determinant"),
        "current_wavenumber": (col("current_wavenumber"), "1", "deformed wavenumber times deformed thickness "
                               "at lambda_c, k H / zeta"),
        "unloaded_eigenvalue": (col("unloaded_eigenvalue"), "mu/H^2", "lowest constrained eigenvalue at lambda = 1"),
        "dofs": (col("dofs"), "1", "degrees of freedom of the 1D problem"),
        "mode_Y": ((("step", "node"), ragged("mode_Y")), "H", "reference height above the base"),
        "mode_a": ((("step", "node"), ragged("mode_a")), "1", "mode: u_x = a(Y) sin kX (max |(a, b)| = 1)"),
        "mode_b": ((("step", "node"), ragged("mode_b")), "1", "mode: u_y = b(Y) cos kX, b(1) > 0"),
        "mode_c": ((("step", "node"), ragged("mode_c")), "mu/H", "mode: pressure p0 + c(Y) cos kX"),
        "exact_mode_a": ((("step", "node"), ragged("exact_mode_a")), "1", "a(Y) of the exact determinant's mode"),
        "exact_mode_b": ((("step", "node"), ragged("exact_mode_b")), "1", "b(Y) of the exact determinant's mode"),
        "exact_wavenumber": ((("curve",), kh_exact), "1/H", "kH of the exact curve"),
        "exact_curve": ((("curve",), lam_exact), "1", "lambda_c(kH) from the exact determinant"),
    }
    parameters = {"half_space_stretch": (layer.half_space_stretch(config.base), "1",
                                         "critical stretch of the half-space (Biot)"),
                  "thin_layer_wavenumber": (layer.thin_layer_wavenumber(), "1",
                                            "q_*: the thin layer is marginal at zeta = kH/q_*")}
    return io.branch_dataset(KIND, np.arange(len(records)), variables, parameters=parameters,
                             attrs={"base": config.base}, step_name="wavenumber of the sweep")


def run_stability(config: StabilityConfig, out, *, threads: int = 1, force: bool = False) -> dict:
    """Sweep the wavenumbers of ``config`` into the run directory ``out`` (a finished run of it is
    returned as it is, unless ``force``); returns the summary."""
    from crease.plots.stability import stability_figure

    t0 = time.perf_counter()
    job = Job.of(KIND, config, out, force=force, threads=threads)
    with job:
        if (summary := job.done()) is not None:
            return summary
        resumed = job.resume()
        records = resumed.records if resumed is not None else []
        khs = config.wavenumber_values()
        for i in range(len(records), khs.size):
            records.append(solve_wavenumber(float(khs[i]), config))
            log.info("kH = %.4g: lambda_c = %.8f (exact %.8f)", khs[i], records[-1]["critical_stretch"],
                     records[-1]["exact_stretch"])
            job.checkpoint.save(i, records[-1], {"wavenumber": np.array(khs[i])}, {"steps": i + 1})
        critical = critical_over_wavenumbers(records, config)
        io.write_dataset_atomic(job.run.branch, records_to_dataset(records, config))
        # the figure and the comparisons read the saved branch
        ds = io.read_dataset(job.run.branch)
        job.run.figures.mkdir(exist_ok=True)
        stability_figure(job.run.path)
        err = ds.critical_stretch.values - ds.exact_stretch.values
        lam_b = float(ds.attrs["half_space_stretch"])
        kh_min = float(ds.wavenumber.values[0])
        summary = {
            "kind": KIND, "base": config.base,
            "critical_stretch": critical["critical_stretch"],
            "critical_strain": 1.0 - critical["critical_stretch"],
            "critical_wavenumber": critical["critical_wavenumber"],
            "critical_wavenumber_reason": critical.get("reason"),
            "critical_at_wavenumber": critical["at_wavenumber"],
            "half_space": {"stretch": lam_b, "strain": 1.0 - lam_b, "stretch_ratio": layer.biot_ratio(),
                           "gap": lam_b - critical["critical_stretch"],
                           "equation": "(1 + zeta^2)^2 - 4 zeta = 0, zeta = lambda_1/lambda_n"},
            "exact": {"max_abs_error": float(np.max(np.abs(err))),
                      "at_wavenumber": float(ds.wavenumber.values[int(np.argmax(np.abs(err)))]),
                      "critical_stretch": layer.layer_stretch(critical["at_wavenumber"], config.base)},
            "thin_layer": {"q_star": float(ds.attrs["thin_layer_wavenumber"]), "wavenumber": kh_min,
                           "law_stretch": float(layer.thin_layer_stretch(kh_min, config.base)),
                           "critical_stretch": float(ds.critical_stretch.values[0])},
            "mesh": {"elements": config.elements, "order": 2, "dofs": int(ds.dofs.values[0])},
            "units": {"length": "H (reference thickness)", "wavenumber": "1/H (reference)", "stress": "mu"},
            "timing": {"wall_s": time.perf_counter() - t0},
            "versions": io.versions(),
        }
        return job.finish(summary)
