"""The flat state's instability in closed form (``crease.theory.layer``): Biot's half-space values and the
bonded layer's exact determinant in its thick and thin limits."""

import numpy as np
import pytest

from crease.theory import layer
from crease.theory.exponents import biot_stretch, equibiaxial_biot_stretch


def test_half_space_determinant_is_biots_cubic_times_the_trivial_root():
    z = np.linspace(-2.0, 3.0, 41)
    assert np.allclose(layer.half_space_determinant(z), (z - 1.0) * (z**3 + z**2 + 3.0 * z - 1.0), rtol=0, atol=1e-12)
    zb = layer.biot_ratio()
    assert abs(zb**3 + zb**2 + 3.0 * zb - 1.0) < 1e-15


def test_half_space_values_are_biots():
    # Biot (1963): the plane-strain surface wrinkles at lambda = 0.5437, a compressive strain of 0.456
    lam = layer.half_space_stretch("plane")
    assert lam == pytest.approx(0.5437, abs=5e-5) and 1.0 - lam == pytest.approx(0.456, abs=5e-4)
    # equibiaxial: the same zeta = lambda_1/lambda_n with lambda_n = lambda^-2, lambda = zeta^(1/3)
    lam_e = layer.half_space_stretch("equibiaxial")
    assert lam_e == pytest.approx(0.666, abs=5e-4)
    assert lam_e**3 == pytest.approx(lam**2, rel=1e-14)
    # the furrow's Biot stretches are these
    assert biot_stretch("map") == lam and equibiaxial_biot_stretch() == lam_e


@pytest.mark.parametrize("base", ["plane", "equibiaxial"])
def test_thick_layer_tends_to_the_half_space_as_exp_minus_2kh(base):
    lam_b = layer.half_space_stretch(base)
    kh = np.arange(4.0, 11.0)
    gap = lam_b - np.array([layer.layer_stretch(k, base) for k in kh])
    assert np.all(gap > 0), "the rigid base stabilises: lambda_c below the half-space value"
    # the base reflects the slow part e^(-zeta k_c y) of the mode: a correction e^(-2 zeta q) = e^(-2 kH)
    slope = np.polyfit(kh, np.log(gap), 1)[0]
    assert slope == pytest.approx(-2.0, abs=0.02)
    assert abs(layer.layer_stretch(30.0, base) - lam_b) < 1e-14


@pytest.mark.parametrize("base", ["plane", "equibiaxial"])
def test_thin_layer_law(base):
    # kH -> 0 at fixed q = kH/zeta: q sinh q - 5 cosh q + 4 = 0, q_* = 4.9435, and zeta_c = kH/q_* (1 + O(kH^2))
    q = layer.thin_layer_wavenumber()
    assert abs(layer.thin_layer_determinant(q)) < 1e-11 * np.cosh(q)
    rel = []
    for kh in (1e-2, 1e-1):
        zeta = float(layer.stretch_ratio(layer.layer_stretch(kh, base), base))
        rel.append(zeta * q / kh - 1.0)
    assert abs(rel[0]) < 2e-5 and abs(rel[1]) < 2e-3
    assert rel[1] / rel[0] == pytest.approx(100.0, rel=0.05)  # the O(kH^2) correction


def test_lambda_c_grows_with_the_wavenumber():
    kh = np.geomspace(0.01, 20.0, 30)
    lam = np.array([layer.layer_stretch(k) for k in kh])
    assert np.all(np.diff(lam) > 0)
