"""Configuration of a furrow run: physical inputs in laboratory units, validated once.

Lengths are given in mm, the modulus in Pa and the surface tension in N/m, as on the command line; the
solver works in units of ell (the gap between inclusion and free surface) and mu, and the conversion is
made here, once (``nondimensional``).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields, replace
from typing import Any, Literal

from crease.errors import ConfigError
from crease.geometry.inclusion import InclusionDomain
from crease.fe.materials import Material, make_material

PRESETS: dict[str, dict[str, Any]] = {
    # Paper Fig. 2: axisymmetric cavity, mu = 1 kPa, R = 2.1 mm, ell = 2.4 mm.
    "fig2": dict(geometry="axisym", radius=2.1, gap=2.4, modulus=1000.0),
    # Paper Fig. 2, the 2D version of the experiment.
    "fig2-plane": dict(geometry="plane", radius=2.1, gap=2.4, modulus=1000.0),
    # The sharpening case: a wide plane-strain inclusion (R/ell = 3) whose thin gel cover is pulled in
    # strongly; surface tension gamma/(mu ell) = 0.002 regularises the tip (the surface band is meshed
    # at that length), wall tension 0.04 N/m (water/PDMS) the inclusion wall. Measured: kappa*ell grows
    # to 22 at d/ell = 2.454, where the furrow loses stability (docs/furrow.md).
    "sharpening": dict(geometry="plane", radius=7.2, gap=2.4, modulus=1000.0, surface_tension=0.0048,
                       wall_tension=0.04, tip_size=2e-5, surface_size=0.002, refine_width=1.0,
                       final_volume=0.1, max_curvature=200.0),
}


@dataclass(frozen=True, kw_only=True)
class FurrowConfig:
    """Inputs of ``crease furrow`` (units in the field names' docs)."""

    geometry: Literal["plane", "axisym"] = "axisym"
    inclusion: Literal["liquid", "contracting"] = "liquid"
    # the gel: "neo-hookean" (the paper) or "gent", strain-stiffening with locking at I1 - 3 = gent_jm
    material: Literal["neo-hookean", "gent"] = "neo-hookean"
    gent_jm: float | None = None  # J_m of the Gent material (dimensionless)
    radius: float = 2.1  # R [mm]
    gap: float = 2.4  # ell [mm]
    modulus: float = 1000.0  # mu [Pa]
    surface_tension: float = 0.0  # gamma [N/m], gel-air
    wall_tension: float = 0.0  # gamma_w [N/m], gel-liquid on the inclusion wall
    half_width: float = 15.0  # container half-width [mm]
    center_height: float = 0.0  # inclusion centre above the bottom [mm]
    tip_size: float = 1e-3  # element size at the tip [ell]
    surface_size: float = 0.01  # element size along the surface near the axis [ell]
    refine_width: float = 0.5  # width of that refined surface band [ell]
    surface_layer: float = 0.0  # depth of an isotropic layer under that band [ell]; 0: refined edge only
    max_curvature: float = 1e3  # stop when kappa * ell reaches it
    final_volume: float = 0.05  # stop when V / V0 reaches it
    initial_step: float = 0.02  # first decrement of V / V0
    max_step: float = 0.02
    min_step: float = 1e-6
    max_steps: int = 2000
    follow_unstable: bool = False  # go on past a loss of stability (recorded in the summary)
    # the liquid inclusion after its first volume step: tip deflection d prescribed, or the stretch of
    # the surface next to the tip ("tip": passes the turning points of d and V near the Biot stretch)
    control: Literal["deflection", "tip"] = "deflection"
    order: int = 2  # displacement order (pressure one lower: Taylor-Hood)
    preset: str | None = None

    # --- construction -------------------------------------------------------------------------
    @classmethod
    def from_preset(cls, name: str | None = "fig2", **overrides: Any) -> "FurrowConfig":
        """A preset with overrides (``None`` values are ignored); validated."""
        base: dict[str, Any] = {}
        if name is not None:
            if name not in PRESETS:
                raise ConfigError(f"--preset must be one of {sorted(PRESETS)} (got '{name}')")
            base = dict(PRESETS[name], preset=name)
        base.update({k: v for k, v in overrides.items() if v is not None})
        known = {f.name for f in fields(cls)}
        unknown = set(base) - known
        if unknown:
            raise ConfigError(f"unknown furrow parameter(s): {sorted(unknown)}")
        cfg = cls(**base)
        cfg.validate()
        return cfg

    def replace(self, **changes: Any) -> "FurrowConfig":
        cfg = replace(self, **changes)
        cfg.validate()
        return cfg

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    # --- validation ---------------------------------------------------------------------------
    def validate(self) -> None:
        def need(cond: bool, option: str, allowed: str, value: Any) -> None:
            if not cond:
                raise ConfigError(f"--{option} must be {allowed} (got {value})")

        finite = lambda v: isinstance(v, (int, float)) and math.isfinite(v)  # noqa: E731
        need(self.geometry in ("plane", "axisym"), "geometry", "'plane' or 'axisym'", self.geometry)
        need(self.inclusion in ("liquid", "contracting"), "inclusion", "'liquid' or 'contracting'",
             self.inclusion)
        need(self.material in ("neo-hookean", "gent"), "material", "'neo-hookean' or 'gent'", self.material)
        if self.material == "gent":
            need(self.gent_jm is not None and finite(self.gent_jm) and self.gent_jm > 0, "gent-jm",
                 "> 0 for the Gent material", self.gent_jm)
        else:
            need(self.gent_jm is None, "gent-jm", "unset unless --material gent", self.gent_jm)
        need(self.control in ("deflection", "tip"), "control", "'deflection' or 'tip'", self.control)
        need(finite(self.radius) and self.radius > 0, "radius", "> 0 mm", self.radius)
        need(finite(self.gap) and self.gap > 0, "gap", "> 0 mm", self.gap)
        need(finite(self.modulus) and self.modulus > 0, "modulus", "> 0 Pa", self.modulus)
        need(finite(self.surface_tension) and self.surface_tension >= 0, "surface-tension", ">= 0 N/m",
             self.surface_tension)
        need(finite(self.wall_tension) and self.wall_tension >= 0, "wall-tension", ">= 0 N/m",
             self.wall_tension)
        need(finite(self.half_width) and self.half_width > 1.2 * self.radius, "half-width",
             f"> 1.2 x radius = {1.2 * self.radius:g} mm", self.half_width)
        need(self.gap < self.half_width, "gap", f"smaller than the slab half-width {self.half_width:g} mm",
             self.gap)
        need(finite(self.center_height) and self.center_height > -self.radius, "center-height",
             f"> -radius = {-self.radius:g} mm", self.center_height)
        need(finite(self.tip_size) and 1e-7 <= self.tip_size <= 0.1, "tip-size", "in [1e-7, 0.1] (units of ell)",
             self.tip_size)
        need(finite(self.surface_size) and self.tip_size <= self.surface_size <= 0.5, "surface-size",
             "in [tip-size, 0.5] (units of ell)", self.surface_size)
        need(finite(self.max_curvature) and self.max_curvature > 0, "max-curvature", "> 0 (kappa*ell)",
             self.max_curvature)
        need(finite(self.final_volume) and 0 < self.final_volume < 1, "final-volume", "in (0, 1)",
             self.final_volume)
        need(finite(self.max_step) and 0 < self.max_step < 1, "max-step", "in (0, 1)", self.max_step)
        need(0 < self.min_step <= self.max_step, "min-step", f"in (0, max-step = {self.max_step:g}]",
             self.min_step)
        need(finite(self.surface_layer) and 0 <= self.surface_layer < 0.5,
             "surface-layer", "in [0, 0.5) (units of ell; 0 for none)", self.surface_layer)
        need(finite(self.refine_width) and 0 < self.refine_width <= 0.5 * self.half_width / self.gap,
             "refine-width", f"in (0, half-width/2 = {0.5 * self.half_width / self.gap:g}] (units of ell)",
             self.refine_width)
        need(isinstance(self.max_steps, int) and self.max_steps > 0, "max-steps", "a positive integer",
             self.max_steps)
        need(self.order in (2, 3), "order", "2 or 3", self.order)

    # --- derived, in units of ell and mu -----------------------------------------------------
    @property
    def ell(self) -> float:
        """The length unit ell [m]."""
        return self.gap * 1e-3

    @property
    def domain(self) -> InclusionDomain:
        return InclusionDomain(radius=self.radius / self.gap, center_height=self.center_height / self.gap,
                               half_width=self.half_width / self.gap)

    @property
    def gel(self) -> "Material":
        """The strain energy, in units of mu."""
        return make_material(self.material, mu=1.0, jm=self.gent_jm)

    @property
    def wall_tension_nd(self) -> float:
        """gamma_w / (mu ell)."""
        return self.wall_tension / (self.modulus * self.ell)

    @property
    def surface_tension_nd(self) -> float:
        """gamma / (mu ell): the elastocapillary length in units of ell."""
        return self.surface_tension / (self.modulus * self.ell)
