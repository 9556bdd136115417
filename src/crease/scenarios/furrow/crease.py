r"""The crease on the furrow: the slab over the liquid inclusion with a self-contacting fold on the axis.

Plane strain, units of ell and mu. The free surface near the axis, the reference segment
``0 <= X <= X_C`` of the top (``fold``), lies on the symmetry line in the creased state (frictionless
self-contact, bilateral on T-C); beyond C (``top``) it is free. As for the compressed block
(``crease.scenarios.block.model``), X_C is prescribed, so that the mesh is graded where C is, and the
load is the unknown: here the inclusion volume V, fixed by the edge intensity at C, ``K = 0`` (the
Signorini end of the contact), in a bordered Newton solve. The inclusion pressure P stays the
multiplier of the volume. Surface tension acts on the whole free surface, the fold included (the faces
in contact keep their surface energy: no adhesion).
"""

from __future__ import annotations

import logging
import math
import time

import numpy as np

from crease.errors import ConvergenceError
from crease.fe.contact import ContactSurface
from crease.fe.materials import Material, NeoHookean
from crease.fe.newton import Border, NewtonOptions
from crease.fe.transfer import interpolate
from crease.fold.creased import CreasedBody, solved_on_a_mesh
from crease.fold.observables import edge_intensity
from crease.geometry.grading import FoldGrading, mesh_variants
from crease.geometry.inclusion import InclusionDomain, inclusion_crease_mesh
from crease.scenarios.furrow.model import InclusionModel

log = logging.getLogger(__name__)

#: element sizes at C and T (units of X_C) for seeding and following the crease branch
COARSE_CUSP = 1e-2
COARSE_TIP = 1e-3
#: the mesh the seed is pushed onto the symmetry line on, before it is carried to its own grading:
#: element size at T and in the surface layer (units of X_C). Measured on the default cycle: 87 s at
#: T = 1e-2 against 134-143 s at COARSE_TIP; 433 s in a layer of 0.1 against 90-130 s in one of 0.05 (the
#: push of the fold fails and is halved more often); the crease's volume the same to 1e-11
SEED_TIP = 1e-2
SEED_LAYER = 0.05


class InclusionCrease(CreasedBody):
    """Spaces, Lagrangian, contact surfaces and solvers for one mesh of the creased slab."""

    def __init__(self, domain: InclusionDomain, fold_reference_length: float, grading: FoldGrading | None = None,
                 *, material: Material | None = None, surface_tension: float = 0.0, wall_tension: float = 0.0,
                 options: NewtonOptions | None = None, layer_extent: float = 1.5):
        self.domain = domain
        self._xc = float(fold_reference_length)
        self.mesh_options = grading or FoldGrading(tip_size=COARSE_TIP, cusp_size=COARSE_CUSP, max_size=0.5)
        self.material = material or NeoHookean()
        self.surface_tension, self.wall_tension = float(surface_tension), float(wall_tension)
        self.layer_extent = layer_extent
        t = time.perf_counter()
        self.mesh = inclusion_crease_mesh(domain, self._xc, self.mesh_options, layer_extent=layer_extent)
        self.mesh_time = time.perf_counter() - t
        self.model = InclusionModel(mesh=self.mesh, domain=domain, geometry="plane",
                                    surface_tension=self.surface_tension, wall_tension=self.wall_tension,
                                    material=self.material, free_surface="fold|top")
        self.body = self.model.body
        self.space, self.state, self.lagrangian = self.body.space, self.body.state, self.body.lagrangian
        self.vx, self.vy = self.space.components[0], self.space.components[1]
        self.contact = ContactSurface(self.vx, "fold|top", offset=0, weight=2.0, mu=self.material.mu)
        self.contact_y = ContactSurface(self.vy, "fold|top", offset=self.body.offset(1), weight=2.0)
        self.fold_nodes = self.contact.vertex_X <= self._xc * (1 + 1e-9)
        self.cusp_vertex = int(np.argmin(np.abs(self.contact.vertex_X - self._xc)))
        self.options = options or NewtonOptions(atol=1e-11, rtol=1e-11, max_iterations=40)
        self.newton = self.body.newton(self.options)
        self.last_solve: dict | None = None

    # --- the creased-model interface of crease.fold.observables --------------------------------
    @property
    def fold_reference_length(self) -> float:
        return self._xc

    @property
    def surface_height(self) -> float:
        return self.domain.thickness

    # --- the load ------------------------------------------------------------------------------
    @property
    def volume_fraction(self) -> float:
        """V/V0, the prescribed volume (the bordered solves change it)."""
        return float(self.model.v_target.Get()) / self.model.reference_volume

    def set_volume_fraction(self, fraction: float) -> None:
        self.model.v_target.Set(fraction * self.model.reference_volume)

    # --- the fold ------------------------------------------------------------------------------
    def seed_from(self, furrow, *, steps: int = 4) -> None:
        """A first creased state from the furrow state ``furrow`` (an ``InclusionModel``) at its volume:
        interpolate it, move the fold surface (both components) along straight lines onto the symmetry
        line, ``(x(X), y(X)) -> (0, y_T + X/sqrt2)`` with ``y_T`` the furrow's tip lowered by X_C/sqrt2
        (the fold solution's T for a fold of X_C), then release its tangential motion."""
        interpolate(furrow.body, self.body, midpoints=self.domain.wall_midpoints)
        self.model.v_target.Set(float(furrow.v_target.Get()))
        self.newton.set_fixed([])
        self.newton.solve()  # the furrow on this mesh
        cy = self.contact_y
        u_tip = self.vec[cy.vertex_dofs[int(np.argmin(cy.vertex_X))] + cy.offset]
        fy = self._push_fold_onto_axis(u_tip - self._xc / math.sqrt(2.0), steps)
        self.release(fy, steps=steps)

    def release(self, dofs: np.ndarray, *, steps: int = 10) -> None:
        """Free the held DOFs ``dofs`` gradually: their reactions become external forces ramped to zero."""
        fixed_rest = self._fold_fixed()
        reactions = np.zeros(self.ndof)
        reactions[dofs] = self.body.residual()[dofs]
        self.newton.set_fixed(fixed_rest)
        try:
            for f in np.linspace(1.0 - 1.0 / steps, 0.0, steps):
                self.newton.external = f * reactions
                self.newton.solve()
        finally:
            self.newton.external = None

    def follow_volume(self, fraction: float):
        """The fold held (bilateral), the volume moved to ``fraction`` V0 and solved."""
        return self._solve_held_at(fraction)

    def _load(self):
        return (lambda: self.volume_fraction), self.set_volume_fraction

    def solve_fold(self, *, intensity_target: float = 0.0) -> dict:
        """Bordered Newton: equilibrium with the fold bilateral on [0, X_C] and ``K = intensity_target``
        at C, the inclusion volume the extra unknown. Returns a report dict; raises ConvergenceError."""
        self._hold_fold()
        b = np.zeros(self.ndof)
        b[self.body.offset(3)] = 1.0  # R_P = V_target - V(u)
        border = Border(parameter=self.model.v_target, target=intensity_target,
                        residual_functional=self._intensity_functional(), load_gradient=b, weight=self._xc)
        return self._solve_bordered(border, volume_fraction=lambda: self.volume_fraction)

    def solve_equilibrium(self, *, first_step: float = 0.005, approach: float = 0.6,
                          max_step: float = 0.05) -> dict:
        """From a seeded fold, follow V with the fold held until K has come to ``approach`` times its
        seeded value (or changed sign), then solve ``K = 0`` with V the unknown (if that bordered solve
        fails from there, the path goes on to half that K first).

        The direction of V is the one that brings K towards 0 (deflate if the seeded K < 0, a contact
        pulled open at C); after the first step the next ones go most of the way to where the secant
        of K(V) through the last two states reaches ``approach`` K_seed."""
        k_seed = edge_intensity(self)
        sign = -1.0 if k_seed < 0 else 1.0
        frac, k, step = self.volume_fraction, k_seed, first_step
        while abs(k) > approach * abs(k_seed):
            try:
                self.follow_volume(frac + sign * step)
            except ConvergenceError:
                step *= 0.5
                if step < 1e-7:
                    raise ConvergenceError(f"crease: the fold could not be followed beyond V/V0 = {frac:.6f}",
                                           reason="fold path") from None
                continue
            f_new, k_new = self.volume_fraction, edge_intensity(self)
            log.debug("fold path: V/V0 %.6f, K %.4e", f_new, k_new)
            if np.sign(k_new) != np.sign(k_seed):
                break
            # the secant of K(V): how far V still has to go to bring K to approach * K_seed
            slope = (k_new - k) / (f_new - frac)
            frac, k = f_new, k_new
            remaining = abs((approach * k_seed - k) / slope) if slope != 0 else step
            step = float(np.clip(0.8 * remaining, 0.5 * step, min(2 * step, max_step)))
        backup, v_backup = self.vec.copy(), self.volume_fraction
        try:
            return self.solve_fold()
        except ConvergenceError:
            if approach < 0.1:
                raise
            self.vec[:] = backup
            self.set_volume_fraction(v_backup)
            return self.solve_equilibrium(first_step=first_step, approach=0.5 * approach, max_step=max_step)

    def carried_to(self, fold_reference_length: float | None = None, grading: FoldGrading | None = None,
                   *, volume_guess: float | None = None, material: Material | None = None) -> "InclusionCrease":
        """A crease on a new mesh (another X_C, or finer at C and T), or of another ``material``, and
        solved again for K = 0 (V the unknown). The state is carried over by interpolation, and for
        another X_C by the similarity map of the crease near T (:meth:`similarity_field`)."""
        xc = fold_reference_length or self._xc
        field = None if xc == self._xc else self.similarity_field(xc / self._xc)
        material = material or self.material

        def build(variant):
            new = InclusionCrease(self.domain, xc, variant, material=material,
                                  surface_tension=self.surface_tension, wall_tension=self.wall_tension,
                                  options=self.options, layer_extent=self.layer_extent)
            interpolate(self.body, new.body, field=field, midpoints=self.domain.wall_midpoints)
            new.model.v_target.Set(float(self.model.v_target.Get()))
            if volume_guess is not None:
                new.set_volume_fraction(volume_guess)
            new.solve_fold()
            return new

        return solved_on_a_mesh(mesh_variants(grading or self.mesh_options), build, f"the crease of X_C = {xc:.6g} ell")

    def similarity_field(self, scale: float, *, inner: float = 2.0):
        """The displacement and pressure of this crease scaled by ``s = scale`` about T, as a function of
        reference points (for ``crease.fe.transfer.interpolate``).

        Near T (``|X - T| < R1 = inner * X_C``, the larger of the two folds) the crease is self-similar:
        its deformed configuration is mapped by the homothety of ratio s about C, ``x_new(X) = x_C +
        s (x_old(T + (X - T)/s) - x_C)``, and p (logarithmic at T, scale-free otherwise) by
        ``p_new(X) = p_old(T + (X - T)/s)``; beyond ``R2 = 2 R1`` the old state is kept, and a smooth
        window joins the two. The contact zone [0, X_C] maps onto [0, s X_C] and the cusp above C onto
        the cusp above the new C."""
        from crease.fe.transfer import evaluate
        from crease.fold.observables import fold_observables

        s = float(scale)
        T = np.array([0.0, self.surface_height])
        ob = fold_observables(self)
        x_c = np.array([ob.x_C, ob.y_C])
        r1 = inner * self._xc * max(s, 1.0)
        r2 = 2.0 * r1
        comps = self.state.components[:3]

        def old(points):
            return evaluate(self.mesh, comps, points)

        def field(P):
            rad = np.hypot(P[:, 0] - T[0], P[:, 1] - T[1])
            w = np.cos(0.5 * np.pi * np.clip((rad - r1) / (r2 - r1), 0.0, 1.0)) ** 2
            Q = T + (P - T) / s
            ux_q, uy_q, p_q = old(Q)
            ux_p, uy_p, p_p = old(P)
            x_new = x_c[0] + s * (Q[:, 0] + ux_q - x_c[0])
            y_new = x_c[1] + s * (Q[:, 1] + uy_q - x_c[1])
            return (w * (x_new - P[:, 0]) + (1 - w) * ux_p, w * (y_new - P[:, 1]) + (1 - w) * uy_p,
                    w * p_q + (1 - w) * p_p)

        return field
