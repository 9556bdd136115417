"""Inputs of ``crease fold`` (the compressed block): one frozen dataclass, validated once.

Lengths in units of the block size H, stresses in mu.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from crease.errors import ConfigError

# lambda_0 of the fold-length law L = c sqrt(H (lambda_0 - lambda)), the stretch at which the crease
# vanishes (measured: 0.64742-0.64752 over L = 0.0025-0.043 H, docs/crease.md); the predictor of
# rescaled_crease and the check of a requested stretch use it
VANISHING_STRETCH = 0.6474


@dataclass(frozen=True, kw_only=True)
class CreaseConfig:
    """Inputs of ``crease fold`` (lengths in units of H, the block size; stresses in mu).

    Exactly one of ``stretch`` (the compression lambda, in (0, 1]), ``fold_length`` (L/H in (0, 0.1]) or
    ``stretch_range`` ((start, stop, n), a sweep along the crease branch) is given; ``fold_length`` is
    the default (H/320, the paper's Fig. 4 block, see crease.scenarios.block.job).
    """

    stretch: float | None = None
    fold_length: float | None = None
    stretch_range: tuple[float, float, int] | None = None
    tip_size: float = 1e-6  # element size at T, units of the reference fold length X_C
    cusp_size: float = 1e-6  # element size at C, units of X_C
    seed_stretch: float = 0.75

    def validate(self) -> None:
        given = [k for k in ("stretch", "fold_length", "stretch_range") if getattr(self, k) is not None]
        if len(given) > 1:
            raise ConfigError(f"give only one of --stretch, --fold-length, --stretch-range (got {', '.join(given)})")

        def stretch_ok(v, name):
            if not (isinstance(v, (int, float)) and math.isfinite(v) and 0.0 < v <= 1.0):
                raise ConfigError(f"{name} must be in (0, 1] (got {v})")

        def no_crease(v, name):
            if v >= VANISHING_STRETCH:
                raise ConfigError(f"{name}: no equilibrium crease at lambda >= {VANISHING_STRETCH} (the crease "
                                  f"vanishes at lambda_0 = {VANISHING_STRETCH}; got {v})")

        if self.stretch is not None:
            stretch_ok(self.stretch, "--stretch")
            no_crease(self.stretch, "--stretch")
        if self.fold_length is not None:
            v = self.fold_length
            if not (isinstance(v, (int, float)) and math.isfinite(v) and 0.0 < v <= 0.1):
                raise ConfigError(f"--fold-length must be in (0, 0.1] (units of H, at most H/10) (got {v})")
        if self.stretch_range is not None:
            a, b, n = self.stretch_range
            stretch_ok(a, "--stretch-range START")
            stretch_ok(b, "--stretch-range STOP")
            no_crease(max(a, b), "--stretch-range")
            if not (isinstance(n, int) and n >= 2):
                raise ConfigError(f"--stretch-range N must be an integer >= 2 (got {n})")
        for name, v, lo, hi in (("--tip-size", self.tip_size, 1e-9, 0.1), ("--cusp-size", self.cusp_size, 1e-9, 0.1)):
            if not (isinstance(v, (int, float)) and math.isfinite(v) and lo <= v <= hi):
                raise ConfigError(f"{name} must be in [{lo:g}, {hi:g}] (units of the reference fold length) (got {v})")

    def to_dict(self) -> dict:
        d = asdict(self)
        if d["stretch_range"] is not None:
            d["stretch_range"] = list(d["stretch_range"])
        return d


