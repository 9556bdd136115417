"""The crease branch of the compressed block (paper Fig. 4 and Eq. 2): a sweep in the compression.

Follows the equilibrium crease over ``lambda = 0.635 ... 0.646`` (the crease vanishes at 0.6474), and
prints, from the saved run directory, the fold length law ``L = c sqrt(H (lambda_0 - lambda))``, the
energy of each crease and the cusp exponent of the last one. Set CREASE_EXAMPLE_COARSE=1 for a quick
run (C and T left at the coarse grading, so the cusp is resolved over about two decades only).
"""

import os
import sys

from crease.scenarios.block.config import CreaseConfig
from crease.scenarios.block.job import run_fold
from crease.io import read_run

coarse = os.environ.get("CREASE_EXAMPLE_COARSE") == "1"
out = sys.argv[1] if len(sys.argv) > 1 else "runs/example-crease-branch"
cfg = CreaseConfig(stretch_range=(0.635, 0.646, 4), **(dict(cusp_size=1e-2, tip_size=1e-3) if coarse else {}))
run_fold(cfg, out)
_, branch, summary = read_run(out)  # fits read saved results only
for lam, L, dE in zip(branch.stretch.values, branch.fold_length.values, branch.energy_difference.values):
    print(f"lambda = {lam:.5f}: L = {L:.5f} H, Delta E = {dE:.3e} mu H^2")
fl = summary["fits"]["fold_length"]
print(f"fold length law: c = {fl['c']:.4f} +- {fl['c_err']:.4f}, lambda_0 = {fl['stretch_0']:.5f}")
cusp = summary["fits"]["cusp"]
print(f"cusp of the last crease: y ~ x^{cusp['exponent']:.4f} over {cusp['decades']:.1f} decades")
print(f"figures in {out}/figures")
