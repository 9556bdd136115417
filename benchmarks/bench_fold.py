"""Benchmark: the default ``crease fold`` run (target: 4 decades of the cusp in < 2 min on 2 cores).

``run()`` times ``crease.crease_block.run_fold`` with the default configuration. While the fold solve
does not converge (docs/crease.md, "What is left") it returns ``passed: False`` with the error, the
wall time to the failure and the DOFs, so that the benchmark table shows the state honestly.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path


def run() -> dict:
    from crease.crease_block import CreaseConfig, run_fold
    from crease.errors import ConvergenceError

    cfg = CreaseConfig()
    t0 = time.perf_counter()
    out: dict = {"name": "fold_default", "target_s": 120.0, "target_decades": 4.0}
    with tempfile.TemporaryDirectory(prefix="crease-bench-fold-") as tmp:
        try:
            summary = run_fold(cfg, Path(tmp) / "run")
            out.update(wall_s=time.perf_counter() - t0, dofs=summary["mesh"]["dofs"],
                       cusp_decades=summary.get("fits", {}).get("cusp", {}).get("decades", 0.0))
            out["passed"] = bool(out["wall_s"] < 120.0 and out["cusp_decades"] >= 4.0)
        except ConvergenceError as exc:
            out.update(wall_s=time.perf_counter() - t0, dofs=None, cusp_decades=0.0, passed=False, error=str(exc))
    return out


if __name__ == "__main__":  # pragma: no cover
    import json

    print(json.dumps(run(), indent=2))
