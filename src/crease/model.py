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

import math
from dataclasses import dataclass
from typing import Literal

import ngsolve as ngs

from crease.geometry.inclusion import InclusionDomain
from crease.kinematics import Geometry, cofactor, in_plane_gradient, invariants, measure_weight
from crease.kinematics import out_of_plane_stretch, surface_weight
from crease.materials import Material, NeoHookean, mixed_energy_density

InclusionModelName = Literal["liquid", "contracting"]


def bulk_lagrangian_density(geometry: Geometry, material: Material, ux, uy, p):
    """[W(I1) - p (J - 1)] times the whole-body measure weight, per unit reference area of the half-model."""
    F = in_plane_gradient(ux, uy)
    i1, j = invariants(F, out_of_plane_stretch(geometry, ux))
    return mixed_energy_density(material, i1, j, p) * measure_weight(geometry)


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

    def __post_init__(self) -> None:
        mesh, k = self.mesh, self.order
        wall = "|inclusion" if self.inclusion == "contracting" else ""
        # The contracting wall drags the gel along the container bottom at the inclusion's foot: the
        # bottom then slides (u_y = 0 only) instead of a displacement jump at the foot.
        bottom_x = "" if self.inclusion == "contracting" else "bottom|"
        vx = ngs.H1(mesh, order=k, dirichlet=bottom_x + "wall|axis" + wall)
        vy = ngs.H1(mesh, order=k, dirichlet="bottom|wall" + wall)
        q = ngs.H1(mesh, order=k - 1)
        spaces = [vx, vy, q]
        if self.inclusion == "liquid":
            spaces.append(ngs.NumberSpace(mesh, definedon=mesh.Boundaries("inclusion")))
        self.space = ngs.FESpace(spaces)
        self.state = ngs.GridFunction(self.space)
        self.v_target = ngs.Parameter(self.reference_volume)
        trial = self.space.TrialFunction()
        self.lagrangian = ngs.BilinearForm(self.space, symmetric=True)
        self.lagrangian += ngs.Variation(self._bulk_density(trial) * ngs.dx)
        surf = self._surface_density(trial)
        if surf is not None:
            self.lagrangian += ngs.Variation(surf * ngs.ds("top"))
        if self.wall_tension and self.inclusion == "liquid":
            self.lagrangian += ngs.Variation(self._tension_density(trial, self.wall_tension) * ngs.ds("inclusion"))
        if self.inclusion == "liquid":
            pin = trial[3]
            volume_density = self._volume_density(trial[0], trial[1])
            self.lagrangian += ngs.Variation(-pin * volume_density * ngs.ds("inclusion"))
            self.lagrangian += ngs.Variation(pin * self.v_target / self._wall_length * ngs.ds("inclusion"))

    # --- pieces of the Lagrangian -------------------------------------------------------------
    def _F(self, ux, uy):
        return in_plane_gradient(ux, uy)

    def _bulk_density(self, trial):
        return bulk_lagrangian_density(self.geometry, self.material, trial[0], trial[1], trial[2])

    def _deformed_line_element(self, ux, uy):
        """|F t| on a boundary (deformed length per reference length)."""
        t = ngs.specialcf.tangential(2)
        gx, gy = ngs.grad(ux).Trace(), ngs.grad(uy).Trace()
        ft = ngs.CF((t[0] + gx * t, t[1] + gy * t))
        return ngs.sqrt(ft * ft)

    def _tension_density(self, trial, gamma):
        """gamma times the deformed area element of a boundary (whole body)."""
        ux, uy = trial[0], trial[1]
        return gamma * self._deformed_line_element(ux, uy) * surface_weight(self.geometry, ux)

    def _surface_density(self, trial):
        if self.surface_tension == 0.0:
            return None
        return self._tension_density(trial, self.surface_tension)

    def _volume_density(self, ux, uy):
        """Boundary density on the cavity wall whose integral is the whole inclusion volume.

        Plane: V = -(int phi . cof(F) N dS) (twice the half-model area, 1/2 oint phi . n).
        Axisym: V = -(2 pi / 3) int r phi . cof(F) N dS. N is the gel's outward normal (into the
        inclusion); the axis and bottom contribute nothing since phi . n = 0 there.
        """
        n = self._wall_normal
        gx, gy = ngs.grad(ux).Trace(), ngs.grad(uy).Trace()
        F = ngs.CF((1 + gx[0], gx[1], gy[0], 1 + gy[1]), dims=(2, 2))
        phi = ngs.CF((ngs.x + ux, ngs.y + uy))
        flux = phi * (cofactor(F) * n)
        if self.geometry == "plane":
            return -flux
        return -(2 * math.pi / 3) * (ngs.x + ux) * flux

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
        return ngs.CF((self.state.components[0], self.state.components[1]))

    @property
    def solid_pressure(self):
        return self.state.components[2]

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
        """Total elastic + surface energy (units mu ell^2 per depth, or mu ell^3).

        Evaluated as the Lagrangian with the assembler's own quadrature: at an equilibrium the
        multiplier terms vanish (int p (J - 1) = 0 for p in the pressure space, V = V_target), so it
        equals int W + gamma * area, and dE/dV = P holds to round-off.
        """
        return float(self.lagrangian.Energy(self.state.vec))

    def cauchy_stress(self):
        ux, uy = self.state.components[0], self.state.components[1]
        F = self._F(ux, uy)
        i1, _ = invariants(F, out_of_plane_stretch(self.geometry, ux))
        return 2.0 * self.material.dW_dI1(i1) * F * F.trans - self.solid_pressure * ngs.Id(2)

    def det_F(self):
        ux, uy = self.state.components[0], self.state.components[1]
        _, j = invariants(self._F(ux, uy), out_of_plane_stretch(self.geometry, ux))
        return j

    def mean_wall_pressure(self) -> float:
        """-(sigma n . n) averaged over the deformed cavity wall (the liquid's pressure if uniform)."""
        ux, uy = self.state.components[0], self.state.components[1]
        n = self._wall_normal
        F = self._F(ux, uy)
        cn = cofactor(F) * n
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
        from crease.solver import set_boundary_values

        set_boundary_values(self.state.components[0], (s - 1) * ngs.x, "inclusion")
        set_boundary_values(self.state.components[1], (s - 1) * (ngs.y - c), "inclusion")
