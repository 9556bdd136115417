"""Benchmark: ``crease stability`` on its default (the thick layer, kH = 0.1-10, 32 elements), in its own
process. Target: under 10 s on one core. The physics: the critical stretch against the half-space value
and the largest difference from the exact determinant.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _child import child_main, measure, run_in_temporary  # noqa: E402

TARGET_S = 10.0


def child(name: str, args: list[str]) -> dict:
    t0 = time.perf_counter()
    from crease.scenarios.stability.config import StabilityConfig
    from crease.scenarios.stability.job import run_stability

    imports = time.perf_counter() - t0
    summary, wall = run_in_temporary("crease-bench-stability-", lambda d: run_stability(StabilityConfig(), d))
    out = dict(name=name, imports_s=imports, wall_s=wall, critical_stretch=summary["critical_stretch"],
               half_space_gap=summary["half_space"]["gap"], max_abs_error=summary["exact"]["max_abs_error"],
               dofs=summary["mesh"]["dofs"])
    return out


def run(names=None) -> dict:
    res = measure("bench_stability", "stability_default")
    if "error" not in res:
        # the default's FE error is 1.5e-7 (docs/stability.md); fails only if lambda_c is wrong
        res.update(target_s=TARGET_S, target_met=bool(res["process_wall_s"] < TARGET_S),
                   passed=bool(res["max_abs_error"] < 1e-6 and abs(res["half_space_gap"]) < 1e-6))
    return {"stability_default": res}


if __name__ == "__main__":
    if "--child" in sys.argv:
        child_main(child)
    else:
        import json

        print(json.dumps(run(), indent=2))
