"""Inputs of ``crease cycle`` (laboratory units, as ``crease furrow``), validated once.

The default is the plane-strain slab over an inclusion of R/ell = 2 (R = 4.8 mm, ell = 2.4 mm,
mu = 1 kPa) whose wall carries a tension of 0.2 N/m, so that the inclusion wall stays smooth and the
stable furrow ends at its minimum of V rather than by the wall creasing first. The free surface carries
no surface tension: the crease of the paper (a sharp fold T, a cusp at C, the Signorini end of contact
K = 0) exists only then; a surface tension pulls the fold's two ends as point forces of 2 gamma (docs).
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import TYPE_CHECKING, Any

from crease.errors import ConfigError
from crease.params import param
from crease.scenarios.furrow.config import InclusionSample

if TYPE_CHECKING:
    from crease.geometry.grading import FoldGrading

#: a fold of the free surface closer to the axis than this (ell), with the tip compressed beyond the
#: creasing threshold, is the furrow's tip creasing while V still falls: the stable furrow ends at the
#: last state before it (as at a loss of stability)
TIP_FOLD = 0.01


def tip_creased(fold_x: float | None, tip_stretch: float) -> bool:
    """A surface fold at ``fold_x`` (ell from the axis) is the tip creasing: within ``TIP_FOLD`` of the
    axis, the tip's surface stretch of the last state before it below the flat surface's creasing
    threshold (a fold at a tip less compressed is a failure of the mesh)."""
    from crease.scenarios.block.config import VANISHING_STRETCH

    return fold_x is not None and fold_x < TIP_FOLD and tip_stretch < VANISHING_STRETCH


@dataclass(frozen=True, kw_only=True)
class CycleConfig(InclusionSample):
    """Inputs of ``crease cycle`` (each field's unit in its declaration)."""

    geometry: str = param("plane", "plane strain; the crease breaks the axisymmetry, so axisym is refused",
                          choices=("plane", "axisym"))
    radius: float = param(4.8, "inclusion radius R", unit="mm", gt=0)
    surface_tension: float = param(0.0, "surface tension of the free surface (must be 0: see the docs)",
                                   unit="N/m", ge=0)
    wall_tension: float = param(0.2, "tension of the inclusion wall (gel-liquid)", unit="N/m", ge=0)
    tip_size: float = param(1e-4, "furrow mesh: element size at the tip", unit="ell", ge=1e-7, le=0.1)
    surface_size: float = param(0.004, "furrow mesh: element size along the surface near the axis", unit="ell",
                                le=0.5)
    refine_width: float = param(1.0, "furrow mesh: width of the refined surface band", unit="ell", gt=0)
    max_step: float = param(0.04, "furrow: largest step of V/V0 (scaled to the tip control after the first)",
                            gt=0, lt=1)
    seed_fold_length: float = param(0.03, "reference length X_C of the first crease (seeded from the furrow)",
                                    unit="ell", gt=0, le=0.2)
    seed_tip_stretch: float = param(0.72, "the crease is seeded on the last furrow state whose surface "
                                    "stretch at the tip is above this (less compressed than the creasing "
                                    "threshold of a flat surface, 0.65)", gt=0.6, lt=1)
    final_volume: float = param(0.425, "deflate on the crease branch down to this V/V0 (if below d_b's)",
                                gt=0, lt=1)
    min_fold_length: float = param(0.004, "re-inflate on the crease branch until L falls below this",
                                   unit="ell", gt=0, le=0.05)
    fold_step: float = param(0.2, "relative step of X_C along the crease branch", gt=0, le=0.5)
    crease_layer_size: float = param(0.1, "crease meshes: element size in the layer under the surface near "
                                     "the fold (the resolution of the crease's far field; the seed is pushed "
                                     "onto the axis in one of 0.05 at most)", unit="X_C", ge=0.01, le=0.2)
    refined_size: float = param(1e-6, "element size at C and T of the refined crease at d_b (the cusp fit)",
                                unit="X_C", ge=1e-9, le=1e-2)

    def check(self) -> None:
        if self.geometry != "plane":
            raise ConfigError("--geometry must be plane: the crease is essentially two-dimensional and breaks "
                              "the axisymmetry (the paper), so crease cycle is not simulated axisymmetric")
        if self.surface_tension != 0.0:
            raise ConfigError("--surface-tension must be 0 for crease cycle: the paper's crease (a sharp fold "
                              "T with K = 0 at C) has no surface tension; a tension pulls T and C as point "
                              "forces of 2 gamma (docs/cycle.md)")
        self.check_sample()
        if not self.min_fold_length < self.seed_fold_length:
            raise ConfigError(f"--min-fold-length must be below --seed-fold-length = {self.seed_fold_length:g} ell "
                              f"(got {self.min_fold_length})")

    @property
    def crease_grading(self) -> "FoldGrading":
        """The mesh grading of the crease branch's meshes (units of X_C; C and T at the coarse sizes)."""
        from crease.geometry.grading import FoldGrading
        from crease.scenarios.furrow.crease import COARSE_CUSP, COARSE_TIP

        return FoldGrading(tip_size=COARSE_TIP, cusp_size=COARSE_CUSP, max_size=0.5, layer_size=self.crease_layer_size)

    @classmethod
    def with_overrides(cls, **values: Any) -> "CycleConfig":
        known = {f.name for f in fields(cls)}
        unknown = set(values) - known
        if unknown:
            raise ConfigError(f"unknown cycle parameter(s): {sorted(unknown)}")
        cfg = cls(**{k: v for k, v in values.items() if v is not None})
        cfg.validate()
        return cfg
