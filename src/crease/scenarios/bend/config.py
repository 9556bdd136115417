"""Inputs of ``crease bend`` (the bent block): one frozen dataclass, validated once.

Lengths in units of the block's thickness H, stresses in mu.
"""

from __future__ import annotations

from dataclasses import dataclass

from crease.errors import ConfigError
from crease.fe.materials import MaterialChoice
from crease.geometry.grading import FoldGrading
from crease.params import param

#: the longest fold of the branch (units of H): the block crease's limit (``crease fold --fold-length``)
MAX_FOLD_LENGTH = 0.1


@dataclass(frozen=True, kw_only=True)
class BendConfig(MaterialChoice):
    """Inputs of ``crease bend`` (lengths in units of H, the block's thickness; stresses in mu).

    The bent branch is the equilibrium creases of the fold lengths ``fold_lengths`` (START STOP N,
    equally spaced in log L); the last (the shortest, unless START > STOP) is refined at C and T for
    the cusp."""

    fold_lengths: tuple[float, float, int] = param(
        (0.012, 0.005, 4), "START STOP N: the fold lengths L of the bent branch (N from START to STOP, "
        "equally spaced in log L); the last one is refined at C and T", unit="H")
    half_length: float = param(0.5, "half length W of the block (the end section at X = W)", unit="H",
                               ge=0.5, le=4.0)
    tip_size: float = param(1e-4, "element size at the fold tip T of the refined crease", unit="X_C", ge=1e-9,
                            le=1e-3)
    cusp_size: float = param(1e-4, "element size at C of the refined crease", unit="X_C", ge=1e-9, le=1e-2)
    mesh_scale: float = param(1.0, "every element size of the mesh but those at C and T of the branch's "
                              "creases (the surface layer, the fold, the bulk) times this factor", ge=0.25, le=2.0)
    block_size: float = param(10.0, "block thickness H: the length scale of branch.nc and the fields",
                              unit="mm", gt=0)
    modulus: float = param(1000.0, "shear modulus mu: the stress scale of branch.nc and the fields",
                           unit="Pa", gt=0)

    def check(self) -> None:
        self.check_material()
        a, b, n = self.fold_lengths
        for v, name in ((a, "START"), (b, "STOP")):
            if not 0.0 < v <= MAX_FOLD_LENGTH:
                raise ConfigError(f"--fold-lengths {name} must be in (0, {MAX_FOLD_LENGTH:g}] H (got {v:g})")
        if not (int(n) == n and 2 <= n <= 40):
            raise ConfigError(f"--fold-lengths N must be an integer in [2, 40] (got {n:g})")
        if a == b:
            raise ConfigError(f"--fold-lengths START and STOP must differ (got {a:g} twice)")

    def grading(self) -> FoldGrading:
        """The mesh sizes of the branch's creases (C and T as the block's branch: 1e-2 and 1e-3 X_C)."""
        base = FoldGrading()
        f = self.mesh_scale
        return FoldGrading(fold_size=base.fold_size * f, layer_size=base.layer_size * f,
                           max_size=base.max_size * f)
