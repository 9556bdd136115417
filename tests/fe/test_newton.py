"""The shared Newton (crease.fe.newton): termination at round-off, bordered solves against exact solutions.

The compressed block without a crease has the exact homogeneous solution x = lambda X, y = -D + (Y + D)/lambda,
p = mu/lambda^2 (zero top traction), which the P2/P1 discretisation reproduces to round-off: any
equilibrium that Newton reports must be it.
"""

import numpy as np
import pytest

from crease.scenarios.block.model import BlockDomain, CreaseModel, FoldGrading, _Stretch
from crease.errors import ConvergenceError
from crease.fe.newton import Border, Newton, NewtonOptions


@pytest.fixture(scope="module")
def block():
    return CreaseModel(BlockDomain(fold_reference_length=0.05),
                       FoldGrading(tip_size=1e-2, cusp_size=1e-2, layer_width=4.0, max_size=0.2))


def _exact_error(model, stretch):
    """Largest nodal deviation from the homogeneous solution at ``stretch`` (vertices, u and p)."""
    vec = model.vec.copy()
    model.set_homogeneous(stretch)
    exact = model.vec.copy()
    model.vec[:] = vec
    return float(np.abs(vec - exact).max())


def test_a_converged_state_returns_at_once(block):
    block.set_homogeneous(0.7)
    block.newton.set_fixed([])
    rep = block.newton.solve()
    assert rep.iterations == 0
    assert rep.residual < block.options.atol


def test_below_the_round_off_floor_newton_stops_converged_not_failed(block):
    """With atol = rtol = 0 no merit is small enough; Newton must stop at the round-off floor."""
    block.set_homogeneous(0.7)
    block.vec[block.newton.free] += 1e-4 * np.sin(np.arange(block.ndof))[block.newton.free]
    newton = Newton(block.lagrangian, block.state, NewtonOptions(atol=0.0, rtol=0.0, max_iterations=30))
    rep = newton.solve()
    assert rep.converged_by == "round-off floor"
    assert rep.residual <= newton.options.floor_factor * rep.floor
    # the floor is eps-sized relative to the forces: the state is the exact one to round-off
    assert rep.floor < 1e-11
    assert _exact_error(block, 0.7) < 1e-11
    # it stops as soon as it gets there: full Newton steps, no iterations spent on round-off
    assert rep.iterations <= 6
    assert all(h["damping"] == 1.0 for h in rep.history[1:])


def test_bordered_solve_with_a_moving_wall_finds_the_exact_stretch(block):
    """Border: the stretch lambda is the unknown (it moves the wall DOFs), the surface height on the axis
    prescribed, u_y(T) = t: exact lambda = D / (D + t)."""
    block.set_homogeneous(0.9)
    block.newton.set_fixed([])
    cy = block.contact_y
    tip = int(np.argmin(np.hypot(cy.vertex_X, cy.vertex_Y)))
    c = np.zeros(block.ndof)
    c[cy.vertex_dofs[tip] + cy.offset] = 1.0
    t = 0.25
    ew = np.zeros(block.ndof)
    ew[block.wall_dofs] = block.domain.half_width
    border = Border(parameter=_Stretch(block), constraint=c, target=t, fixed_direction=ew)
    rep = block.newton.solve(border=border)
    exact = block.domain.depth / (block.domain.depth + t)
    assert block.stretch == pytest.approx(exact, abs=1e-12)
    assert _exact_error(block, exact) < 1e-11
    assert rep.iterations <= 8


def test_bordered_solve_on_a_reaction_force_finds_the_exact_stretch(block):
    """Border on a functional of the residual: the total wall reaction a . R (a = 1 on the wall's vertex
    DOFs) prescribed. Homogeneous state: P_xx = mu (lambda - lambda^-3), whole-body force on the wall
    2 D P_xx (both halves)."""
    block.set_homogeneous(0.9)
    block.newton.set_fixed([])
    a = np.zeros(block.ndof)
    a[block.wall_dofs] = 1.0
    ew = np.zeros(block.ndof)
    ew[block.wall_dofs] = block.domain.half_width
    lam = 0.75
    force = 2 * block.domain.depth * (lam - lam**-3)
    border = Border(parameter=_Stretch(block), residual_functional=a, target=force, fixed_direction=ew)
    block.newton.solve(border=border)
    assert block.stretch == pytest.approx(lam, abs=1e-11)
    assert _exact_error(block, lam) < 1e-11


def test_the_other_direct_solver_takes_over(block):
    """Starting with sparsecholesky (LDL^T without pivoting) on the saddle-point system: the solve
    converges to the exact state whichever solver ends up used."""
    block.set_homogeneous(0.8)
    block.vec[block.newton.free] += 1e-5
    newton = Newton(block.lagrangian, block.state, NewtonOptions(atol=0.0, rtol=0.0, inverse="sparsecholesky"))
    rep = newton.solve()
    assert rep.converged_by == "round-off floor"
    assert _exact_error(block, 0.8) < 1e-11
    assert {h["solver"] for h in rep.history[1:]} <= {"umfpack", "sparsecholesky"}


def test_a_failing_solve_names_its_merit_history(block):
    block.set_homogeneous(0.8)
    block.vec[block.newton.free] += 0.5 * np.cos(np.arange(block.ndof))[block.newton.free]
    newton = Newton(block.lagrangian, block.state, NewtonOptions(max_iterations=2))
    with pytest.raises(ConvergenceError, match="merits"):
        newton.solve()
