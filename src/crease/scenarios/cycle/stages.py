"""The stages of the hysteresis loop of paper Fig. 2, in plane strain, units of ell and mu.

1. ``furrow_deflate``: deflate the inclusion on the furrow branch to its end: the first minimum of V, a
   loss of stability or the tip folding at the creasing compression, whichever first: d_b, V_b.
2. ``crease_seed``: a first crease (reference fold length ``seed_fold_length``) seeded on a furrow state
   still less compressed than the creasing threshold, its volume found by K = 0.
3. ``crease_jump``: the crease of the same V as the furrow's end (the fold grown until V falls to V_b):
   the state the furrow snaps to at d_b; its fold length is the fold length at nucleation.
4. ``crease_deflate``: deflate further on the crease branch (X_C growing) to ``final_volume``, or to the
   last crease that converges.
5. ``crease_inflate``: re-inflate on the crease branch (X_C shrinking, the similarity map carrying each
   crease to the next) until L < ``min_fold_length``; the fold-length law gives d0 where L vanishes.
6. ``furrow_return``: the furrow at the volume where the fold vanished (its tip radius jumps from 0 to a
   finite value), re-inflated in V to V0.

Each state is a :class:`CycleRecord`; ``d`` is the deflection of the visible surface on the axis (the
furrow's tip; the crease's C, the tip of the cusp above the fold).
"""

from __future__ import annotations

import logging
import math
from dataclasses import asdict, dataclass

import numpy as np

from crease.errors import ConvergenceError
from crease.fold.observables import edge_intensity, fold_observables
from crease.geometry.grading import quantized_length
from crease.scenarios.furrow.crease import InclusionCrease

log = logging.getLogger(__name__)

NAN = float("nan")


@dataclass
class CycleRecord:
    """One equilibrium of the cycle (lengths in ell, stresses in mu, energies in mu ell^2 per depth)."""

    step: int
    branch: str  # "furrow" or "crease"
    direction: str  # "deflate" or "inflate"
    volume_fraction: float
    pressure: float
    d: float
    energy: float
    kappa: float = NAN  # furrow: tip curvature (the crease's tip radius is 0)
    tip_stretch: float = NAN
    min_eigenvalue: float = NAN
    fold_length: float = 0.0
    fold_reference_length: float = 0.0
    edge_intensity: float = NAN
    max_penetration: float = NAN
    max_tension: float = NAN
    dofs: int = 0

    def to_dict(self) -> dict:
        return asdict(self)


def furrow_record(step: int, rec, direction: str, dofs: int) -> CycleRecord:
    """A furrow step record (``crease.scenarios.furrow.branch.StepRecord``) as a cycle record."""
    return CycleRecord(step=step, branch="furrow", direction=direction, volume_fraction=rec.volume_fraction,
                       pressure=rec.pressure, d=rec.d, energy=rec.energy, kappa=rec.kappa,
                       tip_stretch=rec.tip_stretch, min_eigenvalue=rec.min_eigenvalue, dofs=dofs)


def crease_record(step: int, crease: InclusionCrease, direction: str) -> CycleRecord:
    ob = fold_observables(crease)
    m = crease.contact_metrics()
    return CycleRecord(step=step, branch="crease", direction=direction, volume_fraction=crease.volume_fraction,
                       pressure=crease.model.inclusion_pressure, d=crease.surface_height - ob.y_C,
                       energy=crease.energy(), fold_length=ob.fold_length,
                       fold_reference_length=crease.fold_reference_length, edge_intensity=edge_intensity(crease),
                       max_penetration=m.max_penetration, max_tension=m.max_tension, dofs=crease.ndof)


def seed_state_index(tip_stretch: np.ndarray, threshold: float) -> int:
    """The last furrow state whose tip stretch is above ``threshold`` (the seed must not be set on a
    surface compressed beyond the creasing threshold: it then folds at the mesh scale next to the seed)."""
    ok = np.flatnonzero(np.asarray(tip_stretch) > threshold)
    if ok.size == 0:
        raise ConvergenceError(f"no furrow state with a tip stretch above {threshold:g} to seed the crease on",
                               reason="crease seed")
    return int(ok[-1])


class CreaseBranch:
    """Steps along the crease branch in X_C, each crease carried from the last (``carried_to``), with
    the volume predicted from the last two states by the fold-length law (V linear in L^2)."""

    def __init__(self, crease: InclusionCrease, *, ratio: float):
        self.crease = crease
        self.ratio = ratio
        self.history: list[tuple[float, float]] = [(crease.fold_reference_length, crease.volume_fraction)]

    def _guess(self, xc: float) -> float | None:
        if len(self.history) < 2:
            return None
        (x0, v0), (x1, v1) = self.history[-2], self.history[-1]
        if x0 == x1:
            return None
        return v1 + (v1 - v0) / (x1**2 - x0**2) * (xc**2 - x1**2)

    def step_to(self, xc: float, *, depth: int = 3) -> InclusionCrease:
        """The crease of reference fold length ``xc`` (halving the step in ln X_C on failure)."""
        xc = quantized_length(xc)
        try:
            new = self.crease.carried_to(xc, volume_guess=self._guess(xc))
        except ConvergenceError:
            if depth == 0:
                raise
            mid = math.sqrt(xc * self.crease.fold_reference_length)
            self.step_to(mid, depth=depth - 1)
            return self.step_to(xc, depth=depth - 1)
        self.crease = new
        self.history.append((new.fold_reference_length, new.volume_fraction))
        log.info("crease: X_C = %.5g ell, V/V0 = %.6f, L = %.5g ell", xc, new.volume_fraction,
                 fold_observables(new).fold_length)
        return new

    def grow(self) -> InclusionCrease:
        return self.step_to(self.crease.fold_reference_length * (1 + self.ratio))

    def shrink(self) -> InclusionCrease:
        return self.step_to(self.crease.fold_reference_length * (1 - self.ratio))
