"""Exactness of the discretisation: affine states to round-off, residual = derivative of the Lagrangian."""

import math

import netgen.occ as occ
import ngsolve as ngs
import numpy as np
import pytest

from crease.geometry.inclusion import InclusionDomain, inclusion_mesh
from crease.fe.kinematics import in_plane_gradient, invariants, out_of_plane_stretch
from crease.fe.materials import CompressibleNeoHookean, Gent, MooneyRivlin, NeoHookean
from crease.fe.energy import bulk_density
from crease.scenarios.furrow.model import InclusionModel
from crease.fe.newton import Newton


def _block(geometry, material=NeoHookean()):
    """Unit block [0.2, 1.2] x [0, 1] (off the axis for axisymmetry): left and right edges displaced
    along X (free along Y), bottom on rollers, top traction-free."""
    wp = occ.WorkPlane()
    x0 = 0.2
    wp.MoveTo(x0, 0).LineTo(x0 + 1, 0, "bottom").LineTo(x0 + 1, 1, "right").LineTo(x0, 1, "top").Close("left")
    mesh = ngs.Mesh(occ.OCCGeometry(wp.Face(), dim=2).GenerateMesh(maxh=0.3))
    vx = ngs.H1(mesh, order=2, dirichlet="left|right")
    vy = ngs.H1(mesh, order=2, dirichlet="bottom")
    X = ngs.FESpace([vx, vy, ngs.H1(mesh, order=1)])
    a = ngs.BilinearForm(X, symmetric=True)
    tr = X.TrialFunction()
    a += ngs.Variation(bulk_density(geometry, material, tr[0], tr[1], tr[2]) * ngs.dx)
    return mesh, a, ngs.GridFunction(X)


def _exact(geometry, lam, material):
    """The homogeneous state (x = lam X, top traction-free) in closed form: (u_x, u_y, p, W per reference
    volume). Plane strain: ``Material.plane_strain``; axisymmetric (incompressible): r = lam R,
    z = Z / lam^2, sigma_zz = a lam^-4 + c lam^-8 - p = 0 fixes p (sigma = a b + c b^2 - p I)."""
    if geometry == "plane":
        h = material.plane_strain(lam)
        return (lam - 1) * ngs.x, (h.stretch_y - 1) * ngs.y, h.pressure, h.energy_density
    i1, i2 = 2 * lam**2 + lam**-4, lam**4 + 2 * lam**-2
    a, c, _ = material.stress_coefficients(i1, i2, 1.0, 0.0)
    return (lam - 1) * ngs.x, (1 / lam**2 - 1) * ngs.y, a * lam**-4 + c * lam**-8, material.energy_density(i1, i2, 1.0)


INCOMPRESSIBLE = [NeoHookean(), Gent(jm=3.0), MooneyRivlin(fraction=0.3)]
CASES = ([("plane", m) for m in INCOMPRESSIBLE + [CompressibleNeoHookean(bulk_modulus=10.0),
                                                  CompressibleNeoHookean(bulk_modulus=math.inf)]]
         + [("axisym", m) for m in INCOMPRESSIBLE])


@pytest.mark.parametrize("stretch", [0.7, 1.3])
@pytest.mark.parametrize("geometry, material", CASES, ids=[f"{g}-{type(m).__name__}-{getattr(m, 'bulk_modulus', '')}"
                                                          for g, m in CASES])
def test_homogeneous_stretch_is_reproduced_to_round_off(geometry, stretch, material):
    """The FE state, its energy and its Cauchy stress are the closed form's, for every material.

    Gent J_m = 3: at the axisymmetric stretch 0.7, I1 - 3 = 2.1 is 70 % of the way to locking, so the
    secant modulus 2 W'(I1) is 3.4 mu and the test sees the stiffening; Mooney-Rivlin in axisymmetry
    (I2 != I1) and the compressible solid (lambda_y != 1/lambda) see their own terms."""
    mesh, a, gf = _block(geometry, material)
    solver = Newton(a, gf)
    # ramp the boundary stretch; each increment of the Dirichlet data is lifted into the interior
    # (u_x extended affinely; u_y and p are left to Newton)
    for lam in np.linspace(1, stretch, 5)[1:]:
        uxe, uye, pe, we = _exact(geometry, lam, material)
        gf.components[0].Set(uxe)
        solver.solve()
    err = lambda f, e: math.sqrt(ngs.Integrate((f - e) ** 2, mesh))  # noqa: E731
    assert err(gf.components[0], uxe) < 1e-11
    assert err(gf.components[1], uye) < 1e-11
    assert err(gf.components[2], pe) < 1e-10
    # the whole-body energy: W times 2 (plane, both halves) or 2 pi int X dA = 1.4 pi (axisym)
    volume = 2.0 if geometry == "plane" else 1.4 * math.pi
    assert a.Energy(gf.vec) == pytest.approx(we * volume, rel=1e-11, abs=1e-13)
    # sigma_xx (plane) = sigma_rr (axisym): the material's stress formula on the FE fields
    ux, uy, p = gf.components
    F = in_plane_gradient(ux, uy)
    ca, cc, cs = material.stress_coefficients(*invariants(F, out_of_plane_stretch(geometry, ux)), p)
    b = F * F.trans
    sxx = (ca * b + cc * (b * b) - cs * ngs.Id(2))[0, 0]
    if geometry == "plane":
        exact_sxx = material.plane_strain(stretch).stress_xx
    else:
        # sigma_rr - sigma_zz = a (lam^2 - lam^-4) + c (lam^4 - lam^-8), sigma_zz = 0
        i1, i2 = 2 * stretch**2 + stretch**-4, stretch**4 + 2 * stretch**-2
        ea, ec, _ = material.stress_coefficients(i1, i2, 1.0, 0.0)
        exact_sxx = ea * (stretch**2 - stretch**-4) + ec * (stretch**4 - stretch**-8)
    assert ngs.Integrate(sxx, mesh) == pytest.approx(exact_sxx, rel=1e-10)


def _small_inclusion_model(geometry, surface_tension=0.0):
    dom = InclusionDomain(radius=0.8, center_height=0.0, half_width=3.0)
    mesh = inclusion_mesh(dom, tip_size=0.05, surface_size=0.1, max_size=0.5)
    return InclusionModel(mesh=mesh, domain=dom, geometry=geometry, surface_tension=surface_tension)


@pytest.mark.parametrize("geometry", ["plane", "axisym"])
def test_residual_is_the_derivative_of_the_lagrangian(geometry, rng):
    """Central differences of L along random directions match R . delta (py-pde style self-check),
    and those of R match the automatic tangent."""
    m = _small_inclusion_model(geometry, surface_tension=0.05)
    vec = m.state.vec
    free = np.array(list(m.space.FreeDofs()), dtype=bool)
    base = rng.normal(scale=0.02, size=vec.size) * free
    vec.FV().NumPy()[:] = base
    res = vec.CreateVector()
    m.lagrangian.Apply(vec, res)
    m.lagrangian.AssembleLinearization(vec)
    r0 = res.FV().NumPy().copy()
    K = m.lagrangian.mat
    for _ in range(3):
        delta = rng.normal(size=vec.size) * free
        h = 1e-5
        vals = []
        for s in (h, -h):
            vec.FV().NumPy()[:] = base + s * delta
            vals.append(m.lagrangian.Energy(vec))
        fd = (vals[0] - vals[1]) / (2 * h)
        assert fd == pytest.approx(r0 @ delta, rel=1e-7)
        # tangent: (R(x + h d) - R(x - h d)) / 2h = K d
        rs = []
        for s in (h, -h):
            vec.FV().NumPy()[:] = base + s * delta
            m.lagrangian.Apply(vec, res)
            rs.append(res.FV().NumPy().copy())
        dvec = vec.CreateVector()
        dvec.FV().NumPy()[:] = delta
        kd = (K * dvec).Evaluate().FV().NumPy()
        fd_r = (rs[0] - rs[1]) / (2 * h)
        assert np.linalg.norm(fd_r - kd) <= 1e-6 * np.linalg.norm(kd)
        vec.FV().NumPy()[:] = base


@pytest.mark.parametrize("geometry", ["plane", "axisym"])
def test_reference_volume_and_zero_pressure_at_rest(geometry):
    m = _small_inclusion_model(geometry)
    assert m.volume() == pytest.approx(m.reference_volume, rel=1e-6)
    Newton(m.lagrangian, m.state).solve()
    assert abs(m.inclusion_pressure) < 1e-10
    assert m.energy() == pytest.approx(0.0, abs=1e-12)


def test_surface_layer_mesh_keeps_the_boundaries_and_its_element_size():
    """The isotropic surface layer (``surface_layer``) is glued in: the named boundaries are those of
    the plain mesh, and the elements are ``surface_size`` through the layer's whole depth."""
    dom = InclusionDomain(radius=0.8, center_height=0.0, half_width=3.0)
    plain = inclusion_mesh(dom, tip_size=0.01, surface_size=0.02, refine_width=0.4)
    layered = inclusion_mesh(dom, tip_size=0.01, surface_size=0.02, refine_width=0.4, surface_layer=0.06)
    for name in ("top", "axis", "wall", "bottom", "inclusion"):
        lengths = [ngs.Integrate(1.0, m, definedon=m.Boundaries(name)) for m in (plain, layered)]
        assert lengths[1] == pytest.approx(lengths[0], rel=1e-12)
    # elements whose centroid lies in the lower half of the layer, away from the tip grading
    P = np.array([v.point for v in layered.vertices])
    h = dom.thickness
    sizes = []
    for el in layered.Elements(ngs.VOL):
        q = P[[v.nr for v in el.vertices]]
        c = q.mean(axis=0)
        if 0.1 < c[0] < 0.3 and h - 0.06 < c[1] < h - 0.03:
            sizes.append(max(np.linalg.norm(q[i] - q[j]) for i, j in ((0, 1), (1, 2), (2, 0))))
    assert len(sizes) > 20
    assert max(sizes) < 1.5 * 0.02  # without the layer they grow with depth at netgen's grading


def test_the_compressible_solid_recovers_from_an_inverted_element():
    """A carried state may invert an element: the compressible solid's -ln J is continued below
    ``LOG_FLOOR`` (value, slope and curvature of ln J there; finite for J <= 0), so that Newton can start
    from such a state. From a slightly inverted guess it returns to the homogeneous closed form; a guess
    inverted further, from which Newton converges with the element left inverted (an equilibrium of
    the continuation only), is refused as not the solid's."""
    from crease.errors import ConvergenceError
    from crease.fe.materials import LOG_FLOOR, _log_continued

    h = 1e-7
    for j in (LOG_FLOOR - h, LOG_FLOOR + h):
        assert _log_continued(j) == pytest.approx(math.log(j), rel=1e-12)
    assert math.isfinite(float(_log_continued(-1.0)))

    material = CompressibleNeoHookean(bulk_modulus=10.0)

    def carried(bubble):
        """The homogeneous state of stretch 0.7 with ``bubble`` added to the u_y edge bubble nearest the
        centre: a curved element, inverted at some of its points beyond about 0.87."""
        mesh, a, gf = _block("plane", material)
        solver = Newton(a, gf, inadmissible=lambda: _below_floor(mesh, gf, LOG_FLOOR))
        for lam in np.linspace(1, 0.7, 4)[1:]:
            uxe, uye, _, _ = _exact("plane", lam, material)
            gf.components[0].Set(uxe)
            solver.solve()
        edges = list(mesh.edges)
        mids = np.array([np.mean([mesh.vertices[v.nr].point for v in e.vertices], axis=0) for e in edges])
        k = int(np.argmin(np.hypot(mids[:, 0] - 0.7, mids[:, 1] - 0.5)))
        gf.vec.FV().NumPy()[gf.space.components[1].GetDofNrs(edges[k])[0] + gf.space.Range(1).start] += bubble
        return mesh, gf, solver, uxe, uye

    for bubble, recovers in ((0.9, True), (1.0, False)):
        mesh, gf, solver, uxe, uye = carried(bubble)
        assert _below_floor(mesh, gf, 0.0) is not None  # the guess inverts part of the body
        J = ngs.Det(in_plane_gradient(gf.components[0], gf.components[1]))
        assert not math.isfinite(ngs.Integrate(ngs.log(J), mesh))  # the solid's own -ln J: no residual
        if recovers:
            solver.solve()
            err = lambda f, e: math.sqrt(ngs.Integrate((f - e) ** 2, mesh))  # noqa: E731
            assert err(gf.components[0], uxe) < 1e-11 and err(gf.components[1], uye) < 1e-11
        else:  # Newton converges with the element still inverted: an equilibrium of the continuation
            with pytest.raises(ConvergenceError, match="not the solid's: det F is below"):
                solver.solve()


def _below_floor(mesh, gf, floor):
    """Body.inadmissible on a bare block: the reference area where det F < floor, as a reason, or None."""
    J = ngs.Det(in_plane_gradient(gf.components[0], gf.components[1]))
    area = ngs.Integrate(ngs.IfPos(floor - J, 1.0, 0.0), mesh)
    return f"det F is below {floor:g} on a reference area of {area:.3g}" if area > 0 else None
