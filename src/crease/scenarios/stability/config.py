"""Inputs of ``crease stability`` (the compressed layer on a rigid base): one frozen dataclass, validated once.

Lengths in units of the layer's reference thickness H, wavenumbers in 1/H (reference), stresses in mu.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crease.errors import ConfigError
from crease.params import Config, param

#: the allowed reference wavenumbers kH: below 0.01 the layer is marginal only at lambda < 0.045 (the
#: scan's end, ``crease.scenarios.stability.model.SCAN``); above 50 the mode's depth 1/k is 0.02 H and
#: lambda_c differs from the half-space value by e^(-2 kH) < 1e-43
WAVENUMBER_RANGE = (0.01, 50.0)


@dataclass(frozen=True, kw_only=True)
class StabilityConfig(Config):
    """Inputs of ``crease stability``; the default is a thick layer, kH up to 10 (the wavelength 0.63 H)."""

    base: str = param("plane", "the homogeneous compression: plane (lambda along the surface, 1/lambda "
                      "across) or equibiaxial (lambda in both surface directions, 1/lambda^2 across: the "
                      "axisymmetric tip)", choices=("plane", "equibiaxial"))
    wavenumbers: tuple[float, float, int] = param(
        (0.1, 10.0, 12), "START STOP N: N reference wavenumbers kH from START to STOP, equally spaced in "
        "log kH (H the layer thickness)")
    elements: int = param(32, "P2/P1 elements across the layer (graded towards the free surface)", ge=2, le=2048)

    def check(self) -> None:
        lo, hi = WAVENUMBER_RANGE
        start, stop, n = self.wavenumbers
        for v, name in ((start, "START"), (stop, "STOP")):
            if not lo <= v <= hi:
                raise ConfigError(f"--wavenumbers {name} must be in [{lo:g}, {hi:g}] (kH; got {v:g})")
        if not start < stop:
            raise ConfigError(f"--wavenumbers START must be below STOP (got {start:g} and {stop:g})")
        if not (int(n) == n and 2 <= n <= 200):
            raise ConfigError(f"--wavenumbers N must be an integer in [2, 200] (got {n:g})")

    def wavenumber_values(self) -> np.ndarray:
        """The kH of the sweep (1)."""
        start, stop, n = self.wavenumbers
        return np.geomspace(start, stop, int(n))
