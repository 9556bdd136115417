r"""The bent block with an equilibrium crease on its inner face: the compressed block's creased model
(``crease.scenarios.block.model.CreaseModel``) with the side wall replaced by a rotated end section.

Physics (units: the block's thickness H for lengths, mu for stresses). Half of a block of thickness H
and length 2W, in plane strain: the reference rectangle ``0 <= X <= W, -H <= Y <= 0``. The inner face
``Y = 0`` carries the crease at its middle (the symmetry line ``X = 0``, the fold T-C on it exactly as in
the compressed block: bilateral frictionless contact on ``0 <= X <= X_C``, ``K = 0`` at C). The outer
face ``Y = -H`` is free, the symmetry line below T has ``u_x = 0``, and the end section ``X = W`` lies on
a frictionless platen turned to the end rotation ``theta`` of pure bending (``BendModel``).

**Pure bending** (Rivlin's solution of an incompressible isotropic solid). A block bent to the
curvature ``alpha`` (angle per reference length) maps ``(X, Y)`` to the annular sector

.. math:: x = r \sin(\alpha X), \quad y = r_i - r \cos(\alpha X), \quad r^2 = r_i^2 - 2Y/\alpha ,

(area-preserving; the centre of curvature on the symmetry line above the inner face, T fixed at the
origin), with the hoop stretch ``lambda = alpha r`` and the radial ``1/lambda``. Traction-free faces
need ``W(lambda_o) = W(lambda_i)`` (``W(lambda)`` the plane-strain energy, symmetric in ``lambda ->
1/lambda`` for every solid of (I1, I2)), so ``lambda_o = 1/lambda_i`` and ``2 H alpha = lambda_i^-2 -
lambda_i^2``; the radial stress is ``sigma_rr = W(lambda) - W(lambda_i)``. The load parameter is the
*inner-face stretch* ``lambda_i`` of this uncreased state (``stretch``, as the compression of the block),
the end rotation ``theta = alpha W`` follows from it. A compressible solid's platen is turned as for
the incompressible one.
"""

from __future__ import annotations

import logging

import ngsolve as ngs
import numpy as np

from crease.fe.energy import deformed_line_element
from crease.fe.materials import Material, NeoHookean
from crease.fe.newton import Border
from crease.scenarios.block.model import CreaseModel, _boundary_dofs, set_nodal_state

log = logging.getLogger(__name__)


def curvature(stretch, thickness: float = 1.0):
    """The curvature alpha (angle per reference length) of pure bending with the inner-face stretch
    ``stretch``: ``2 H alpha = lambda_i^-2 - lambda_i^2``."""
    return (stretch**-2 - stretch**2) / (2.0 * thickness)


def end_rotation(stretch, half_length: float, thickness: float = 1.0):
    """The rotation theta = alpha W of the end section X = W (rad)."""
    return curvature(stretch, thickness) * half_length


def pure_bending(points: np.ndarray, stretch: float, thickness: float = 1.0,
                 material: Material | None = None):
    """(u_x, u_y, p) of pure bending at the reference ``points`` (n, 2) (module docstring)."""
    material = material or NeoHookean()
    X, Y = points[:, 0], points[:, 1]
    alpha = curvature(stretch, thickness)
    ri = stretch / alpha
    r = np.sqrt(ri**2 - 2.0 * np.minimum(Y, 0.0) / alpha)
    lam = alpha * r
    hoop, inner = material.plane_strain(lam), material.plane_strain(stretch)
    p = hoop.pressure - (hoop.energy_density - inner.energy_density)
    return r * np.sin(alpha * X) - X, ri - r * np.cos(alpha * X) - Y, np.broadcast_to(p, X.shape).copy()


class _InnerStretch:
    """The load lambda_i as the scalar unknown of a bordered solve (it turns the end platen)."""

    def __init__(self, model: "BendModel"):
        self.model = model

    def Get(self) -> float:  # noqa: N802 - the Parameter protocol of crease.fe.newton
        return self.model.stretch

    def Set(self, value: float) -> None:  # noqa: N802
        self.model.set_stretch(float(value))


class BendModel(CreaseModel):
    """One mesh of the creased bent block: the block's mesh (``wall`` is the end section), fold,
    contact and solvers, with the end section on a frictionless platen turned to the end rotation of
    pure bending (module docstring).

    The platen is the line through the centre of curvature ``(0, r_i)`` at the angle ``theta``:
    ``g = cos(theta) x + sin(theta) (y - r_i) = 0`` on the end section, imposed by a multiplier field
    ``rho`` on it (``Body``'s boundary field, P2 as the displacement, so g = 0 at its nodes) with the term
    ``2 rho g`` in the Lagrangian; the shear traction there is zero. ``rho`` is minus the nominal normal
    traction of the end (both halves).
    """

    dirichlet_x, dirichlet_y = "axis", ""
    boundary_fields = ("wall",)

    def __init__(self, *args, **kwargs):
        self.theta = ngs.Parameter(0.0)
        self.pivot = ngs.Parameter(0.0)
        super().__init__(*args, **kwargs)
        ux, uy, rho = self.body.trial[0], self.body.trial[1], self.body.trial[3]
        gap = ngs.cos(self.theta) * (ngs.x + ux) + ngs.sin(self.theta) * (ngs.y + uy - self.pivot)
        self.body.add(2.0 * rho * gap * ngs.ds("wall"))
        self.set_stretch(1.0)
        self._uncreased: dict | None = None

    # --- the load ----------------------------------------------------------------------------------
    def set_stretch(self, stretch: float) -> None:
        """Turn the end platen to the pure bending of the inner-face stretch ``stretch``."""
        self.stretch = float(stretch)
        if self.stretch >= 1.0:
            self.theta.Set(0.0)
            self.pivot.Set(0.0)
            return
        alpha = curvature(self.stretch, self.domain.depth)
        self.theta.Set(float(alpha * self.domain.half_width))
        self.pivot.Set(float(self.stretch / alpha))

    def set_homogeneous(self, stretch: float) -> None:
        """The uncreased state: pure bending at the inner-face stretch ``stretch`` (the platen's
        multiplier 0)."""
        set_nodal_state(self, lambda P: self.uncreased_field(P, stretch))
        self.vec[self.body.offset(3):] = 0.0
        self.set_stretch(stretch)

    @classmethod
    def from_arrays(cls, arrays, **kwargs) -> "BendModel":
        """The model of ``state_arrays`` (``CreaseModel.from_arrays``) with its platen turned to its stretch."""
        model = super().from_arrays(arrays, **kwargs)
        model.set_stretch(model.stretch)
        return model

    def uncreased_field(self, points: np.ndarray, stretch: float):
        return pure_bending(points, stretch, self.domain.depth, self.material)

    def impose_supports(self, stretch: float) -> None:
        self.set_stretch(stretch)
        self.vec[_boundary_dofs(self.vx, "axis")] = 0.0

    @property
    def end_rotation(self) -> float:
        return float(end_rotation(self.stretch, self.domain.half_width, self.domain.depth))

    def follow_stretch(self, stretch: float):
        """Turn the end platen to ``stretch`` with the fold held and solve (the state restored if Newton
        fails)."""
        return self._solve_held_at(stretch)

    def load_gradient(self, h: float = 1e-6) -> np.ndarray:
        """dR/dlambda_i at the state (central difference: the platen's angle and pivot)."""
        lam = self.stretch
        self.set_stretch(lam + h)
        up = self.residual()
        self.set_stretch(lam - h)
        down = self.residual()
        self.set_stretch(lam)
        return (up - down) / (2 * h)

    def solve_fold(self, *, intensity_target: float = 0.0) -> dict:
        """Bordered Newton: the fold bilateral, ``K = intensity_target`` at C, the inner-face stretch
        lambda_i (the end rotation) the extra unknown; its load gradient is that of the starting state."""
        self._hold_fold()
        border = Border(parameter=_InnerStretch(self), target=intensity_target,
                        residual_functional=self._intensity_functional(), load_gradient=self.load_gradient(),
                        weight=self.domain.fold_reference_length)
        return self._solve_bordered(border, stretch=lambda: self.stretch)

    # --- the uncreased bent block on the same mesh ---------------------------------------------------
    def uncreased(self) -> dict:
        """The uncreased bent block at this end rotation, solved on this mesh (the fold free): its
        energy and the shortening over length of its inner face, ``1 - l / W`` (l its deformed length).
        The state and the fixed DOFs of the creased model are restored."""
        if self._uncreased is not None and self._uncreased["stretch"] == self.stretch:
            return self._uncreased
        saved, stretch = self.vec.copy(), self.stretch
        fixed = np.flatnonzero(self.newton._space_free & ~self.newton.free)
        try:
            self.set_homogeneous(stretch)
            self.newton.set_fixed(np.zeros(0, dtype=int))
            self.newton.solve()
            energy = self.energy()
            ux, uy = self.state.components[0], self.state.components[1]
            length = ngs.Integrate(deformed_line_element(ux, uy), self.mesh, ngs.BND,
                                   definedon=self.mesh.Boundaries("fold|top"))
        finally:
            self.vec[:] = saved
            self.stretch = stretch
            self.newton.set_fixed(fixed)
        self._uncreased = {"stretch": stretch, "energy": float(energy),
                           "face_strain": 1.0 - float(length) / self.domain.half_width}
        return self._uncreased

    def energy_difference(self) -> float:
        """E - E of the uncreased bent block at the same end rotation, on the same mesh."""
        return self.energy() - self.uncreased()["energy"]
