"""Benchmark: the default ``crease fold`` run (target: 4 decades of the cusp in < 2 min on 2 cores).

``run()`` times ``crease.scenarios.block.job.run_fold`` with the default configuration (L = H/320, the
paper's Fig. 4) and reports the DOFs, the decades over which the cusp and the traction power laws hold,
and their exponents. A failed solve is reported as ``passed: False`` with the error.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path


def run() -> dict:
    from crease.scenarios.block.config import CreaseConfig
    from crease.scenarios.block.job import run_fold
    from crease.errors import ConvergenceError

    cfg = CreaseConfig()
    t0 = time.perf_counter()
    out: dict = {"name": "fold_default", "target_s": 120.0, "target_decades": 4.0}
    with tempfile.TemporaryDirectory(prefix="crease-bench-fold-") as tmp:
        try:
            summary = run_fold(cfg, Path(tmp) / "run")
            fits = summary["fits"]
            out.update(wall_s=time.perf_counter() - t0, dofs=summary["mesh"]["dofs"],
                       cusp_decades=fits["cusp"]["decades"], cusp_exponent=fits["cusp"]["exponent"],
                       traction_decades=fits["traction"]["decades"],
                       traction_exponent=fits["traction"]["exponent"], stretch=summary["stretch"],
                       fold_length=summary["fold_length"])
            out["passed"] = bool(out["wall_s"] < 120.0 and out["cusp_decades"] >= 4.0)
        except ConvergenceError as exc:
            out.update(wall_s=time.perf_counter() - t0, dofs=None, cusp_decades=0.0, passed=False, error=str(exc))
    return out


if __name__ == "__main__":  # pragma: no cover
    import json

    print(json.dumps(run(), indent=2))
