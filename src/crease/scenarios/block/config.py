"""Inputs of ``crease fold`` (the compressed block): one frozen dataclass, validated once.

Lengths in units of the block size H, stresses in mu.
"""

from __future__ import annotations

from dataclasses import dataclass

from crease.errors import ConfigError
from crease.fe.materials import MaterialChoice
from crease.params import param

# lambda_0 of the fold-length law L = c sqrt(H (lambda_0 - lambda)), the stretch at which the crease
# vanishes (measured: 0.64742-0.64752 over L = 0.0025-0.043 H, docs/crease.md); the predictor of
# rescaled_crease and the check of a requested stretch use it
VANISHING_STRETCH = 0.6474


@dataclass(frozen=True, kw_only=True)
class CreaseConfig(MaterialChoice):
    """Inputs of ``crease fold`` (lengths in units of H, the block size; stresses in mu).

    Exactly one of ``stretch``, ``fold_length`` or ``stretch_range`` (a sweep along the crease branch)
    is given; none means ``fold_length`` = H/320, the paper's Fig. 4 block.
    """

    stretch: float | None = param(None, "compression lambda; the fold length follows", gt=0, le=1)
    fold_length: float | None = param(None, "fold length L", unit="H", gt=0, le=0.1)
    stretch_range: tuple[float, float, int] | None = param(
        None, "START STOP N: a sweep of N creases along the branch, lambda from START to STOP")
    tip_size: float = param(1e-6, "element size at the fold tip T", unit="X_C", ge=1e-9, le=0.1)
    cusp_size: float = param(1e-6, "element size at C, the end of the contact", unit="X_C", ge=1e-9, le=0.1)
    adhesion: float = param(0.0, "work of adhesion w of the faces in contact, per unit undeformed area of the "
                            "interface (0: no adhesion, the end of contact where K = 0)", unit="mu H", ge=0, le=1)
    block_size: float = param(10.0, "block size H: the length scale of branch.nc and the fields (the "
                              "crease has none of its own)", unit="mm", gt=0)
    modulus: float = param(1000.0, "shear modulus mu: the stress scale of branch.nc and the fields",
                           unit="Pa", gt=0)
    seed_stretch: float = param(0.75, "compression at which the crease is seeded", gt=VANISHING_STRETCH,
                                le=1, cli=False)

    def check(self) -> None:
        self.check_material()
        given = [k for k in ("stretch", "fold_length", "stretch_range") if getattr(self, k) is not None]
        if len(given) > 1:
            raise ConfigError(f"give only one of --stretch, --fold-length, --stretch-range (got "
                              f"{', '.join('--' + g.replace('_', '-') for g in given)})")

        def no_crease(v, name):
            # (adhesion holds creases at smaller compressions: docs/adhesion.md)
            if v >= VANISHING_STRETCH and self.adhesion == 0.0:
                raise ConfigError(f"{name}: no equilibrium crease without adhesion at lambda >= {VANISHING_STRETCH} "
                                  f"(the crease vanishes at lambda_0 = {VANISHING_STRETCH}, a compressible solid's "
                                  f"below it; got {v})")

        if self.stretch is not None:
            no_crease(self.stretch, "--stretch")
        if self.stretch_range is not None:
            a, b, n = self.stretch_range
            for v, name in ((a, "START"), (b, "STOP")):
                if not 0.0 < v <= 1.0:
                    raise ConfigError(f"--stretch-range {name} must be in (0, 1] (got {v})")
            no_crease(max(a, b), "--stretch-range")
            if not (int(n) == n and n >= 2):
                raise ConfigError(f"--stretch-range N must be an integer >= 2 (got {n})")
