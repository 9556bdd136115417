"""The paper's Fig. 2 inclusion (R = 2.1 mm, ell = 2.4 mm, mu = 1 kPa) in plane strain.

Deflates the liquid inclusion, follows the furrow until a monitor stops the run, and prints the stop
reason and the fit of the curvature law kappa = k ell (d_c - d)^-2 from the saved run directory.
Set CREASE_EXAMPLE_COARSE=1 for a quick run.
"""

import os
import sys

from crease import run_furrow
from crease.scenarios.furrow.config import FurrowConfig
from crease.io import read_run

coarse = os.environ.get("CREASE_EXAMPLE_COARSE") == "1"
out = sys.argv[1] if len(sys.argv) > 1 else "runs/example-furrow-plane"
cfg = FurrowConfig.from_preset("fig2-plane", **(dict(tip_size=0.01, surface_size=0.05) if coarse else {}))
result = run_furrow(cfg, out, progress=not coarse)
_, branch, summary = read_run(result.path)  # plots and fits read saved results only
print(f"stop: {summary['stop_reason']}: {summary['stop_message']}")
print(f"reached V/V0 = {summary['final']['volume_fraction']:.3f}, d/ell = {summary['final']['d_over_ell']:.4f}, "
      f"kappa*ell = {summary['final']['kappa_ell']:.4f} in {len(branch.step) - 1} steps")
fit = summary["fits"]["curvature"]
if fit.get("k_fixed_exponent") is None:  # too few resolved steps for a fit (NaN is saved as null)
    print("kappa = k ell (d_c - d)^-2: not enough resolved steps to fit")
else:
    print(f"kappa = k ell (d_c - d)^-2: k = {fit['k_fixed_exponent']:.3g}, "
          f"d_c/ell = {fit['d_c_fixed_exponent']:.3f}")
print(f"figures in {result.path / 'figures'}")
