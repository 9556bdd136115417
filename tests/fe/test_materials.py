"""Strain energies: stresses are derivatives of the energies, the homogeneous plane-strain compression in
closed form, and every material tends to neo-Hookean in its limit."""

import math

import numpy as np
import pytest

from crease.errors import ConfigError
from crease.scenarios.block.config import CreaseConfig
from crease.scenarios.furrow.config import FurrowConfig
from crease.fe.materials import CompressibleNeoHookean, Gent, MooneyRivlin, NeoHookean, make_material

MATERIALS = [NeoHookean(mu=1.7), Gent(mu=1.7, jm=2.5), MooneyRivlin(mu=1.7, fraction=0.3),
             CompressibleNeoHookean(mu=1.7, bulk_modulus=10.0), CompressibleNeoHookean(mu=1.7, bulk_modulus=math.inf)]
IDS = ["neo-hookean", "gent", "mooney-rivlin", "compressible-10", "compressible-inf"]


@pytest.mark.parametrize("material", MATERIALS[:3], ids=IDS[:3])
def test_stress_factors_are_the_derivatives_of_the_energy(material):
    i1, i2 = np.linspace(3.0, 4.5, 7), np.linspace(3.0, 5.0, 7)
    h = 1e-6
    d1 = (material.energy_density(i1 + h, i2, 1.0) - material.energy_density(i1 - h, i2, 1.0)) / (2 * h)
    d2 = (material.energy_density(i1, i2 + h, 1.0) - material.energy_density(i1, i2 - h, 1.0)) / (2 * h)
    np.testing.assert_allclose(material.dW_dI1(i1, i2, 1.0), d1, rtol=1e-7)
    np.testing.assert_allclose(material.dW_dI2(i1, i2, 1.0), d2, rtol=1e-7, atol=1e-9)
    assert material.energy_density(3.0, 3.0, 1.0) == 0.0
    # the small-strain shear modulus is mu for all: W_1 + W_2 = mu/2 at the reference state
    assert material.dW_dI1(3.0, 3.0, 1.0) + material.dW_dI2(3.0, 3.0, 1.0) == pytest.approx(0.85)


@pytest.mark.parametrize("material", MATERIALS, ids=IDS)
@pytest.mark.parametrize("stretch", [0.6, 0.8, 1.25])
def test_plane_strain_compression_in_closed_form(material, stretch):
    """sigma_yy = 0, and sigma_xx lambda_y = dw/dlambda (w the energy per reference volume along the
    homogeneous path: the first Piola stress, lambda_y being stationary)."""
    h = material.plane_strain(stretch)
    a, c, s = material.stress_coefficients(h.stretch**2 + h.stretch_y**2 + 1.0,
                                           (h.stretch * h.stretch_y)**2 + h.stretch**2 + h.stretch_y**2,
                                           h.stretch * h.stretch_y, h.pressure)
    assert a * h.stretch_y**2 + c * h.stretch_y**4 - s == pytest.approx(0.0, abs=1e-13)
    assert a * h.stretch**2 + c * h.stretch**4 - s == pytest.approx(h.stress_xx, rel=1e-13)
    dl = 1e-5
    dw = (material.plane_strain(stretch + dl).energy_density - material.plane_strain(stretch - dl).energy_density)
    assert h.stress_xx * h.stretch_y == pytest.approx(dw / (2 * dl), rel=1e-8)
    # a stress-free reference state
    ref = material.plane_strain(1.0)
    assert ref.stress_xx == pytest.approx(0.0, abs=1e-14) and ref.energy_density == pytest.approx(0.0, abs=1e-14)


@pytest.mark.parametrize("material", MATERIALS, ids=IDS)
def test_plane_strain_takes_an_array_of_stretches(material):
    """The homogeneous compression of an array of stretches is that of each (pure bending evaluates it
    at every point's hoop stretch)."""
    stretches = np.array([0.6, 0.8, 1.0, 1.25])
    many = material.plane_strain(stretches)
    for k, lam in enumerate(stretches):
        one = material.plane_strain(float(lam))
        for a, b in zip(many, one):
            assert float(np.broadcast_to(a, stretches.shape)[k]) == pytest.approx(b, rel=1e-14, abs=1e-15)


@pytest.mark.parametrize("stretch", [0.5, 0.6474, 0.9])
def test_mooney_rivlin_in_plane_strain_is_neo_hookean(stretch):
    """I2 = I1 in incompressible plane strain: energy and sigma_xx are neo-Hookean for every C2 fraction
    (to round-off), the pressure is shifted by 2 C2 = fraction mu; fraction 0 is neo-Hookean."""
    nh = NeoHookean(mu=1.7).plane_strain(stretch)
    assert nh.stress_xx == pytest.approx(1.7 * (stretch**2 - stretch**-2), rel=1e-14)
    assert nh.energy_density == pytest.approx(0.85 * (stretch**2 + stretch**-2 - 2), rel=1e-14)
    for fraction in (0.0, 0.2, 0.9):
        mr = MooneyRivlin(mu=1.7, fraction=fraction).plane_strain(stretch)
        assert mr.stretch_y == nh.stretch_y
        assert mr.energy_density == pytest.approx(nh.energy_density, rel=1e-14)
        assert mr.stress_xx == pytest.approx(nh.stress_xx, rel=1e-14)
        assert mr.pressure - nh.pressure == pytest.approx(1.7 * fraction, abs=1e-14)


@pytest.mark.parametrize("stretch", [0.5, 0.6474, 0.9])
def test_compressible_neo_hookean_tends_to_neo_hookean_as_one_over_K(stretch):
    """K = inf is the neo-Hookean state to round-off; at finite K the departure (lambda_y, p, sigma_xx,
    W) falls as mu/K (first order, measured over K/mu = 1e3 ... 1e5), and J < 1: the compressed block
    loses volume."""
    nh = NeoHookean().plane_strain(stretch)
    inf = CompressibleNeoHookean(bulk_modulus=math.inf).plane_strain(stretch)
    for a, b in zip(inf[1:], nh[1:]):
        assert a == pytest.approx(b, rel=1e-14, abs=1e-15)
    errs = []
    for k in (1e3, 1e4, 1e5):
        h = CompressibleNeoHookean(bulk_modulus=k).plane_strain(stretch)
        assert h.stretch * h.stretch_y < 1.0
        errs.append([abs(a - b) for a, b in zip(h[1:], nh[1:])])
    errs = np.array(errs)
    # the O(1/K^2) remainder: 4 % of the first-order term at K = 100 mu, 0.4 % at 1e3 mu
    np.testing.assert_allclose(errs[0] / errs[1], 10.0, rtol=0.01)
    np.testing.assert_allclose(errs[1] / errs[2], 10.0, rtol=0.001)


def test_gent_tends_to_neo_hookean_and_locks():
    i1 = np.array([3.5, 5.0, 8.0])
    nh = NeoHookean().energy_density(i1, i1, 1.0)
    # W_Gent = W_nH (1 + x/2 + x^2/3 + ...), x = (I1 - 3)/J_m; the next term is x^3/4
    for jm in (1e2, 1e4):
        x = (i1 - 3) / jm
        rel = Gent(jm=jm).energy_density(i1, i1, 1.0) / nh - 1
        np.testing.assert_allclose(rel, x / 2 + x**2 / 3, rtol=2e-3)
    assert Gent(jm=2.0).dW_dI1(4.99, 0, 1) > 100 * NeoHookean().dW_dI1(4.99, 0, 1)  # I1 - 3 -> J_m: locking


def test_material_choice_is_validated():
    assert isinstance(make_material("gent", jm=3.0), Gent)
    assert FurrowConfig.from_preset("fig2", material="gent", gent_jm=4.0).gel == Gent(jm=4.0)
    assert CreaseConfig(material="mooney-rivlin").solid == MooneyRivlin(fraction=0.2)
    assert CreaseConfig(material="compressible-neo-hookean", bulk_modulus=10.0).solid == \
        CompressibleNeoHookean(bulk_modulus=10.0)
    with pytest.raises(ConfigError, match="--gent-jm must be > 0"):
        FurrowConfig.from_preset("fig2", material="gent")
    with pytest.raises(ConfigError, match="--gent-jm must be > 0"):
        FurrowConfig.from_preset("fig2", material="gent", gent_jm=-1.0)
    with pytest.raises(ConfigError, match="--gent-jm must be unset"):
        FurrowConfig.from_preset("fig2", gent_jm=4.0)
    with pytest.raises(ConfigError, match="--material must be"):
        FurrowConfig.from_preset("fig2", material="rubber")
    for bad, match in ((dict(material="mooney-rivlin", mooney_fraction=1.0), r"--mooney-fraction must be in \[0, 1\)"),
                       (dict(mooney_fraction=0.2), "--mooney-fraction must be unset unless --material mooney-rivlin"),
                       (dict(material="compressible-neo-hookean"), "--bulk-modulus must be > 0.666667 mu for"),
                       (dict(material="compressible-neo-hookean", bulk_modulus=0.5), "--bulk-modulus must be > 0.666667"),
                       (dict(bulk_modulus=10.0), "--bulk-modulus must be unset")):
        with pytest.raises(ConfigError, match=match):
            CreaseConfig(**bad).validate()
