"""Inclusion pressure-volume of a small, deep cavity against the exact infinite-medium solution."""

import numpy as np
import pytest

from crease.scenarios.furrow.branch import FurrowBranch
from crease.scenarios.furrow.exact import cavity_pressure
from crease.geometry.inclusion import InclusionDomain, inclusion_mesh
from crease.fe.materials import Gent, MooneyRivlin, NeoHookean
from crease.scenarios.furrow.model import InclusionModel


def test_exact_cavity_limits():
    # small deformations: P ~ mu (dV/V0) (plane: 2 ln s ~ dV/V0 ... linear elasticity P = mu dV/V0)
    dv = 1e-6
    assert cavity_pressure(1 - dv, "plane") == pytest.approx(-dv, rel=1e-5)
    # sphere: P = (4/3) mu dV/V0 in linear elasticity
    assert cavity_pressure(1 - dv, "axisym") == pytest.approx(-4 / 3 * dv, rel=1e-5)
    # inflation to infinity: the cavitation limit 5 mu / 2
    assert cavity_pressure(1e12, "axisym") == pytest.approx(2.5, rel=1e-3)


@pytest.mark.parametrize("geometry", ["plane", "axisym"])
def test_gent_cavity_law(geometry):
    v = np.array([0.5, 0.8, 0.99, 1.5])
    # the quadrature reproduces the neo-Hookean closed form as J_m -> infinity
    np.testing.assert_allclose(cavity_pressure(v, geometry, Gent(jm=1e9)), cavity_pressure(v, geometry),
                               rtol=1e-8)
    # small strain: the same shear modulus as the neo-Hookean solid
    assert cavity_pressure(1 - 1e-6, geometry, Gent(jm=2.0)) == pytest.approx(cavity_pressure(1 - 1e-6, geometry),
                                                                             rel=1e-5)
    # strain stiffening: a larger suction for the same deflation, growing as the wall nears locking
    stiff = cavity_pressure(0.5, geometry, Gent(jm=2.0)) / cavity_pressure(0.5, geometry)
    assert stiff > cavity_pressure(0.8, geometry, Gent(jm=2.0)) / cavity_pressure(0.8, geometry) > 1.0


def _deflate_small_cavity(geometry, wall_tension=0.0, material=NeoHookean()):
    """R = ell / 20, centre 1 ell above the bottom, deflated to V/V0 = 0.5: (model, step records)."""
    dom = InclusionDomain(radius=0.05, center_height=1.0, half_width=2.0)
    mesh = inclusion_mesh(dom, tip_size=0.05, surface_size=0.1, inclusion_size=0.002)
    model = InclusionModel(mesh=mesh, domain=dom, geometry=geometry, wall_tension=wall_tension,
                           material=material)
    run = FurrowBranch(model, final_volume=0.5, max_curvature=1e9, initial_step=0.05, max_step=0.05,
                    min_step=1e-4, max_steps=100)
    seen = []
    stop = run.run(1.0, 0, prev=run.observe(0, 1.0, 0), on_step=seen.append)
    assert stop.reason == "target_reached"
    return model, seen


def test_mooney_rivlin_cavity_law():
    """Plane strain: I2 = I1, the neo-Hookean law for any C2 fraction. Spherical, with s = a/A:
    P = -int_s^1 [C1 4 (l^3 + 1)/l^5 + C2 4 (l^3 + 1)/l^3] dl = C1 (5 - 4/s - s^-4) - C2 (2 - 4 s + 2 s^-2)."""
    v = np.array([0.5, 0.8, 1.5])
    mr = MooneyRivlin(fraction=0.4)
    np.testing.assert_allclose(cavity_pressure(v, "plane", mr), cavity_pressure(v, "plane"), rtol=1e-10)
    s = v ** (1 / 3)
    exact = mr.c1 * (5 - 4 / s - s**-4) - mr.c2 * (2 - 4 * s + 2 * s**-2)
    np.testing.assert_allclose(cavity_pressure(v, "axisym", mr), exact, rtol=1e-10)
    assert not np.allclose(exact, cavity_pressure(v, "axisym"), rtol=1e-2)  # I2 matters in 3D


@pytest.mark.parametrize("geometry", ["plane", "axisym"])
@pytest.mark.parametrize("material", [NeoHookean(), Gent(jm=2.0), MooneyRivlin(fraction=0.4)],
                         ids=["neo-hookean", "gent", "mooney-rivlin"])
def test_small_deep_cavity_matches_infinite_medium(geometry, material):
    # R = ell / 20, centre 1 ell above the bottom: the walls and the free surface sit 20 radii away;
    # their influence scales as (R/distance)^2 ~ 3e-3 of the pressure, and is the error floor here.
    model, seen = _deflate_small_cavity(geometry, material=material)
    v = np.array([r.volume_fraction for r in seen])
    p = np.array([r.pressure for r in seen])
    assert v[-1] == pytest.approx(0.5)
    # the measured volume is the prescribed one
    assert np.allclose([r.volume / model.reference_volume for r in seen], v, rtol=1e-9)
    rel = np.abs(p / cavity_pressure(v, geometry, material) - 1)
    # issue: within 1 %; measured 3e-4 (plane) and 1e-4 (axisym) on this mesh, neo-Hookean and Gent
    assert rel.max() < 1e-3, rel


@pytest.mark.parametrize("geometry, n_curv", [("plane", 1.0), ("axisym", 2.0)])
def test_wall_tension_adds_the_laplace_pressure(geometry, n_curv):
    """A surface tension gamma_w on the cavity wall (energy gamma_w x deformed area) adds the Laplace
    pressure n gamma_w / a to the infinite-medium law, a the deformed radius (n = 1 for the cylinder,
    2 for the sphere): this fixes the magnitude of the tension terms (wall and free surface share them)."""
    gamma = 0.005  # gamma_w / (mu ell): gamma_w / R = 0.1 mu at rest
    model, seen = _deflate_small_cavity(geometry, wall_tension=gamma)
    v = np.array([r.volume_fraction for r in seen])
    p = np.array([r.pressure for r in seen])
    a = model.domain.radius * v ** (1.0 / (n_curv + 1.0))
    expected = cavity_pressure(v, geometry) + n_curv * gamma / a
    # the Laplace term is 0.10-0.14 mu (plane) and 0.20-0.25 mu (sphere); measured error 2.3e-4 and
    # 1.2e-4 mu, the error floor of the test above
    np.testing.assert_allclose(p, expected, rtol=0, atol=1e-3)
