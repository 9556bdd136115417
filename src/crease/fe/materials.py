r"""Strain energies of hyperelastic solids, written once as functions of the invariants (I1, I2, J).

Every density works both on NGSolve coefficient functions (assembly, automatic differentiation) and on
numpy arrays (tests, exact solutions). Stresses are in units of the small-strain shear modulus mu; every
material here has that modulus mu. The mixed (displacement/pressure) density is

* incompressible, W(I1, I2): ``W - p (J - 1)``, p the Lagrange multiplier of J = 1 (the solid pressure);
* compressible neo-Hookean: ``mu/2 (I1 - 3) - mu ln J - (p - mu)(J - 1) - (p - mu)^2 / (2 Lambda)``, whose
  stationarity in p gives ``p - mu = -Lambda (J - 1)`` and eliminates to
  ``W = mu/2 (I1 - 3 - 2 ln J) + Lambda/2 (J - 1)^2``; at J = 1 the p is the incompressible one.

The in-plane Cauchy stress is ``sigma = a b + c b^2 - s I`` (b = F F^T) with the coefficients of
``stress_coefficients``. A new material is a class with ``mu``, ``energy_density(i1, i2, j)``,
``mixed_density(i1, i2, j, p)``, ``stress_coefficients(i1, i2, j, p)``, ``plane_strain(stretch)`` and
``volume_floor`` (the J below which its density is a continuation, not the solid's: None if none).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar, NamedTuple, Union

import numpy as np

from crease.params import Config, need, param


def _log(x):
    """Natural log of an NGSolve CoefficientFunction or of a number / numpy array."""
    if isinstance(x, (int, float, np.ndarray, np.floating)):
        return np.log(x)
    import ngsolve as ngs

    return ngs.log(x)


#: below this volume ratio the compressible solid's -ln J is continued by its second-order Taylor
#: polynomial about it (``_log_continued``): finite and convex for every J, so that Newton can start
#: from a carried state that inverts an element; equilibria stay far above it
LOG_FLOOR = 1e-3


def _log_continued(j, floor: float = LOG_FLOOR):
    """ln J for J >= ``floor``; below, ln a + (J - a)/a - (J - a)^2/(2 a^2) (a = ``floor``): the same
    value, slope and curvature at a, finite for J <= 0."""
    if isinstance(j, (int, float, np.ndarray, np.floating)):
        j = np.asarray(j, dtype=float)
        below = np.minimum(j - floor, 0.0)
        return np.log(np.maximum(j, floor)) + below / floor - below**2 / (2.0 * floor**2)
    import ngsolve as ngs

    below = ngs.IfPos(j - floor, 0.0, j - floor)
    return ngs.log(ngs.IfPos(j - floor, j, floor)) + below / floor - below * below / (2.0 * floor**2)


class PlaneStrain(NamedTuple):
    """The homogeneous plane-strain compression x = stretch X, y = stretch_y Y (lambda_3 = 1) with
    sigma_yy = 0: the block without a crease. Stresses in mu, energy per unit reference volume."""

    stretch: float
    stretch_y: float
    pressure: float  # the solid pressure p of the mixed form
    stress_xx: float  # Cauchy sigma_xx (compressive negative)
    energy_density: float


class Incompressible:
    """Mixed density ``W(I1, I2) - p (J - 1)``; sigma = 2 (W_1 + I1 W_2) b - 2 W_2 b^2 - p I (J = 1)."""

    mu: float
    volume_floor: ClassVar[float | None] = None  # W(I1, I2) has no barrier in J

    def dW_dI2(self, i1, i2, j):
        return 0.0 * i1

    def mixed_density(self, i1, i2, j, p):
        return self.energy_density(i1, i2, j) - p * (j - 1.0)

    def stress_coefficients(self, i1, i2, j, p):
        """(a, c, s) of sigma = a b + c b^2 - s I."""
        w2 = self.dW_dI2(i1, i2, j)
        return 2.0 * (self.dW_dI1(i1, i2, j) + i1 * w2), -2.0 * w2, p

    def plane_strain(self, stretch: float) -> PlaneStrain:
        """y = Y/lambda; sigma_yy = 0 fixes p = a lambda^-2 + c lambda^-4."""
        ly = 1.0 / stretch
        i1 = stretch**2 + ly**2 + 1.0  # = I2 in incompressible plane strain
        a, c, _ = self.stress_coefficients(i1, i1, 1.0, 0.0)
        p = a * ly**2 + c * ly**4
        return PlaneStrain(stretch, ly, p, a * stretch**2 + c * stretch**4 - p, self.energy_density(i1, i1, 1.0))


@dataclass(frozen=True, kw_only=True)
class NeoHookean(Incompressible):
    """Incompressible neo-Hookean solid, W = (mu/2)(I1 - 3): sigma = mu b - p I (paper eq. (nH))."""

    mu: float = 1.0

    def energy_density(self, i1, i2, j):
        return 0.5 * self.mu * (i1 - 3.0)

    def dW_dI1(self, i1, i2, j):
        return 0.5 * self.mu + 0.0 * i1


@dataclass(frozen=True, kw_only=True)
class Gent(Incompressible):
    """Incompressible Gent solid, W = -(mu J_m / 2) ln(1 - (I1 - 3)/J_m) (Gent 1996).

    Strain-stiffening: the chains lock at I1 - 3 = J_m; neo-Hookean as J_m -> infinity.
    """

    mu: float = 1.0
    jm: float = 20.0  # J_m, the locking value of I1 - 3

    def __post_init__(self) -> None:
        if not (math.isfinite(self.jm) and self.jm > 0):
            raise ValueError(f"Gent J_m must be > 0 (got {self.jm})")

    def energy_density(self, i1, i2, j):
        """Infinite (NaN for NGSolve) at and beyond locking."""
        return -0.5 * self.mu * self.jm * _log(1.0 - (i1 - 3.0) / self.jm)

    def dW_dI1(self, i1, i2, j):
        return 0.5 * self.mu / (1.0 - (i1 - 3.0) / self.jm)


@dataclass(frozen=True, kw_only=True)
class MooneyRivlin(Incompressible):
    """Incompressible Mooney-Rivlin solid, W = C1 (I1 - 3) + C2 (I2 - 3), C1 + C2 = mu/2.

    ``fraction`` = C2 / (C1 + C2) in [0, 1); neo-Hookean at 0. In incompressible plane strain I2 = I1, so
    the energy, the displacements and the in-plane deviatoric stress are the neo-Hookean ones for every
    fraction; only p (by 2 C2 = fraction mu) and sigma_zz differ. Axisymmetric states do differ.
    """

    mu: float = 1.0
    fraction: float = 0.2

    def __post_init__(self) -> None:
        if not (math.isfinite(self.fraction) and 0.0 <= self.fraction < 1.0):
            raise ValueError(f"Mooney-Rivlin C2 fraction must be in [0, 1) (got {self.fraction})")

    @property
    def c1(self) -> float:
        return 0.5 * self.mu * (1.0 - self.fraction)

    @property
    def c2(self) -> float:
        return 0.5 * self.mu * self.fraction

    def energy_density(self, i1, i2, j):
        return self.c1 * (i1 - 3.0) + self.c2 * (i2 - 3.0)

    def dW_dI1(self, i1, i2, j):
        return self.c1 + 0.0 * i1

    def dW_dI2(self, i1, i2, j):
        return self.c2 + 0.0 * i1


@dataclass(frozen=True, kw_only=True)
class CompressibleNeoHookean:
    """Compressible neo-Hookean solid, W = mu/2 (I1 - 3 - 2 ln J) + Lambda/2 (J - 1)^2, mixed form.

    ``bulk_modulus`` K is the small-strain bulk modulus (units of mu), Lambda = K - 2 mu/3 the Lame
    modulus (K > 2 mu/3: Poisson's ratio nu = (3K - 2mu)/(2(3K + mu)) > 0). Perturbed Lagrangian in the
    shifted pressure q = p - mu: ``mu/2 (I1 - 3) - mu ln J - q (J - 1) - q^2/(2 Lambda)``; K = inf
    (compliance 0) imposes J = 1, and then differs from the neo-Hookean mixed density by
    mu (J - 1 - ln J) = O((J - 1)^2) only, zero on every isochoric state. Cauchy stress
    sigma = (mu/J)(b - I) - q I.
    """

    mu: float = 1.0
    bulk_modulus: float = 100.0
    #: -ln J is continued below this J (``_log_continued``): an equilibrium must lie above it
    volume_floor: ClassVar[float] = LOG_FLOOR

    def __post_init__(self) -> None:
        if not (self.bulk_modulus > 2.0 * self.mu / 3.0):  # also refuses NaN; inf is incompressible
            raise ValueError(f"bulk modulus K must be > 2 mu/3 (got {self.bulk_modulus})")

    @property
    def compliance(self) -> float:
        """1/Lambda (0 for K = inf)."""
        return 0.0 if math.isinf(self.bulk_modulus) else 1.0 / (self.bulk_modulus - 2.0 * self.mu / 3.0)

    def energy_density(self, i1, i2, j):
        """The eliminated density (infinite for J != 1 when K = inf)."""
        lame = math.inf if self.compliance == 0.0 else 1.0 / self.compliance
        return 0.5 * self.mu * (i1 - 3.0 - 2.0 * _log_continued(j)) + 0.5 * lame * (j - 1.0) ** 2

    def mixed_density(self, i1, i2, j, p):
        q = p - self.mu
        return (0.5 * self.mu * (i1 - 3.0) - self.mu * _log_continued(j) - q * (j - 1.0)
                - 0.5 * self.compliance * q * q)

    def stress_coefficients(self, i1, i2, j, p):
        return self.mu / j, 0.0 * i1, p - self.mu + self.mu / j

    def plane_strain(self, stretch: float) -> PlaneStrain:
        """sigma_yy = 0: (mu + Lambda lambda^2) l^2 - Lambda lambda l - mu = 0 for l = stretch_y (a
        stretch or an array of them, as the incompressible solids take)."""
        lam, mu, comp = np.asarray(stretch, dtype=float), self.mu, self.compliance
        # the quadratic times 1/Lambda, so that K = inf gives l = 1/lambda
        qa, qb, qc = mu * comp + lam**2, -lam, -mu * comp
        ly = (-qb + np.sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa)
        j = lam * ly
        q = mu * (ly**2 - 1.0) / j  # sigma_yy = (mu/J)(l^2 - 1) - q = 0
        w = 0.5 * mu * (lam**2 + ly**2 - 2.0 - 2.0 * np.log(j)) + 0.5 * comp * q * q
        out = (lam, ly, q + mu, mu * (lam**2 - 1.0) / j - q, w)
        return PlaneStrain(*(float(v) for v in out) if lam.ndim == 0 else out)


Material = Union[NeoHookean, Gent, MooneyRivlin, CompressibleNeoHookean]

MATERIALS = ("neo-hookean", "gent", "mooney-rivlin", "compressible-neo-hookean")


def make_material(name: str, mu: float = 1.0, *, jm: float | None = None, fraction: float | None = None,
                  bulk_modulus: float | None = None) -> Material:
    """The material called ``name`` (one of ``MATERIALS``) with its parameter."""
    if name == "neo-hookean":
        return NeoHookean(mu=mu)
    if name == "gent":
        if jm is None:
            raise ValueError("the Gent material needs J_m (--gent-jm)")
        return Gent(mu=mu, jm=jm)
    if name == "mooney-rivlin":
        return MooneyRivlin(mu=mu, fraction=0.2 if fraction is None else fraction)
    if name == "compressible-neo-hookean":
        if bulk_modulus is None:
            raise ValueError("the compressible neo-Hookean material needs K (--bulk-modulus)")
        return CompressibleNeoHookean(mu=mu, bulk_modulus=bulk_modulus)
    raise ValueError(f"material must be one of {', '.join(MATERIALS)} (got {name!r})")


def mixed_energy_density(material: Material, i1, i2, j, p):
    """The material's mixed density (units of mu), e.g. W(I1, I2) - p (J - 1)."""
    return material.mixed_density(i1, i2, j, p)


@dataclass(frozen=True, kw_only=True)
class MaterialChoice(Config):
    """The solid of a scenario and its parameter, declared once for every command."""

    material: str = param("neo-hookean", "the solid: neo-hookean (the paper), gent (strain-stiffening), "
                          "mooney-rivlin or compressible-neo-hookean", choices=MATERIALS)
    gent_jm: float | None = param(None, "Gent locking value J_m of I1 - 3 (with --material gent)", gt=0)
    mooney_fraction: float | None = param(None, "Mooney-Rivlin C2/(C1 + C2), W = C1 (I1 - 3) + C2 (I2 - 3) "
                                          "with C1 + C2 = mu/2 (with --material mooney-rivlin; default 0.2)",
                                          ge=0, lt=1)
    bulk_modulus: float | None = param(None, "small-strain bulk modulus K of the compressible neo-Hookean "
                                       "solid (with --material compressible-neo-hookean)", unit="mu",
                                       gt=2.0 / 3.0)

    def check_material(self) -> None:
        """Each material's parameter is given with it, and only with it (one-line ``ConfigError``)."""
        for option, owner, required in (("gent-jm", "gent", True), ("mooney-fraction", "mooney-rivlin", False),
                                        ("bulk-modulus", "compressible-neo-hookean", True)):
            value = getattr(self, option.replace("-", "_"))
            if self.material == owner:
                spec = type(self).__dataclass_fields__[option.replace("-", "_")].metadata["spec"]
                need(value is not None or not required, option,
                      f"{spec.allowed()} for --material {owner}", value)
            else:
                need(value is None, option, f"unset unless --material {owner}", value)

    def material_summary(self) -> dict:
        """The solid and the parameter it was made with (a default included), for a summary.json."""
        solid = self.solid
        return {"material": self.material, "gent_jm": getattr(solid, "jm", None),
                "mooney_fraction": getattr(solid, "fraction", None),
                "bulk_modulus": getattr(solid, "bulk_modulus", None)}

    @property
    def solid(self) -> Material:
        """The strain energy, in units of mu."""
        return make_material(self.material, mu=1.0, jm=self.gent_jm, fraction=self.mooney_fraction,
                             bulk_modulus=self.bulk_modulus)
