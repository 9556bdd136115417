"""Strain energies: the stress factor is the derivative of the energy, and Gent tends to neo-Hookean."""

import numpy as np
import pytest

from crease.errors import ConfigError
from crease.scenarios.furrow.config import FurrowConfig
from crease.fe.materials import Gent, NeoHookean, make_material


@pytest.mark.parametrize("material", [NeoHookean(mu=1.7), Gent(mu=1.7, jm=2.5)], ids=["neo-hookean", "gent"])
def test_stress_factor_is_the_derivative_of_the_energy(material):
    i1 = np.linspace(3.0, 5.0, 9)
    h = 1e-6
    fd = (material.energy_density(i1 + h) - material.energy_density(i1 - h)) / (2 * h)
    np.testing.assert_allclose(material.dW_dI1(i1), fd, rtol=1e-7)
    assert material.energy_density(3.0) == 0.0
    assert material.dW_dI1(3.0) == pytest.approx(0.85)  # mu / 2: the same small-strain modulus


def test_gent_tends_to_neo_hookean_and_locks():
    i1 = np.array([3.5, 5.0, 8.0])
    nh = NeoHookean().energy_density(i1)
    # W_Gent = W_nH (1 + x/2 + x^2/3 + ...), x = (I1 - 3)/J_m; the next term is x^3/4
    for jm in (1e2, 1e4):
        x = (i1 - 3) / jm
        rel = Gent(jm=jm).energy_density(i1) / nh - 1
        np.testing.assert_allclose(rel, x / 2 + x**2 / 3, rtol=2e-3)
    assert Gent(jm=2.0).dW_dI1(4.99) > 100 * NeoHookean().dW_dI1(4.99)  # I1 - 3 -> J_m: locking


def test_material_choice_is_validated():
    assert isinstance(make_material("gent", jm=3.0), Gent)
    assert FurrowConfig.from_preset("fig2", material="gent", gent_jm=4.0).gel == Gent(jm=4.0)
    with pytest.raises(ConfigError, match="--gent-jm must be > 0"):
        FurrowConfig.from_preset("fig2", material="gent")
    with pytest.raises(ConfigError, match="--gent-jm must be > 0"):
        FurrowConfig.from_preset("fig2", material="gent", gent_jm=-1.0)
    with pytest.raises(ConfigError, match="--gent-jm must be unset"):
        FurrowConfig.from_preset("fig2", gent_jm=4.0)
    with pytest.raises(ConfigError, match="--material must be"):
        FurrowConfig.from_preset("fig2", material="rubber")
