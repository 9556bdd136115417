"""A tip-controlled furrow that stalls where its control turns beyond the creasing threshold: the tip
creases, not a solver failure; a stall at a tip that cannot crease goes on under volume control.

The bordered Jacobian [[K, b], [c, 0]] of tip control is singular where the control's rate c . dx/dV
vanishes, so Newton stalls there at any step (crease.scenarios.furrow.branch.TIP_TURN_FRACTION). The
rates come from the linearised response of the equilibrium to the volume (``Newton.response``), checked
here against converged states; the turn itself is made by a control whose rate is zero by construction.
"""

from dataclasses import replace

import numpy as np
import pytest

from crease.errors import ConvergenceError
from crease.geometry.inclusion import inclusion_mesh
from crease.scenarios.block.config import VANISHING_STRETCH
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
    """What ``stalled`` makes of a Newton failure at ``prev``; the branch is put back as it was."""
    m = branch.model
    state, v_target = m.state.vec.FV().NumPy().copy(), m.v_target.Get()
    mode, size, turns, load = branch.mode, branch.steps.size, list(branch.control_turns), branch._prev_load
    try:
        return branch.stalled(prev.step, prev, ConvergenceError("stalled"), branch.steps)
    finally:
        m.state.vec.FV().NumPy()[:] = state
        m.v_target.Set(v_target)
        branch.mode, branch.steps.size, branch.control_turns, branch._prev_load = mode, size, turns, load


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


def test_on_a_regular_branch_the_control_tracks_the_tip_and_a_stall_goes_on_in_the_volume(tip_branch):
    branch, prev = tip_branch
    state = branch.model.state.vec.FV().NumPy().copy()
    dx = branch.solver.response(branch.border.load_gradient)
    branch.model.state.vec.FV().NumPy()[:] = state
    per_d = float(branch.border.constraint @ dx) / float(branch._tip_row @ dx)
    # the compression next to the tip grows with d at about the rate of the tip stretch's fall: twice
    # the threshold of a turn at least
    assert 0.5 * branch._slope0 < per_d < 2.0 * branch._slope0
    assert per_d > 2 * TIP_TURN_FRACTION * branch._slope0
    # V still falls and has passed no minimum: the volume takes over the control, no run ends
    m = branch.model
    state = m.state.vec.FV().NumPy().copy()
    try:
        assert branch.stalled(prev.step, prev, ConvergenceError("stalled"), branch.steps) is None
        assert branch.mode == "volume" and branch.control_turns[-1]["cause"] == "tip_control_stalls"
    finally:
        m.state.vec.FV().NumPy()[:] = state
        branch.mode = "tip"
        branch.control_turns.clear()


def test_a_stall_where_the_tip_control_turns_is_the_tip_folding(tip_branch):
    branch, prev = tip_branch
    border = branch.border
    c = border.constraint
    state = branch.model.state.vec.FV().NumPy().copy()
    dx = branch.solver.response(border.load_gradient)
    branch.model.state.vec.FV().NumPy()[:] = state
    # a control at its turn: the stretch next to the tip less the part that moves with d
    border.constraint = c - float(c @ dx) / float(branch._tip_row @ dx) * branch._tip_row
    # the same state with its tip compressed beyond the flat surface's creasing threshold, or not
    creased = replace(prev, tip_stretch=VANISHING_STRETCH - 0.05)
    assert prev.tip_stretch > VANISHING_STRETCH
    try:
        stop = _stall(branch, creased)
        assert _stall(branch, prev) is None  # a tip that cannot crease: the volume takes over
    finally:
        border.constraint = c
    assert stop.reason == "surface_folding"
    assert stop.where[0] == 0.0 and stop.details["d_over_ell"] == prev.d
    assert abs(stop.details["dcontrol_dd"]) < 1e-6 * branch._slope0
    assert stop.details["dd_dvolume"] < 0  # d still grows as V falls
    # the cycle ends its stable furrow there when the tip is beyond the creasing threshold
    assert tip_creased(stop.where[0], 0.60) and not tip_creased(stop.where[0], 0.70)
