"""The ``crease bend`` job: the bent branch of equilibrium creases on the inner face of a bent block, the
crease strain where the crease first appears, and the run directory (config.toml, branch.nc, fields/,
figures/bend.png, summary.json last).

Lengths in units of the block's thickness H, stresses in mu. The branch is parametrised by the fold
length L as ``crease fold`` is: one crease seeded at ``SEED_REFERENCE_LENGTH``, carried to each L by the
block's secant on X_C (``crease.scenarios.block.job``), each with its uncreased bent block at the same
end rotation on the same mesh (the face strain, ``BendModel.uncreased``); the last crease is refined at C
and T for the cusp.
"""

from __future__ import annotations

import logging
import time

import numpy as np

from crease import io
from crease.job import Job
from crease.scenarios.bend.config import BendConfig
from crease.scenarios.bend.model import BendModel, curvature
from crease.scenarios.block.job import _fold_length, _secant, crease_state, records_to_dataset
from crease.scenarios.block.model import refine_crease, solve_crease
from crease.geometry.block import BlockDomain

log = logging.getLogger(__name__)

KIND = "bend"

#: the reference fold length (H) of the seeded crease: seeding and following lambda_i to K = 0 work
#: there (X_C = 0.05 H: K is still -0.072 mu H^(1/2) at lambda_i = 0.645, where the fold cannot be
#: followed further)
SEED_REFERENCE_LENGTH = 0.01
#: the path to the bent seed (``solve_crease``): the fold pushed in 5 steps, lambda_i followed in steps
#: of 0.02 to K = 0.2 K_seed; with the block's (6, 0.05, 0.6) the bent fold is lost at lambda_i = 0.648
SEED_PATH = dict(seed_steps=5, follow_step=0.02, approach=0.2)


def bend_state(model: BendModel) -> dict:
    """The block crease's observables (``crease_state``) and the bent block's: the end rotation, the
    curvature and the face strain of the uncreased block at the same end rotation."""
    rec = crease_state(model)
    un = model.uncreased()
    rec.update(end_rotation=model.end_rotation, curvature=float(curvature(model.stretch, model.domain.depth)),
               face_strain=un["face_strain"])
    return rec


def bent_branch(coarse: BendModel, fold_lengths):
    """The bent creases of the fold lengths ``fold_lengths`` (H), each carried from the one before by the
    block's secant on X_C: yields (model, ``bend_state`` record) per crease."""
    for k, L in enumerate(fold_lengths, start=1):
        log.info("step %d/%d: the bent crease of L = %.5g H", k, len(fold_lengths), L)
        coarse = _secant(coarse, _fold_length, L, tol=1e-3 * L)
        record = bend_state(coarse)
        log.info("L = %.5g H: lambda_i = %.6f, face strain %.6f, theta = %.4f", record["fold_length"],
                 coarse.stretch, record["face_strain"], coarse.end_rotation)
        yield coarse, record


def _dataset(records: list[dict], cfg: BendConfig):
    ds = records_to_dataset(records, cfg)
    extra = {
        "end_rotation": ("rad", "rotation theta of the end section X = W"),
        "curvature": ("1/m", "curvature alpha of pure bending (angle per reference length)"),
        "face_strain": ("1", "shortening over length 1 - l/W of the inner face of the uncreased bent block "
                             "at the same end rotation"),
    }
    H = cfg.block_size * 1e-3
    for name, (unit, text) in extra.items():
        scale = 1.0 / H if name == "curvature" else 1.0
        ds[name] = ("step", np.array([r[name] for r in records], dtype=float) * scale,
                    {"units": unit, "long_name": text})
    ds.attrs["half_length_H"] = cfg.half_length
    return ds


def _spread(fit: dict) -> float | None:
    g = fit["gradient"]
    if fit["crease_strain"] is None or g.get("eps_0") is None or g.get("reason"):
        return None
    return abs(fit["crease_strain"] - g["eps_0"])


def run_bend(config: BendConfig, out, *, threads: int = 2, force: bool = False) -> dict:
    """Solve the bent branch of ``config`` and write the run directory ``out``; returns the summary.

    A finished run of the same configuration in ``out`` is returned as it is (``force`` reruns it)."""
    from crease.analysis.bend import crease_strain_fit
    from crease.analysis.block import block_units, cusp_fits
    from crease.fe.vtk import VtkSeries
    from crease.plots.bend import bend_figure

    t0 = time.perf_counter()
    job = Job.of(KIND, config, out, force=force, threads=threads)
    with job:
        if (summary := job.done()) is not None:
            return summary
        a, b, n = config.fold_lengths
        targets = [float(v) for v in np.geomspace(a, b, int(n))]
        domain = BlockDomain(half_width=config.half_length, depth=1.0)
        resumed = job.resume()
        if resumed is not None:
            records = resumed.records
            coarse = BendModel.from_arrays(resumed.state, material=config.solid)
            log.info("resuming the branch after %d finished step(s)", len(records))
        else:
            records = []
            log.info("seeding the bent crease of X_C = %g H", SEED_REFERENCE_LENGTH)
            coarse = solve_crease(SEED_REFERENCE_LENGTH, material=config.solid, domain=domain,
                                  model_class=BendModel, grading=config.grading(), **SEED_PATH)
        for coarse, record in bent_branch(coarse, targets[len(records):]):
            records.append(record)
            job.checkpoint.save(len(records) - 1, records[-1], coarse.state_arrays(), {"steps": len(records)})
        log.info("refining C and T of the last crease to %g and %g X_C", config.cusp_size, config.tip_size)
        model = refine_crease(coarse, config.cusp_size, config.tip_size)
        refined = bend_state(model)
        VtkSeries(model.body, job.run.fields, name="crease", length_scale=config.block_size * 1e-3,
                  stress_scale=config.modulus).write(0)
        io.write_dataset_atomic(job.run.branch, _dataset([*records, refined], config))
        ds = block_units(io.read_dataset(job.run.branch))
        branch, last = ds.isel(step=slice(0, -1)), ds.isel(step=-1)
        fits = cusp_fits(last)
        fits["crease_strain"] = crease_strain_fit(branch.fold_length.values, branch.face_strain.values)
        job.run.figures.mkdir(exist_ok=True)
        bend_figure(job.run.path)
        summary = {
            "kind": KIND,
            "material": config.material_summary(),
            "crease_strain": fits["crease_strain"]["crease_strain"],
            "crease_strain_reason": fits["crease_strain"].get("reason"),
            # the extrapolation's dependence on its form: the fold-length law against eps_0 + a L + b L^2
            "crease_strain_form_spread": _spread(fits["crease_strain"]),
            "definition": "crease_strain = 1 - l/W, the shortening over length of the inner face of the "
                          "uncreased bent block at the end rotation where the crease appears (L -> 0 along "
                          "the bent branch)",
            "branch": {"fold_length": branch.fold_length.values.tolist(),
                       "face_strain": branch.face_strain.values.tolist(),
                       "stretch": branch.stretch.values.tolist(),
                       "end_rotation": branch.end_rotation.values.tolist(),
                       "energy_difference": branch.energy_difference.values.tolist()},
            "refined": {"fold_length": float(last.fold_length), "stretch": float(last.stretch),
                        "face_strain": float(last.face_strain), "end_rotation": float(last.end_rotation),
                        "energy_difference": float(last.energy_difference)},
            "fits": fits,
            # the last crease of the branch (C and T graded to 1e-2 and 1e-3 X_C) and the same crease refined
            "mesh_convergence": {"fold_reference_length": float(last.fold_reference_length),
                                 "face_strain_branch_mesh": float(branch.face_strain.values[-1]),
                                 "face_strain_refined": float(last.face_strain),
                                 "difference": float(last.face_strain - branch.face_strain.values[-1]),
                                 "dofs": [int(branch.dofs.values[-1]), int(last.dofs)]},
            "contact": {"max_penetration": float(ds.max_penetration.max()),
                        "max_tension": float(ds.max_tension.max())},
            "mesh": {"dofs": int(last.dofs), "branch_dofs": [int(v) for v in branch.dofs.values],
                     "tip_size": config.tip_size, "cusp_size": config.cusp_size,
                     "mesh_scale": config.mesh_scale},
            "units": {"length": "H", "stress": "mu", "energy": "mu H^2", "H_m": config.block_size * 1e-3,
                      "mu_Pa": config.modulus},
            "timing": {"wall_s": time.perf_counter() - t0},
            "versions": io.versions(),
        }
        return job.finish(summary)
