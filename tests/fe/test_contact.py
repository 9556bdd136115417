"""Unilateral contact with the symmetry line: exact cases, sign of the traction, round-off penetration."""

import netgen.occ as occ
import ngsolve as ngs
import numpy as np
import pytest

from crease.fe.contact import ActiveSetSolver, ContactSurface
from crease.fe.materials import NeoHookean
from crease.fe.energy import bulk_density
from crease.fe.newton import set_boundary_values


def _pressed_block(gap=0.1, length=1.0, height=0.5, maxh=0.1, order=2):
    """Block [gap, gap + length] x [0, height]: frictionless bottom (u_y = 0), right face displaced
    (u_x prescribed, u_y free), top free, left face in unilateral contact with x = 0."""
    wp = occ.WorkPlane()
    wp.MoveTo(gap, 0).LineTo(gap + length, 0, "bottom").LineTo(gap + length, height, "right")
    wp.LineTo(gap, height, "top").LineTo(gap, 0, "left")
    mesh = ngs.Mesh(occ.OCCGeometry(wp.Face(), dim=2).GenerateMesh(maxh=maxh))
    vx = ngs.H1(mesh, order=order, dirichlet="right")
    vy = ngs.H1(mesh, order=order, dirichlet="bottom")
    q = ngs.H1(mesh, order=order - 1)
    space = ngs.FESpace([vx, vy, q])
    state = ngs.GridFunction(space)
    trial = space.TrialFunction()
    form = ngs.BilinearForm(space, symmetric=True)
    form += ngs.Variation(bulk_density("plane", NeoHookean(), trial[0], trial[1], trial[2]) * ngs.dx)
    contact = ContactSurface(vx, "left", offset=space.Range(0).start, weight=2.0)
    return mesh, space, state, form, contact


@pytest.mark.parametrize("order", [1, 2])
def test_uniform_compression_against_the_symmetry_line_is_exact(order):
    """Push the block by s > gap: it slides (zero energy) until the face touches x = 0, then is compressed
    uniformly, x = lambda (X - gap), y = Y / lambda, lambda = (length - (s - gap)) / length, p = mu/lambda^2.
    The contact traction (nominal, per reference length) is mu (lambda^-2 - lambda^2) / lambda everywhere
    on the face (sigma_xx = mu(lambda^2 - lambda^-2), sigma_yy = 0)."""
    gap, length, s = 0.1, 1.0, 0.3
    mesh, space, state, form, contact = _pressed_block(gap=gap, length=length, order=order)
    ux, uy, p = state.components
    ux.Set(ngs.CF(-s))  # the rigid slide; the face then penetrates by s - gap and gets activated
    p.Set(1.0)
    set_boundary_values(ux, ngs.CF(-s), "right")
    solver = ActiveSetSolver(form, state, [contact], length_scale=length)
    report = solver.solve()
    lam = (length - (s - gap)) / length
    err = ngs.Integrate((ux - (lam * (ngs.x - gap) - ngs.x)) ** 2 + (uy - (ngs.y / lam - ngs.y)) ** 2, mesh) ** 0.5
    assert err < 1e-12
    assert abs(p(mesh(0.5, 0.2)) - 1 / lam**2) < 1e-11
    m = report.metrics[0]
    assert m.active_vertices == contact.vertex_X.size  # the whole face in contact
    assert m.max_penetration < 1e-14
    assert m.max_tension == 0.0
    assert m.complementarity < 1e-14
    tv, tm = contact.nodal_tractions(solver.residual())
    t_exact = (lam**-2 - lam**2) / lam
    np.testing.assert_allclose(np.concatenate([tv, tm]), t_exact, rtol=1e-10)
    assert report.active_set_iterations >= 2  # empty set -> whole face: the active set did the work


def test_no_contact_when_the_push_does_not_close_the_gap():
    """s < gap: a rigid slide, no active node, zero traction, positive gap gap - s everywhere."""
    gap, s = 0.1, 0.05
    mesh, space, state, form, contact = _pressed_block(gap=gap)
    ux = state.components[0]
    state.components[2].Set(1.0)
    set_boundary_values(ux, ngs.CF(-s), "right")
    solver = ActiveSetSolver(form, state, [contact])
    report = solver.solve()
    m = report.metrics[0]
    assert m.active_vertices == 0 and m.max_penetration == 0.0
    gv, gm, gmin = contact.gaps(state.vec.FV().NumPy())
    np.testing.assert_allclose(np.concatenate([gv, gm, gmin]), gap - s, rtol=1e-9)


def test_partial_contact_of_a_tilted_push():
    """A block pushed obliquely (the right face displaced by u_x = -s0 - k Y, more at the top) touches
    x = 0 only over part of its face when the bottom is held (bonded). Whatever the contact set, the
    solution is a Signorini state: non-negative traction, zero penetration at round-off, and the
    complementarity residual at round-off; the contact region is a proper subset of the face."""
    wp = occ.WorkPlane()
    gap, length, height = 0.02, 1.0, 0.5
    wp.MoveTo(gap, 0).LineTo(gap + length, 0, "bottom").LineTo(gap + length, height, "right")
    wp.LineTo(gap, height, "top").LineTo(gap, 0, "left")
    mesh = ngs.Mesh(occ.OCCGeometry(wp.Face(), dim=2).GenerateMesh(maxh=0.05))
    vx = ngs.H1(mesh, order=2, dirichlet="right|bottom")
    vy = ngs.H1(mesh, order=2, dirichlet="bottom|right")
    q = ngs.H1(mesh, order=1)
    space = ngs.FESpace([vx, vy, q])
    state = ngs.GridFunction(space)
    trial = space.TrialFunction()
    form = ngs.BilinearForm(space, symmetric=True)
    form += ngs.Variation(bulk_density("plane", NeoHookean(), trial[0], trial[1], trial[2]) * ngs.dx)
    contact = ContactSurface(vx, "left", weight=2.0)
    state.components[2].Set(1.0)
    solver = ActiveSetSolver(form, state, [contact], length_scale=height)
    # push in a few load steps (the top of the right face moves most)
    for s in np.linspace(0.02, 0.12, 6):
        set_boundary_values(state.components[0], -s * ngs.y / height, "right")
        report = solver.solve()
    m = report.metrics[0]
    assert 0 < m.active_vertices < contact.vertex_X.size
    assert m.max_penetration < 1e-13
    assert m.max_tension < 1e-12
    assert m.complementarity < 1e-12
    assert abs(m.contact_work) < 1e-13
    tv, tm = contact.nodal_tractions(solver.residual())
    assert tv[contact.active].max() > 0.01  # there is real contact pressure
