"""``crease furrow`` on its default (the paper's Fig. 2 cavity, axisymmetric, R = 2.1 mm, ell = 2.4 mm), as a
user runs it from the command line.

In this geometry the liquid inclusion's own wall creases before the free surface sharpens: a spherical
wall in equibiaxial hoop compression creases at lambda = 2.4^(-1/3) = 0.747 (the lambda_3/lambda_1 = 2.4
criterion of Hong, Zhao & Suo 2009); the run must stop there with that reason, not fail.
"""

import json
import os
import subprocess
import sys


def test_default_furrow_stops_where_the_inclusion_wall_creases(tmp_path):
    out = tmp_path / "run"
    proc = subprocess.run([sys.executable, "-m", "crease", "furrow", "--no-progress", "--out", str(out)],
                          capture_output=True, text=True, env=dict(os.environ, MPLBACKEND="agg"), timeout=600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "stop: wall_instability" in proc.stdout
    s = json.loads((out / "summary.json").read_text())
    assert s["stop_reason"] == "wall_instability"
    threshold = 2.4 ** (-1.0 / 3.0)
    assert s["stop_details"]["wall_crease_threshold"] == threshold
    assert s["stop_details"]["wall_min_stretch"] < threshold
    assert 0.5 < s["final"]["volume_fraction"] < 0.9
    for name in ("config.toml", "branch.nc", "figures/curvature.png"):
        assert (out / name).exists()
