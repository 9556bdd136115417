"""Benchmark: ``crease bend`` on its default (W = H/2, four creases of L = 0.012-0.005 H, the last refined
to 1e-4 X_C at C and T), in its own process. The physics: the crease strain, the two-mesh difference,
the cusp exponent and its decades.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _child import child_main, measure, run_in_temporary  # noqa: E402


def child(name: str, args: list[str]) -> dict:
    t0 = time.perf_counter()
    from crease.scenarios.bend.config import BendConfig
    from crease.scenarios.bend.job import run_bend

    imports = time.perf_counter() - t0
    summary, wall = run_in_temporary("crease-bench-bend-", lambda d: run_bend(BendConfig(), d))
    cusp = summary["fits"]["cusp"]
    return dict(name=name, imports_s=imports, wall_s=wall, crease_strain=summary["crease_strain"],
                mesh_difference=summary["mesh_convergence"]["difference"], cusp_exponent=cusp["exponent"],
                cusp_decades=cusp["decades"], dofs=summary["mesh"]["dofs"])


def run(names=None) -> dict:
    res = measure("bench_bend", "bend_default")
    if "error" not in res:
        # fails only if the crease is wrong: the 2/3 cusp within 1 %
        exponent = res["cusp_exponent"]
        res["passed"] = bool(exponent is not None and abs(exponent - 2.0 / 3.0) < 2.0 / 300.0)
    return {"bend_default": res}


if __name__ == "__main__":
    if "--child" in sys.argv:
        child_main(child)
    else:
        import json

        print(json.dumps(run(), indent=2))
