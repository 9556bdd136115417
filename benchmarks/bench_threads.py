"""Benchmark: the NGSolve thread count of a furrow run, on the machine as it is and beside one busy
process (issue 18: a workstation or a study's worker is usually shared).

``bench_furrow``'s size M (``fig2-plane --final-volume 0.8``, 20k DOFs) with 1 and 2 threads (the BLAS
under the direct solver always on one), each in a fresh process, interleaved, ``CREASE_THREADS_REPEATS``
times (default 2); then once each with one other busy process on the machine (``yes > /dev/null``).
Reported per case: the medians of the process wall, the run's wall and its Newton part (assembly,
factorisation, solves, residuals), and the final d/ell (the same for every thread count: the results
do not depend on it).
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _child import measure, median, one_busy_process  # noqa: E402

THREADS = (1, 2)
SIZE = "furrow_M"


def _run(threads: int) -> dict:
    return measure("bench_furrow", SIZE, ["--no-reference", "--threads", str(threads)])


def _summary(rows: list[dict]) -> dict:
    ok = [r for r in rows if "error" not in r]
    if not ok:
        return {"error": "every run failed", "runs": rows}

    def med(key):
        return median([r[key] for r in ok])

    newton = median([r["assembly_s"] + r["factorisation_s"] + (r["solve_s"] or 0.0) + r["residual_s"] for r in ok])
    return {"runs": len(ok), "process_wall_s": med("process_wall_s"), "wall_s": med("wall_s"), "newton_s": newton,
            "dofs": ok[-1]["dofs"], "final_d_over_ell": ok[-1]["final_d_over_ell"],
            "load_1min": [r["load_1min"] for r in ok]}


def _compare(repeats: int) -> dict:
    rows: dict[int, list[dict]] = {n: [] for n in THREADS}
    for _ in range(repeats):
        for n in THREADS:
            rows[n].append(_run(n))
    out = {f"threads_{n}": _summary(r) for n, r in rows.items()}
    a, b = out["threads_1"], out["threads_2"]
    if "error" not in a and "error" not in b:
        out["speedup_2_over_1"] = a["process_wall_s"] / b["process_wall_s"]
        out["same_result"] = abs(a["final_d_over_ell"] - b["final_d_over_ell"]) <= 1e-9 * abs(a["final_d_over_ell"])
    return out


def run() -> dict:
    repeats = int(os.environ.get("CREASE_THREADS_REPEATS", "2"))
    out = {"quiet": _compare(repeats)}
    with one_busy_process():
        out["busy"] = _compare(1)
    return out


if __name__ == "__main__":
    print(json.dumps(run(), indent=2))
