"""Newton's method for a stationary point of a Lagrangian: one termination logic for every solve.

The unknowns are the DOF vector x of an NGSolve GridFunction, part of it held fixed (Dirichlet values,
contact), and optionally one scalar lambda with one extra scalar equation g = 0 (a *border*: the load
parameter of a continuation in another quantity, or the compression of a crease with K = 0 at its end).
The Lagrangian is a saddle-point functional (pressure multipliers), so the merit function is the
Euclidean norm of the residual over the free DOFs, sqrt(|R_f|^2 + (w g)^2); Dirichlet rows hold
reactions and are left out.

Termination, for every solve alike:

* converged when the merit is below ``max(atol, rtol * merit_0)``;
* or when it is at the round-off floor of the residual, ``eps * || |K| |x| ||`` over the free rows
  (plus the border's share): the size of the rounding errors of evaluating ``R`` at ``x`` itself
  (each row of R sums terms of the size of ``|K_ij| |x_j|``), below which no step can lower the merit;
* a line search that cannot lower the merit at the floor is a converged state, not a failure; above it
  the iteration is repeated once with the other direct solver, then ``ConvergenceError`` is raised with
  the merit history.

Each linear solve is checked by its residual ``|K du - r| <= 1e-8 |r|`` and refined once with the same
factorisation if needed (a regularised ``sparsecholesky`` factorisation: until 1e-14, ``REGULARISATION``);
a solver that still fails the check is replaced by the other one.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, field
from typing import Callable, Protocol

import numpy as np
import ngsolve as ngs
import scipy.sparse as sp

from crease.errors import ConvergenceError

log = logging.getLogger(__name__)

EPS = float(np.finfo(float).eps)
SOLVERS = ("umfpack", "sparsecholesky")
#: a linear solve is accepted when |K du - r| <= LINEAR_RTOL |r| on the free rows
LINEAR_RTOL = 1e-8
#: NGSolve's ``sparsecholesky`` is an LDL^T without pivoting: the zero diagonal of a saddle-point
#: matrix's multiplier block (solid pressures, the inclusion pressure) is a zero pivot, NaN. For the
#: factorisation only, those diagonals are set to -REGULARISATION times the median of the nonzero free
#: diagonal (a quasi-definite matrix, which has an LDL^T in any order), and each solve is refined
#: against the exact matrix until |K du - r| <= REFINED_RTOL |r| (at most MAX_REFINEMENTS steps).
#: Measured on a 20k-DOF furrow tangent: relative residual 8.5e-10 from the factorisation, 1.7e-15
#: after one refinement step; factorisation 0.19 s and solve 0.012 s against UMFPACK's 0.29 and 0.059 s
#: (1e-12: 1.5e-8 then 1.6e-14; 1e-14: 7e-6, the small pivots' growth, then 2.6e-10, 2.9e-15).
REGULARISATION = 1e-10
REFINED_RTOL = 1e-14
MAX_REFINEMENTS = 3


@dataclass(frozen=True, kw_only=True)
class NewtonOptions:
    """Tolerances of one Newton solve (merit in the units of the residual).

    ``atol``, ``rtol``: converged when the merit is <= max(atol, rtol * merit_0).
    ``floor_factor``: the merit counts as converged below ``floor_factor`` times the round-off floor.
    ``inverse``: the first direct solver tried ('umfpack' or 'sparsecholesky', the latter with its zero
    pivots regularised and every solve refined: ``REGULARISATION``).
    """

    atol: float = 1e-10
    rtol: float = 1e-10
    max_iterations: int = 25
    min_damping: float = 1.0 / 64
    inverse: str = "umfpack"
    floor_factor: float = 10.0

    def __post_init__(self) -> None:
        if self.inverse not in SOLVERS:
            raise ValueError(f"inverse must be one of {SOLVERS} (got {self.inverse!r})")


class Parameter(Protocol):
    """A scalar unknown: ``ngs.Parameter`` or anything with ``Get()`` and ``Set(value)``."""

    def Get(self) -> float: ...  # noqa: N802 - NGSolve's spelling
    def Set(self, value: float) -> None: ...  # noqa: N802


@dataclass
class Border:
    """One scalar unknown lambda and one equation g(x, lambda) = 0 beside the equilibrium R_f = 0.

    ``g = c . x + c_lambda lambda + a . R(x) - target``, with ``c`` = ``constraint``,
    ``c_lambda`` = ``parameter_coefficient`` and ``a`` = ``residual_functional`` (a linear functional of
    the full residual, reactions included: the edge intensity K at the end of a contact zone).
    lambda enters the residual explicitly with ``load_gradient`` = dR/dlambda at fixed x, and/or moves
    fixed DOFs along ``fixed_direction`` = dx_fixed/dlambda. ``weight`` scales g in the merit.
    """

    parameter: Parameter
    target: float = 0.0
    constraint: np.ndarray | None = None
    parameter_coefficient: float = 0.0
    residual_functional: np.ndarray | None = None
    load_gradient: np.ndarray | None = None
    fixed_direction: np.ndarray | None = None
    weight: float = 1.0

    def value(self, x: np.ndarray, residual: np.ndarray) -> float:
        """g at the state ``x`` with full residual ``residual``."""
        g = self.parameter_coefficient * self.parameter.Get() - self.target
        if self.constraint is not None:
            g += float(self.constraint @ x)
        if self.residual_functional is not None:
            g += float(self.residual_functional @ residual)
        return g

    def residual(self, x: np.ndarray) -> float:
        """g of a border without a residual functional (a linear constraint on x and lambda)."""
        if self.residual_functional is not None:
            raise ValueError("this border's g depends on the residual: use value(x, residual)")
        return self.value(x, x)


@dataclass
class NewtonReport:
    """Outcome of one solve: iterations, final merit, how it converged, the per-iteration history."""

    iterations: int
    residual: float
    floor: float = float("nan")
    converged_by: str = "tolerance"
    damping: list[float] = field(default_factory=list)
    history: list[dict] = field(default_factory=list)
    timing: dict[str, float] = field(default_factory=dict)


def _bits(mask: np.ndarray) -> ngs.BitArray:
    bits = ngs.BitArray(mask.size)
    bits.Clear()
    for i in np.flatnonzero(mask):
        bits.Set(int(i))
    return bits


def _storage(mat) -> tuple[int, int]:
    """The address and size of an NGSolve sparse matrix's values: the same matrix while both stay."""
    vals = mat.AsVector().FV().NumPy()
    return vals.__array_interface__["data"][0], vals.size


def diagonal_positions(mat) -> tuple[np.ndarray, np.ndarray]:
    """(positions in the values of an NGSolve sparse matrix, row numbers) of its diagonal entries."""
    rows, cols, _ = mat.COO()
    rows, cols = np.asarray(rows), np.asarray(cols)
    pos = np.flatnonzero(rows == cols)
    return pos, rows[pos]


def regularised_cholesky(mat, free_bits, free: np.ndarray, diagonal: tuple[np.ndarray, np.ndarray]):
    """NGSolve's ``sparsecholesky`` of ``mat`` on the free DOFs with its free zero diagonals set to
    -REGULARISATION x the median free nonzero diagonal for the factorisation (restored to 0 at once);
    returns (factorisation, whether any diagonal was regularised). ``diagonal``: ``diagonal_positions``.
    """
    pos, idx = diagonal
    vals = mat.AsVector().FV().NumPy()
    d, f = vals[pos], free[idx]
    zero = pos[(d == 0.0) & f]
    nonzero = np.abs(d[(d != 0.0) & f])
    vals[zero] = -REGULARISATION * (float(np.median(nonzero)) if nonzero.size else 1.0)
    try:
        inv = mat.Inverse(free_bits, inverse="sparsecholesky")
    finally:
        vals[zero] = 0.0
    return inv, bool(zero.size)


def scipy_matrix(mat) -> sp.csr_matrix:
    """An assembled NGSolve sparse matrix as a scipy CSR matrix."""
    rows, cols, vals = mat.COO()
    n = mat.height
    return sp.csr_matrix((np.asarray(vals), (np.asarray(rows), np.asarray(cols))), shape=(n, n))


class Newton:
    """Solve ``R(x) = 0`` on the free DOFs of ``state`` for the Lagrangian ``form`` (``Variation`` terms).

    The set of fixed DOFs is the space's Dirichlet DOFs plus those given to :meth:`set_fixed` (contact,
    a prescribed fold). ``solve`` iterates from the current state; ``solve_fixed_to`` moves fixed DOFs
    to new values with a consistent predictor and solves.
    """

    def __init__(self, form: ngs.BilinearForm, state: ngs.GridFunction, options: NewtonOptions | None = None,
                 *, inadmissible: Callable[[], str | None] | None = None):
        self.form = form
        #: called at a converged state: a reason why it is not a state of the solid (raises), or None
        self.inadmissible = inadmissible
        self.state = state
        self.options = options or NewtonOptions()
        fd = state.space.FreeDofs()
        self._space_free = np.array([fd[i] for i in range(len(fd))], dtype=bool)
        self._res = state.vec.CreateVector()
        self._du = state.vec.CreateVector()
        self._tmp = state.vec.CreateVector()
        self._out = state.vec.CreateVector()
        self.timing = {"assembly": 0.0, "factorisation": 0.0, "solve": 0.0, "residual": 0.0}
        self.inverse_name = self.options.inverse
        #: (factorisation, free DOFs) of the tangent at the last iterate of the last solve that converged
        #: after at least one iteration: within that iteration's correction of the solved state's tangent
        self.last_factorisation: tuple | None = None
        self.external: np.ndarray | None = None  # nodal forces beside the Lagrangian's (release of a constraint)
        self.set_fixed(np.zeros(0, dtype=int))

    # --- free and fixed DOFs -------------------------------------------------------------------
    def set_fixed(self, fixed) -> None:
        """Free DOFs = the space's free DOFs minus ``fixed`` (global indices)."""
        free = self._space_free.copy()
        free[np.asarray(fixed, dtype=int)] = False
        self.free = free
        self._free_bits = _bits(free)

    @property
    def vec(self) -> np.ndarray:
        return self.state.vec.FV().NumPy()

    # --- residual and merit --------------------------------------------------------------------
    def residual(self) -> np.ndarray:
        """The full residual R(x) - f (a view, overwritten by the next evaluation); ``f`` is the
        ``external`` force vector (None: no external forces)."""
        t = time.perf_counter()
        self.form.Apply(self.state.vec, self._res)
        self.timing["residual"] += time.perf_counter() - t
        r = self._res.FV().NumPy()
        if self.external is not None:
            r -= self.external
        return r

    def merit(self, border: Border | None = None) -> tuple[float, float]:
        """(merit, g): sqrt(|R_f|^2 + (w g)^2) and the border's g (0 without a border)."""
        r = self.residual()
        rf = float(np.linalg.norm(r[self.free]))
        if border is None:
            return rf, 0.0
        g = border.value(self.vec, r)
        return math.hypot(rf, border.weight * g), g

    def roundoff_floor(self, border: Border | None = None) -> float:
        """eps * || (|K| |x|)_free ||, with the border's share: the rounding error of R at x.

        Uses the tangent last assembled (``form.mat``)."""
        absk = abs(scipy_matrix(self.form.mat))
        size = absk @ np.abs(self.vec)
        floor = EPS * float(np.linalg.norm(size[self.free]))
        if border is not None:
            share = 0.0
            if border.residual_functional is not None:
                share += float(np.abs(border.residual_functional) @ size)
            if border.constraint is not None:
                share += float(np.abs(border.constraint) @ np.abs(self.vec))
            floor = math.hypot(floor, EPS * border.weight * share)
        return floor

    # --- linear algebra ------------------------------------------------------------------------
    def _assemble(self) -> None:
        t = time.perf_counter()
        self.form.AssembleLinearization(self.state.vec)
        self.timing["assembly"] += time.perf_counter() - t
        # one per iteration, those of solves that fail included (a solver switch re-factorises only)
        self.timing["assemblies"] = self.timing.get("assemblies", 0) + 1

    def factorise(self):
        """The direct solver of the assembled tangent on the free DOFs.

        UMFPACK's factorisation is kept and refactored in place (``Update``: the numeric factorisation of
        the new values with the symbolic analysis of the first, the ordering of the same sparsity) while
        the matrix and the free DOFs stay the same; anything else gets a new factorisation."""
        t = time.perf_counter()
        mat = self.form.mat
        key = (self.inverse_name, _storage(mat))
        cached = getattr(self, "_factor", None)
        inv = None
        if (cached is not None and cached[0] == key and np.array_equal(cached[1], self.free)
                and self.inverse_name == "umfpack"):
            inv = cached[2]
            inv.Update()
        if inv is None and self.inverse_name == "sparsecholesky":
            inv = self._regularised_cholesky(mat, key)
        elif inv is None:
            inv = mat.Inverse(self._free_bits, inverse=self.inverse_name)
            self._factor = (key, self.free.copy(), inv)
        self.timing["factorisation"] += time.perf_counter() - t
        self.timing["factorisations"] = self.timing.get("factorisations", 0) + 1
        return inv

    def _regularised_cholesky(self, mat, key):
        """``regularised_cholesky`` of the tangent, marked for refined solves."""
        cached = getattr(self, "_diagonal", None)
        if cached is None or cached[0] != key:
            self._diagonal = cached = (key, diagonal_positions(mat))
        inv, regularised = regularised_cholesky(mat, self._free_bits, self.free, cached[1])
        self._regularised = inv if regularised else None
        return inv

    def _apply(self, op, v: np.ndarray) -> np.ndarray:
        self._tmp.FV().NumPy()[:] = v
        self._out.data = op * self._tmp
        return self._out.FV().NumPy().copy()

    def _solve_checked(self, inv, rhs: np.ndarray) -> tuple[np.ndarray, float]:
        """x = K_ff^-1 rhs_f, refined once if its linear residual is above LINEAR_RTOL; (x, rel. residual)."""
        t = time.perf_counter()
        b = np.where(self.free, rhs, 0.0)
        nb = float(np.linalg.norm(b))
        x = self._apply(inv, b)
        rel = 0.0
        # a regularised factorisation is refined to REFINED_RTOL (until it stalls), any other once if needed
        regularised = inv is getattr(self, "_regularised", None)
        target, steps = (REFINED_RTOL, MAX_REFINEMENTS) if regularised else (LINEAR_RTOL, 1)
        if nb > 0:
            last = math.inf
            for refinement in range(steps + 1):
                lin = np.where(self.free, self._apply(self.form.mat, x), 0.0) - b
                rel = float(np.linalg.norm(lin)) / nb
                if not math.isfinite(rel):
                    rel = math.inf
                    break
                if rel <= target or refinement == steps or rel > 0.5 * last:
                    break
                last = rel
                x -= self._apply(inv, lin)
        self.timing["solve"] = self.timing.get("solve", 0.0) + time.perf_counter() - t
        return x, rel

    # --- the iteration -------------------------------------------------------------------------
    def solve(self, *, border: Border | None = None, step: int | None = None,
              monitor: Callable | None = None) -> NewtonReport:
        """Newton iterations from the current state; raises ``ConvergenceError`` on failure.

        ``monitor(state)`` is called after every accepted iterate and may raise to abort.
        """
        opt = self.options
        where = f"step {step}: " if step is not None else ""
        self.last_factorisation = None
        m, g = self.merit(border)
        m0 = m
        tol = max(opt.atol, opt.rtol * m0)
        report = NewtonReport(iterations=0, residual=m, history=[{"merit": m}])
        if not math.isfinite(m):
            raise ConvergenceError(f"{where}residual is not finite at the initial guess", step=step)
        fallback_used = False
        it = 0
        # the residual at the current iterate, as the merit's evaluation left it (None: evaluate it)
        r_now = self._res.FV().NumPy().copy()
        while m > tol:
            if it >= opt.max_iterations:
                if not math.isfinite(report.floor):
                    report.floor = self.roundoff_floor(border)
                if m <= opt.floor_factor * report.floor:
                    report.converged_by = "round-off floor"
                    break
                raise ConvergenceError(
                    f"{where}Newton did not converge in {opt.max_iterations} iterations (merit {m:.3e} > "
                    f"tolerance {tol:.3e}; {self._history_text(report)})", step=step)
            self._assemble()
            inv = self.factorise()
            rhs = r_now if r_now is not None else self.residual().copy()
            du, lin = self._solve_checked(inv, rhs)
            if lin > LINEAR_RTOL:
                self._switch_solver(f"linear residual {lin:.1e}")
                inv = self.factorise()
                du, lin = self._solve_checked(inv, rhs)
            dlam = 0.0
            if border is not None:
                du, dlam = self._bordered_step(inv, du, g, border)
            alpha, m_new, g_new = self._line_search(du, dlam, border, m, tol)
            # the line search's last evaluation is at the iterate it accepted (or at a rejected one)
            r_now = self._res.FV().NumPy().copy() if alpha is not None else None
            if alpha is None:
                if not math.isfinite(report.floor):  # only needed here: one |K| |x| product
                    report.floor = self.roundoff_floor(border)
                if m <= opt.floor_factor * report.floor:
                    report.converged_by = "round-off floor"
                    break
                if fallback_used:
                    raise ConvergenceError(
                        f"{where}Newton line search failed at iteration {it + 1} (merit {m:.3e}, tolerance "
                        f"{tol:.3e}, round-off floor {report.floor:.1e}, no decrease down to damping "
                        f"{opt.min_damping:g} with {SOLVERS[0]} and {SOLVERS[1]}; "
                        f"{self._history_text(report)})", step=step)
                fallback_used = True
                self._switch_solver(f"line search failed at merit {m:.3e}")
                continue
            it += 1
            stalled = m_new > 0.5 * m
            m, g = m_new, g_new
            report.damping.append(alpha)
            report.history.append({"merit": m, "damping": alpha, "linear_residual": lin,
                                   "solver": self.inverse_name})
            log.debug("%snewton %d: merit %.3e, damping %g, linear residual %.1e", where, it, m, alpha, lin)
            if monitor is not None:
                monitor(self.state)
                r_now = None  # the monitor may evaluate anything
            if stalled and m > tol:  # a weak decrease: is the merit at the round-off floor already?
                if not math.isfinite(report.floor):
                    report.floor = self.roundoff_floor(border)
                if m <= opt.floor_factor * report.floor:
                    report.converged_by = "round-off floor"
                    break
        report.iterations = it
        report.residual = m
        report.timing = dict(self.timing)
        why = self.inadmissible() if self.inadmissible is not None else None
        if why is not None:
            raise ConvergenceError(f"{where}Newton converged to a state that is not the solid's: {why}", step=step)
        if it:
            self.last_factorisation = (inv, self.free.copy())
        return report

    def _switch_solver(self, why: str) -> None:
        other = SOLVERS[1] if self.inverse_name == SOLVERS[0] else SOLVERS[0]
        log.debug("switching the direct solver %s -> %s (%s)", self.inverse_name, other, why)
        self.inverse_name = other

    def _bordered_step(self, inv, z1: np.ndarray, g: float, border: Border) -> tuple[np.ndarray, float]:
        """Keller's block elimination with the one factorisation of K_ff.

        With the increments dx (fixed DOFs moving as e dl, e = dx_fixed/dlambda) and dl:
        K_ff dx_f = -R_f - (K e + b)_f dl and g + G_x . dx + G_l dl = 0, where G_x = c + K a and
        G_l = c_lambda + a . b. With z1 = K_ff^-1 R_f, z2 = K_ff^-1 (K e + b)_f:
        dl = -(g - G_x . z1) / (G_x . (e - z2) + G_l), dx = -z1 + dl (e - z2).
        Returned as (du, dlam) = (-dx, -dl), the update being x - alpha du, lambda - alpha dlam.
        """
        n = z1.size
        e = border.fixed_direction if border.fixed_direction is not None else np.zeros(n)
        b = border.load_gradient if border.load_gradient is not None else np.zeros(n)
        dr = self._apply(self.form.mat, e) + b if border.fixed_direction is not None else b.copy()
        z2, _ = self._solve_checked(inv, dr)
        gx = np.zeros(n) if border.constraint is None else border.constraint.copy()
        gl = border.parameter_coefficient
        if border.residual_functional is not None:
            a = border.residual_functional
            gx += self._apply(self.form.mat, a)  # (a^T K)^T = K a, K symmetric
            gl += float(a @ b)
        dl = -(g - float(gx @ z1)) / (float(gx @ (e - z2)) + gl)
        return z1 - dl * (e - z2), -dl

    def _line_search(self, du: np.ndarray, dlam: float, border: Border | None, m: float, tol: float):
        """Backtracking on the merit: (alpha, merit, g) of the first acceptable step, or (None, ., .)."""
        opt = self.options
        base = self.vec.copy()
        lam0 = border.parameter.Get() if border is not None else 0.0
        alpha = 1.0
        while alpha >= opt.min_damping:
            self.vec[:] = base - alpha * du
            if border is not None:
                border.parameter.Set(lam0 - alpha * dlam)
            m_new, g_new = self.merit(border)
            if math.isfinite(m_new) and (m_new < (1 - 1e-4 * alpha) * m or m_new <= tol):
                return alpha, m_new, g_new
            alpha *= 0.5
        self.vec[:] = base
        if border is not None:
            border.parameter.Set(lam0)
        return None, m, 0.0

    @staticmethod
    def _history_text(report: NewtonReport) -> str:
        return "merits " + ", ".join(f"{h['merit']:.2e}" for h in report.history[-8:])

    def response(self, load_gradient: np.ndarray) -> np.ndarray:
        """dx/dlambda of the equilibrium R(x, lambda) = 0 at the current state, for the load gradient
        ``load_gradient`` = dR/dlambda at fixed x: -K_ff^-1 b_f on the free DOFs, 0 on the fixed ones
        (the tangent assembled here). A border's constraint c gives its control's rate c . dx/dlambda:
        zero where that control turns along the branch (its bordered Jacobian is singular there)."""
        self._assemble()
        return -np.where(self.free, self._linear_solve(load_gradient, "response"), 0.0)

    def _linear_solve(self, rhs: np.ndarray, what: str) -> np.ndarray:
        """K_ff^-1 rhs with the assembled tangent, on the fallback solver if the first is inaccurate."""
        x, lin = self._solve_checked(self.factorise(), rhs)
        if lin > LINEAR_RTOL:
            self._switch_solver(f"{what}: linear residual {lin:.1e}")
            x, lin = self._solve_checked(self.factorise(), rhs)
        if not lin <= LINEAR_RTOL:
            raise ConvergenceError(f"{what}: the linear solve failed (relative residual {lin:.1e})")
        return x

    # --- fixed DOFs that move ------------------------------------------------------------------
    def predict(self, delta: np.ndarray) -> None:
        """Apply the increment ``delta`` (nonzero on fixed DOFs only) with the linearised response
        of the free DOFs, du_f = -K_ff^-1 (R_f + K_fd delta_d)."""
        self._assemble()
        du = self._linear_solve(self.residual() + self._apply(self.form.mat, delta), "predictor")
        self.vec[:] += delta - np.where(self.free, du, 0.0)

    def solve_fixed_to(self, target: np.ndarray, fixed: np.ndarray, *, step: int | None = None,
                       max_bisections: int = 8) -> NewtonReport:
        """Move the DOFs ``fixed`` to ``target`` (same length) and solve for the others; the jump is
        halved on failure, ``max_bisections`` times at most.

        Writing new Dirichlet values into a converged state and iterating from there distorts the first
        layer of elements (a contact face jumping by 0.2 at once: the line search fails); the tangent
        predictor of :meth:`predict` does not.
        """
        vec = self.vec
        saved = vec.copy()
        start = vec[fixed].copy()
        done, frac, total = 0.0, 1.0, 0
        last_good = saved.copy()
        rep = None
        while done < 1.0:
            to = min(1.0, done + frac)
            delta = np.zeros_like(vec)
            delta[fixed] = start + to * (target - start) - vec[fixed]
            try:
                if np.any(delta != 0.0):
                    self.predict(delta)
                rep = self.solve(step=step)
                total += rep.iterations
                done = to
                last_good = vec.copy()
                frac = min(2 * frac, 1.0 - done) if done < 1.0 else frac
                log.debug("fixed DOFs moved %.4g of the way (%d iterations)", done, rep.iterations)
            except ConvergenceError:
                log.debug("fixed DOFs: the step to %.4g of the way failed, halved", to)
                vec[:] = last_good
                frac *= 0.5
                if frac < 0.5**max_bisections:
                    vec[:] = saved
                    raise
        if rep is None:
            rep = self.solve(step=step)
        rep.iterations = total
        return rep


def set_boundary_values(component: ngs.GridFunction, cf, boundaries: str) -> None:
    """Set the Dirichlet values of one component on ``boundaries`` and nothing else.

    ``GridFunction.Set(..., definedon=...)`` on a boundary also overwrites the interior coefficients of
    the elements it touches, which would destroy the current state (and the Newton predictor).
    """
    space = component.space
    tmp = ngs.GridFunction(space)
    tmp.Set(cf, definedon=space.mesh.Boundaries(boundaries))
    mask = np.zeros(space.ndof, dtype=bool)
    names = boundaries.split("|")
    for el in space.Elements(ngs.BND):
        if el.mat in names:
            mask[list(el.dofs)] = True
    fd = space.FreeDofs()
    mask &= ~np.array([fd[i] for i in range(space.ndof)], dtype=bool)
    component.vec.FV().NumPy()[mask] = tmp.vec.FV().NumPy()[mask]
