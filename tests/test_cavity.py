"""Inclusion pressure-volume of a small, deep cavity against the exact infinite-medium solution."""

import numpy as np
import pytest

from crease.continuation import Deflation
from crease.exact import cavity_pressure
from crease.geometry.inclusion import InclusionDomain, inclusion_mesh
from crease.model import InclusionModel


def test_exact_cavity_limits():
    # small deformations: P ~ mu (dV/V0) (plane: 2 ln s ~ dV/V0 ... linear elasticity P = mu dV/V0)
    dv = 1e-6
    assert cavity_pressure(1 - dv, "plane") == pytest.approx(-dv, rel=1e-5)
    # sphere: P = (4/3) mu dV/V0 in linear elasticity
    assert cavity_pressure(1 - dv, "axisym") == pytest.approx(-4 / 3 * dv, rel=1e-5)
    # inflation to infinity: the cavitation limit 5 mu / 2
    assert cavity_pressure(1e12, "axisym") == pytest.approx(2.5, rel=1e-3)


def _deflate_small_cavity(geometry, wall_tension=0.0):
    """R = ell / 20, centre 1 ell above the bottom, deflated to V/V0 = 0.5: (model, step records)."""
    dom = InclusionDomain(radius=0.05, center_height=1.0, half_width=2.0)
    mesh = inclusion_mesh(dom, tip_size=0.05, surface_size=0.1, inclusion_size=0.002)
    model = InclusionModel(mesh=mesh, domain=dom, geometry=geometry, wall_tension=wall_tension)
    run = Deflation(model, final_volume=0.5, max_curvature=1e9, initial_step=0.05, max_step=0.05,
                    min_step=1e-4, max_steps=100)
    seen = []
    stop = run.run(1.0, 0, prev=run.observe(0, 1.0, 0), on_step=seen.append)
    assert stop.reason == "target_reached"
    return model, seen


@pytest.mark.parametrize("geometry", ["plane", "axisym"])
def test_small_deep_cavity_matches_infinite_medium(geometry):
    # R = ell / 20, centre 1 ell above the bottom: the walls and the free surface sit 20 radii away;
    # their influence scales as (R/distance)^2 ~ 3e-3 of the pressure, and is the error floor here.
    model, seen = _deflate_small_cavity(geometry)
    v = np.array([r.volume_fraction for r in seen])
    p = np.array([r.pressure for r in seen])
    assert v[-1] == pytest.approx(0.5)
    # the measured volume is the prescribed one
    assert np.allclose([r.volume / model.reference_volume for r in seen], v, rtol=1e-9)
    rel = np.abs(p / cavity_pressure(v, geometry) - 1)
    # issue: within 1 %; measured 3e-4 (plane) and 1e-4 (axisym) on this mesh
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
