"""Mesh convergence of the furrow observables, and mesh independence of the stop point.

The default inclusion sits on the bonded bottom: the foot of its wall is a stress singularity that
limits the global convergence of a P2/P1 discretisation to about first order (measured on the
fig2-plane case at V/V0 = 0.8: d as h^0.9-1.0, kappa as h^1.2 then h^0.5, with relative changes of
2e-3 between the two finest meshes). The rate test therefore uses a floating inclusion, whose only
singular point (the free surface meeting the bonded side wall) is far from the tip.
"""

import math

import numpy as np
import pytest

from crease.scenarios.furrow.config import FurrowConfig
from crease.scenarios.furrow.branch import FurrowBranch
from crease.scenarios.furrow.job import run_furrow
from crease.geometry.inclusion import InclusionDomain, inclusion_mesh
from crease.scenarios.furrow.model import InclusionModel

R_OVER_ELL = 2.1 / 2.4  # the paper's Fig. 2 inclusion, here in plane strain


def _branch(scale: float, center_height: float):
    dom = InclusionDomain(radius=R_OVER_ELL, center_height=center_height, half_width=6.25)
    mesh = inclusion_mesh(dom, tip_size=0.004 * scale, surface_size=0.02 * scale,
                          inclusion_size=0.04 * scale, max_size=0.25 * scale, refine_width=0.5)
    model = InclusionModel(mesh=mesh, domain=dom, geometry="plane")
    run = FurrowBranch(model, final_volume=0.8, max_curvature=1e9, initial_step=0.05, max_step=0.05,
                    min_step=1e-3, max_steps=20, stability_every=0)
    recs = [run.observe(0, 1.0, 0)]
    stop = run.run(1.0, 0, prev=recs[0], on_step=recs.append)
    assert stop.reason == "target_reached"
    d = np.array([r.d for r in recs])
    kappa = np.array([r.kappa for r in recs])
    return d, kappa, model.space.ndof


def _at(d, values, d_star):
    """Quadratic interpolation through the three steps nearest to d_star."""
    i = np.argsort(np.abs(d - d_star))[:3]
    return np.polyval(np.polyfit(d[i], values[i], 2), d_star)


@pytest.mark.slow
def test_tip_curvature_converges_at_fixed_deflection():
    """A floating inclusion (no foot on the bottom): kappa at fixed d converges at second order."""
    d_star = 0.08  # d/ell, reached near V/V0 = 0.87 on every mesh
    scales = [2.0, 1.0, 0.5, 0.25]
    kappas = []
    for s in scales:
        d, kappa, _ = _branch(s, center_height=2.6 / 2.4)
        assert d[0] < d_star < d[-1]
        kappas.append(_at(d, kappa, d_star))
    k = np.array(kappas)
    diffs = np.abs(np.diff(k))
    orders = np.log2(diffs[:-1] / diffs[1:])
    # measured: kappa*ell = 0.066828 at d = 0.08 ell, orders 1.9 and 3.9 (P2 displacements: the
    # curvature, a second derivative, is expected at order >= 1; the local fit smooths it further)
    assert np.all(orders > 1.5), orders
    # error of the finest mesh, estimated from the last difference and the last order
    p = orders[-1]
    err = diffs[-1] / (2**p - 1)
    assert err / k[-1] < 1e-4, (k, orders)


def test_stop_point_and_critical_deflection_are_mesh_independent(tmp_path):
    """fig2-plane on two tip/surface meshes: same stop reason, V/V0 at the stop within 1 %.

    Measured on three meshes (tip 2e-3, 1e-3, 5e-4 ell): the wall fails at V/V0 = 0.732, 0.738, 0.726;
    the onset depends on the wall's local element size (the wall creases at the mesh scale), and the
    fixed-exponent fit of kappa gives d_c/ell = 0.209, 0.219, 0.228 (an extrapolation: the curvature
    has not started to diverge when the wall fails).
    """
    out = []
    for tip, surf in [(2e-3, 0.02), (1e-3, 0.01)]:
        cfg = FurrowConfig.from_preset("fig2-plane", tip_size=tip, surface_size=surf)
        out.append(run_furrow(cfg, tmp_path / f"t{tip}", progress=False).summary)
    assert out[0]["stop_reason"] == out[1]["stop_reason"] == "wall_instability"
    v = [s["final"]["volume_fraction"] for s in out]
    assert abs(v[0] - v[1]) < 0.01 * v[1]
    dc = [s["fits"]["curvature"]["d_c_fixed_exponent"] for s in out]
    assert all(math.isfinite(x) for x in dc)
    assert abs(dc[0] - dc[1]) < 0.1 * dc[1]
