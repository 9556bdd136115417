"""Newton's method with a backtracking line search on the residual norm, for one equilibrium.

The Lagrangian is a saddle-point functional (pressure multipliers), so the merit function is the
Euclidean norm of the residual over the free degrees of freedom (Dirichlet rows hold reactions and are
excluded). The tangent is NGSolve's automatic linearisation of the Lagrangian; it is factorised by a
sparse direct solver (``sparsecholesky``, LDL^T, falling back to ``umfpack`` when the linear residual
shows that pivoting was needed).
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, field

import ngsolve as ngs

from crease.errors import ConvergenceError

log = logging.getLogger(__name__)


@dataclass
class NewtonOptions:
    """Tolerances: stop when |R| <= max(atol, rtol |R_0|) on the free DOFs."""

    atol: float = 1e-10
    rtol: float = 1e-10
    max_iterations: int = 25
    min_damping: float = 1.0 / 64
    inverse: str = "sparsecholesky"


@dataclass
class NewtonReport:
    iterations: int
    residual: float
    damping: list[float] = field(default_factory=list)
    timing: dict[str, float] = field(default_factory=dict)


def _free_norm(vec, free) -> float:
    tmp = vec.CreateVector()
    tmp.data = vec
    tmp.FV().NumPy()[~free] = 0.0
    return math.sqrt(ngs.InnerProduct(tmp, tmp))


@dataclass
class Border:
    """One extra unknown lambda and one extra equation g(x) = 0 (a bordered Newton system).

    Used for continuation in a quantity other than the load: lambda is the load parameter (an
    ``ngs.Parameter``), ``load_gradient`` = dR/dlambda (a vector over the DOFs), and the constraint is
    linear, g(x, lambda) = c . x + c_lambda lambda - target (the tip displacement prescribed, or a
    pseudo-arclength condition along the secant in (d, V)).
    """

    parameter: ngs.Parameter
    load_gradient: "object"  # numpy array, dR/dlambda
    constraint: "object"  # numpy array c
    target: float
    parameter_coefficient: float = 0.0  # c_lambda: g = c . x + c_lambda lambda - target

    def residual(self, x) -> float:
        return float(self.constraint @ x + self.parameter_coefficient * self.parameter.Get() - self.target)


class NewtonSolver:
    """Solve ``a.Apply(x) = 0`` for the free DOFs of ``x`` (a GridFunction), fixed ones held.

    With a ``border`` the load parameter is an unknown too and the border's equation is added; the
    bordered system is solved by block elimination with the one factorisation of the tangent
    (Keller's bordering), which stays well posed where the tangent itself is singular (a limit point
    of the load).
    """

    def __init__(self, form: ngs.BilinearForm, state: ngs.GridFunction, options: NewtonOptions | None = None):
        self.form = form
        self.state = state
        self.options = options or NewtonOptions()
        import numpy as np

        self._free_bits = state.space.FreeDofs()
        self._free = np.array([self._free_bits[i] for i in range(len(self._free_bits))], dtype=bool)
        self._res = state.vec.CreateVector()
        self._du = state.vec.CreateVector()
        self._trial = state.vec.CreateVector()
        self.timing = {"assembly": 0.0, "factorisation": 0.0, "residual": 0.0}
        self._inverse_name = self.options.inverse

    def residual_norm(self) -> float:
        t = time.perf_counter()
        self.form.Apply(self.state.vec, self._res)
        self.timing["residual"] += time.perf_counter() - t
        return _free_norm(self._res, self._free)

    def _merit(self, border: Border | None) -> float:
        r = self.residual_norm()
        if border is None:
            return r
        return math.hypot(r, border.residual(self.state.vec.FV().NumPy()))

    def solve(self, *, step: int | None = None, monitor=None, border: Border | None = None) -> NewtonReport:
        """Newton iterations from the current state; raises ``ConvergenceError`` on failure.

        ``monitor(state)`` may raise to abort (e.g. when an element inverts during the iterations).
        """
        opt = self.options
        r0 = self._merit(border)
        tol = max(opt.atol, opt.rtol * r0)
        r = r0
        report = NewtonReport(iterations=0, residual=r0)
        if not math.isfinite(r0):
            raise ConvergenceError(f"step {step}: residual is not finite at the initial guess", step=step)
        for it in range(1, opt.max_iterations + 1):
            if r <= tol:
                break
            t = time.perf_counter()
            self.form.AssembleLinearization(self.state.vec)
            self.timing["assembly"] += time.perf_counter() - t
            t = time.perf_counter()
            inv = self._factorise()
            self._du.data = inv * self._res
            self.timing["factorisation"] += time.perf_counter() - t
            if self._inverse_name == "sparsecholesky" and not self._linear_solve_ok():
                log.debug("sparsecholesky inaccurate, switching to umfpack")
                self._inverse_name = "umfpack"
                t = time.perf_counter()
                inv = self._factorise()
                self._du.data = inv * self._res
                self.timing["factorisation"] += time.perf_counter() - t
            dlam = 0.0
            lam0 = 0.0
            if border is not None:
                # K dx + b dlam = -R, c.dx = -g  ->  dx = -(z1 + dlam z2), z1 = K^-1 R, z2 = K^-1 b
                bvec = self._res.CreateVector()
                bvec.FV().NumPy()[:] = border.load_gradient
                z2 = self._res.CreateVector()
                t = time.perf_counter()
                z2.data = inv * bvec
                self.timing["factorisation"] += time.perf_counter() - t
                c = border.constraint
                g = border.residual(self.state.vec.FV().NumPy())
                z1n, z2n = self._du.FV().NumPy(), z2.FV().NumPy()
                # c.dx + c_lambda dlam = -g
                dlam = (g - c @ z1n) / (c @ z2n - border.parameter_coefficient)
                self._du.data += dlam * z2  # the step is -(z1 + dlam z2), applied below as -alpha du
                lam0 = border.parameter.Get()
            self._trial.data = self.state.vec
            alpha = 1.0
            while True:
                self.state.vec.data = self._trial - alpha * self._du
                if border is not None:
                    border.parameter.Set(lam0 + alpha * dlam)
                r_new = self._merit(border)
                if math.isfinite(r_new) and r_new < (1 - 1e-4 * alpha) * r:
                    break
                alpha *= 0.5
                if alpha < opt.min_damping:
                    self.state.vec.data = self._trial
                    if border is not None:
                        border.parameter.Set(lam0)
                    raise ConvergenceError(
                        f"step {step}: Newton line search failed at iteration {it} "
                        f"(residual {r:.3e}, no decrease down to damping {opt.min_damping})",
                        step=step,
                    )
            report.damping.append(alpha)
            r = r_new
            report.iterations = it
            report.residual = r
            if monitor is not None:
                monitor(self.state)
        else:
            if r > tol:
                raise ConvergenceError(
                    f"step {step}: Newton did not converge in {opt.max_iterations} iterations "
                    f"(residual {r:.3e} > tolerance {tol:.3e})",
                    step=step,
                )
        report.timing = dict(self.timing)
        return report

    def _factorise(self):
        return self.form.mat.Inverse(self._free_bits, inverse=self._inverse_name)

    def _linear_solve_ok(self) -> bool:
        check = self._res.CreateVector()
        check.data = self.form.mat * self._du - self._res
        rn = _free_norm(self._res, self._free)
        return _free_norm(check, self._free) <= 1e-8 * max(rn, 1e-300)


def set_boundary_values(component: ngs.GridFunction, cf, boundaries: str) -> None:
    """Set the Dirichlet values of one component on ``boundaries`` and nothing else.

    ``GridFunction.Set(..., definedon=...)`` on a boundary also overwrites the interior coefficients of
    the elements it touches, which would destroy the current state (and the Newton predictor).
    """
    import numpy as np

    space = component.space
    tmp = ngs.GridFunction(space)
    mesh = space.mesh
    tmp.Set(cf, definedon=mesh.Boundaries(boundaries))
    mask = np.zeros(space.ndof, dtype=bool)
    for el in space.Elements(ngs.BND):
        if el.mat in boundaries.split("|"):
            mask[list(el.dofs)] = True
    free = np.array(list(space.FreeDofs()), dtype=bool)
    mask &= ~free
    component.vec.FV().NumPy()[mask] = tmp.vec.FV().NumPy()[mask]
