"""The energy functional of the inclusion scenario: material + surface tension + volume constraint.

Unknowns (all in units of ell and mu): displacement (u_x, u_y) in P2, solid pressure p in P1
(Taylor-Hood, inf-sup stable), and the inclusion pressure P, a single number on the inclusion wall.
The stationary points of the Lagrangian

    L = int [W(I1) - p (J - 1)] dV + gamma int da  -  P (V(u) - V_target)

are the equilibria: P is the Lagrange multiplier of the prescribed inclusion volume, equal to the
inclusion pressure minus atmospheric (positive when it pushes the wall outwards). Residual and tangent
come from NGSolve's automatic differentiation of L (``Variation``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import ngsolve as ngs

from crease.fe.body import Body
from crease.fe.energy import deformed_line_element, enclosed_volume_density
from crease.fe.kinematics import Geometry, cofactor, in_plane_gradient
from crease.fe.materials import Material, NeoHookean
from crease.fe.newton import set_boundary_values
from crease.geometry.inclusion import InclusionDomain

InclusionModelName = Literal["liquid", "contracting"]


@dataclass
class InclusionModel:
    """Spaces, Lagrangian and monitors for one mesh of the inclusion slab.

    ``inclusion="liquid"``: uniform pressure, prescribed volume (the experiment).
    ``inclusion="contracting"``: the wall is displaced to a uniformly shrunk copy of itself,
    u = (s - 1)(X - X_c) with X_c the inclusion centre; s is the load and no pressure unknown is
    used. It removes the wall's own creasing instability (see docs/furrow.md). The container bottom
    is then frictionless (u_y = 0), so that the foot of the wall can move inwards.
    """

    mesh: ngs.Mesh
    domain: InclusionDomain
    geometry: Geometry = "plane"
    surface_tension: float = 0.0  # gamma / (mu ell), gel-air on the free surface
    wall_tension: float = 0.0  # gamma_w / (mu ell), gel-liquid on the inclusion wall
    inclusion: InclusionModelName = "liquid"
    order: int = 2
    material: Material = NeoHookean()
    free_surface: str = "top"  # the boundary (or boundaries, "fold|top") that carries the surface tension

    def __post_init__(self) -> None:
        liquid = self.inclusion == "liquid"
        wall = "" if liquid else "|inclusion"
        # The contracting wall drags the gel along the container bottom at the inclusion's foot: the
        # bottom then slides (u_y = 0 only) instead of a displacement jump at the foot.
        bottom_x = "bottom|" if liquid else ""
        self.body = Body(self.mesh, geometry=self.geometry, material=self.material, order=self.order,
                         dirichlet_x=bottom_x + "wall|axis" + wall, dirichlet_y="bottom|wall" + wall,
                         multipliers=("inclusion",) if liquid else ())
        self.v_target = ngs.Parameter(self.reference_volume)
        if self.surface_tension:
            self.body.add_surface_tension(self.surface_tension, self.free_surface)
        if self.wall_tension and liquid:
            self.body.add_surface_tension(self.wall_tension, "inclusion")
        if liquid:
            trial = self.body.trial
            pin = trial[3]
            volume = enclosed_volume_density(self.geometry, trial[0], trial[1], self._wall_normal)
            self.body.add(-pin * volume * ngs.ds("inclusion"))
            self.body.add(pin * self.v_target / self._wall_length * ngs.ds("inclusion"))

    # --- the body ------------------------------------------------------------------------------
    @property
    def space(self):
        return self.body.space

    @property
    def state(self):
        return self.body.state

    @property
    def lagrangian(self):
        return self.body.lagrangian

    def _volume_density(self, ux, uy):
        return enclosed_volume_density(self.geometry, ux, uy, self._wall_normal)

    @property
    def _wall_normal(self):
        """The gel's outward normal on the cavity wall (pointing into the inclusion).

        NGSolve orients a boundary normal by the segment's orientation, which is not guaranteed to be
        outward for a hole, so it is fixed once against the centre of the disk.
        """
        if not hasattr(self, "_wall_sign"):
            n = ngs.specialcf.normal(2)
            outward_of_disk = ngs.CF((ngs.x, ngs.y - self.domain.center_height)) * n
            s = ngs.Integrate(outward_of_disk, self.mesh, definedon=self.mesh.Boundaries("inclusion"))
            self._wall_sign = -1.0 if s > 0 else 1.0
        return self._wall_sign * ngs.specialcf.normal(2)

    # --- geometry-derived constants -----------------------------------------------------------
    @property
    def axisymmetric(self) -> bool:
        return self.geometry == "axisym"

    @property
    def reference_volume(self) -> float:
        """V0 of the discrete (curved) mesh, so that the undeformed state is exactly at rest; it differs
        from ``domain.inclusion_volume`` by the geometry error of the curved wall (~1e-7)."""
        if not hasattr(self, "_v0"):
            zero = ngs.GridFunction(ngs.H1(self.mesh, order=1))
            self._v0 = ngs.Integrate(self._volume_density(zero, zero), self.mesh,
                                     definedon=self.mesh.Boundaries("inclusion"))
        return self._v0

    @property
    def _wall_length(self) -> float:
        if not hasattr(self, "_wall_len"):
            self._wall_len = ngs.Integrate(ngs.CF(1.0), self.mesh, definedon=self.mesh.Boundaries("inclusion"))
        return self._wall_len

    # --- fields of the current state -----------------------------------------------------------
    @property
    def displacement(self):
        return self.body.displacement

    @property
    def solid_pressure(self):
        return self.body.solid_pressure

    @property
    def inclusion_pressure(self) -> float:
        """P (units of mu): the volume multiplier, or the mean normal wall traction if contracting."""
        if self.inclusion == "liquid":
            return float(self.state.components[3].vec[0])
        return self.mean_wall_pressure()

    def volume(self) -> float:
        """Current inclusion volume (whole inclusion, ell^2 or ell^3)."""
        ux, uy = self.state.components[0], self.state.components[1]
        return ngs.Integrate(self._volume_density(ux, uy), self.mesh, definedon=self.mesh.Boundaries("inclusion"))

    def energy(self) -> float:
        """Total elastic + surface energy (units mu ell^2 per depth, or mu ell^3); dE/dV = P to round-off
        (``Body.energy``: at an equilibrium int p (J - 1) = 0 and V = V_target)."""
        return self.body.energy()

    def cauchy_stress(self):
        return self.body.cauchy_stress()

    def det_F(self):
        return self.body.det_F()

    def mean_wall_pressure(self) -> float:
        """-(sigma n . n) averaged over the deformed cavity wall (the liquid's pressure if uniform)."""
        ux, uy = self.state.components[0], self.state.components[1]
        cn = cofactor(in_plane_gradient(ux, uy)) * self._wall_normal
        da = ngs.sqrt(cn * cn)
        nd = cn / da
        sig = self.cauchy_stress()
        w = 1.0 if self.geometry == "plane" else ngs.x + ux
        bnd = self.mesh.Boundaries("inclusion")
        num = ngs.Integrate(-(nd * (sig * nd)) * da * w, self.mesh, definedon=bnd)
        den = ngs.Integrate(da * w, self.mesh, definedon=bnd)
        return num / den

    def set_wall_contraction(self, s: float) -> None:
        """Contracting model: impose u = (s - 1)(X - X_c) on the cavity wall."""
        c = self.domain.center_height
        set_boundary_values(self.state.components[0], (s - 1) * ngs.x, "inclusion")
        set_boundary_values(self.state.components[1], (s - 1) * (ngs.y - c), "inclusion")
