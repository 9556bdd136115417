"""Benchmark: the furrow runs (default plane strain, default axisymmetric, the sharpening preset).

Each run goes through ``crease.run_furrow`` as a user's would; the figures returned are the wall time,
the DOFs, the steps and Newton iterations, and where the time went (assembly of the tangent,
factorisation + solve, residual evaluations, the rest = Python, monitors, I/O, fits, figures).
Targets on 2 cores: plane strain < 60 s, axisymmetric < 120 s.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

CASES = {
    "furrow_plane_default": dict(preset="fig2-plane"),
    "furrow_axisym_default": dict(preset="fig2"),
    "furrow_sharpening": dict(preset="sharpening"),
}


def run_case(name: str) -> dict:
    from crease.scenarios.furrow.config import FurrowConfig
    from crease.scenarios.furrow.job import run_furrow

    kw = dict(CASES[name])
    cfg = FurrowConfig.from_preset(kw.pop("preset"), **kw)
    with tempfile.TemporaryDirectory(prefix="crease-bench-") as tmp:
        res = run_furrow(cfg, Path(tmp) / name, progress=False)
    s = res.summary
    t = s["timing"]
    solver = t["assembly"] + t["factorisation"] + t["residual"]
    return {
        "wall_s": t["wall_s"],
        "dofs": s["mesh"]["dofs"],
        "steps": s["steps"],
        "newton_iterations": t["newton_iterations"],
        "assembly_s": t["assembly"],
        "factorisation_s": t["factorisation"],
        "residual_s": t["residual"],
        "mesh_s": t["mesh_s"],
        "stability_s": t.get("stability"),
        "checkpoint_vtk_s": t.get("checkpoint_vtk_s"),
        "fits_figures_s": t.get("fits_figures_s"),
        "non_solver_s": t["wall_s"] - solver,
        "non_solver_share": (t["wall_s"] - solver) / t["wall_s"],
        "stop_reason": s["stop_reason"],
        "final_d_over_ell": s["final"]["d_over_ell"],
        "final_kappa_ell": s["final"]["kappa_ell"],
    }


def run() -> dict:
    return {name: run_case(name) for name in CASES}


if __name__ == "__main__":
    import json

    names = sys.argv[1:] or list(CASES)
    print(json.dumps({n: run_case(n) for n in names}, indent=2))
