"""A tip-controlled furrow that stalls where its control turns: the tip folds, not a solver failure.

The bordered Jacobian [[K, b], [c, 0]] of tip control is singular where the control's rate c . dx/dV
vanishes, so Newton stalls there at any step (crease.scenarios.furrow.branch.TIP_TURN_FRACTION). The
rates come from the linearised response of the equilibrium to the volume (``Newton.response``), checked
here against converged states; the turn itself is made by a control whose rate is zero by construction.
"""

import numpy as np
import pytest

from crease.errors import ConvergenceError
from crease.geometry.inclusion import inclusion_mesh
from crease.scenarios.cycle.config import CycleConfig, tip_creased
from crease.scenarios.furrow.branch import TIP_TURN_FRACTION, FurrowBranch
from crease.scenarios.furrow.model import InclusionModel


@pytest.fixture(scope="module")
def tip_branch():
    """The cycle's furrow on a coarse mesh, a few steps into tip control (a regular, stable branch)."""
    cfg = CycleConfig.with_overrides(tip_size=0.01, surface_size=0.05)
    mesh = inclusion_mesh(cfg.domain, tip_size=cfg.tip_size, surface_size=cfg.surface_size,
                          refine_width=cfg.refine_width, order=2)
    model = InclusionModel(mesh=mesh, domain=cfg.domain, geometry="plane", wall_tension=cfg.wall_tension_nd,
                           material=cfg.gel)
    branch = FurrowBranch(model, final_volume=0.1, max_curvature=1e4, initial_step=0.02, max_step=0.04,
                          min_step=1e-6, max_steps=4, control="tip", stop_at_volume_minimum=True)
    records = [branch.observe(0, 1.0, 0)]
    stop = branch.run(prev=records[0], on_step=records.append)
    assert stop.reason == "max_steps" and branch.mode == "tip"
    return branch, records[-1]


def _stall(branch, prev):
    state = branch.model.state.vec.FV().NumPy().copy()
    try:
        return branch.stalled(prev.step, prev, ConvergenceError("stalled"), branch.steps)
    finally:
        branch.model.state.vec.FV().NumPy()[:] = state


def test_the_response_to_the_volume_is_that_of_the_converged_states(tip_branch):
    branch, _ = tip_branch
    m, newton = branch.model, branch.solver
    x0, v0 = m.state.vec.FV().NumPy().copy(), m.v_target.Get()
    dx = newton.response(branch.border.load_gradient)
    h = 1e-4 * v0
    ends = []
    for sign in (1, -1):
        m.v_target.Set(v0 + sign * h)
        newton.solve()
        ends.append(m.state.vec.FV().NumPy().copy())
        m.state.vec.FV().NumPy()[:] = x0
    m.v_target.Set(v0)
    fd = (ends[0] - ends[1]) / (2 * h)
    # central differences: second order in h, against a response of order one
    assert np.abs(fd - dx).max() < 1e-4 * np.abs(dx).max()
    assert np.all(dx[~newton.free] == 0.0)


def test_on_a_regular_branch_the_control_tracks_the_tip_and_a_stall_is_a_failure(tip_branch):
    branch, prev = tip_branch
    state = branch.model.state.vec.FV().NumPy().copy()
    dx = branch.solver.response(branch.border.load_gradient)
    branch.model.state.vec.FV().NumPy()[:] = state
    per_d = float(branch.border.constraint @ dx) / float(branch._tip_row @ dx)
    # the compression next to the tip grows with d at about the rate of the tip stretch's fall: twice
    # the threshold of a turn at least
    assert 0.5 * branch._slope0 < per_d < 2.0 * branch._slope0
    assert per_d > 2 * TIP_TURN_FRACTION * branch._slope0
    assert _stall(branch, prev).reason == "solver_failure"


def test_a_stall_where_the_tip_control_turns_is_the_tip_folding(tip_branch):
    branch, prev = tip_branch
    border = branch.border
    c = border.constraint
    state = branch.model.state.vec.FV().NumPy().copy()
    dx = branch.solver.response(border.load_gradient)
    branch.model.state.vec.FV().NumPy()[:] = state
    # a control at its turn: the stretch next to the tip less the part that moves with d
    border.constraint = c - float(c @ dx) / float(branch._tip_row @ dx) * branch._tip_row
    try:
        stop = _stall(branch, prev)
    finally:
        border.constraint = c
    assert stop.reason == "surface_folding"
    assert stop.where[0] == 0.0 and stop.details["d_over_ell"] == prev.d
    assert abs(stop.details["dcontrol_dd"]) < 1e-6 * branch._slope0
    assert stop.details["dd_dvolume"] < 0  # d still grows as V falls
    # the cycle ends its stable furrow there when the tip is beyond the creasing threshold
    assert tip_creased(stop.where[0], 0.60) and not tip_creased(stop.where[0], 0.70)
