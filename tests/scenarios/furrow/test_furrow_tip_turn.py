"""The furrow under tip control that stalls before any minimum of V goes on under volume control: at a
minimum of the tip stretch (R/ell = 0.4, below) and where a wall element collapses (R/ell = 1, last test).

Over a small inclusion (R/ell = 0.4, the whole disc of ``examples/parameter_map.toml``, wall tension
0.2 N/m) the furrow stays a broad dimple, and its tip stretch has a minimum while V still falls: the
inclusion wall, in hoop compression far beyond its creasing stretch, takes up the deflation and the
surface stops being pulled in. No tip stretch below that minimum can be prescribed, so under tip control
Newton fails there at every step size; the branch goes on under volume control (``control_turns``) and
ends by a monitor, not by ``solver_failure``. On a coarse mesh (tip 1e-3 ell)."""

import numpy as np
import pytest

from crease.geometry.inclusion import inclusion_mesh
from crease.scenarios.cycle.config import CycleConfig
from crease.scenarios.furrow.branch import FurrowBranch
from crease.scenarios.furrow.model import InclusionModel


def _tip_controlled_furrow(cfg: CycleConfig):
    """The map point ``cfg``'s furrow under tip control, deflated towards V/V0 = 0.1: (branch, records, stop)."""
    dom = cfg.domain
    mesh = inclusion_mesh(dom, tip_size=cfg.tip_size, surface_size=cfg.surface_size, refine_width=cfg.refine_width)
    model = InclusionModel(mesh=mesh, domain=dom, geometry="plane", wall_tension=cfg.wall_tension_nd)
    branch = FurrowBranch(model, final_volume=0.1, max_curvature=1e4, initial_step=0.02, max_step=cfg.max_step,
                          min_step=1e-6, max_steps=200, control="tip", stop_at_volume_minimum=True)
    recs = [branch.observe(0, 1.0, 0)]
    return branch, recs, branch.run(prev=recs[0], on_step=recs.append)


@pytest.mark.slow
def test_a_minimum_of_the_tip_stretch_is_passed_in_the_volume():
    branch, recs, end = _tip_controlled_furrow(
        CycleConfig(radius=0.96, center_height=1.44, half_width=15, tip_size=1e-3, surface_size=0.01))
    # the run ends where the wall collapses (an element at the wall nearly inverted), not in the solver
    assert end.reason == "wall_instability", end.message
    assert len(branch.control_turns) == 1
    turn = branch.control_turns[0]
    assert (turn["from"], turn["to"], turn["cause"]) == ("tip", "volume", "tip_stretch_minimum")
    assert branch.mode == "volume"
    v = np.array([r.volume_fraction for r in recs])
    lam = np.array([r.tip_stretch for r in recs])
    k = next(i for i, r in enumerate(recs) if r.step == turn["step"])
    # V falls monotonically through the turn and well beyond it; no minimum of V
    assert np.all(np.diff(v) < 0)
    assert v[-1] < turn["volume_fraction"] - 0.01
    # the turn is the minimum of the tip stretch: it fell to it and rises past it, far from creasing
    assert np.all(np.diff(lam[:k + 1]) < 0)
    assert lam.min() == pytest.approx(lam[k], abs=1e-4)
    assert lam[-1] > lam[k] and lam[k] > 0.9
    # the wall is what collapses: its hoop stretch keeps falling, far below its creasing stretch (0.65)
    wall = np.array([r.wall_min_stretch for r in recs])
    assert wall[k] < 0.55 and np.all(np.diff(wall[k:]) < 0)


@pytest.mark.slow
def test_a_stall_of_tip_control_where_the_wall_collapses_is_passed_in_the_volume():
    """R/ell = 1 of the map on the cycle's own furrow mesh (tip 1e-4 ell, surface 0.004 ell): an element of
    the inclusion wall collapses while the tip hardly moves, and tip control stalls with V still falling
    and the tip stretch still falling (no minimum of it). Under volume control the wall element reaches
    the det F monitor: the run ends by ``wall_instability`` at the wall, not by ``solver_failure``."""
    from crease.scenarios.block.config import VANISHING_STRETCH
    from crease.scenarios.furrow.branch import MIN_DET_F, WALL_CREASE_STRETCH

    branch, recs, end = _tip_controlled_furrow(CycleConfig(radius=2.4, center_height=3.6, half_width=15))
    assert end.reason == "wall_instability", end.message
    assert [t["cause"] for t in branch.control_turns] == ["tip_control_stalls"]
    turn = branch.control_turns[0]
    v = np.array([r.volume_fraction for r in recs])
    lam = np.array([r.tip_stretch for r in recs])
    k = next(i for i, r in enumerate(recs) if r.step == turn["step"])
    # V and the tip stretch fall monotonically to the turn and beyond: no limit point of either
    assert np.all(np.diff(v) < 0) and np.all(np.diff(lam) < 0) and len(recs) > k + 1
    # the tip is not creasing (above the flat surface's creasing stretch); the wall is far below its own
    assert lam[-1] > VANISHING_STRETCH
    assert recs[-1].wall_min_stretch < 0.5 * WALL_CREASE_STRETCH["plane"]
    assert recs[-1].min_det_F < MIN_DET_F <= recs[k].min_det_F
    assert branch._distance_to_wall(end.where) < branch._distance_to_top(end.where)
