"""What every creased model shares: the fold T-C held on the symmetry line, seeded, and solved for K = 0.

A creased model (the compressed block, ``crease.scenarios.block.model.CreaseModel``; the slab over the
inclusion, ``crease.scenarios.furrow.crease.InclusionCrease``) is a Taylor-Hood body whose free surface
``fold|top`` is in frictionless contact with the symmetry line x = 0 on the reference segment
0 <= X <= X_C (``fold_nodes``). It differs from another only in its load: the compression lambda of the
block, the volume V of the inclusion. :class:`CreasedBody` holds the rest; a subclass sets ``body``,
``newton``, ``contact`` (u_x on ``fold|top``), ``contact_y`` (u_y there), ``fold_nodes`` and
``fold_reference_length``.
"""

from __future__ import annotations

import logging
import math
import time
from typing import Callable, Iterable

import numpy as np

from crease.errors import ConvergenceError
from crease.fe.contact import ContactMetrics
from crease.fe.newton import Border

log = logging.getLogger(__name__)

#: relative tolerance of the adhesive balance -G_C = w, met for the default ring of the domain integral
#: (rings from 0.02 to 0.6 X_C agree to 0.05-0.2 %, docs/adhesion.md)
ADHESION_RTOL = 1e-3


class CreasedBody:
    """The fold of a creased model (see the module docstring)."""

    last_solve: dict | None = None  # the report of the last K = 0 solve
    #: work of adhesion w of the faces in contact (mu H; per unit undeformed area of the interface): the
    #: end of contact is the Signorini one (K = 0) when 0, the adhesive balance (``solve_adhesion``) else
    adhesion: float = 0.0

    @property
    def ndof(self) -> int:
        return self.body.space.ndof

    @property
    def vec(self) -> np.ndarray:
        return self.body.vec

    def residual(self) -> np.ndarray:
        return self.body.residual()

    def energy(self) -> float:
        """The energy of the whole body (the Lagrangian; its multiplier terms vanish at equilibrium)."""
        return self.body.energy()

    def contact_metrics(self) -> ContactMetrics:
        return self.contact.metrics(self.vec, self.residual(), self.fold_reference_length)

    # --- the fold ----------------------------------------------------------------------------------
    def _fold_fixed(self) -> np.ndarray:
        """The fold bilateral on [0, X_C] (u_x = 0 at its vertices): the DOFs it fixes."""
        self.contact.set_active(self.fold_nodes)
        return self.contact.fixed_dofs()

    def _hold_fold(self) -> np.ndarray:
        """The fold held on the symmetry line in the state and in Newton; returns its fixed DOFs."""
        fx = self._fold_fixed()
        target = self.vec.copy()
        self.contact.impose(target)
        self.vec[fx] = target[fx]
        self.newton.set_fixed(fx)
        return fx

    def _load(self) -> tuple[Callable[[], float], Callable[[float], None]]:
        """The getter and the setter of the load that the bordered solve moves: the stretch of the block
        and of the bent block (the inclusion's volume overrides it)."""
        return (lambda: self.stretch), self.set_stretch

    def solve_contact_end(self) -> dict:
        """Equilibrium with the fold held and its end C free: ``solve_fold`` at K = 0 without adhesion,
        ``solve_adhesion`` with it."""
        if self.adhesion == 0.0:
            return self.solve_fold(intensity_target=0.0)
        return self.solve_adhesion(self.adhesion)

    def solve_adhesion(self, adhesion: float, *, rtol: float = ADHESION_RTOL, max_solves: int = 12) -> dict:
        r"""The adhesive end of contact: ``solve_fold`` at the edge intensity K < 0 (tension at C) at which
        the energy that a receding contact releases balances the work of adhesion, -G_C = w
        (``crease.fold.observables.edge_release_rate``; w in mu H, per unit undeformed area of the
        interface). G_C = -c K^2 with c of order one (pi/2 for an incompressible solid at small strain):
        the first K is -sqrt(2 w / pi), then a secant in K on sqrt(-G_C) - sqrt(w), nearly linear in K,
        until |G_C + w| <= ``rtol`` w; a solve that fails is made again half way from the last K solved.
        Raises ConvergenceError."""
        from crease.fold.observables import edge_intensity, edge_release_rate

        if not adhesion > 0:
            raise ValueError(f"solve_adhesion: the adhesion must be > 0 (got {adhesion})")
        get_load, set_load = self._load()
        k, g, last = -math.sqrt(adhesion / (math.pi / 2)), math.nan, None
        reached = (edge_intensity(self), self.vec.copy(), get_load())  # the last K solved
        for _ in range(max_solves):
            try:
                report = self.solve_fold(intensity_target=k)
            except ConvergenceError:
                # too far from the last solved K at once: half way there first
                self.vec[:] = reached[1]
                set_load(reached[2])
                k = 0.5 * (reached[0] + k)
                continue
            reached = (k, self.vec.copy(), get_load())
            g = edge_release_rate(self)
            if abs(g + adhesion) <= rtol * adhesion:
                report.update(intensity_target=k, release_rate=g)
                return report
            if not g < 0:
                break
            h = math.sqrt(-g) - math.sqrt(adhesion)
            if last is None or h == last[1]:
                step = k * (math.sqrt(adhesion / -g) - 1.0)  # the step of G_C = -c K^2 at this c
            else:
                step = -h * (k - last[0]) / (h - last[1])
            last = (k, h)
            k = min(k + step, 0.5 * k)  # K stays a tension
        raise ConvergenceError(f"adhesion: G_C = {g:.4g} mu H where -w = {-adhesion:.4g} after {max_solves} solves",
                               reason="fold solve")

    def _solve_held_at(self, load: float) -> dict:
        """The fold held (bilateral), the load (``_load``) moved to ``load`` and solved; the state and
        the load restored if Newton fails (ConvergenceError re-raised)."""
        get_load, set_load = self._load()
        self.newton.set_fixed(self._fold_fixed())
        saved, old = self.vec.copy(), get_load()
        set_load(load)
        try:
            return self.newton.solve()
        except ConvergenceError:
            self.vec[:] = saved
            set_load(old)
            raise

    def _push_fold_onto_axis(self, tip_displacement: float, steps: int,
                             progress: Callable[[int, int], None] | None = None) -> np.ndarray:
        """Move the fold surface (both components) along straight lines onto the symmetry line,
        ``(x(X), y(X)) -> (0, y_T + X/sqrt2)`` with ``y_T = tip_displacement`` the vertical displacement
        given to T (the fold solution's T for a fold of X_C), in ``steps`` tangent-predicted steps
        (``progress(k, steps)`` after each).
        Returns the u_y DOFs it holds (the caller releases them: the contact is frictionless)."""
        fx = self._fold_fixed()
        cy = self.contact_y
        cy.set_active(self.fold_nodes)
        fy = cy.fixed_dofs()
        target = self.vec.copy()
        self.contact.impose(target)
        target[cy.vertex_dofs[self.fold_nodes] + cy.offset] = (tip_displacement
                                                               + cy.vertex_X[self.fold_nodes] / math.sqrt(2.0))
        target[fy[int(self.fold_nodes.sum()):]] = 0.0  # straight in X: no bubbles
        fixed = np.concatenate([fx, fy])
        start, final = self.vec[fixed].copy(), target[fixed].copy()
        self.newton.set_fixed(fixed)
        for k, f in enumerate(np.linspace(1.0 / steps, 1.0, steps), start=1):
            self.newton.solve_fixed_to(start + f * (final - start), fixed)
            if progress is not None:
                progress(k, steps)
        return fy

    def _intensity_functional(self) -> np.ndarray:
        """The edge intensity at C as a functional of the residual, K = a . R, over all DOFs."""
        from crease.fold.observables import edge_intensity_functional

        a = edge_intensity_functional(self)
        a_full = np.zeros(self.ndof)
        a_full[: a.size] = a
        return a_full

    def _solve_bordered(self, border: Border, **report) -> dict:
        """Bordered Newton with the fold held (``_hold_fold`` first); the report dict (``last_solve``),
        with ``report``'s values evaluated after the solve (callables)."""
        t0 = time.perf_counter()
        try:
            rep = self.newton.solve(border=border)
        except ConvergenceError as exc:
            raise ConvergenceError(f"fold solve: {exc}", reason="fold solve") from None
        self.last_solve = {"iterations": rep.iterations, "merit": rep.residual,
                           **{k: v() if callable(v) else v for k, v in report.items()},
                           "converged_by": rep.converged_by, "history": rep.history,
                           "wall_s": time.perf_counter() - t0}
        return self.last_solve


def solved_on_a_mesh(variants: Iterable, build: Callable, what: str):
    """The first of ``build(variant)`` (a new model, solved, or raising ``ConvergenceError``) that converges
    over the mesh ``variants`` (``crease.geometry.grading.mesh_variants``): the same discretisation on a
    neighbouring netgen mesh, where the first has a near-singular spurious pressure mode."""
    failures = []
    for variant in variants:
        try:
            new = build(variant)
        except ConvergenceError as exc:
            failures.append(f"layer_width {variant.layer_width:.4g}: {exc}")
            continue
        if failures:
            log.info("%s converged on mesh variant layer_width = %.4g (%s)", what, variant.layer_width,
                     "; ".join(failures))
        return new
    raise ConvergenceError(f"{what} did not converge on {len(failures)} meshes ({failures[0]})", reason="fold solve")
