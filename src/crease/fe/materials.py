"""Strain energies of incompressible hyperelastic solids: functions of the deformation gradient only.

Every energy density is written once, as a function of the first invariant I1, and works both on
NGSolve coefficient functions (for assembly and automatic differentiation) and on numpy arrays (for
tests, exact solutions and post-processing). Stresses are in units of the small-strain shear modulus mu.
Another incompressible energy of I1 (Yeoh, Arruda-Boyce, ...) plugs in as a class with the same
``energy_density(i1)`` and ``dW_dI1(i1)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Union

import numpy as np


def _log(x):
    """Natural log of an NGSolve CoefficientFunction or of a number / numpy array."""
    if isinstance(x, (int, float, np.ndarray, np.floating)):
        return np.log(x)
    import ngsolve as ngs

    return ngs.log(x)


@dataclass(frozen=True, kw_only=True)
class NeoHookean:
    """Incompressible neo-Hookean solid, W = (mu/2) (I1 - 3), Cauchy stress sigma = mu F F^T - p I.

    The incompressibility det F = 1 is imposed by the solid pressure p (a Lagrange multiplier), so the
    mixed energy density is ``W(I1) - p (J - 1)`` (paper eq. (nH)).
    """

    mu: float = 1.0

    def energy_density(self, i1, j=None):
        """W = (mu/2)(I1 - 3); ``j`` is accepted for a common interface and unused."""
        return 0.5 * self.mu * (i1 - 3.0)

    def dW_dI1(self, i1):
        """dW/dI1 = mu/2: half the secant shear modulus in sigma = 2 W'(I1) F F^T - p I."""
        return 0.5 * self.mu + 0.0 * i1


@dataclass(frozen=True, kw_only=True)
class Gent:
    """Incompressible Gent solid, W = -(mu J_m / 2) ln(1 - (I1 - 3)/J_m) (Gent 1996).

    A strain-stiffening solid whose chains lock at I1 - 3 = J_m; it tends to the neo-Hookean solid as
    J_m -> infinity and has the same small-strain shear modulus mu. Cauchy stress
    sigma = mu F F^T / (1 - (I1 - 3)/J_m) - p I.
    """

    mu: float = 1.0
    jm: float = 20.0  # J_m, the locking value of I1 - 3

    def __post_init__(self) -> None:
        if not (math.isfinite(self.jm) and self.jm > 0):
            raise ValueError(f"Gent J_m must be > 0 (got {self.jm})")

    def energy_density(self, i1, j=None):
        """W = -(mu J_m/2) ln(1 - (I1 - 3)/J_m); infinite (NaN for NGSolve) at and beyond locking."""
        return -0.5 * self.mu * self.jm * _log(1.0 - (i1 - 3.0) / self.jm)

    def dW_dI1(self, i1):
        """dW/dI1 = (mu/2) / (1 - (I1 - 3)/J_m)."""
        return 0.5 * self.mu / (1.0 - (i1 - 3.0) / self.jm)


Material = Union[NeoHookean, Gent]


def make_material(name: str, mu: float = 1.0, jm: float | None = None) -> Material:
    """The material called ``name`` ('neo-hookean' or 'gent', the latter with J_m = ``jm``)."""
    if name == "neo-hookean":
        return NeoHookean(mu=mu)
    if name == "gent":
        if jm is None:
            raise ValueError("the Gent material needs J_m (--gent-jm)")
        return Gent(mu=mu, jm=jm)
    raise ValueError(f"material must be 'neo-hookean' or 'gent' (got {name!r})")


def mixed_energy_density(material: Material, i1, j, p):
    """Mixed (displacement/pressure) density W(I1) - p (J - 1), in units of mu."""
    return material.energy_density(i1) - p * (j - 1.0)
