"""Stability of an equilibrium: the lowest eigenvalues of the constrained Hessian.

At a solved state the tangent of the Lagrangian is the saddle-point matrix [[K, B^T], [B, 0]]
(displacements; solid-pressure and inclusion-pressure multipliers). The equilibrium is stable when K
is positive definite on the null space of the constraints B (incompressibility, volume). Those
constrained eigenvalues are the finite eigenvalues of the pencil

    [[K, B^T], [B, 0]] x = omega [[M, 0], [0, 0]] x,

with M the L2 mass of the displacements; the multipliers carry no mass, so their eigenvalues are
infinite and shift-invert about omega = 0 (scipy ``eigsh``) finds only the constrained ones. omega
has units of mu / ell^2; it crosses zero where the branch loses stability (a bifurcation, or a limit
point of the volume-controlled path).

Limitation (measured): shift-invert about zero returns the eigenvalues *nearest* zero. On the
compressed block at lambda = 0.545 these are 0.76, 3.11, 7.01, 12.5 mu/H^2 while mesh-scale modes at
-549, -258, -199 exist, so a state reached by a jump can be called stable when it is not. Along a
continuation path an eigenvalue that crosses zero is caught as it passes near zero. A second solve with
a far negative shift at every state (tried) returned negative values on stable furrow states; it is not
made (a shift near -0.05 kappa^2 is, once a mode has gone unstable: below).

Those far negative values are genuine eigenvalues of the *discrete* constrained Hessian, and they are
mesh-scale (measured): the flat block at lambda = 0.70, stable in the continuum and with
50 and 114 mu/H^2 nearest zero, has eigenvalues -9.5e3, -6.0e4, -1.1e5, -1.7e5 mu/H^2 (mode size about
1/sqrt(|omega|) ~ the elements) and, by Sylvester's inertia of the 14k-DOF saddle matrix (dense count:
1726 negative eigenvalues against 1634 multipliers), 92 of them. This is the spurious pressure
instability of mixed elements under strong compression (Auricchio, Beirao da Veiga, Lovadina & Reali,
CMAME 2005). It does not spoil the equilibria (they converge under refinement, docs/furrow.md), but it
rules out an inertia (determinant-sign) count as a stability test: the physical modes are the ones
nearest zero, followed continuously along the path. A mode local to a sharp tip, whose eigenvalue
scales as mu kappa^2 with the L2 mass, leaves that window within a step of crossing zero (seen past the
volume minimum of a furrow), so a negative eigenvalue seen once marks the branch unstable
from there on. It is followed with a second shift (``track_shift``, set by the continuation once a
negative eigenvalue has been seen or a minimum of V passed): measured past the minimum of V of the R/ell = 2 furrow
(gamma/(mu ell) = 0.008, 19.6k DOFs), the tip mode's eigenvalue is -18.5, -80.6, -232,
-465 mu/ell^2 at kappa*ell = 45, 62, 98, 154 (about -0.02 mu kappa^2), its largest displacement at
X = 0.035 ... 0.009 ell from the tip, and no other negative eigenvalue lies in [-5500, 0] mu/ell^2 on
either side of the minimum (the spurious mixed-element modes of the flat block are not there).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import ngsolve as ngs
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from crease.fe.newton import MAX_REFINEMENTS, REFINED_RTOL, diagonal_positions, regularised_cholesky


@dataclass(frozen=True)
class StabilityReport:
    eigenvalues: np.ndarray  # lowest constrained eigenvalues, ascending (mu / ell^2)
    mode_location: tuple[float, float]  # reference point of the largest displacement of the lowest mode

    @property
    def stable(self) -> bool:
        return bool(self.eigenvalues[0] > 0)


def element_vertices(mesh: ngs.Mesh) -> tuple[np.ndarray, np.ndarray]:
    """(vertex coordinates, (nv, dim); vertex numbers of each volume element, (ne, vertices per
    element)) of a mesh of one element type."""
    points = np.array([v.point for v in mesh.vertices])
    return points, np.array([[v.nr for v in el.vertices] for el in mesh.Elements(ngs.VOL)], dtype=int)


def _scipy(mat) -> sp.csc_matrix:
    rows, cols, vals = mat.COO()
    n = mat.height
    return sp.csc_matrix((np.asarray(vals), (np.asarray(rows), np.asarray(cols))), shape=(n, n))


#: relative accuracy of the eigenvalues (ARPACK's ``tol``); 0 (machine precision) needs about twice
#: the shift-invert solves for the same eigenvalues to 5 digits
EIGEN_TOL = 1e-8
#: the shift-invert operator's solves are refined while their relative residual against the exact
#: K - sigma M is above this. A factorisation whose plain solve of a probe is already below it is applied
#: without refinement: its operator is the exact inverse of the regularised matrix, whose constrained
#: eigenvalues differ from K's by O(REGULARISATION) (measured on a 20k-DOF furrow: 3e-9 relative, with
#: a probe residual of 2e-10)
OPERATOR_RTOL = 1e-9
#: an eigenpair from a Newton iterate's factorisation is accepted when its residual against the solved
#: state's tangent, |K x - omega M x| / |K x|, is below this (``StabilityAnalysis._eigsh_factorised``):
#: the Rayleigh quotient's error is of the order of its square. Measured on a 20k-DOF furrow: residuals
#: 2e-9 to 7e-7, eigenvalues equal to those of a new factorisation refined to 1e-12 within 1e-11
#: relative, in 0.28 s against 0.41 s (plain) and 0.68 s (refined)
FACTORISED_RTOL = 1e-5


class _FreeOperator:
    """``x -> A x`` on the free DOFs for an NGSolve operator ``A`` on the whole space (a matrix or a
    factorisation), as a scipy ``LinearOperator``."""

    def __init__(self, op, free: np.ndarray, n: int):
        self.op, self.free = op, free
        self._x = ngs.la.BaseVector(n)
        self._y = ngs.la.BaseVector(n)
        self._x.FV().NumPy()[:] = 0.0

    def apply(self, b: np.ndarray) -> np.ndarray:
        self._x.FV().NumPy()[self.free] = np.ravel(b)
        self._y.data = self.op * self._x
        return self._y.FV().NumPy()[self.free].copy()

    def linear_operator(self) -> sla.LinearOperator:
        m = self.free.size
        return sla.LinearOperator((m, m), matvec=self.apply, dtype=float)


class _RefinedInverse:
    """``b -> (K - sigma M)^-1 b`` on the free DOFs: the regularised ``sparsecholesky`` factorisation of
    the shifted matrix (``crease.fe.newton.regularised_cholesky``), each solve refined against the exact
    K - sigma M to ``OPERATOR_RTOL`` unless the plain solve is that accurate already (``accurate``);
    UMFPACK where refinement does not reach 1e-12."""

    def __init__(self, mat, mass: sp.spmatrix, sigma: float, free: np.ndarray, free_bits, n: int, inverse):
        self.mat, self.mass, self.sigma = _FreeOperator(mat, free, n), mass, sigma
        self.inverse = _FreeOperator(inverse, free, n)
        self.plain = False  # set by ``accurate``: the plain solve meets OPERATOR_RTOL

    def residual(self, x: np.ndarray, b: np.ndarray) -> np.ndarray:
        return b - (self.mat.apply(x) - self.sigma * (self.mass @ x))

    def apply(self, b: np.ndarray, rtol: float = OPERATOR_RTOL) -> np.ndarray:
        x = self.inverse.apply(b)
        if self.plain and rtol >= OPERATOR_RTOL:
            return x
        nb = float(np.linalg.norm(b))
        last = np.inf
        for _ in range(MAX_REFINEMENTS):
            r = self.residual(x, b)
            rel = float(np.linalg.norm(r)) / nb if nb > 0 else 0.0
            if not rel > rtol or rel > 0.5 * last:
                break
            last = rel
            x = x + self.inverse.apply(r)
        return x

    def accurate(self, b: np.ndarray) -> bool:
        """Whether refined solves reach 1e-12 on the probe ``b``; sets ``plain`` if the plain solve
        meets OPERATOR_RTOL there."""
        nb = float(np.linalg.norm(b))
        x0 = self.inverse.apply(b)
        self.plain = bool(np.all(np.isfinite(x0)) and np.linalg.norm(self.residual(x0, b)) <= OPERATOR_RTOL * nb)
        x = self.apply(b, REFINED_RTOL)
        r = self.residual(x, b)
        return bool(np.all(np.isfinite(x)) and np.linalg.norm(r) <= 1e-12 * nb)


class StabilityAnalysis:
    """Lowest eigenvalues of the constrained Hessian of a model's Lagrangian at its current state.

    Each solve gives scipy's ``eigsh`` a shift-invert operator, at the relative accuracy ``EIGEN_TOL``,
    started from the last lowest mode: the factorisation of the last Newton iterate where the caller
    passes it (its pairs corrected to the solved state, ``_eigsh_factorised``), else a factorisation of
    the shifted saddle-point matrix K - sigma M with NGSolve's ``sparsecholesky``, its zero pivots
    regularised and its solves refined where needed (``_RefinedInverse``; UMFPACK if that fails).
    Between solves, :meth:`estimate` follows the eigenvalues of the last modes to first order at the
    cost of three matrix-vector products.
    """

    def __init__(self, model, n_eigenvalues: int = 3):
        self.model = model
        self.k = n_eigenvalues
        space = model.space
        u, v = space.TnT()
        mass = ngs.BilinearForm(space)
        mass += (u[0] * v[0] + u[1] * v[1]) * ngs.dx
        mass.Assemble()
        free_mask = np.array(list(space.FreeDofs()), dtype=bool)
        self.free = np.nonzero(free_mask)[0]
        self._free_bits = space.FreeDofs()
        self._mass_full = _scipy(mass.mat).tocsr()
        self.mass = self._mass_full[self.free][:, self.free]
        self._mass_values: np.ndarray | None = None  # the mass in the tangent's sparsity (_shifted)
        self._free_mask = free_mask
        self._diagonal = None  # crease.fe.newton.diagonal_positions of the tangent
        self._modes: np.ndarray | None = None  # the last modes (free DOFs, columns) and their eigenvalues
        self._mode_values: np.ndarray | None = None
        # reference positions of the x-displacement DOFs, to locate a mode
        self._ux_range = space.Range(0)
        vx = space.components[0]
        self._vx_points = np.full((vx.ndof, 2), np.nan)
        mesh = model.mesh
        points, vertices = element_vertices(mesh)
        centers = points[vertices].mean(axis=1)
        for el, center in zip(vx.Elements(ngs.VOL), centers):
            self._vx_points[list(el.dofs)] = center
        for vtx in mesh.vertices:
            for dof in vx.GetDofNrs(vtx):
                self._vx_points[dof] = vtx.point

    def _eigsh_factorised(self, inverse):
        """The ``self.k`` eigenvalues nearest zero with ``inverse``, a factorisation of a tangent near the
        one in the Lagrangian's matrix, applied without refinement, then corrected to that matrix by
        their Rayleigh quotients (stationary at eigenpairs of the saddle-point pencil: the error is of
        second order in the tangents' difference); None when a corrected pair's residual
        |K x - omega M x| exceeds ``FACTORISED_RTOL`` |K x|."""
        n = self.model.space.ndof
        plain = _FreeOperator(inverse, self.free, n)
        op = sla.LinearOperator((self.free.size,) * 2, matvec=plain.apply, dtype=float)
        stiffness = _FreeOperator(self.model.lagrangian.mat, self.free, n)
        v0 = self._modes[:, 0] if self._modes is not None and self._modes.shape[0] == self.free.size else None
        _, vecs = sla.eigsh(stiffness.linear_operator(), k=self.k, M=self.mass, sigma=0.0, which="LM", OPinv=op,
                            tol=EIGEN_TOL, v0=v0)
        self.model.lagrangian.AssembleLinearization(self.model.state.vec)
        kx = np.column_stack([stiffness.apply(x) for x in vecs.T])
        mx = self.mass @ vecs
        vals = np.einsum("ij,ij->j", vecs, kx) / np.einsum("ij,ij->j", vecs, mx)
        residual = np.linalg.norm(kx - mx * vals, axis=0) / np.linalg.norm(kx, axis=0)
        if not np.all(np.isfinite(residual)) or residual.max() > FACTORISED_RTOL:
            return None
        return vals, vecs

    def _eigsh(self, sigma: float, k: int | None = None):
        """The ``k`` (default ``self.k``) eigenvalues nearest ``sigma`` of the tangent assembled in the
        Lagrangian's matrix."""
        mat = self.model.lagrangian.mat
        if self._mass_values is None:
            # the mass in the sparsity of the Lagrangian's tangent (which holds every coupling of an
            # element), so that K - sigma M is formed in place of K's values
            rows, cols, _ = mat.COO()
            mv = np.asarray(self._mass_full[np.asarray(rows), np.asarray(cols)]).ravel()
            if not np.isclose(mv.sum(), self._mass_full.sum(), rtol=1e-12, atol=0.0):
                raise RuntimeError("the mass matrix has entries outside the sparsity of the tangent")
            self._mass_values = mv
            self._diagonal = diagonal_positions(mat)
        vals = mat.AsVector().FV().NumPy()
        saved = vals.copy()
        vals -= sigma * self._mass_values
        try:  # each factorisation keeps its own copy of the values
            inverse, _ = regularised_cholesky(mat, self._free_bits, self._free_mask, self._diagonal)
        finally:
            vals[:] = saved
        n = self.model.space.ndof
        refined = _RefinedInverse(mat, self.mass, sigma, self.free, self._free_bits, n, inverse)
        probe = self.mass @ np.ones(self.free.size)
        if not refined.accurate(probe):
            vals -= sigma * self._mass_values
            try:
                refined.inverse = _FreeOperator(mat.Inverse(self._free_bits, inverse="umfpack"), self.free, n)
                refined.plain = False
            finally:
                vals[:] = saved
        op = sla.LinearOperator((self.free.size,) * 2, matvec=refined.apply, dtype=float)
        stiffness = _FreeOperator(mat, self.free, n).linear_operator()  # only its shape is used
        v0 = self._modes[:, 0] if self._modes is not None and self._modes.shape[0] == self.free.size else None
        return sla.eigsh(stiffness, k=k or self.k, M=self.mass, sigma=sigma, which="LM", OPinv=op, tol=EIGEN_TOL,
                         v0=v0)

    def __call__(self, track_shift: float | None = None, factorisation: tuple | None = None) -> StabilityReport:
        """The eigenvalues nearest zero; with ``track_shift`` (< 0, mu/ell^2) also those nearest it.

        ``factorisation``: ``Newton.last_factorisation`` of the solve that reached this state, whose
        factorisation of the last iterate's tangent is then the shift-invert operator
        (``_eigsh_factorised``) in place of a new one; a new one is made if the pairs it gives do not
        pass their residual check. The second shift-invert solve follows an unstable mode that has
        left the window about zero (a sharp tip's, whose eigenvalue falls like -mu kappa^2): every
        eigenvalue in (2 track_shift, 0) is nearer to ``track_shift`` than the positive ones are.
        """
        m = self.model
        found = None
        if factorisation is not None and np.array_equal(factorisation[1], self._free_mask):
            found = self._eigsh_factorised(factorisation[0])
        if found is None:
            m.lagrangian.AssembleLinearization(m.state.vec)
            # shift slightly below zero so that a singular (marginal) state is not the shift itself
            found = self._eigsh(-1e-6)
        vals, vecs = found
        if track_shift is not None and track_shift < 0:
            # only the eigenvalue nearest the shift, the followed mode: the next ones there are the
            # positive eigenvalues, all about as far from it, which ARPACK separates slowly (measured:
            # 80-210 shift-invert solves for three eigenvalues, about 20 for one)
            far, far_vecs = self._eigsh(track_shift, k=1)
            new = far < vals.min() - 1e-9 * max(1.0, abs(vals.min()))
            vals, vecs = np.concatenate([vals, far[new]]), np.hstack([vecs, far_vecs[:, new]])
        order = np.argsort(vals)
        vals, vecs = vals[order], vecs[:, order]
        self._modes, self._mode_values = vecs[:, :self.k].copy(), vals[:self.k].copy()
        full = np.zeros(m.space.ndof)
        full[self.free] = vecs[:, 0]
        ux = full[self._ux_range.start:self._ux_range.stop]
        i = int(np.nanargmax(np.abs(ux)))
        where = tuple(float(c) for c in self._vx_points[i])
        return StabilityReport(eigenvalues=vals, mode_location=where)

    def modes(self) -> dict[str, np.ndarray]:
        """The last modes and eigenvalues (what the next solve starts from and :meth:`estimate` follows)."""
        if self._modes is None:
            return {}
        return {"modes": self._modes.copy(), "mode_values": self._mode_values.copy()}

    def restore_modes(self, arrays: dict[str, np.ndarray]) -> None:
        """Put back what :meth:`modes` returned (a resumed run goes on from the same modes)."""
        if "modes" in arrays:
            self._modes, self._mode_values = arrays["modes"].copy(), arrays["mode_values"].copy()

    def estimate(self) -> np.ndarray | None:
        """First-order estimates of the last modes' eigenvalues for the tangent now in the Lagrangian's
        matrix (the one of the last Newton iteration): the Rayleigh quotients x^T K x / x^T M x of the
        last modes x (multipliers included), whose change is the eigenvalues' first-order change.
        None before the first solve."""
        if self._modes is None:
            return None
        n = self.model.space.ndof
        op = _FreeOperator(self.model.lagrangian.mat, self.free, n)
        return np.array([float(x @ op.apply(x)) / float(x @ (self.mass @ x)) for x in self._modes.T])


@dataclass(frozen=True)
class Spectrum:
    """The lowest constrained eigenvalues (ascending, mu / ell^2) and their modes (columns, whole space:
    displacements, and the multipliers that make each a stationary point, K x + B^T y = omega M x)."""

    eigenvalues: np.ndarray
    modes: np.ndarray


def constrained_spectrum(lagrangian: ngs.BilinearForm, space: ngs.FESpace, state: ngs.GridFunction, *,
                         displacements: tuple[int, ...] = (0, 1), count: int = 3) -> Spectrum:
    """The ``count`` lowest eigenvalues of the Hessian of ``lagrangian`` at ``state`` on the null space of
    its constraints, by a dense solve (a small model: every eigenvalue is found, none missed).

    The components ``displacements`` carry the L2 mass; the others are multipliers (the constraint rows
    B of the Hessian). With Z an orthonormal basis of null(B), omega are the eigenvalues of
    (Z^T K Z, Z^T M Z): unlike shift-invert about zero (:class:`StabilityAnalysis`), this is a count of
    all of them.
    """
    import scipy.linalg as sl

    lagrangian.AssembleLinearization(state.vec)
    full = _scipy(lagrangian.mat).toarray()
    if not np.any(np.triu(full, 1)):  # symmetric storage (``symmetric=True``): the lower triangle only
        full = full + np.tril(full, -1).T
    u, v = space.TnT()
    mass = ngs.BilinearForm(space)
    mass += sum(u[i] * v[i] for i in displacements) * ngs.dx
    mass.Assemble()
    free = np.array(list(space.FreeDofs()), dtype=bool)

    def dofs(components):
        idx = np.concatenate([np.arange(space.Range(i).start, space.Range(i).stop) for i in components])
        return idx[free[idx]]

    iu = dofs(displacements)
    im = dofs([i for i in range(len(space.components)) if i not in displacements])
    K, B = full[np.ix_(iu, iu)], full[np.ix_(im, iu)]
    M = _scipy(mass.mat).toarray()[np.ix_(iu, iu)]
    Z = sl.null_space(B)
    omega, y = sl.eigh(Z.T @ K @ Z, Z.T @ M @ Z, subset_by_index=[0, min(count, Z.shape[1]) - 1])
    x = Z @ y
    # the multipliers of each mode: least squares of B^T m = omega M x - K x (exact in the continuum)
    mult = np.linalg.lstsq(B.T, M @ x * omega - K @ x, rcond=None)[0]
    modes = np.zeros((space.ndof, omega.size))
    modes[iu], modes[im] = x, mult
    return Spectrum(eigenvalues=omega, modes=modes)
