"""Benchmark: the furrow runs, each in its own process, and where their time and memory go.

Cases: the defaults (``--preset fig2-plane``, ``fig2``), the sharpening preset, and the three mesh sizes
of issue 18 (``fig2-plane --final-volume 0.8``: S, M, L, 4.7k / 20k / 79k DOFs). Each case runs through
``crease.run_furrow`` as a user's would, in a fresh process (``_child.measure``), and reports

* the wall time of the run and of the whole process (Python start and imports included), the imports
  alone, meshing, and from the run's ``summary.json``: assembly, factorisation, linear solves,
  residuals, the stability monitor (its share of the run and its number of calls), checkpoints and VTK,
  fits and figures;
* the time per Newton iteration (over every iteration made, those of steps cut back or discarded
  included, whose share is reported) against one assembly plus one factorisation of the same tangent with
  the fastest direct solver NGSolve ships (UMFPACK; ``sparsecholesky`` is timed too and reported
  unusable when it returns non-finite values on this indefinite saddle-point matrix), measured on the
  same mesh at V/V0 = 0.98 (median of three);
* the peak resident memory of the process and of the run alone (before the tangent reference), and a
  fit of time ~ DOFs^p (and memory ~ DOFs^q) over S, M, L;
* the physics: the final d/ell and kappa*ell.

Targets (issue 18, 2 cores): stability monitor <= 10 % of a run; fits and figures < 2 s; time per
Newton iteration <= 1.5 x (assembly + factorisation). They are reported (``targets``), not enforced:
a benchmark fails only when its run fails.
Run directly: ``python benchmarks/bench_furrow.py [CASE ...]``.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _child import child_main, measure, peak_rss_mb, power_law, tangent_timings  # noqa: E402

#: issue 18's mesh sizes, crease's options (the peer baseline's are in bench_peer)
SIZES = {
    "S": dict(surface_size=0.0062),
    "M": dict(surface_size=0.0078, surface_layer=0.2),
    "L": dict(surface_size=0.005, surface_layer=0.2, refine_width=0.9),
}
CASES = {
    "furrow_plane_default": dict(preset="fig2-plane"),
    "furrow_axisym_default": dict(preset="fig2"),
    "furrow_sharpening": dict(preset="sharpening"),
    **{f"furrow_{k}": dict(preset="fig2-plane", final_volume=0.8, **v) for k, v in SIZES.items()},
}
TARGETS = {"stability_share": 0.10, "fits_figures_s": 2.0, "per_iteration_ratio": 1.5}


def config(name: str):
    from crease.scenarios.furrow.config import FurrowConfig

    kw = dict(CASES[name])
    return FurrowConfig.from_preset(kw.pop("preset"), **kw)


def tangent_reference(cfg, threads: int = 2, repeats: int = 3) -> dict:
    """One assembly and one factorisation of the tangent at V/V0 = 0.98 on the run's mesh (medians)."""
    from crease.fe.parallel import set_threads
    from crease.geometry.inclusion import inclusion_mesh
    from crease.scenarios.furrow.model import InclusionModel

    set_threads(threads)
    mesh = inclusion_mesh(cfg.domain, tip_size=cfg.tip_size, surface_size=cfg.surface_size,
                          refine_width=cfg.refine_width, order=cfg.order, surface_layer=cfg.surface_layer)
    model = InclusionModel(mesh=mesh, domain=cfg.domain, geometry=cfg.geometry,
                           surface_tension=cfg.surface_tension_nd, wall_tension=cfg.wall_tension_nd,
                           inclusion=cfg.inclusion, order=cfg.order, material=cfg.gel)
    newton = model.body.newton()
    if cfg.inclusion == "liquid":
        model.v_target.Set(0.98 * model.reference_volume)
    else:
        model.set_wall_contraction(0.98 ** (1.0 / (3 if cfg.geometry == "axisym" else 2)))
    newton.solve()
    return tangent_timings(newton, repeats)


def child(name: str, args: list[str]) -> dict:
    t0 = time.perf_counter()
    import crease.analysis.furrow  # noqa: F401 - what a furrow run imports, timed apart
    import crease.fe.vtk  # noqa: F401
    import crease.geometry.inclusion  # noqa: F401
    import crease.plots.furrow  # noqa: F401
    import crease.scenarios.furrow.branch  # noqa: F401
    from crease.scenarios.furrow.job import run_furrow

    imports = time.perf_counter() - t0
    cfg = config(name)
    threads = int(args[args.index("--threads") + 1]) if "--threads" in args else 2  # the CLI's default
    with tempfile.TemporaryDirectory(prefix="crease-bench-") as tmp:
        res = run_furrow(cfg, Path(tmp) / name, progress=False, threads=threads)
    s, t = res.summary, res.summary["timing"]
    solver = t["assembly"] + t["factorisation"] + t.get("solve", 0.0) + t["residual"]
    # every Newton iteration made, those of steps cut back or discarded included (one assembly each)
    its = max(int(t.get("assemblies", t["newton_iterations"])), 1)
    out = {
        "wall_s": t["wall_s"], "imports_s": imports, "dofs": s["mesh"]["dofs"], "steps": s["steps"],
        "run_peak_rss_mb": peak_rss_mb(),  # the run's own, before the tangent reference below
        "newton_iterations": t["newton_iterations"], "factorisations": t.get("factorisations"),
        "all_iterations": its, "discarded_iteration_share": 1.0 - t["newton_iterations"] / its,
        "mesh_s": t["mesh_s"], "assembly_s": t["assembly"], "factorisation_s": t["factorisation"],
        "solve_s": t.get("solve"), "residual_s": t["residual"], "stability_s": t.get("stability", 0.0),
        "stability_calls": t.get("stability_calls"), "stability_share": t.get("stability", 0.0) / t["wall_s"],
        "checkpoint_vtk_s": t.get("checkpoint_vtk_s"), "fits_figures_s": t.get("fits_figures_s"),
        "branch_io_s": t.get("branch_io_s"), "fits_s": t.get("fits_s"), "figures_s": t.get("figures_s"),
        "newton_s_per_iteration": solver / its, "non_solver_s": t["wall_s"] - solver,
        "stop_reason": s["stop_reason"], "final_volume_fraction": s["final"]["volume_fraction"],
        "final_d_over_ell": s["final"]["d_over_ell"], "final_kappa_ell": s["final"]["kappa_ell"],
    }
    if "--no-reference" not in args:  # (the peer comparison times the run alone)
        ref = tangent_reference(cfg)
        out["tangent_reference"] = ref
        out["per_iteration_ratio"] = out["newton_s_per_iteration"] / (ref["assembly_s"] + ref["umfpack_factor_s"])
    return out


def targets(res: dict) -> dict:
    return {k: {"value": res.get(k), "target": v, "met": res.get(k) is not None and res[k] <= v}
            for k, v in TARGETS.items()}


def run_case(name: str) -> dict:
    res = measure("bench_furrow", name)
    if "error" not in res:
        res["targets"] = targets(res)
    return res


def scaling(results: dict) -> dict:
    """time ~ DOFs^p (run wall, process wall, Newton per iteration) and memory ~ DOFs^q over S, M, L."""
    rows = [results.get(f"furrow_{k}") for k in SIZES]
    if any(r is None or "error" in r for r in rows):
        return {"error": "a size did not run"}
    dofs = [r["dofs"] for r in rows]
    return {"wall_s": power_law(dofs, [r["wall_s"] for r in rows]),
            "process_wall_s": power_law(dofs, [r["process_wall_s"] for r in rows]),
            "newton_s_per_iteration": power_law(dofs, [r["newton_s_per_iteration"] for r in rows]),
            "run_peak_rss_mb": power_law(dofs, [r["run_peak_rss_mb"] for r in rows])}


def run(names=None) -> dict:
    out = {name: run_case(name) for name in (names or CASES)}
    if all(f"furrow_{k}" in out for k in SIZES):
        out["dof_scaling"] = scaling(out)
    return out


if __name__ == "__main__":
    if "--child" in sys.argv:
        child_main(child)
    else:
        import json

        print(json.dumps(run(sys.argv[1:] or None), indent=2))
