"""Deflate a small, deep cavity and compare its pressure with the exact infinite-medium law.

Plane strain:  P/mu = ln(a/A) + (1 - (A/a)^2)/2,   spherical:  P/mu = 5/2 - 2 A/a - (A/a)^4/2,
with a/A = (V/V0)^(1/2) or (V/V0)^(1/3) (crease.scenarios.furrow.exact.cavity_pressure).
Set CREASE_EXAMPLE_COARSE=1 for a quick run.
"""

import os

import numpy as np

from crease.scenarios.furrow.branch import FurrowBranch
from crease.scenarios.furrow.exact import cavity_pressure
from crease.geometry.inclusion import InclusionDomain, inclusion_mesh
from crease.scenarios.furrow.model import InclusionModel

coarse = os.environ.get("CREASE_EXAMPLE_COARSE") == "1"
# R = ell/20, one ell above the bottom: the walls are 20 radii away
domain = InclusionDomain(radius=0.05, center_height=1.0, half_width=2.0)
for geometry in ("plane", "axisym"):
    mesh = inclusion_mesh(domain, tip_size=0.05, surface_size=0.1, inclusion_size=0.004 if coarse else 0.001)
    model = InclusionModel(mesh=mesh, domain=domain, geometry=geometry)
    run = FurrowBranch(model, final_volume=0.5, max_curvature=1e9, initial_step=0.1, max_step=0.1,
                    min_step=1e-4, max_steps=50)
    steps = []
    run.run(1.0, 0, prev=run.observe(0, 1.0, 0), on_step=steps.append)
    v = np.array([s.volume_fraction for s in steps])
    p = np.array([s.pressure for s in steps])
    exact = cavity_pressure(v, geometry)
    print(f"{geometry}: {model.space.ndof} DOFs")
    for vi, pi, ei in zip(v, p, exact):
        print(f"  V/V0 = {vi:.2f}   P/mu = {pi:+.5f}   exact {ei:+.5f}   rel. error {abs(pi / ei - 1):.1e}")
