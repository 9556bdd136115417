"""Strain energies of incompressible hyperelastic solids: functions of the deformation gradient only.

Every energy density is written once, as a function of the invariants, and works both on NGSolve
coefficient functions (for assembly and automatic differentiation) and on numpy arrays (for tests and
post-processing). Stresses are in units of the shear modulus mu. Another incompressible energy of I1
(Gent, Yeoh, ...) plugs in as a class with the same ``energy_density(i1)``.
"""

from __future__ import annotations

from dataclasses import dataclass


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


def mixed_energy_density(material: NeoHookean, i1, j, p):
    """Mixed (displacement/pressure) density W(I1) - p (J - 1), in units of mu."""
    return material.energy_density(i1) - p * (j - 1.0)
