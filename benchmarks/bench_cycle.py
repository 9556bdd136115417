"""Benchmark: ``crease cycle`` on its default, in its own process, and where its time goes.

The default loop (R/ell = 2, plane strain): the furrow to d_b, the seeded crease, the jump, the crease
branch down and up, the refined crease at d_b and the return to the furrow, each phase timed by the run
itself (``summary.json``'s ``timing``). Target (issue 18): the whole loop in under 3 minutes on 2 cores. The
physics: d_b, d0, the fold length at d_b, the cusp exponent of the refined crease.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _child import child_main, measure  # noqa: E402

TARGET_S = 180.0


def child(name: str, args: list[str]) -> dict:
    t0 = time.perf_counter()
    from crease.scenarios.cycle.config import CycleConfig
    from crease.scenarios.cycle.job import run_cycle

    out: dict = {"name": name, "imports_s": time.perf_counter() - t0}
    t = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="crease-bench-cycle-") as tmp:
        summary = run_cycle(CycleConfig(), Path(tmp) / "run")
    tr = summary["transition"]
    cusp = (tr.get("crease_at_db") or {}).get("cusp") or {}
    out.update(wall_s=time.perf_counter() - t, stop_reason=summary["stop_reason"], steps=summary["steps"],
               phases_s={k: v for k, v in summary["timing"].items() if k.endswith("_s") and k != "wall_s"},
               d_b=tr.get("d_b"), d0=tr.get("d0"), fold_length_at_db=tr.get("fold_length_at_db"),
               cusp_exponent=cusp.get("exponent"), cusp_decades=cusp.get("decades"))
    return out


def run(names=None) -> dict:
    res = measure("bench_cycle", "cycle_default")
    if "error" not in res:
        res.update(target_s=TARGET_S, target_met=bool(res["process_wall_s"] < TARGET_S),
                   passed=bool(res["stop_reason"] == "complete"))
    return {"cycle_default": res}


if __name__ == "__main__":
    if "--child" in sys.argv:
        child_main(child)
    else:
        import json

        print(json.dumps(run(), indent=2))
