"""The furrow branch: deflate (or re-inflate) the inclusion, follow the furrow, stop with a reason.

A :class:`FurrowBranch` is what the generic continuation (``crease.fe.continuation``) follows. The
control is the inclusion volume fraction V/V0 (liquid model: the prescribed volume; contracting: the
volume of the shrunk wall); a deflating liquid inclusion is followed, after its first volume step, in
the tip deflection d (or the surface stretch next to the tip), so that limit points of V are passed.
Each step is predicted by linear extrapolation of the last two states (secant predictor); a bordered
step that reaches ``final_volume`` is followed by one volume-controlled solve onto it. After each
converged step the monitors look for the reasons a furrow run ends *before* Newton fails. Under tip
control, Newton failing at the smallest step while V still falls and has passed no minimum (a minimum of
the tip stretch: the broad dimple over a small inclusion; or the wall collapsing under a tip that
hardly moves) ends no run: the furrow goes on under volume control (``control_turns``). The stop reasons:

``wall_instability``   an element at the inclusion wall has (nearly) inverted: the wall creases
``surface_folding``    the free surface folds at the mesh scale (local surface stretch collapses, or a
                       surface point crosses the symmetry line x = 0, or the tip curvature turns negative;
                       or tip control stalls where it turns while d grows: the tip creases at the mesh scale)
``target_reached``     V/V0 reached ``final_volume``
``max_curvature``      kappa * ell reached ``max_curvature``
``loss_of_stability``  the lowest eigenvalue of the constrained Hessian turned negative (crease.fe.stability):
                       a bifurcation, or a limit point of the volume-controlled path
``limit_point``        d reaches a maximum under deflection control (the tip sharpens at a fixed d)
``volume_minimum``     V passed its first minimum (with ``stop_at_volume_minimum``: the end of the furrow
                       that a volume-controlled experiment follows)
``solver_failure``     Newton failed at the smallest step with no monitor triggered (under tip control
                       before a minimum of V: under volume control too)
``max_steps``          the step budget ran out
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import ngsolve as ngs

from crease.errors import ConvergenceError
from crease.fe.continuation import Continuation, StepControl, StopInfo
from crease.fe.energy import deformed_line_element
from crease.fe.newton import Border, NewtonOptions
from crease.fe.stability import StabilityAnalysis, element_vertices
from crease.scenarios.furrow.model import InclusionModel
from crease.scenarios.furrow.observables import SurfaceSampler, deflection, surface_stretch, tip_curvature

log = logging.getLogger(__name__)

#: the incompressible solution has det F = 1; an element whose mean det F falls below this is so
#: distorted that the mesh no longer resolves the deformation there (mesh-scale folding)
MIN_DET_F = 0.8
#: the free surface has folded at the mesh scale where its stretch collapses locally: a segment
#: compressed to below FOLD_RATIO times the median stretch of its neighbours (a smooth furrow varies
#: slowly on the sample scale), or below the absolute floor MIN_SURFACE_STRETCH
FOLD_RATIO = 0.6
MIN_SURFACE_STRETCH = 0.2
#: radius (in units of R) around the foot of the inclusion: elements with a vertex inside are excluded
#: from the det F monitor; and the det F below which an element there counts as inverted
FOOT_RADIUS = 0.06
MIN_FOOT_DET_F = 0.2
#: stop reasons that are located by refining the step (the others end the run where they occur)
EVENTS = ("wall_instability", "surface_folding", "loss_of_stability")
#: Tip control: the stretch x(X_1)/X_1 of the surface vertex nearest X_1 (units of ell) is prescribed;
#: X_1 is well inside the tip radius (1/kappa > 0.019 ell on every stable furrow measured).
TIP_CONTROL_X = 1e-3
#: A maximum of d is reported when the tip stretch falls this many times faster per unit d than at
#: the start of the branch (at the turning points measured, 30 to several hundred times).
TURNING_RATIO = 20.0
#: Where tip control stalls with V still falling, the furrow goes on under volume control, from a step
#: of this size in V/V0 (or the last step's, if larger)
TURN_STEP = 0.005
#: Tip control turns where the stretch next to the tip stops falling while d still grows. Measured on
#: the default cycle's Mooney-Rivlin furrow (the neo-Hookean one in plane strain up to the discrete
#: C2 (J - 1)^2): its rate per unit d falls over d/ell = 1.20-1.21 from 0.36 through 0.31, 0.25, 0.19,
#: 0.12 and 0.07 (secants of the accepted steps) to 0.035 of its initial rate (the linearised rate at
#: the last state), at a tip stretch of 0.600, beyond the creasing threshold of a flat surface (0.6474):
#: the compressed surface at the tip creases at the scale of its elements (the first element along it
#: is compressed to 0.581 against 0.60-0.61 beyond; its mean det F 0.986). The bordered Jacobian is singular where the control turns
#: (c . dx/dV = 0), so Newton stalls there at any step. A stall is taken for that turn when the
#: control's linearised rate per unit d has fallen below this fraction of the tip stretch's rate at the
#: start (``_slope0``): about 1 along a regular branch.
TIP_TURN_FRACTION = 0.25
#: Once a mode has gone unstable, the stability solve also looks near -TRACK_SHIFT kappa^2 (ell = 1).
TRACK_SHIFT = 0.05
#: Between the regular stability checks, one is made whenever kappa has grown by this factor since the
#: last, once a tip mode could matter: its eigenvalue is of the order TRACK_SHIFT kappa^2 (ell = 1), and
#: it is watched at every such step once that exceeds TIP_MODE_MARGIN times the lowest eigenvalue seen.
SHARPENING_RATIO = 1.1
TIP_MODE_MARGIN = 0.1
#: A stable branch far from a loss of stability is not checked at every step: a check is skipped when
#: the lowest eigenvalues, estimated to first order from the modes of the last check, and extrapolated
#: with twice their rate of fall since then (per unit path length |dd| + |dV/V0|) over twice the
#: current step, keep more than STABILITY_KEEP of their value at the last check; but never more than
#: MAX_SKIPPED steps in a row.
STABILITY_KEEP = 0.5
MAX_SKIPPED = 10
#: A deflation under volume or deflection control steps in whole numbers of APPROACH_STEP (in V/V0,
#: scaled like ``max_step``; tip control and a re-inflation take the steps they are given, up to
#: ``max_step``), and at most one once an event is within reach: a monitored quantity falling at its
#: rate over the last step would reach its threshold (the wall's creasing stretch, MIN_DET_F,
#: MIN_FOOT_DET_F, MIN_SURFACE_STRETCH, a zero eigenvalue) within the next step at the largest size and
#: APPROACH_MARGIN beyond it. A run then
#: passes through states of the run with ``max_step = APPROACH_STEP`` and approaches an event from the
#: same state, in the same steps: past the wall's creasing threshold the branch is a mesh-scale
#: bifurcation whose end depends on the steps (measured on ``fig2-plane``: steps of 0.045 in V/V0 there
#: end the run at V/V0 = 0.713 instead of 0.738).
APPROACH_STEP = 0.02
APPROACH_MARGIN = 0.15
#: creasing thresholds of a compressed free surface (Hong, Zhao & Suo 2009): plane strain stretch 0.65;
#: equibiaxial (the spherical wall) lambda_3/lambda_1 = 2.4, i.e. lambda = 2.4^(-1/3) = 0.75. Below them
#: the cavity wall creases at the scale of its elements.
WALL_CREASE_STRETCH = {"plane": 0.65, "axisym": 2.4 ** (-1.0 / 3.0)}


@dataclass
class StepRecord:
    """Observables of one converged step, in units of ell and mu."""

    step: int
    volume_fraction: float
    volume: float
    pressure: float
    d: float
    kappa: float
    kappa_resolved: bool
    energy: float
    newton_iterations: int
    min_det_F: float
    foot_min_det_F: float
    min_surface_stretch: float
    wall_min_stretch: float
    min_eigenvalue: float
    surface_x: np.ndarray = field(repr=False)
    surface_y: np.ndarray = field(repr=False)
    wall_s: float = 0.0
    tip_stretch: float = float("nan")  # surface stretch at the tip (NaN in checkpoints of older versions)
    past_volume_minimum: bool = False  # the step lies beyond the first minimum of V along the branch


class FurrowBranch:
    """The furrow branch of one ``InclusionModel``, from its current state towards ``final_volume``.

    ``final_volume`` below the current V/V0 deflates (in V, then in d or the tip stretch: ``control``);
    above it, the inclusion is re-inflated in V. ``run`` follows the branch with the generic
    continuation (``self.continuation``), whose state together with :meth:`state` resumes it exactly.
    """

    def __init__(self, model: InclusionModel, *, final_volume: float, max_curvature: float,
                 initial_step: float, max_step: float, min_step: float, max_steps: int,
                 locate_tolerance: float = 1e-3, stability_every: int | None = None,
                 control: str | None = None, follow_unstable: bool = False,
                 start_volume: float | None = None, stop_at_volume_minimum: bool = False):
        self.model = model
        # the regularised LDL^T with refined solves (crease.fe.newton.REGULARISATION): on the furrow's
        # tangent 1.5-2x faster to factor and 4x faster to solve than UMFPACK, the fallback
        self.solver = model.body.newton(NewtonOptions(inverse="sparsecholesky"))
        self.steps = StepControl(size=initial_step, max=max_step, min=min_step, locate=locate_tolerance)
        self.continuation = Continuation(self, self.steps, max_steps=max_steps)
        self.sampler = SurfaceSampler.for_mesh(model.mesh, model.domain.thickness)
        self.final_volume = final_volume
        self.max_curvature = max_curvature
        self.max_step = max_step
        self.min_step = min_step
        self.locate_tolerance = locate_tolerance
        # the liquid inclusion is followed in the tip deflection d after its first volume step, so that
        # limit points of the volume (where the volume-controlled furrow would jump) are passed
        # ``tip``: the stretch of the surface next to the tip is prescribed instead of d; it falls
        # monotonically where d and V both turn (the tip sharpening at a nearly fixed load)
        self.control_kind = control or ("deflection" if model.inclusion == "liquid" else "volume")
        # re-inflation is followed in the volume (an inflating furrow has no limit point of V)
        self.inflating = final_volume > (1.0 if start_volume is None else start_volume)
        if self.inflating:
            self.control_kind = "volume"
        if self.control_kind not in ("volume", "deflection", "tip", "arclength"):
            raise ValueError(f"control must be 'volume', 'deflection', 'tip' or 'arclength' "
                             f"(got {self.control_kind!r})")
        self.mode = "volume"
        self.border: Border | None = None
        self.limit_points: list[dict] = []
        # follow_unstable: record where the branch loses stability and go on along it (the unstable
        # furrow beyond the crease nucleation) instead of stopping there
        self.follow_unstable = follow_unstable
        # stop at the first minimum of V: where a volume-controlled furrow jumps (the cycle's d_b)
        self.stop_at_volume_minimum = stop_at_volume_minimum
        self.instabilities: list[dict] = []
        # where tip control stalled with V still falling and the volume took over the control
        self.control_turns: list[dict] = []
        self._jump_from: int | None = None
        self._last_step = initial_step
        self.stability = StabilityAnalysis(model)
        # the eigenvalue solve costs about one factorisation: every step on small meshes (0: never)
        if stability_every is None:
            stability_every = 1 if model.space.ndof < 30000 else 5
        self.stability_every = stability_every
        self._mode_location: tuple[float, float] | None = None
        self._eig_max = 0.0
        self._wall_lengths: np.ndarray | None = None
        self.timing = {"stability": 0.0}
        self._l2 = ngs.L2(model.mesh, order=0)
        self._detf = ngs.GridFunction(self._l2)
        points, vertices = element_vertices(model.mesh)
        self._centers = points[vertices].mean(axis=1)
        # The foot of the inclusion on the bonded bottom is a stress singularity: elements there are
        # distorted at every resolution, so they are monitored apart (``foot_min_det_F``).
        dom = model.domain
        foot = math.sqrt(max(dom.radius**2 - dom.center_height**2, 0.0))
        near_foot = np.hypot(points[:, 0] - foot, points[:, 1])[vertices].min(axis=1) < FOOT_RADIUS * dom.radius
        self._foot = near_foot if dom.center_height < dom.radius else np.zeros_like(near_foot)
        self._prev_vec: np.ndarray | None = None
        self._prev_vt = 0.0
        self._prev_load: float | None = None
        self._slope0: float | None = None  # -d(tip stretch)/dd at the start (turning points in d)
        self._kappa_checked = math.inf  # kappa at the last accepted step with a stability check
        # (omega, kappa) of the last negative eigenvalue at an accepted step: that mode is followed
        self._unstable_mode: tuple[float, float] | None = None
        self._check_every_step = False  # set once a loss of stability is being located
        # the path length |dd| + |dV/V0| of the last accepted state, its (d, V/V0), and the last two
        # stability checks at accepted steps as (path length, lowest eigenvalues): when to check next
        self._path: tuple[float, float, float] | None = None
        self._checks: list[tuple[float, list[float]]] = []
        self._skipped = 0
        self._last_eigenvalues: list[float] = []
        self._landed: StepRecord | None = None  # the final state on V = final_volume, found by check()
        self._landing = False
        # this step goes onto V = final_volume under volume control (``target``): the last of a
        # bordered run whose next step would reach it
        self._homing = False
        self._approach = False  # an event is within reach: steps of at most APPROACH_STEP
        self._before: StepRecord | None = None  # the accepted step before the last

    # --- load ---------------------------------------------------------------------------------
    def set_load(self, fraction: float) -> None:
        m = self.model
        if m.inclusion == "liquid":
            m.v_target.Set(fraction * m.reference_volume)
        else:
            m.set_wall_contraction(fraction ** (1.0 / (3 if m.axisymmetric else 2)))

    # --- one step -----------------------------------------------------------------------------
    def observe(self, step: int, fraction: float, iterations: int) -> StepRecord:
        m = self.model
        ux, uy = m.state.components[0], m.state.components[1]
        x, y = self.sampler.deformed(m.mesh, ux, uy)
        tip = tip_curvature(self.sampler.X, x, y, self.sampler.vertex_X)
        self._detf.Set(m.det_F())
        min_eig = float("nan")
        if step > 0 and self.stability_every and self._stability_due(step, deflection(y), fraction, tip.kappa):
            min_eig = self._lowest_eigenvalue(tip.kappa)
            self._eig_max = max(self._eig_max, min_eig)
        return StepRecord(
            step=step, volume_fraction=fraction, volume=m.volume(), pressure=m.inclusion_pressure,
            d=deflection(y), kappa=tip.kappa, kappa_resolved=tip.resolved, tip_stretch=tip.stretch,
            energy=m.energy(),
            newton_iterations=iterations, min_det_F=self._min_det_f(~self._foot),
            foot_min_det_F=self._min_det_f(self._foot),
            min_surface_stretch=float(surface_stretch(self.sampler.X, x, y).min()),
            wall_min_stretch=self.wall_min_stretch(), min_eigenvalue=min_eig, surface_x=x, surface_y=y,
        )

    def _stability_due(self, step: int, d: float, fraction: float, kappa: float) -> bool:
        """Whether the state of ``step`` gets a stability check.

        Every step once an instability is being located, a mode is unstable or a minimum of V has been
        passed (the mode is followed), and whenever the tip sharpens fast enough for its own mode to
        matter (the mode local to a sharp tip is seen near zero only within a step of crossing it,
        crease.fe.stability). Otherwise on the regular cadence (``stability_every``), unless the tip
        mode cannot matter yet and the estimates of the last modes are so far from zero that they
        cannot reach it within the next step (``STABILITY_KEEP``, at most ``MAX_SKIPPED`` steps in a
        row): a sign change is then still seen at the step where it happens.
        """
        if self._check_every_step or self._unstable_mode is not None or self.limit_points:
            return True
        last = min(self._last_eigenvalues) if self._last_eigenvalues else math.nan
        tip_mode = not (TRACK_SHIFT * kappa**2 <= TIP_MODE_MARGIN * last)  # NaN: no check yet
        if tip_mode and kappa > SHARPENING_RATIO * self._kappa_checked:
            return True
        if step % self.stability_every != 0:
            return False
        # the tip mode is not among the modes followed by the estimates: no step skipped while it matters
        if not tip_mode and self._far_from_zero(d, fraction) and self._skipped < MAX_SKIPPED:
            self._skipped += 1
            return False
        return True

    def _far_from_zero(self, d: float, fraction: float) -> bool:
        """The lowest eigenvalues cannot reach zero by the next step (see ``_stability_due``).

        Their values now are estimated to first order from the modes of the last check and the tangent
        of the last Newton iteration (``StabilityAnalysis.estimate``); their fall since that check,
        per unit path length, doubled, is extrapolated over twice the current step."""
        if self._path is None or not self._checks:
            return False
        s_acc, d_acc, v_acc = self._path
        ds = abs(d - d_acc) + abs(fraction - v_acc)
        s_now = s_acc + ds
        s1, w1 = self._checks[-1]
        if not s_now > s1 or not w1 or min(w1) <= 0:
            return False
        est = self.stability.estimate()
        if est is None or len(est) != len(w1) or not np.all(np.isfinite(est)):
            return False
        for w, e in zip(w1, est):
            fall = max(0.0, (w - e) / (s_now - s1))
            if e - 2.0 * fall * (2.0 * ds) <= STABILITY_KEEP * min(w1):
                return False
        return True

    def _tracking_shift(self, kappa: float) -> float | None:
        """Second shift of the stability solve once a mode has gone unstable (crease.fe.stability).

        Unstable means a negative eigenvalue seen at an accepted step, or a minimum of V passed (the
        step may have jumped over the zero crossing). A tip mode's eigenvalue falls like -mu kappa^2
        (measured about -0.02 kappa^2, ell = 1): the shift -TRACK_SHIFT kappa^2, or twice the last value
        scaled by kappa^2 if that is lower, keeps it in the window of the second solve.
        """
        if not math.isfinite(kappa) or (self._unstable_mode is None and not self.limit_points):
            return None
        shift = -TRACK_SHIFT * kappa**2
        if self._unstable_mode is not None:
            omega, kappa0 = self._unstable_mode
            shift = min(shift, 2.0 * omega * (kappa / kappa0) ** 2)
        return shift

    def _lowest_eigenvalue(self, kappa: float) -> float:
        """The lowest constrained eigenvalue of the current state (and where its mode is largest)."""
        t = time.perf_counter()
        report = self.stability(track_shift=self._tracking_shift(kappa),
                                factorisation=self.solver.last_factorisation)
        self.timing["stability"] += time.perf_counter() - t
        self.timing["stability_calls"] = self.timing.get("stability_calls", 0) + 1
        self._mode_location = report.mode_location
        self._last_eigenvalues = [float(v) for v in report.eigenvalues[:self.stability.k]]
        return float(report.eigenvalues[0])

    def _min_det_f(self, mask: np.ndarray) -> float:
        vals = self._detf.vec.FV().NumPy()
        return float(vals[mask].min()) if mask.any() else float("nan")

    def _wall_stretches(self) -> tuple[np.ndarray, np.ndarray]:
        """Mean stretch of each wall segment along the wall (the hoop compression in 2D), and its index."""
        m = self.model
        ux, uy = m.state.components[0], m.state.components[1]
        bnd = m.mesh.Boundaries("inclusion")
        vals = ngs.Integrate(deformed_line_element(ux, uy), m.mesh, definedon=bnd, element_wise=True)
        if self._wall_lengths is None:  # reference segment lengths: fixed, computed once
            lens = ngs.Integrate(ngs.CF(1.0), m.mesh, definedon=bnd, element_wise=True).NumPy().copy()
            self._wall_index = np.nonzero(lens > 0)[0]
            self._wall_lengths = lens[self._wall_index]
        return vals.NumPy()[self._wall_index] / self._wall_lengths, self._wall_index

    def wall_min_stretch(self) -> float:
        st, _ = self._wall_stretches()
        return float(st.min()) if st.size else float("nan")

    def _wall_min_location(self) -> tuple[float, float]:
        st, idx = self._wall_stretches()
        el = list(self.model.mesh.Elements(ngs.BND))[int(idx[int(np.argmin(st))])]
        return _element_center(self.model.mesh, el)

    def check(self, rec: StepRecord, prev: StepRecord | None) -> StopInfo | None:
        """The monitors; None if the step is healthy."""
        if rec.foot_min_det_F < MIN_FOOT_DET_F:
            i = int(np.argmin(np.where(self._foot, self._detf.vec.FV().NumPy(), np.inf)))
            where = tuple(self._centers[i])
            return StopInfo("wall_instability", f"the foot of the inclusion (a singular corner on the "
                            f"bonded bottom) inverts: element at X = ({where[0]:.4g}, {where[1]:.4g}) ell "
                            f"has mean det F = {rec.foot_min_det_F:.3g}", where,
                            {"foot_min_det_F": rec.foot_min_det_F, "wall_min_stretch": rec.wall_min_stretch})
        if rec.min_det_F < MIN_DET_F:
            i = int(np.argmin(np.where(self._foot, np.inf, self._detf.vec.FV().NumPy())))
            where = tuple(self._centers[i])
            wall = self._distance_to_wall(where) < self._distance_to_top(where)
            reason = "wall_instability" if wall else "surface_folding"
            threshold = WALL_CREASE_STRETCH[self.model.geometry]
            return StopInfo(reason, f"element at X = ({where[0]:.4g}, {where[1]:.4g}) ell has mean det F = "
                            f"{rec.min_det_F:.3g}; smallest wall stretch {rec.wall_min_stretch:.3f} (creasing "
                            f"threshold {threshold:.3f})", where,
                            {"min_det_F": rec.min_det_F, "wall_min_stretch": rec.wall_min_stretch,
                             "wall_crease_threshold": threshold,
                             "wall_min_stretch_at": list(self._wall_min_location())})
        # Past a minimum of V (deflection control) the volume-constrained Hessian is indefinite by
        # construction: that is the limit point, recorded in ``limit_points``, not a new instability.
        turned = self.mode != "volume" and (
            bool(self.limit_points) or (prev is not None and rec.volume_fraction > prev.volume_fraction))
        if rec.min_eigenvalue < 0 and not turned and self.follow_unstable:
            if not self.instabilities:
                self.instabilities.append({"step": rec.step, "volume_fraction": rec.volume_fraction,
                                           "d_over_ell": rec.d, "kappa_ell": rec.kappa,
                                           "min_eigenvalue": rec.min_eigenvalue,
                                           "mode_at_ell": list(self._mode_location)})
        elif rec.min_eigenvalue < 0 and not turned:
            where = self._mode_location
            return StopInfo("loss_of_stability", f"the constrained Hessian has a negative eigenvalue "
                            f"{rec.min_eigenvalue:.3g} mu/ell^2; its mode is largest at X = "
                            f"({where[0]:.4g}, {where[1]:.4g}) ell", where,
                            {"min_eigenvalue": rec.min_eigenvalue})
        st = surface_stretch(self.sampler.X, rec.surface_x, rec.surface_y)
        fold = _surface_fold(st)
        if fold is not None or rec.surface_x.min() < -1e-9 * max(1.0, abs(rec.surface_x).max()):
            i = fold if fold is not None else int(np.argmin(rec.surface_x))
            where = (float(self.sampler.X[i]), float(self.model.domain.thickness))
            return StopInfo("surface_folding", f"free surface folds near X = {where[0]:.4g} ell (local "
                            f"stretch {st[i]:.3f} against {np.median(st[max(i - 8, 0):i + 9]):.3f} around "
                            f"it, min x = {rec.surface_x.min():.2e})", where,
                            {"min_surface_stretch": float(st.min())})
        if prev is not None and math.isfinite(prev.kappa) and not (rec.kappa > 0):
            return StopInfo("surface_folding", "tip curvature lost (the tip folds at the mesh scale)",
                            (0.0, self.model.domain.thickness), {"last_kappa": prev.kappa})
        if (self.stop_at_volume_minimum and self.mode != "volume" and prev is not None and not self.limit_points
                and rec.volume_fraction > prev.volume_fraction):
            return StopInfo("volume_minimum", f"V passes its minimum V/V0 = {prev.volume_fraction:.6g} at d/ell = "
                            f"{prev.d:.5g} (kappa*ell = {prev.kappa:.4g}): a volume-controlled furrow ends here",
                            (0.0, self.model.domain.thickness),
                            {"volume_fraction": prev.volume_fraction, "d_over_ell": prev.d, "kappa_ell": prev.kappa,
                             "step": prev.step})
        if rec.kappa >= self.max_curvature:
            return StopInfo("max_curvature", f"kappa*ell = {rec.kappa:.4g} reached {self.max_curvature:g}")
        if self.inflating:
            if rec.volume_fraction >= self.final_volume * (1 - 1e-12):
                return StopInfo("target_reached", f"V/V0 = {rec.volume_fraction:.4g} reached")
        elif rec.volume_fraction <= self.final_volume * (1 + 1e-12) or (
                self.mode != "volume" and rec.volume_fraction <= self.final_volume + self.locate_tolerance):
            if self.mode != "volume" and not self._landing and not self._homing:
                self._land_from(rec, prev)
            return StopInfo("target_reached", f"V/V0 = {rec.volume_fraction:.4g} reached")
        return None

    def _land_from(self, rec: StepRecord, prev: StepRecord | None) -> None:
        """A bordered step that reached or passed ``final_volume``: solve on V = final_volume from it.

        The equilibrium on V = final_volume lies between the last accepted state and this one, which
        both passed the monitors; found here in one volume-controlled solve, it is the final state
        (``self._landed``) if it passes them too, and ``target_reached`` is then not approached in
        ever smaller steps. Otherwise the state is put back and the step is refined as before."""
        m = self.model
        backup = m.state.vec.CreateVector()
        backup.data = m.state.vec
        vt = float(m.v_target.Get())
        self._landing = True
        try:
            landed = self._land_on_volume(rec, rec.step)
            stop = self.check(landed, prev) if landed is not None else None
        finally:
            self._landing = False
        if landed is not None and stop is not None and stop.reason == "target_reached":
            landed.wall_s = rec.wall_s
            self._landed = landed
            return
        m.state.vec.data = backup
        m.v_target.Set(vt)

    def _distance_to_wall(self, p) -> float:
        d = self.model.domain
        return abs(math.hypot(p[0], p[1] - d.center_height) - d.radius)

    def _distance_to_top(self, p) -> float:
        return abs(self.model.domain.thickness - p[1])

    # --- control: volume (V/V0 decreasing), tip deflection d or tip compression (increasing) ------
    def _setup_border(self) -> None:
        """Bordered control: V_target becomes an unknown, one displacement of the surface is prescribed.

        Deflection (and arclength): u_y at the tip, c.u = -d. Tip: u_x of the surface vertex nearest
        X_1 = ``TIP_CONTROL_X``, c.u = u_x(X_1)/X_1 = -(1 - lambda_1), lambda_1 = x(X_1)/X_1 the
        stretch of the surface next to the tip. Either way the control variable is -c.u.
        """
        m = self.model
        space = m.space
        top = m.domain.thickness
        tip = min(m.mesh.vertices, key=lambda v: v.point[0] ** 2 + (v.point[1] - top) ** 2)
        uy_dof = space.Range(1).start + space.components[1].GetDofNrs(tip)[0]
        p_dof = space.Range(3).start
        c = np.zeros(space.ndof)
        c[uy_dof] = 1.0
        self._tip_row = c.copy()
        if self.control_kind == "tip":
            v1 = min((v for v in m.mesh.vertices if abs(v.point[1] - top) < 1e-12 and v.point[0] > 0),
                     key=lambda v: abs(v.point[0] - TIP_CONTROL_X))
            c = np.zeros(space.ndof)
            c[space.Range(0).start + space.components[0].GetDofNrs(v1)[0]] = 1.0 / v1.point[0]
        b = np.zeros(space.ndof)
        b[p_dof] = 1.0  # R_P = V_target - V(u)
        self.border = Border(parameter=m.v_target, load_gradient=b, constraint=c, target=0.0)

    def _bordered_control(self) -> float:
        """The control variable of the current state, -c.u (d, or the tip compression 1 - lambda_1)."""
        return -float(self.border.constraint @ self.model.state.vec.FV().NumPy())

    def control(self, rec: StepRecord) -> float:
        """The control variable of ``rec``, which is the current state."""
        if self.mode == "arclength":
            return self._s
        return rec.volume_fraction if self.mode == "volume" else self._bordered_control()

    def apply(self, target: float) -> None:
        if self.mode == "volume":
            self.set_load(target)
        elif self._homing:
            self.set_load(self.final_volume)
        elif self.mode in ("deflection", "tip"):
            self.border.target = -target  # u_y(tip) = -d, or u_x(X_1)/X_1 = -(1 - lambda_1)
        else:
            # pseudo-arclength in the plane (d / scale, V/V0): the step ds is taken along the secant
            # (t_d, t_v) of the last two states, d = -u_y(tip), V/V0 = V_target / V0
            (d0, v0), (d1, v1) = self._hist
            td, tv = (d1 - d0) / self._scale, v1 - v0
            norm = math.hypot(td, tv)
            td, tv = td / norm, tv / norm
            b = self.border
            b.constraint = -(td / self._scale) * self._tip_row
            b.parameter_coefficient = tv / self.model.reference_volume
            b.target = (target - self._s) + td * d1 / self._scale + tv * v1

    def solve(self, step: int):
        if self.mode == "volume" or self._homing:
            return self.solver.solve(step=step)
        return self.solver.solve(step=step, border=self.border)  # deflection or arclength

    def _switch_to_bordered(self, prev: StepRecord, rec: StepRecord) -> None:
        """After the first volume step: continue in d (or the tip compression), with step limits
        scaled by its rate of change per unit V/V0 there."""
        dv = prev.volume_fraction - rec.volume_fraction
        if self.control_kind == "tip":
            scale = (prev.tip_stretch - rec.tip_stretch) / dv
        else:
            scale = (rec.d - prev.d) / dv
        self.mode = self.control_kind
        self._s = 0.0
        self._hist = [(prev.d, prev.volume_fraction), (rec.d, rec.volume_fraction)]
        self._scale = scale
        self.steps.size *= scale
        self._prev_vec = None
        if self.border is None:
            self._setup_border()

    def limits(self) -> tuple[float, float, float]:
        """(max_step, min_step, locate_tolerance) in the current control variable."""
        k = self._control_scale()
        largest = min(self.max_step, APPROACH_STEP) if self._approach else self.max_step
        return largest * k, self.min_step * k, self.locate_tolerance * k

    def _control_scale(self) -> float:
        """The current control's change per unit V/V0 (by which the step limits are scaled)."""
        return 1.0 if self.mode in ("volume", "arclength") else self._scale

    def _within_reach(self, rec: StepRecord, prev: StepRecord) -> bool:
        """Whether an event is within reach of ``rec`` (see ``APPROACH_STEP``)."""
        if not self._gridded or not self._last_step > 0:
            return False
        reach = (self.max_step + APPROACH_MARGIN) * self._control_scale()
        monitors = [(rec.min_det_F, prev.min_det_F, MIN_DET_F),
                    (rec.foot_min_det_F, prev.foot_min_det_F, MIN_FOOT_DET_F),
                    (rec.wall_min_stretch, prev.wall_min_stretch, WALL_CREASE_STRETCH[self.model.geometry]),
                    (rec.min_surface_stretch, prev.min_surface_stretch, MIN_SURFACE_STRETCH),
                    (rec.min_eigenvalue, prev.min_eigenvalue, 0.0)]
        return any(now - reach * max(before - now, 0.0) / self._last_step <= threshold
                   for now, before, threshold in monitors if math.isfinite(now) and math.isfinite(before))

    # --- checkpoint ---------------------------------------------------------------------------
    def state(self) -> dict:
        """Everything the branch needs to go on exactly as it would have (JSON), the continuation's
        included; the predictor's previous state vector is in :meth:`state_arrays`."""
        return {"continuation": self.continuation.state(), "mode": self.mode,
                "scale": getattr(self, "_scale", 1.0), "v_target": float(self.model.v_target.Get()),
                "border_target": self.border.target if self.border is not None else None,
                "limit_points": self.limit_points, "instabilities": self.instabilities,
                "control_turns": self.control_turns,
                "s": getattr(self, "_s", 0.0), "hist": getattr(self, "_hist", None),
                "unstable_mode": list(self._unstable_mode) if self._unstable_mode else None,
                "jump_from": self._jump_from, "last_step": self._last_step, "eig_max": self._eig_max,
                "mode_location": list(self._mode_location) if self._mode_location else None,
                "prev_vt": self._prev_vt, "prev_load": self._prev_load, "slope0": self._slope0,
                "kappa_checked": self._kappa_checked if math.isfinite(self._kappa_checked) else None,
                "check_every_step": self._check_every_step,
                "path": list(self._path) if self._path is not None else None, "checks": self._checks,
                "skipped": self._skipped, "last_eigenvalues": self._last_eigenvalues,
                "before": _record_dict(self._before) if self._before is not None else None,
                "solver": self.solver.inverse_name, "approach": self._approach}

    def state_arrays(self) -> dict[str, np.ndarray]:
        """The predictor's previous state vector and the last stability modes (the next eigenvalue
        solve starts from them, and whether a check is skipped is decided from them)."""
        arrays = {f"stability_{k}": v for k, v in self.stability.modes().items()}
        if self._prev_vec is not None:
            arrays["prev_vec"] = self._prev_vec
        return arrays

    def restore_state(self, state: dict, arrays: dict[str, np.ndarray]) -> None:
        self.continuation.restore_state(state["continuation"])
        self.steps = self.continuation.steps
        self.mode = state["mode"]
        self._scale = state["scale"]
        self.limit_points = list(state["limit_points"])
        self.instabilities = list(state["instabilities"])
        self.control_turns = list(state.get("control_turns", []))
        self._s = state["s"]
        self._hist = [tuple(h) for h in state["hist"]] if state["hist"] else None
        self._unstable_mode = tuple(state["unstable_mode"]) if state["unstable_mode"] else None
        self._jump_from = state["jump_from"]
        self._last_step = state["last_step"]
        self._eig_max = state["eig_max"]
        self._mode_location = tuple(state["mode_location"]) if state["mode_location"] else None
        self._prev_vt, self._prev_load, self._slope0 = state["prev_vt"], state["prev_load"], state["slope0"]
        self._kappa_checked = state["kappa_checked"] if state["kappa_checked"] is not None else math.inf
        self._check_every_step = state["check_every_step"]
        self._path = tuple(state["path"]) if state.get("path") else None
        self._checks = [(float(a), list(b)) for a, b in state.get("checks", [])]
        self._skipped = int(state.get("skipped", 0))
        self._last_eigenvalues = list(state.get("last_eigenvalues", []))
        self._before = _record(state["before"]) if state["before"] else None
        self._prev_vec = arrays.get("prev_vec")
        self.stability.restore_modes({k[len("stability_"):]: v for k, v in arrays.items()
                                      if k.startswith("stability_")})
        self.solver.inverse_name = state.get("solver", self.solver.inverse_name)
        self._approach = bool(state.get("approach", False))
        self.model.v_target.Set(state["v_target"])
        if self.mode in ("deflection", "tip", "arclength") and self.border is None:
            self._setup_border()
        if self.border is not None:
            self.border.target = state["border_target"]
        self._restored = True

    # --- the continuation's hooks -------------------------------------------------------------
    def run(self, start_fraction: float = 1.0, start_step: int = 0, *, prev: StepRecord | None = None,
            on_step: Callable[[StepRecord], None] | None = None) -> StopInfo:
        """Follow the branch from the current state (the accepted record ``prev``) to a stop."""
        if prev is None:
            prev = self.observe(start_step, start_fraction, 0)
        self.continuation.step = max(self.continuation.step, start_step)
        if self.mode in ("deflection", "tip") and not getattr(self, "_restored", False):
            self.border.target = -self._bordered_control()
        return self.continuation.run(prev, on_step=on_step)

    @property
    def events(self) -> tuple[str, ...]:
        located = self.mode != "volume" and self._landed is None and not self._homing
        # the minimum of V located like any event: d_b to within the locate tolerance of the control
        minimum = ("volume_minimum",) if self.stop_at_volume_minimum else ()
        return EVENTS + minimum + (("target_reached",) if located else ())

    def target(self, current: float, size: float) -> float:
        size = self._on_grid(size)
        if self.mode != "volume":
            home = self._homing_target(current, size)
            return home if home is not None else current + size
        if self.inflating:
            return min(current + size, self.final_volume)
        return max(current - size, self.final_volume)

    def snapshot(self):
        backup = self.model.state.vec.CreateVector()
        backup.data = self.model.state.vec
        return backup, float(self.model.v_target.Get())

    def restore(self, snap) -> None:
        self.model.state.vec.data = snap[0]
        self.model.v_target.Set(snap[1])
        self._homing = False

    def record(self, step: int, target: float, report) -> StepRecord:
        m = self.model
        if self.mode == "volume":
            fraction = target
        elif self._homing:
            fraction = self.final_volume
        else:
            fraction = float(m.v_target.Get()) / m.reference_volume
        return self.observe(step, fraction, report.iterations)

    def located(self, stop: StopInfo) -> None:
        # the smaller steps must see the instability too, not only every few steps
        self._check_every_step = self._check_every_step or stop.reason == "loss_of_stability"

    def stalled(self, step: int, prev: StepRecord, exc: ConvergenceError, steps: StepControl) -> StopInfo | None:
        """Newton failed at the smallest step: jump over a bifurcation (``follow_unstable``), or say why."""
        min_step = self.limits()[1]
        if self.follow_unstable and self._jump_from != step:
            # at a bifurcation the tangent is singular and Newton stalls in small steps; a step
            # larger than the last accepted one lands on the branch beyond it
            self._jump_from = step
            steps.size = 4 * self._last_step
            return None
        stop = self.check(prev, None)
        if stop is not None:
            return stop
        if self.stability_every and not math.isfinite(prev.min_eigenvalue) and prev.step > 0:
            # a step whose check was skipped: the state is ``prev`` again, look now
            prev.min_eigenvalue = self._lowest_eigenvalue(prev.kappa)
            self._eig_max = max(self._eig_max, prev.min_eigenvalue)
        if self._eig_max > 0 and prev.min_eigenvalue < 0.1 * self._eig_max:
            where = self._mode_location
            return StopInfo("loss_of_stability", f"Newton stalls where the lowest eigenvalue "
                            f"of the constrained Hessian has fallen to {prev.min_eigenvalue:.3g} "
                            f"(from {self._eig_max:.3g}) mu/ell^2: the branch reaches a "
                            f"bifurcation; its mode is largest at X = ({where[0]:.4g}, "
                            f"{where[1]:.4g}) ell", where,
                            {"min_eigenvalue": prev.min_eigenvalue, "max_eigenvalue": self._eig_max})
        turn = self._turning_in_d(prev) or self._tip_control_turns(prev)
        if turn is not None:
            return turn
        if self._volume_still_falls(prev):
            self._to_volume_control(prev, steps)
            return None
        return StopInfo("solver_failure", f"{exc} (step size below {min_step:g})",
                        details={"last_volume_fraction": prev.volume_fraction, "control": self.mode})

    def accept(self, rec: StepRecord, prev: StepRecord, snap, current: float, target: float,
               stop: StopInfo | None, step: int) -> StepRecord:
        backup, vt_backup = snap
        self._prev_vec, self._prev_vt, self._prev_load = backup.FV().NumPy().copy(), vt_backup, current
        self._last_step = abs(target - current)
        if self.mode == "arclength":
            self._s = target
            self._hist = [self._hist[1], (rec.d, rec.volume_fraction)]
        if self.mode != "volume" and rec.volume_fraction > prev.volume_fraction and not self.limit_points:
            # V passed a minimum along the branch: under volume control the furrow would jump here
            self.limit_points.append({"step": prev.step, "volume_fraction": prev.volume_fraction,
                                      "d_over_ell": prev.d, "kappa_ell": prev.kappa})
            if not rec.min_eigenvalue < 0:
                # the step jumped over the zero crossing of the mode, which is unstable under
                # volume control from here on: look again, where a tip mode's eigenvalue goes
                rec.min_eigenvalue = self._lowest_eigenvalue(rec.kappa)
        if stop is not None and stop.reason == "target_reached" and self.mode != "volume" and not self._homing:
            if self._landed is not None:
                rec, self._landed = self._landed, None
                rec.step = step
            else:
                rec = self._land_on_volume(rec, step) or rec
        # beyond the minimum of V the furrow is unstable under volume control (the experiment)
        rec.past_volume_minimum = bool(self.limit_points)
        self._homing = False
        return rec

    def advance(self, rec: StepRecord, prev: StepRecord) -> None:
        self._approach = self._approach or self._within_reach(rec, prev)
        if self.mode == "volume" and self.control_kind in ("deflection", "tip", "arclength") and not self.control_turns:
            self._switch_to_bordered(prev, rec)  # after the first volume step (not after a turn to V)
        elif self._slope0 is None and rec.d > prev.d:
            self._slope0 = (prev.tip_stretch - rec.tip_stretch) / (rec.d - prev.d)
        self._before = prev
        s_prev = self._path[0] if self._path is not None else 0.0
        d_prev = self._path[1] if self._path is not None else prev.d
        v_prev = self._path[2] if self._path is not None else prev.volume_fraction
        path = s_prev + abs(rec.d - d_prev) + abs(rec.volume_fraction - v_prev)
        self._path = (path, rec.d, rec.volume_fraction)
        if math.isfinite(rec.min_eigenvalue):
            self._checks = (self._checks + [(path, list(self._last_eigenvalues))])[-2:]
            self._skipped = 0
        if math.isfinite(rec.min_eigenvalue) and math.isfinite(rec.kappa):
            self._kappa_checked = rec.kappa
            if rec.min_eigenvalue < 0:
                self._unstable_mode = (rec.min_eigenvalue, rec.kappa)

    def _turning_in_d(self, prev: StepRecord) -> StopInfo | None:
        """A maximum of d under deflection control: the tip compresses while d no longer grows.

        Detected from the last two accepted steps: the tip stretch falls more than
        ``TURNING_RATIO`` times faster per unit d than over the first deflection-controlled steps.
        """
        if self.mode != "deflection" or not self._slope0 or self._slope0 < 0 or self._before is None:
            return None
        dd = prev.d - self._before.d
        dlam = self._before.tip_stretch - prev.tip_stretch
        if not (dlam > 0 and dd < dlam / (TURNING_RATIO * self._slope0)):
            return None
        return StopInfo("limit_point", f"d reaches a maximum, d/ell = {prev.d:.6g} (V/V0 = "
                        f"{prev.volume_fraction:.5g}, kappa*ell = {prev.kappa:.4g}, tip stretch "
                        f"{prev.tip_stretch:.4f}): the tip sharpens at a fixed deflection, which "
                        f"deflection control cannot follow; --control tip passes it",
                        (0.0, self.model.domain.thickness),
                        {"d_over_ell": prev.d, "volume_fraction": prev.volume_fraction,
                         "kappa_ell": prev.kappa, "tip_stretch": prev.tip_stretch,
                         "dlambda_dd": dlam / max(dd, 1e-300), "dlambda_dd_initial": self._slope0})

    def _volume_still_falls(self, prev: StepRecord) -> bool:
        """Tip control has stalled where V still falls and has passed no minimum: V can take over.

        Tip control is there to pass the minimum of V (d_b); before it, V is as good a control, and
        the volume-constrained state is followed where prescribing the tip stretch no longer can be:
        at a minimum of the tip stretch (``_turning_in_tip``), or where the tip hardly moves while
        the inclusion wall collapses."""
        if self.mode != "tip" or self.inflating or self.limit_points or self._before is None:
            return False
        return self._before.volume_fraction > prev.volume_fraction

    def _turning_in_tip(self, prev: StepRecord) -> bool:
        """Whether the tip stretch is at a minimum (V still falling): over the last two accepted steps
        it falls ``TURNING_RATIO`` times more slowly per unit V/V0 than over the first step under tip
        control (``_scale``). The broad dimple over a small inclusion does so; no tip stretch beyond
        it can be prescribed, so Newton fails there at every step size."""
        if self._before is None or not getattr(self, "_scale", 0.0) > 0:
            return False
        dv = self._before.volume_fraction - prev.volume_fraction
        dlam = self._before.tip_stretch - prev.tip_stretch
        return dv > 0 and dlam < dv * self._scale / TURNING_RATIO

    def _to_volume_control(self, prev: StepRecord, steps: StepControl) -> None:
        """Go on from ``prev`` under volume control (``_volume_still_falls``), recorded in
        ``control_turns`` with its cause. The secant predictor goes on from the last two states,
        their V the control."""
        m = self.model
        dv = self._before.volume_fraction - prev.volume_fraction
        cause = "tip_stretch_minimum" if self._turning_in_tip(prev) else "tip_control_stalls"
        self.control_turns.append({"step": prev.step, "volume_fraction": prev.volume_fraction, "d_over_ell": prev.d,
                                   "tip_stretch": prev.tip_stretch, "wall_min_stretch": prev.wall_min_stretch,
                                   "min_det_F": prev.min_det_F, "cause": cause, "from": self.mode, "to": "volume"})
        log.info("tip control stalls at V/V0 = %.6g, tip stretch %.6g (%s): going on under volume control",
                 prev.volume_fraction, prev.tip_stretch, cause)
        self.mode = "volume"
        self._prev_load = self._prev_vt / m.reference_volume  # the state before prev, in V/V0
        m.v_target.Set(prev.volume_fraction * m.reference_volume)
        steps.size = min(self.max_step, max(dv, TURN_STEP))

    def _tip_control_turns(self, prev: StepRecord) -> StopInfo | None:
        """The tip creases where tip control stalls beyond the creasing threshold of a flat surface
        (tip stretch below ``VANISHING_STRETCH``): its control turns while d still grows.

        The bordered Jacobian [[K, b], [c, 0]] (b = dR/dV, c the control's row) is singular where K is
        or where the control's rate c . K^-1 b vanishes; ``stalled`` has looked at the lowest eigenvalue
        of the constrained Hessian first. Both rates, of the control and of d per unit V, come from one
        solve with the tangent at ``prev`` (``TIP_TURN_FRACTION``). A tip less compressed cannot crease:
        there a stall goes on under volume control (``_volume_still_falls``)."""
        from crease.scenarios.block.config import VANISHING_STRETCH

        if (self.mode != "tip" or self._before is None or not self._slope0 or self._slope0 < 0
                or not prev.d > self._before.d or not prev.tip_stretch < VANISHING_STRETCH):
            return None
        dx = self.solver.response(self.border.load_gradient) * self.model.reference_volume  # per unit V/V0
        rate = -float(self.border.constraint @ dx)  # d(1 - lambda_1)/d(V/V0)
        rate_d = -float(self._tip_row @ dx)  # dd/d(V/V0), negative while d grows as V falls
        per_d = rate / rate_d if rate_d < 0 else math.inf
        if not abs(per_d) < TIP_TURN_FRACTION * self._slope0:
            return None
        return StopInfo("surface_folding", f"the surface folds at the tip: the stretch next to it stops "
                        f"falling (by {per_d:.3g} per unit d, {self._slope0:.3g} at the start) while d grows, "
                        f"at d/ell = {prev.d:.6g} (V/V0 = {prev.volume_fraction:.5g}, tip stretch "
                        f"{prev.tip_stretch:.4f}); tip control cannot pass it",
                        (0.0, self.model.domain.thickness),
                        {"d_over_ell": prev.d, "volume_fraction": prev.volume_fraction,
                         "tip_stretch": prev.tip_stretch, "dcontrol_dd": per_d,
                         "dcontrol_dd_initial": self._slope0, "dd_dvolume": rate_d,
                         "last_unfolded_step": prev.step})

    def _land_on_volume(self, rec: StepRecord, step: int) -> StepRecord | None:
        """Finish a deflection-controlled run exactly on ``final_volume`` (one volume-controlled solve)."""
        m = self.model
        backup = m.state.vec.CreateVector()
        backup.data = m.state.vec
        vt = float(m.v_target.Get())
        m.v_target.Set(self.final_volume * m.reference_volume)
        try:
            report = self.solver.solve(step=step)
        except ConvergenceError:
            m.state.vec.data = backup
            m.v_target.Set(vt)
            return None
        return self.observe(step, self.final_volume, rec.newton_iterations + report.iterations)

    @property
    def _gridded(self) -> bool:
        """Whether steps are whole numbers of APPROACH_STEP: a deflation in V or d (tip control and a
        re-inflation take the steps they are given)."""
        return self.control_kind != "tip" and not self.inflating

    def _on_grid(self, size: float) -> float:
        """The step taken for the step control's ``size``: at most APPROACH_STEP once an event is within
        reach (``_approach``); before, a whole number of APPROACH_STEPs from that size up (scaled to the
        control). The states of a run are then states of the run with ``max_step = APPROACH_STEP``, and
        an event is approached from the same state, in the same steps, as that run approaches it."""
        if not self._gridded:
            return size
        base = APPROACH_STEP * self._control_scale()
        if self._approach:
            size = self.steps.size = min(size, base)
            return size
        if size < base * (1 - 1e-9):
            return size
        return base * math.floor(size / base + 1e-9)

    def _homing_target(self, current: float, size: float) -> float | None:
        """The bordered control at which the secant predictor reaches V = ``final_volume``, if a step
        of ``size`` would bring V to within the locate tolerance of it or past it (None otherwise).

        That step is then made under volume control onto ``final_volume`` (``_homing``), from the
        state the secant predicts there: the run ends on the final volume in one solve."""
        if self.inflating or self._prev_vec is None or self._prev_load is None or self._prev_load == current:
            return None
        v0 = self.model.reference_volume
        v = float(self.model.v_target.Get()) / v0
        dv = v - self._prev_vt / v0  # the change of V/V0 over the last step
        w = size / (current - self._prev_load)
        if not (dv < 0 and w > 0) or v + dv * w > self.final_volume + self.locate_tolerance:
            return None
        self._homing = True
        return current + (current - self._prev_load) * (self.final_volume - v) / dv

    def predict(self, current: float, target: float) -> None:
        """Secant predictor: extrapolate the last two converged states linearly in the control."""
        if self._prev_vec is None or self._prev_load is None or self._prev_load == current:
            return
        w = (target - current) / (current - self._prev_load)
        cur = self.model.state.vec.FV().NumPy()
        cur += (cur - self._prev_vec) * w
        if self.mode != "volume":
            vt = float(self.model.v_target.Get())
            self.model.v_target.Set(vt + (vt - self._prev_vt) * w)


def _surface_fold(stretch: np.ndarray, half: int = 8) -> int | None:
    """Index of a sample segment where the surface stretch collapses locally, or None."""
    if stretch.min() < MIN_SURFACE_STRETCH:
        return int(np.argmin(stretch))
    from scipy.ndimage import median_filter

    ref = median_filter(stretch, size=2 * half + 1, mode="nearest")
    bad = np.nonzero(stretch < FOLD_RATIO * ref)[0]
    return int(bad[np.argmin(stretch[bad])]) if bad.size else None


def _element_center(mesh: ngs.Mesh, el) -> tuple[float, float]:
    pts = np.array([mesh.vertices[v.nr].point for v in el.vertices])
    return tuple(pts.mean(axis=0))


def _record_dict(rec: StepRecord) -> dict:
    """A step record as JSON-able values (for the controller state of a checkpoint)."""
    from dataclasses import asdict

    return {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in asdict(rec).items()}


def _record(values: dict) -> StepRecord:
    """A step record from the values of :func:`_record_dict` (or of a record file)."""
    return StepRecord(**{k: (np.asarray(v) if k in ("surface_x", "surface_y") else v) for k, v in values.items()})
