"""Why the furrow stops sharpening: its tip curvature against the stretch of the surface at the tip.

A wide plane-strain inclusion (R/ell = 2, gamma/(mu ell) = 0.002, wall tension 0.2 N/m, the sharpening
preset's mesh) is deflated until the furrow ends. The tip curvature follows

    (kappa ell)^(-1/2) = c (lambda_tip - lambda_*),   c ~ 3.4, lambda_* ~ 0.45

(docs/furrow.md), so a cusp would need the tip compressed far below the Biot stretch 0.5437, where the
compressed surface goes unstable. Prints the fitted law and what it gives at the Biot stretch, from the
saved run directory. Set CREASE_EXAMPLE_COARSE=1 for a quick run (a coarse mesh, stopped at kappa ell = 10).
"""

import os
import sys

from crease import run_furrow
from crease.scenarios.furrow.config import FurrowConfig
from crease.io import read_run

coarse = os.environ.get("CREASE_EXAMPLE_COARSE") == "1"
out = sys.argv[1] if len(sys.argv) > 1 else "runs/example-tip-stretch"
mesh = dict(tip_size=1e-3, surface_size=0.01, max_curvature=10.0) if coarse else {}
cfg = FurrowConfig.from_preset("sharpening", radius=4.8, wall_tension=0.2, **mesh)
result = run_furrow(cfg, out, progress=not coarse)
_, branch, summary = read_run(result.path)  # fits and figures read saved results only
law = summary["fits"].get("tip_stretch")
print(f"stop: {summary['stop_reason']} at kappa*ell = {summary['final']['kappa_ell']:.3g} "
      f"({summary['mesh']['dofs']} DOFs)")
if law is None:
    print("tip-stretch law: too few steps with kappa*ell >= 1 to fit")
else:
    print(f"tip-stretch law: (kappa ell)^-1/2 = {law['c']:.3f} (lambda_tip - {law['lambda_star']:.4f}), "
          f"rms {law['residual']:.2g} over {law['n_points']} steps")
    print(f"at the Biot stretch {law['biot_stretch']:.4f}: kappa*ell = {law['kappa_ell_at_biot']:.3g}; "
          f"kappa*ell = 100 would need lambda_tip = {law['tip_stretch_at_100']:.3f}; "
          f"the sharpest step has lambda_tip = {law['final_tip_stretch']:.3f}")
print(f"figures in {result.path / 'figures'} (tip_stretch.png)")
