"""Configuration of a furrow run: physical inputs in laboratory units, validated once.

Lengths are given in mm, the modulus in Pa and the surface tension in N/m, as on the command line; the
solver works in units of ell (the gap between inclusion and free surface) and mu, and the conversion is
made here, once (``nondimensional``).
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import Any

from crease.errors import ConfigError
from crease.params import need, param
from crease.geometry.inclusion import InclusionDomain
from crease.fe.materials import Material, MaterialChoice

PRESETS: dict[str, dict[str, Any]] = {
    # Paper Fig. 2: axisymmetric cavity, mu = 1 kPa, R = 2.1 mm, ell = 2.4 mm.
    "fig2": dict(geometry="axisym", radius=2.1, gap=2.4, modulus=1000.0),
    # Paper Fig. 2, the 2D version of the experiment.
    "fig2-plane": dict(geometry="plane", radius=2.1, gap=2.4, modulus=1000.0),
    # The sharpening case: a wide plane-strain inclusion (R/ell = 3) whose thin gel cover is pulled in
    # strongly; surface tension gamma/(mu ell) = 0.002 regularises the tip (the surface band is meshed
    # at that length), wall tension 0.04 N/m (water/PDMS) the inclusion wall. Measured: kappa*ell grows
    # to 22 at d/ell = 2.454, where the furrow loses stability (docs/furrow.md); its tip-stretch law is
    # fitted over the steps of 0.02 in V/V0 (scaled to d) that it was measured with.
    "sharpening": dict(geometry="plane", radius=7.2, gap=2.4, modulus=1000.0, surface_tension=0.0048,
                       wall_tension=0.04, tip_size=2e-5, surface_size=0.002, refine_width=1.0,
                       final_volume=0.1, max_curvature=200.0, max_step=0.02),
}


@dataclass(frozen=True, kw_only=True)
class InclusionSample(MaterialChoice):
    """The gel slab over a liquid inclusion, in laboratory units: what every inclusion scenario
    (``crease furrow``, ``crease cycle``) declares alike, its rules and its values in units of ell, mu."""

    geometry: str = param("axisym", "plane strain (2D experiment) or axisymmetric (3D)",
                          choices=("plane", "axisym"))
    radius: float = param(2.1, "inclusion radius R", unit="mm", gt=0)
    gap: float = param(2.4, "gap ell between the inclusion top and the free surface", unit="mm", gt=0)
    modulus: float = param(1000.0, "shear modulus mu", unit="Pa", gt=0)
    surface_tension: float = param(0.0, "surface tension gamma of the free surface (gel-air)", unit="N/m",
                                   ge=0)
    wall_tension: float = param(0.0, "tension of the inclusion wall (gel-liquid)", unit="N/m", ge=0)
    half_width: float = param(15.0, "container half-width", unit="mm", gt=0)
    center_height: float = param(0.0, "height of the inclusion centre above the container bottom",
                                 unit="mm")

    def check_sample(self) -> None:
        """The rules between the sample's fields (one-line ``ConfigError``)."""
        self.check_material()
        # the mesh is built in units of ell: keep the domain within what netgen grades in seconds
        need(0.05 <= self.radius / self.gap <= 50, "radius", f"between 0.05 and 50 gaps ell = {self.gap:g} mm "
             "(R/ell; the paper: 0.4-6)", self.radius)
        need(self.half_width > 1.2 * self.radius, "half-width", f"> 1.2 x radius = {1.2 * self.radius:g} mm",
             self.half_width)
        need(self.half_width <= 100 * self.gap, "half-width", f"at most 100 gaps ell = {100 * self.gap:g} mm "
             "(the mesh is built in units of ell)", self.half_width)
        need(self.gap < self.half_width, "gap", f"smaller than the slab half-width {self.half_width:g} mm",
             self.gap)
        need(self.center_height > -self.radius, "center-height", f"> -radius = {-self.radius:g} mm",
             self.center_height)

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
        return self.solid

    @property
    def wall_tension_nd(self) -> float:
        """gamma_w / (mu ell)."""
        return self.wall_tension / (self.modulus * self.ell)

    @property
    def surface_tension_nd(self) -> float:
        """gamma / (mu ell): the elastocapillary length in units of ell."""
        return self.surface_tension / (self.modulus * self.ell)


@dataclass(frozen=True, kw_only=True)
class FurrowConfig(InclusionSample):
    """Inputs of ``crease furrow``, in laboratory units (each field's unit in its declaration)."""

    inclusion: str = param("liquid", "the inclusion: liquid (uniform pressure, prescribed volume) or "
                           "contracting (its wall driven to a shrunk copy of itself)",
                           choices=("liquid", "contracting"))
    tip_size: float = param(1e-3, "element size at the tip", unit="ell", ge=1e-7, le=0.1)
    surface_size: float = param(0.01, "element size along the surface near the axis", unit="ell", le=0.5)
    refine_width: float = param(0.5, "width of the refined surface band", unit="ell", gt=0)
    surface_layer: float = param(0.0, "depth of an isotropic layer under that band (0: refined edge "
                                 "only)", unit="ell", ge=0, lt=0.5)
    max_curvature: float = param(1e3, "stop when kappa*ell reaches this", gt=0)
    final_volume: float = param(0.05, "stop when V/V0 reaches this", gt=0, lt=1)
    initial_step: float = param(0.02, "first decrement of V/V0", gt=0, lt=1)
    max_step: float = param(0.06, "largest decrement of V/V0 per step (in the control's units once "
                            "the branch is followed in d or the tip stretch)", gt=0, lt=1)
    min_step: float = param(1e-6, "smallest step before the run stops", gt=0, lt=1)
    max_steps: int = param(2000, "step budget", gt=0)
    follow_unstable: bool = param(False, "go on along the branch past a loss of stability",
                                  flag="--follow-unstable/--stop-on-instability")
    control: str = param("deflection", "liquid inclusion, after its first volume step: follow the branch "
                         "in the tip deflection d (deflection) or in the surface stretch next to the tip "
                         "(tip, passes the turning points of d and V)", choices=("deflection", "tip"))
    order: int = param(2, "displacement order (the pressure one lower: Taylor-Hood)", choices=(2, 3))
    preset: str | None = param(None, "named configuration", choices=tuple(PRESETS), cli=False)

    # --- construction -------------------------------------------------------------------------
    @classmethod
    def from_preset(cls, name: str | None = "fig2", **overrides: Any) -> "FurrowConfig":
        """A preset with overrides (``None`` values are ignored); validated."""
        base: dict[str, Any] = {}
        if name is not None:
            if name not in PRESETS:
                raise ConfigError(f"--preset must be one of {', '.join(PRESETS)} (got '{name}')")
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

    # --- rules between fields -----------------------------------------------------------------
    def check(self) -> None:
        self.check_sample()
        need(self.inclusion == "liquid" or self.control == "deflection", "control",
             "deflection with --inclusion contracting (its wall is driven: there is no volume to turn "
             "into an unknown)", self.control)
        need(self.surface_size >= self.tip_size, "surface-size", f"in [tip-size = {self.tip_size:g}, 0.5] "
             "(units of ell)", self.surface_size)
        need(self.refine_width <= 0.5 * self.half_width / self.gap, "refine-width",
             f"in (0, half-width/2 = {0.5 * self.half_width / self.gap:g}] (units of ell)", self.refine_width)
        need(self.min_step <= self.max_step, "min-step", f"in (0, max-step = {self.max_step:g}]", self.min_step)
