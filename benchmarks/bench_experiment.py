"""Benchmark: analysis of a 200-frame 1024x1024 synthetic shadowgraph sequence (target: < 60 s, 2 cores).

``run()`` renders the sequence (16-bit TIFF stack in a temporary folder; not timed), then times
``crease.experiment.sequence.analyse_shadowgraph`` on it: reading, edge, tip fit, d and kappa of every
frame, ``branch.nc``, the fits of ``crease.analysis.furrow`` and ``summary.json`` (figures off). Also returns
the worst kappa error against the ground truth, so that a fast but wrong analysis does not pass.
Run directly: ``python benchmarks/bench_experiment.py [frames] [size] [workers]``.
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def run(n_frames: int = 200, size: int = 1024, workers: int = 1) -> dict:
    from crease.experiment.sequence import analyse_shadowgraph
    from crease.experiment.synthetic import cusp_law_shapes, write_shadowgraph_sequence

    ell = 2.4e-3
    scale = 5e-6 * 1024 / size  # ell = 480 px at 1024 px
    d = np.linspace(0.45, 0.554, n_frames - 1) * ell
    shapes = [None] + cusp_law_shapes(d, k=0.05, d_c=0.6 * ell, a=1.2, ell=ell)
    workers = max(1, min(int(workers), os.cpu_count() or 1))
    with tempfile.TemporaryDirectory(prefix="crease-bench-") as tmp:
        t0 = time.perf_counter()
        target = write_shadowgraph_sequence(Path(tmp) / "syn", shapes, shape=(size, size), scale=scale,
                                            seed=1)
        t_render = time.perf_counter() - t0
        truth = json.loads((Path(tmp) / "syn" / "truth.json").read_text())
        t0 = time.perf_counter()
        res = analyse_shadowgraph(target, scale_um=scale * 1e6, out=Path(tmp) / "run", ell_mm=ell * 1e3,
                                  workers=workers, figures=False)
        wall = time.perf_counter() - t0
    kappa = res.branch["kappa"].values[1:]
    k_true = np.array([f["kappa"] for f in truth["frames"][1:]])
    fits = res.summary["fits"]["curvature"]
    return {
        "name": "experiment_shadowgraph",
        "frames": int(n_frames),
        "shape": [size, size],
        "workers": workers,
        "wall_s": wall,
        "frames_per_s": n_frames / wall,
        "target_s": 60.0,
        "passed": bool(wall < 60.0),
        "render_s": t_render,
        "rejected": len(res.rejected),
        "kappa_max_rel_error": float(np.nanmax(np.abs(kappa / k_true - 1))),
        "k_fixed_exponent": fits.get("k_fixed_exponent"),
        "d_c_fixed_exponent": fits.get("d_c_fixed_exponent"),
    }


if __name__ == "__main__":  # pragma: no cover
    args = [int(a) for a in sys.argv[1:4]]
    print(json.dumps(run(*args), indent=2))
