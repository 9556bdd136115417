r"""Frictionless unilateral contact of a boundary with the symmetry line x = x0 (the half-model's mirror).

Physics. In the half-model the self-contact of the free surface with its mirror image becomes contact
with the line ``x = x0`` (``x0 = 0``: the symmetry axis). On the contact boundary

.. math::
    g = x - x_0 = X + u_x - x_0 \ge 0,\qquad t_n \ge 0,\qquad t_n\, g = 0,\qquad t_t = 0,

with ``t_n`` the normal contact traction, compressive positive. Frictionless: only the x-displacement is
constrained, the tangential (y) motion is free and carries no traction.

Discretisation (see docs/crease.md, "Contact"). The x-component is an NGSolve ``H1`` space of order 1 or
2 with the hierarchical basis (vertex hats, plus for order 2 one edge bubble per edge whose value at the
edge midpoint is ``-1/8`` of its coefficient, so ``u_mid = (u_a + u_b)/2 - c/8``). The constraint is
imposed at the vertices *and* at the edge midpoints of the contact boundary, and the active set lives on
the vertices: an edge whose two vertices are active is active as a whole (vertex values and bubble
fixed so that ``g = 0`` at its three nodes, hence along it). A midpoint of an edge with an inactive vertex
that would penetrate activates both vertices (the edge). This is the fix for the measured failure of
a vertex-only active set with P2 (midpoints between an active and an inactive vertex
penetrated by 2e-5): the penetration is then zero along every active edge, to round-off.

Multiplier. The contact force on DOF ``i`` is the reaction ``R_i = dL/du_i`` of the Lagrangian ``L`` at
a fixed DOF (the obstacle pushes in +x, so ``R_i >= 0`` is compressive). Since P2 vertex functions
integrate to zero along an edge, nodal reactions do not have the sign of the traction; the traction is
the field ``t_h`` in the span of the fixed DOFs' traces with ``int t_h phi_i ds = R_i / w`` (``w`` the
whole-body weight of the Lagrangian, 2 in plane strain), i.e. ``M_AA t_A = R_A / w``: the nominal traction
(force per reference length), which is what the complementarity test and the active-set update use.

Method: primal-dual active set (semi-smooth Newton in the outer loop): with the active set fixed, the
equilibrium is solved by Newton to round-off (active DOFs are Dirichlet); then vertices with ``g < 0``
are activated, active vertices with tensile traction ``t_h < 0`` are released; repeat until the set no
longer changes. Every solved state reports its largest penetration (over vertices, midpoints and the
minimum of the quadratic gap along each edge) and the complementarity residual
``max_i |min(g_i / l, t_i / mu)|`` over all contact nodes (vertices and midpoints).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np
import ngsolve as ngs
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from crease.errors import ConvergenceError
from crease.fe.newton import Newton, NewtonOptions, NewtonReport

log = logging.getLogger(__name__)


@dataclass
class ContactMetrics:
    """Quality of the contact conditions of one state (lengths in the mesh unit, tractions in mu).

    ``max_penetration``: largest ``-g`` over vertices, midpoints and edge interiors (0 if none);
    ``max_tension``: largest tensile traction ``-t_h`` at active nodes (0 if none);
    ``complementarity``: ``max_i |min(g_i / length_scale, t_i / mu)|`` over all contact nodes, with
    ``t_i`` the multiplier (traction) of node i if its DOF is held by the active set and 0 otherwise;
    ``contact_work``: ``int t_h g ds`` (zero for exact complementarity); ``active_vertices``: number.
    """

    max_penetration: float
    max_tension: float
    complementarity: float
    contact_work: float
    active_vertices: int

    def to_dict(self) -> dict:
        return dict(self.__dict__)


class ContactSurface:
    """One contact boundary of the x-displacement space ``space_x`` with the line ``x = x0``.

    Parameters
    ----------
    space_x
        The H1 space of u_x (order 1 or 2), a component of the compound space.
    boundary
        Boundary name(s), ``"a|b"`` allowed.
    offset
        Global index of ``space_x``'s first DOF in the compound vector (``space.Range(i).start``).
    x0
        Position of the obstacle line.
    weight
        Whole-body weight of the Lagrangian (2 in plane strain: reactions are twice the half-model's).
    """

    def __init__(self, space_x: ngs.FESpace, boundary: str, *, offset: int = 0, x0: float = 0.0,
                 weight: float = 2.0, mu: float = 1.0):
        self.space = space_x
        self.boundary = boundary
        self.offset = int(offset)
        self.x0 = float(x0)
        self.weight = float(weight)
        self.mu = float(mu)
        mesh = space_x.mesh
        names = set(boundary.split("|"))
        order = space_x.globalorder
        if order not in (1, 2):
            raise ValueError(f"contact needs an order 1 or 2 space for u_x, got order {order}")
        verts: dict[int, int] = {}
        edges = []
        for el in mesh.Elements(ngs.BND):
            if el.mat not in names:
                continue
            vnrs = [v.nr for v in el.vertices]
            for v in vnrs:
                verts.setdefault(v, len(verts))
            bubble = -1
            if order == 2:
                (edge,) = el.edges
                dofs = space_x.GetDofNrs(edge)
                bubble = dofs[0] if len(dofs) else -1
            edges.append((vnrs[0], vnrs[1], bubble))
        if not verts:
            raise ValueError(f"no boundary elements named {boundary!r}")
        self.vertex_nrs = np.array(sorted(verts), dtype=int)
        index = {v: i for i, v in enumerate(self.vertex_nrs)}
        pts = np.array([mesh.vertices[int(v)].point for v in self.vertex_nrs])
        self.vertex_X = pts[:, 0]
        self.vertex_Y = pts[:, 1]
        self.vertex_dofs = np.array([space_x.GetDofNrs(ngs.NodeId(ngs.VERTEX, int(v)))[0]
                                     for v in self.vertex_nrs], dtype=int)
        self.edge_vertices = np.array([(index[a], index[b]) for a, b, _ in edges], dtype=int)
        self.edge_bubbles = np.array([b for _, _, b in edges], dtype=int)
        ea, eb = self.edge_vertices[:, 0], self.edge_vertices[:, 1]
        # midpoints of (straight) boundary edges; on curved ones netgen's midpoint would differ slightly
        self.mid_X = 0.5 * (self.vertex_X[ea] + self.vertex_X[eb])
        self.mid_Y = 0.5 * (self.vertex_Y[ea] + self.vertex_Y[eb])
        self.edge_length = np.hypot(self.vertex_X[eb] - self.vertex_X[ea], self.vertex_Y[eb] - self.vertex_Y[ea])
        self._active_edges = np.zeros(len(edges), dtype=bool)
        self._mass = None

    # --- the active set ------------------------------------------------------------------------
    @property
    def active_edges(self) -> np.ndarray:
        return self._active_edges

    @property
    def active(self) -> np.ndarray:
        """Active vertices: the end points of active edges."""
        v = np.zeros(self.vertex_X.size, dtype=bool)
        v[self.edge_vertices[self._active_edges].ravel()] = True
        return v

    @active.setter
    def active(self, mask) -> None:
        self.set_active(mask)

    def set_active(self, mask) -> None:
        """Activate the edges whose two vertices are in the vertex ``mask``."""
        mask = np.asarray(mask, dtype=bool)
        self._active_edges = mask[self.edge_vertices[:, 0]] & mask[self.edge_vertices[:, 1]]

    def fixed_dofs(self) -> np.ndarray:
        """Global DOF numbers held by the active set (active vertices, bubbles of active edges)."""
        dofs = [self.vertex_dofs[self.active]]
        if (self.edge_bubbles >= 0).any():
            dofs.append(self.edge_bubbles[self.active_edges & (self.edge_bubbles >= 0)])
        return np.concatenate(dofs).astype(int) + self.offset

    def impose(self, vec: np.ndarray) -> None:
        """Write the contact values ``g = 0`` into the fixed DOFs of the compound vector ``vec``."""
        va = self.active
        vec[self.vertex_dofs[va] + self.offset] = self.x0 - self.vertex_X[va]
        ae = self.active_edges & (self.edge_bubbles >= 0)
        # u_mid = (u_a + u_b)/2 - c/8 = x0 - X_mid, with u_v = x0 - X_v: c = 8 (X_mid - (X_a + X_b)/2)
        ea, eb = self.edge_vertices[ae, 0], self.edge_vertices[ae, 1]
        vec[self.edge_bubbles[ae] + self.offset] = 8.0 * (self.mid_X[ae] - 0.5 * (self.vertex_X[ea] + self.vertex_X[eb]))

    # --- gaps ----------------------------------------------------------------------------------
    def _values(self, vec: np.ndarray):
        uv = vec[self.vertex_dofs + self.offset]
        ea, eb = self.edge_vertices[:, 0], self.edge_vertices[:, 1]
        c = np.where(self.edge_bubbles >= 0, vec[np.maximum(self.edge_bubbles, 0) + self.offset], 0.0)
        um = 0.5 * (uv[ea] + uv[eb]) - c / 8.0
        return uv, um

    def gaps(self, vec: np.ndarray):
        """(vertex gaps, midpoint gaps, minimum gap along each edge) of the compound vector ``vec``."""
        uv, um = self._values(vec)
        gv = self.vertex_X + uv - self.x0
        gm = self.mid_X + um - self.x0
        ga, gb = gv[self.edge_vertices[:, 0]], gv[self.edge_vertices[:, 1]]
        # quadratic through (0, ga), (1/2, gm), (1, gb): g(s) = ga + (4gm - 3ga - gb) s + 2(ga + gb - 2gm) s^2
        b = 4 * gm - 3 * ga - gb
        a = 2 * (ga + gb - 2 * gm)
        with np.errstate(divide="ignore", invalid="ignore"):
            s = np.where(a > 0, -b / (2 * a), 0.0)
        s = np.clip(s, 0.0, 1.0)
        gmin = np.minimum(np.minimum(ga, gb), ga + b * s + a * s * s)
        return gv, gm, gmin

    # --- tractions -----------------------------------------------------------------------------
    def _boundary_mass(self) -> sp.csr_matrix:
        if self._mass is None:
            u, v = self.space.TnT()
            m = ngs.BilinearForm(self.space)
            m += u * v * ngs.ds(self.boundary)
            m.Assemble()
            rows, cols, vals = m.mat.COO()
            n = self.space.ndof
            self._mass = sp.csr_matrix((np.array(vals), (np.array(rows), np.array(cols))), shape=(n, n))
        return self._mass

    def _active_local_dofs(self) -> np.ndarray:
        return self.fixed_dofs() - self.offset

    def traction_coefficients(self, residual: np.ndarray) -> np.ndarray:
        """Coefficients ``t_A`` of the nominal traction field on the fixed DOFs (``M_AA t_A = R_A / w``)."""
        loc = self._active_local_dofs()
        if loc.size == 0:
            return np.zeros(0)
        m = self._boundary_mass()[loc][:, loc].tocsc()
        r = residual[loc + self.offset] / self.weight
        return spla.spsolve(m, r) if loc.size > 1 else r / m.toarray()[0, 0]

    def traction_functional(self, vertex: int) -> np.ndarray:
        """Vector ``a`` over the compound DOFs with ``t_h(vertex) = a . R`` (vertex: local index)."""
        loc = self._active_local_dofs()
        m = self._boundary_mass()[loc][:, loc].tocsc()
        e = np.zeros(loc.size)
        pos = np.flatnonzero(loc == self.vertex_dofs[vertex])
        if pos.size != 1:
            raise ValueError("traction_functional: the vertex is not active")
        e[pos[0]] = 1.0
        w = spla.spsolve(m.T, e)
        out = np.zeros(self.space.ndof)
        out[loc] = w / self.weight
        return out  # local to the component; callers add the offset

    def nodal_traction_matrix(self) -> sp.csr_matrix:
        """Sparse ``N`` with ``(t_vertices, t_midpoints) = N t_A``, ``t_A`` the traction coefficients on
        the fixed DOFs (in the order of :meth:`fixed_dofs`)."""
        loc = self._active_local_dofs()
        pos = {int(d): i for i, d in enumerate(loc)}
        nv, ne = self.vertex_X.size, self.edge_vertices.shape[0]
        rows, cols, vals = [], [], []
        for i, d in enumerate(self.vertex_dofs):
            if int(d) in pos:
                rows.append(i), cols.append(pos[int(d)]), vals.append(1.0)
        for e, (a, b) in enumerate(self.edge_vertices):
            for v in (a, b):
                if int(self.vertex_dofs[v]) in pos:
                    rows.append(nv + e), cols.append(pos[int(self.vertex_dofs[v])]), vals.append(0.5)
            bub = int(self.edge_bubbles[e])
            if bub >= 0 and bub in pos:
                rows.append(nv + e), cols.append(pos[bub]), vals.append(-1.0 / 8.0)
        return sp.csr_matrix((vals, (rows, cols)), shape=(nv + ne, loc.size))

    def traction_functional_of_nodes(self, weights: np.ndarray) -> np.ndarray:
        """Vector ``a`` over the component's DOFs with ``sum_n weights_n t_n = a . R`` (``t_n`` the nodal
        tractions of :meth:`nodal_tractions`, vertices then midpoints; R the residual, local indices)."""
        loc = self._active_local_dofs()
        m = self._boundary_mass()[loc][:, loc].tocsc()
        w = spla.spsolve(m, self.nodal_traction_matrix().T @ np.asarray(weights, dtype=float))
        out = np.zeros(self.space.ndof)
        out[loc] = np.atleast_1d(w) / self.weight
        return out

    def nodal_tractions(self, residual: np.ndarray):
        """Nominal traction ``t_h`` at the vertices and midpoints (zero where no DOF is fixed)."""
        loc = self._active_local_dofs()
        coeff = np.zeros(self.space.ndof)
        if loc.size:
            coeff[loc] = self.traction_coefficients(residual)
        tv = coeff[self.vertex_dofs]
        ea, eb = self.edge_vertices[:, 0], self.edge_vertices[:, 1]
        c = np.where(self.edge_bubbles >= 0, coeff[np.maximum(self.edge_bubbles, 0)], 0.0)
        tm = 0.5 * (tv[ea] + tv[eb]) - c / 8.0
        return tv, tm

    # --- quality and the active-set update ---------------------------------------------------
    def metrics(self, vec: np.ndarray, residual: np.ndarray, length_scale: float = 1.0) -> ContactMetrics:
        gv, gm, gmin = self.gaps(vec)
        tv, tm = self.nodal_tractions(residual)
        ae = self.active_edges
        active = self.active
        pen = max(0.0, float(-min(gv.min(), gm.min(), gmin.min())))
        t_act = np.concatenate([tv[active], tm[ae]])
        tension = max(0.0, float(-t_act.min())) if t_act.size else 0.0
        # the multiplier lives on the fixed DOFs only: at a free node it is zero (its trace-space value on
        # the edge next to the end of the contact zone is a property of the representation, not a force)
        tv = np.where(active, tv, 0.0)
        tm = np.where(ae, tm, 0.0)
        g_all = np.concatenate([gv, gm]) / length_scale
        t_all = np.concatenate([tv, tm]) / self.mu
        comp = float(np.max(np.abs(np.minimum(g_all, t_all))))
        # Simpson's rule per edge for int t g ds
        ea, eb = self.edge_vertices[:, 0], self.edge_vertices[:, 1]
        work = float(np.sum(self.edge_length / 6.0 * (tv[ea] * gv[ea] + 4 * tm * gm + tv[eb] * gv[eb])))
        return ContactMetrics(max_penetration=pen, max_tension=tension, complementarity=comp,
                              contact_work=work, active_vertices=int(active.sum()))

    def update_active_set(self, vec: np.ndarray, residual: np.ndarray, *, gap_tol: float = 0.0,
                          traction_tol: float = 0.0) -> bool:
        """One primal-dual active-set update on the edges; returns True if the set changed.

        An inactive edge with a negative gap anywhere along it (vertices, midpoint, interior minimum)
        is activated; an active edge whose mean traction ``int_e t_h ds / |e|`` is tensile is released.
        Edge means, not nodal values, decide the release: the consistent traction of P2 oscillates
        between vertex and midpoint next to the end of a contact zone (its vertex value can be negative
        where the traction is compressive on average), and a vertex-based release chattered in the
        tilted-push test (docs/crease.md).
        """
        gv, gm, gmin = self.gaps(vec)
        tv, tm = self.nodal_tractions(residual)
        ea, eb = self.edge_vertices[:, 0], self.edge_vertices[:, 1]
        act = self._active_edges
        new = act.copy()
        new[(~act) & (np.minimum(gm, gmin) < -gap_tol)] = True
        mean_t = (tv[ea] + 4.0 * tm + tv[eb]) / 6.0
        new[act & (mean_t < -traction_tol)] = False
        changed = bool(np.any(new != act))
        self._active_edges = new
        return changed


@dataclass
class ContactReport:
    """Outcome of an active-set solve: outer iterations, Newton iterations, metrics per contact."""

    active_set_iterations: int
    newton_iterations: int
    residual: float
    metrics: list[ContactMetrics] = field(default_factory=list)


class ActiveSetSolver:
    """Equilibrium with unilateral contact: Newton on a fixed active set inside a primal-dual update loop.

    ``form`` is the Lagrangian (a ``BilinearForm`` of ``Variation`` terms), ``state`` its GridFunction, and
    ``contacts`` the contact boundaries (``ContactSurface`` objects on components of ``state``).
    """

    def __init__(self, form: ngs.BilinearForm, state: ngs.GridFunction, contacts: list[ContactSurface],
                 options: NewtonOptions | None = None, *, length_scale: float = 1.0, max_updates: int = 50):
        self.form = form
        self.state = state
        self.contacts = list(contacts)
        self.newton = Newton(form, state, options)
        self.length_scale = float(length_scale)
        self.max_updates = int(max_updates)
        self._res = state.vec.CreateVector()

    def residual(self) -> np.ndarray:
        self.form.Apply(self.state.vec, self._res)
        return self._res.FV().NumPy().copy()

    def _fix(self, *, step=None) -> NewtonReport:
        """Fix the active DOFs and move them onto the obstacle, solving for the rest."""
        fixed = np.concatenate([c.fixed_dofs() for c in self.contacts]) if self.contacts else np.zeros(0, int)
        vec = self.state.vec.FV().NumPy()
        target = vec.copy()
        for c in self.contacts:
            c.impose(target)
        self.newton.set_fixed(fixed)
        return self.newton.solve_fixed_to(target[fixed], fixed, step=step)

    def solve(self, *, step: int | None = None) -> ContactReport:
        its = 0
        for k in range(1, self.max_updates + 1):
            rep = self._fix(step=step)
            its += rep.iterations
            vec = self.state.vec.FV().NumPy()
            res = self.residual()
            changed = False
            for c in self.contacts:
                changed |= c.update_active_set(vec, res, gap_tol=1e-13 * self.length_scale)
            log.debug("active set iteration %d: %s active", k, [int(c.active.sum()) for c in self.contacts])
            if not changed:
                metrics = [c.metrics(vec, res, self.length_scale) for c in self.contacts]
                return ContactReport(active_set_iterations=k, newton_iterations=its, residual=rep.residual,
                                     metrics=metrics)
        raise ConvergenceError(f"step {step}: contact active set did not settle in {self.max_updates} updates",
                               step=step, reason="contact chatter")


def merged_metrics(metrics: list[ContactMetrics]) -> ContactMetrics:
    """The worst of several contact boundaries' metrics."""
    if not metrics:
        return ContactMetrics(0.0, 0.0, 0.0, 0.0, 0)
    return ContactMetrics(
        max_penetration=max(m.max_penetration for m in metrics),
        max_tension=max(m.max_tension for m in metrics),
        complementarity=max(m.complementarity for m in metrics),
        contact_work=sum(m.contact_work for m in metrics),
        active_vertices=sum(m.active_vertices for m in metrics),
    )


__all__ = ["ContactSurface", "ContactMetrics", "ContactReport", "ActiveSetSolver",
           "merged_metrics"]
