"""Benchmark: ``crease fold``, each run in its own process, and where its time and memory go.

Cases: the default (L = H/320, the paper's Fig. 4; target: the command under 40 s on 2 cores, ``command_s``:
the process less the reference timing of the tangent after the run; and the cusp over 4 decades)
and two larger creases, L = H/80 and H/160, for the fit of time ~ DOFs^p (and memory ~ DOFs^q)
over three sizes. Each run goes through ``crease.scenarios.block.job.run_fold`` as a user's would, in a
fresh process (``_child.measure``). The breakdown is collected from every ``CreaseModel`` the run makes
(one per mesh): the number of meshes and the meshing time, Newton solves, iterations and
factorisations, assembly, factorisation, linear solves and residuals; the phases (seeding, the secant
on X_C with its rescaling, the refinement at C and T, the rest: fields, fits, figures); the imports;
and the time per Newton iteration against one assembly plus one factorisation of the final tangent with
UMFPACK (``sparsecholesky`` timed too, and reported unusable when it returns non-finite values).
The physics: lambda, L, the cusp and traction exponents and decades.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _child import child_main, measure, peak_rss_mb, power_law, tangent_timings  # noqa: E402

CASES = {"fold_L80": dict(fold_length=1.0 / 80), "fold_L160": dict(fold_length=1.0 / 160), "fold_default": {}}
TARGET_S = 40.0


def _instrument():
    """Wrap what a fold run calls, to collect its models and the time of its phases."""
    import crease.fe.newton as newton
    import crease.scenarios.block.job as job
    import crease.scenarios.block.model as model

    models, phases, solves = [], {"seed": 0.0, "secant": 0.0, "refine": 0.0}, {"solves": 0, "iterations": 0}
    init = model.CreaseModel.__init__

    def tracked_init(self, *a, **k):
        init(self, *a, **k)
        models.append(self)

    model.CreaseModel.__init__ = tracked_init
    solve = newton.Newton.solve

    def counted(self, *a, **k):
        rep = solve(self, *a, **k)
        solves["solves"] += 1
        solves["iterations"] += rep.iterations
        return rep

    newton.Newton.solve = counted
    for attr, phase in (("solve_crease", "seed"), ("_secant", "secant"), ("refine_crease", "refine")):
        fn = getattr(job, attr)

        def timed(*a, _fn=fn, _phase=phase, **k):
            t = time.perf_counter()
            try:
                return _fn(*a, **k)
            finally:
                phases[_phase] += time.perf_counter() - t

        setattr(job, attr, timed)
    return models, phases, solves


def child(name: str, args: list[str]) -> dict:
    t0 = time.perf_counter()
    import crease.analysis.block  # noqa: F401 - what a fold run imports, timed apart
    import crease.fe.vtk  # noqa: F401
    import crease.plots.block  # noqa: F401
    from crease.errors import ConvergenceError
    from crease.scenarios.block.config import CreaseConfig
    from crease.scenarios.block.job import run_fold

    imports = time.perf_counter() - t0
    models, phases, solves = _instrument()
    cfg = CreaseConfig(**CASES[name])
    out: dict = {"name": name, "imports_s": imports}
    t = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="crease-bench-fold-") as tmp:
        try:
            summary = run_fold(cfg, Path(tmp) / "run")
        except ConvergenceError as exc:
            return {**out, "wall_s": time.perf_counter() - t, "passed": False, "error": str(exc)}
    wall = time.perf_counter() - t
    run_rss = peak_rss_mb()  # the run's own peak, before the reference factorisation below
    fits = summary["fits"]
    tim = {k: sum(m.newton.timing.get(k, 0.0) for m in models)
           for k in ("assembly", "factorisation", "solve", "residual", "factorisations", "assemblies")}
    solver = tim["assembly"] + tim["factorisation"] + tim["solve"] + tim["residual"]
    # every iteration made (one assembly each), those of solves that failed included
    all_its = int(tim.pop("assemblies")) or solves["iterations"]
    out.update(
        wall_s=wall, run_peak_rss_mb=run_rss, dofs=summary["mesh"]["dofs"], meshes=len(models),
        mesh_s=sum(m.mesh_time for m in models), newton_solves=solves["solves"],
        newton_iterations=solves["iterations"], all_iterations=all_its,
        **{f"{k}_s" if k != "factorisations" else k: v for k, v in tim.items()},
        phases_s={**phases, "rest": wall - sum(phases.values())},
        newton_s_per_iteration=solver / max(all_its, 1),
        stretch=summary["stretch"], fold_length=summary["fold_length"],
        cusp_exponent=fits["cusp"]["exponent"], cusp_decades=fits["cusp"]["decades"],
        traction_exponent=fits["traction"]["exponent"], traction_decades=fits["traction"]["decades"],
    )
    t = time.perf_counter()
    ref = tangent_timings(models[-1].newton)
    out["tangent_reference"] = ref
    out["reference_s"] = time.perf_counter() - t  # not part of a user's command: left out of command_s
    out["per_iteration_ratio"] = out["newton_s_per_iteration"] / (ref["assembly_s"] + ref["umfpack_factor_s"])
    return out


def run_case(name: str) -> dict:
    res = measure("bench_fold", name)
    if "error" in res or name != "fold_default":
        return res
    # the command as a user runs it: the process without the reference timing of the tangent after the run
    res["command_s"] = res["process_wall_s"] - res["reference_s"]
    res.update(target_s=TARGET_S, target_decades=4.0, target_met=bool(res["command_s"] < TARGET_S))
    # fails only when the crease is wrong or far slower than before (the previous bound, 120 s)
    res["passed"] = bool(res["cusp_decades"] >= 4.0 and res["wall_s"] < 120.0)
    return res


def run(names=None) -> dict:
    out = {name: run_case(name) for name in (names or CASES)}
    rows = [out.get(n) for n in CASES]
    if all(r is not None and "error" not in r for r in rows):
        dofs = [r["dofs"] for r in rows]
        out["dof_scaling"] = {"wall_s": power_law(dofs, [r["wall_s"] for r in rows]),
                              "newton_s_per_iteration": power_law(dofs, [r["newton_s_per_iteration"] for r in rows]),
                              "run_peak_rss_mb": power_law(dofs, [r["run_peak_rss_mb"] for r in rows])}
    return out


if __name__ == "__main__":
    if "--child" in sys.argv:
        child_main(child)
    else:
        import json

        print(json.dumps(run(sys.argv[1:] or None), indent=2))
