"""The body of every scenario (incompressible, or nearly so in the mixed form): Taylor-Hood spaces, its state and its Lagrangian.

Unknowns: the displacement (u_x, u_y) in P_k and the solid pressure p in P_{k-1} (Taylor-Hood, inf-sup
stable; k = 2 by default), plus one global multiplier per constrained boundary quantity (an
``ngs.NumberSpace`` defined on that boundary only: a multiplier coupled to every element makes the
factorisation 5-12x slower). The Lagrangian starts with the material's mixed bulk term (``W - p (J - 1)``);
scenarios add their terms (surface tension, volume constraints). Residual and tangent are NGSolve's
automatic derivatives of it (``Variation``).
"""

from __future__ import annotations

import ngsolve as ngs
import numpy as np

from crease.fe.energy import bulk_density, surface_energy_density
from crease.fe.kinematics import Geometry, in_plane_gradient, invariants, out_of_plane_stretch
from crease.fe.materials import Material, NeoHookean
from crease.fe.newton import Newton, NewtonOptions


class Body:
    """Spaces, state and Lagrangian of one mesh of a solid in the mixed (u, p) form.

    ``dirichlet_x`` / ``dirichlet_y``: boundary names (``"a|b"``) where u_x / u_y are prescribed;
    ``multipliers``: boundary names, one global scalar unknown each (components 3, 4, ... of the state);
    ``boundary_fields``: boundary names, one field of order ``order`` on each (after the multipliers: the
    multiplier of a constraint along that boundary).
    """

    def __init__(self, mesh: ngs.Mesh, *, geometry: Geometry = "plane", material: Material | None = None,
                 order: int = 2, dirichlet_x: str = "", dirichlet_y: str = "", multipliers: tuple[str, ...] = (),
                 boundary_fields: tuple[str, ...] = ()):
        self.mesh = mesh
        self.geometry = geometry
        self.material = material or NeoHookean()
        self.order = order
        vx = ngs.H1(mesh, order=order, dirichlet=dirichlet_x)
        vy = ngs.H1(mesh, order=order, dirichlet=dirichlet_y)
        q = ngs.H1(mesh, order=order - 1)
        extra = [ngs.NumberSpace(mesh, definedon=mesh.Boundaries(b)) for b in multipliers]
        extra += [ngs.H1(mesh, order=order, definedon=mesh.Boundaries(b)) for b in boundary_fields]
        self.space = ngs.FESpace([vx, vy, q, *extra])
        self.state = ngs.GridFunction(self.space)
        self.trial = self.space.TrialFunction()
        self.lagrangian = ngs.BilinearForm(self.space, symmetric=True)
        self.add(bulk_density(geometry, self.material, *self.trial[:3]) * ngs.dx)
        self._res = self.state.vec.CreateVector()

    # --- the Lagrangian ------------------------------------------------------------------------
    def add(self, term) -> None:
        """Add ``term`` (a coefficient function times ``dx`` or ``ds(...)``) to the Lagrangian."""
        self.lagrangian += ngs.Variation(term)

    def add_surface_tension(self, gamma, boundary: str) -> None:
        """gamma times the deformed area of ``boundary`` (gamma a number or an ``ngs.Parameter``)."""
        self.add(surface_energy_density(self.geometry, gamma, self.trial[0], self.trial[1]) * ngs.ds(boundary))

    def newton(self, options: NewtonOptions | None = None) -> Newton:
        """Newton's method on the Lagrangian, its converged states checked by :meth:`inadmissible`."""
        return Newton(self.lagrangian, self.state, options, inadmissible=self.inadmissible)

    def inadmissible(self) -> str | None:
        """Why the current state is not one of the solid's, or None: part of the body below the
        material's ``volume_floor`` in J, where its energy is a continuation (an element inverted by a
        carried state, left inverted)."""
        floor = self.material.volume_floor
        if floor is None:
            return None
        area = ngs.Integrate(ngs.IfPos(floor - self.det_F(), 1.0, 0.0), self.mesh)
        if area > 0:
            return f"det F is below {floor:g} on a reference area of {area:.3g}"
        return None

    # --- the state -----------------------------------------------------------------------------
    @property
    def ndof(self) -> int:
        return self.space.ndof

    @property
    def vec(self) -> np.ndarray:
        """The state vector (a numpy view)."""
        return self.state.vec.FV().NumPy()

    def offset(self, component: int) -> int:
        """Index of the first DOF of ``component`` (0: u_x, 1: u_y, 2: p, 3...: multipliers)."""
        return self.space.Range(component).start

    @property
    def displacement(self):
        return ngs.CF((self.state.components[0], self.state.components[1]))

    @property
    def solid_pressure(self):
        return self.state.components[2]

    def residual(self) -> np.ndarray:
        """The full residual dL/dx at the state (a copy)."""
        self.lagrangian.Apply(self.state.vec, self._res)
        return self._res.FV().NumPy().copy()

    def energy(self) -> float:
        """The Lagrangian at the state, with the assembler's quadrature: at an equilibrium its multiplier
        terms vanish, so it is the total energy (whole body), and dE/dload equals the load's multiplier."""
        return float(self.lagrangian.Energy(self.state.vec))

    # --- fields --------------------------------------------------------------------------------
    def _invariants(self):
        ux, uy = self.state.components[0], self.state.components[1]
        F = in_plane_gradient(ux, uy)
        return F, invariants(F, out_of_plane_stretch(self.geometry, ux))

    def det_F(self):
        return self._invariants()[1][2]

    def cauchy_stress(self):
        """In-plane Cauchy stress sigma = a b + c b^2 - s I, b = F F^T (the material's coefficients; units
        of mu)."""
        F, inv = self._invariants()
        a, c, s = self.material.stress_coefficients(*inv, self.solid_pressure)
        b = F * F.trans
        return a * b + c * (b * b) - s * ngs.Id(2)
