r"""The compressed block with an equilibrium crease (paper Fig. 4): model, solver, branch, run directory.

Physics (units: the block size H for lengths, mu for stresses). A block ``H`` wide and ``H`` deep, in
plane strain, compressed horizontally to the stretch ``lambda`` by frictionless side walls on a
frictionless bottom. Without a crease the state is homogeneous, ``x = lambda X, y = Y/lambda``, with
energy ``E_0 = (mu/2)(lambda^2 + lambda^-2 - 2) H^2`` (whole block). With a crease at ``x = 0``, the
surface segment T-C lies on the symmetry line (self-contact, frictionless); ``Delta E = E - E_0`` at the
same ``lambda`` is reported in ``mu H^2``, whole body (both halves).

Formulation (docs/crease.md). The *reference* fold length ``X_C`` (the surface segment ``0 <= X <= X_C``
that is in contact) is prescribed, so that the mesh is graded towards C where C actually is, and the
compression ``lambda`` is the unknown: the contact on T-C is bilateral (``x = 0`` at every node of the
segment, frictionless) and one extra equation fixes ``lambda``: the edge intensity at C vanishes,
``K = 0`` (``crease.fold.observables.edge_intensity``, a fit of the contact traction next to C). A bilateral contact that ends at a point has a square-root singular traction
``K s^{-1/2}`` there (a punch edge, K of either sign); the equilibrium crease is the one with ``K = 0``
(Signorini: ``K > 0`` means penetration beyond C, ``K < 0`` a tensile contact traction), which leaves
the regular ``s^{1/2}`` traction and the ``s^{3/2}`` gap of the cusp. The resulting state is checked a
posteriori as a Signorini solution: the traction on T-C non-negative, no penetration beyond C
(``crease.fe.contact``). The extra equation is solved together with the equilibrium by a bordered Newton
method (Schur complement of the scalar unknown).

A prescribed ``lambda`` or ``L`` is reached by a secant iteration on ``ln X_C`` (``crease.scenarios.block.job``),
each iterate a solve at prescribed ``X_C``. States are carried from one ``X_C`` (and mesh) to the next
by the self-similarity of the crease near T, ``delta_new(X) = s delta_old(X/s)`` for the crease's own field
``delta`` with ``s = X_C,new / X_C,old``, joined to the far field scaled in amplitude
(``transfer_state``), at the compression that the fold-length law predicts. The procedure (seed, follow,
K = 0, refine, rescale) and why each step is there: docs/crease.md.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import ngsolve as ngs

from crease.fe.body import Body
from crease.fe.contact import ContactSurface
from crease.fe.newton import Border, NewtonOptions
from crease.errors import ConvergenceError
from crease.fold.creased import CreasedBody, solved_on_a_mesh
from crease.geometry.block import BlockDomain, block_mesh
from crease.geometry.grading import FoldGrading, mesh_variants, quantized_length
from crease.scenarios.block.config import VANISHING_STRETCH
from crease.fe.materials import Material, NeoHookean

log = logging.getLogger(__name__)


class _Stretch:
    """The compression lambda of a model as the scalar unknown of a bordered solve (the wall DOFs move
    with it along the border's ``fixed_direction``)."""

    def __init__(self, model: "CreaseModel"):
        self.model = model

    def Get(self) -> float:  # noqa: N802 - the Parameter protocol of crease.fe.newton
        return self.model.stretch

    def Set(self, value: float) -> None:  # noqa: N802
        self.model.stretch = float(value)


def homogeneous_energy(stretch: float, area: float, material: Material | None = None) -> float:
    """Energy of the homogeneously compressed block, ``W(lambda) * area``; neo-Hookean
    ``(mu/2)(lambda^2 + lambda^-2 - 2) * area``."""
    return (material or NeoHookean()).plane_strain(stretch).energy_density * area


class CreaseModel(CreasedBody):
    """Spaces, Lagrangian, contact surface and the two solvers for one mesh of the creased block."""

    #: the boundaries where u_x and u_y are prescribed, and those that carry a multiplier field
    dirichlet_x, dirichlet_y = "axis|wall", "bottom"
    boundary_fields: tuple[str, ...] = ()

    def __init__(self, domain: BlockDomain, mesh_options: FoldGrading | None = None,
                 material: Material | None = None, options: NewtonOptions | None = None,
                 surface_tension: float = 0.0):
        self.domain = domain
        self.mesh_options = mesh_options or FoldGrading()
        self.material = material or NeoHookean()
        mo = self.mesh_options
        t = time.perf_counter()
        self.mesh = block_mesh(domain, mo)
        self.mesh_time = time.perf_counter() - t
        mesh = self.mesh
        self.body = Body(mesh, geometry="plane", material=self.material, dirichlet_x=self.dirichlet_x,
                         dirichlet_y=self.dirichlet_y, boundary_fields=self.boundary_fields)
        self.space, self.state, self.lagrangian = self.body.space, self.body.state, self.body.lagrangian
        self.vx, self.vy, self.vp = self.space.components[:3]
        # optional surface tension on the free surface beyond C (gamma / (mu H)); a regulariser of the
        # mesh-scale wrinkling of the compressed surface during seeding, ramped to zero afterwards
        self.surface_tension = ngs.Parameter(float(surface_tension))
        self.body.add_surface_tension(self.surface_tension, "top")
        off_y = self.space.Range(1).start
        self.contact = ContactSurface(self.vx, "fold|top", offset=0, weight=2.0, mu=self.material.mu)
        self.contact_y = ContactSurface(self.vy, "fold|top", offset=off_y, weight=2.0)
        xc = domain.fold_reference_length
        self.fold_nodes = self.contact.vertex_X <= xc * (1 + 1e-9)
        self.cusp_vertex = int(np.argmin(np.abs(self.contact.vertex_X - xc)))
        # u_x on the wall: (lambda - 1) W at the vertex DOFs (bubbles 0)
        wall, wall_all = set(), set()
        for el in mesh.Elements(ngs.BND):
            if el.mat == "wall":
                wall.update(v.nr for v in el.vertices)
                wall_all.update(self.vx.GetDofNrs(el))
        self.wall_dofs = np.array(sorted(self.vx.GetDofNrs(ngs.NodeId(ngs.VERTEX, v))[0] for v in wall), dtype=int)
        self.wall_bubbles = np.array(sorted(wall_all - set(self.wall_dofs.tolist())), dtype=int)
        self.options = options or NewtonOptions(atol=1e-12, rtol=1e-11, max_iterations=40, inverse="umfpack")
        self.newton = self.body.newton(self.options)
        self.stretch = 1.0
        self.last_solve: dict | None = None  # the report of the last K = 0 solve (solve_fold)
        self.rescaled_from: tuple[float, float] | None = None  # (X_C, lambda) of the crease rescaled to this
        self._face_tension: ngs.Parameter | None = None  # the faces' tension term, made by tension_response

    # --- state -----------------------------------------------------------------------------------
    #: the reference height of the free surface (T is at (0, 0))
    surface_height = 0.0

    @property
    def fold_reference_length(self) -> float:
        return self.domain.fold_reference_length

    def set_stretch(self, stretch: float) -> None:
        self.stretch = float(stretch)
        self.vec[self.wall_dofs] = (self.stretch - 1.0) * self.domain.half_width
        self.vec[self.wall_bubbles] = 0.0

    def set_homogeneous(self, stretch: float) -> None:
        """The uncreased state: x = lambda X, y = -D + lambda_y (Y + D) (the bottom stays at y = -D), with
        lambda_y and p from zero top traction (neo-Hookean: 1/lambda and mu / lambda^2)."""
        h = self.material.plane_strain(stretch)
        ux, uy, p = self.state.components
        ux.Set((stretch - 1) * ngs.x)
        uy.Set((h.stretch_y - 1) * (ngs.y + self.domain.depth))
        p.Set(h.pressure)
        self.set_stretch(stretch)

    def energy_difference(self) -> float:
        return self.energy() - homogeneous_energy(self.stretch, self.domain.area, self.material)

    def tension_response(self, tensions: tuple[float, ...] = (1e-7, 3e-7), *, faces: bool = True) -> list[float]:
        """The first-order shift of this crease's compression by a surface tension gamma (units mu H):
        ``(lambda(gamma) - lambda) / gamma`` for each of ``tensions``, X_C held and K = 0 at C solved
        again, with gamma on the free surface beyond C and, if ``faces``, on the faces in contact too (no
        adhesion). The solved state is restored afterwards; the faces' tension term stays in the
        Lagrangian at zero (docs/adhesion.md: what a small tension does to the crease)."""
        if self._face_tension is None:
            self._face_tension = ngs.Parameter(0.0)
            self.body.add_surface_tension(self._face_tension, "fold")
        start, stretch, report = self.state.vec.CreateVector(), self.stretch, self.last_solve
        start.data = self.state.vec
        slopes = []
        try:
            for gamma in tensions:
                self.state.vec.data = start
                self.set_stretch(stretch)
                self.surface_tension.Set(gamma)
                self._face_tension.Set(gamma if faces else 0.0)
                self.solve_fold()
                slopes.append((self.stretch - stretch) / gamma)
        finally:
            self.surface_tension.Set(0.0)
            self._face_tension.Set(0.0)
            self.state.vec.data = start
            self.set_stretch(stretch)
            self.last_solve = report
        return slopes

    def uncreased_field(self, points: np.ndarray, stretch: float):
        """(u_x, u_y, p) of the uncreased state at ``stretch`` at the reference ``points`` (n, 2): the
        homogeneous compression about the bottom on the axis (``transfer_state`` splits it off)."""
        h = self.material.plane_strain(stretch)
        return (points[:, 0] * (stretch - 1.0), (points[:, 1] + self.domain.depth) * (h.stretch_y - 1.0),
                np.full(len(points), h.pressure))

    def impose_supports(self, stretch: float) -> None:
        """The prescribed values of a carried state: the walls at ``stretch``, u_y = 0 on the bottom,
        u_x = 0 on the axis."""
        self.set_stretch(stretch)
        self.vec[self.body.offset(1) + _boundary_dofs(self.vy, "bottom")] = 0.0
        self.vec[_boundary_dofs(self.vx, "axis")] = 0.0

    # --- saving and restoring a solved state (checkpoints) -----------------------------------------
    def state_arrays(self) -> dict[str, np.ndarray]:
        """The state, the compression and what rebuilds the mesh (for a checkpoint or ``save_state``)."""
        from dataclasses import asdict

        d = self.domain
        meta = {"fold_reference_length": d.fold_reference_length, "half_width": d.half_width,
                "depth": d.depth, "stretch": self.stretch, "ndof": self.ndof,
                "surface_tension": float(self.surface_tension.Get()), **asdict(self.mesh_options)}
        return {"vec": self.vec.copy(), **{k: np.asarray(v) for k, v in meta.items()}}

    @classmethod
    def from_arrays(cls, arrays: dict[str, np.ndarray], **kwargs) -> "CreaseModel":
        """The model of ``state_arrays``: the same mesh is rebuilt (netgen is deterministic for the same
        inputs; the DOF count is checked) and the state restored."""
        meta = {k: np.asarray(v).item() for k, v in arrays.items() if k != "vec"}
        vec = np.asarray(arrays["vec"])
        mo = FoldGrading(**{k: meta[k] for k in FoldGrading.__dataclass_fields__})
        domain = BlockDomain(fold_reference_length=meta["fold_reference_length"],
                             half_width=meta["half_width"], depth=meta["depth"])
        model = cls(domain, mo, surface_tension=meta["surface_tension"], **kwargs)
        if model.ndof != meta["ndof"] or vec.size != model.ndof:
            raise ConvergenceError(f"crease state: the rebuilt mesh has {model.ndof} DOFs, the saved state "
                                   f"{vec.size}", reason="checkpoint")
        model.vec[:] = vec
        model.stretch = float(meta["stretch"])
        return model

    def save_state(self, path) -> None:
        """Write :meth:`state_arrays` to ``path`` (npz, atomically)."""
        from crease import io

        io.write_npz_atomic(Path(path), **self.state_arrays())

    @classmethod
    def load_state(cls, path, **kwargs) -> "CreaseModel":
        with np.load(path) as f:
            return cls.from_arrays({k: f[k] for k in f.files}, **kwargs)

    # --- the fold as a bilateral contact ---------------------------------------------------------
    def seed(self, stretch: float = 0.75, steps: int = 10) -> None:
        """A first creased state: from the homogeneous state at ``stretch``, move the fold surface (both
        components) along straight lines onto the symmetry line, ``(lambda X, 0) -> (0, y_T + X/sqrt2)``
        with ``y_T`` the homogeneous top lowered by ``X_C/sqrt2``, then release its tangential motion
        (frictionless contact).

        Why this path (docs/crease.md): pushing only the x-component leaves the corner T at 90 degrees
        in the limit and Newton stalls; the fold must be seeded at a compression above the creasing
        threshold (at 0.64 the free surface next to the seed folds at the mesh scale and Newton stalls
        at f ~ 0.05 of the path).
        """
        self.set_homogeneous(stretch)
        xc = self.domain.fold_reference_length
        # u_y of T: the uncreased top, lowered by X_C/sqrt2 (the fold solution's T for a fold of X_C)
        cy = self.contact_y
        u_tip = float(self.vec[cy.vertex_dofs[int(np.argmin(cy.vertex_X))] + cy.offset])
        self._push_fold_onto_axis(
            u_tip - xc / math.sqrt(2.0), steps,
            progress=lambda k, n: log.info("seed: the fold surface %d/%d of the way onto the symmetry line "
                                           "(lambda = %.3f, %d DOFs)", k, n, stretch, self.ndof))
        fx = self._fold_fixed()
        self.newton.set_fixed(fx)
        self.newton.solve()

    def follow_stretch(self, stretch: float):
        """Move the side walls to ``stretch`` with the fold held (bilateral) and solve.

        The walls move through ``solve_fixed_to`` (tangent predictor of the jump). Writing the new wall
        values into the state first leaves the predictor nothing to predict, distorts the wall
        elements and made Newton fail at lambda = 0.71 (docs/crease.md, items 4-5); with the predictor
        the fold follows lambda to 0.678.
        """
        fx = self._fold_fixed()
        self.newton.set_fixed(fx)
        fixed = np.concatenate([self.wall_dofs, self.wall_bubbles])
        values = np.concatenate([np.full(self.wall_dofs.size, (stretch - 1.0) * self.domain.half_width),
                                 np.zeros(self.wall_bubbles.size)])
        rep = self.newton.solve_fixed_to(values, fixed)
        self.stretch = float(stretch)
        return rep

    def solve_fold(self, *, intensity_target: float = 0.0) -> dict:
        """Bordered Newton: equilibrium with the fold bilateral on [0, X_C] and the edge intensity at C
        ``K = intensity_target`` (``crease.fold.observables.edge_intensity``), the compression ``lambda`` the extra
        unknown (it moves the wall DOFs). Returns a report dict; raises ConvergenceError."""
        self._hold_fold()
        ew = np.zeros(self.ndof)
        ew[self.wall_dofs] = self.domain.half_width
        border = Border(parameter=_Stretch(self), target=intensity_target,
                        residual_functional=self._intensity_functional(), fixed_direction=ew,
                        weight=self.domain.fold_reference_length)
        return self._solve_bordered(border, stretch=lambda: self.stretch)

    def solve_equilibrium(self, *, first_step: float = 0.01, fine_below: float = 0.66,
                          fine_step: float = 0.0025, approach: float = 0.6) -> dict:
        """From a seeded fold (K < 0), follow lambda down until K has risen to ``approach`` times its
        seeded value (or changed sign), then solve ``K = 0`` with lambda unknown (``solve_contact_end``:
        the adhesive balance instead with ``adhesion``); if that bordered solve fails from there, the
        path goes on to half that K first.

        Why in two stages (docs/crease.md): ``K = 0`` is far from the seed (K = -0.12 at 0.75 for
        X_C = 0.05 H), and the bordered solve from there stalls; following lambda with the tangent
        predictor keeps every state an equilibrium of the bilateral fold. From K = 0.55 K_seed
        (lambda = 0.65 for X_C = 0.05 H) the bordered solve converges in 7 iterations, the same crease
        to 1e-14 in lambda as from K = 0.2 K_seed after five more steps of the path.
        """
        from crease.fold.observables import edge_intensity

        k_seed = edge_intensity(self)
        lam, step = self.stretch, first_step
        while True:
            target = lam - step
            try:
                self.follow_stretch(target)
            except ConvergenceError:
                step *= 0.5
                if step < 1e-5:
                    raise ConvergenceError(f"crease: the fold could not be followed below lambda = {lam:.5f}",
                                           reason="fold path")
                continue
            lam = target
            k = edge_intensity(self)
            log.info("fold path: lambda = %.5f, K = %.4e mu H^(1/2) (followed until K >= %.3e)", lam, k,
                     approach * k_seed)
            if lam < fine_below + 1e-12:
                step = min(step, fine_step)
            if k < approach * k_seed:
                continue
            log.info("fold path: solving K = 0 with lambda unknown from lambda = %.5f", lam)
            backup = self.vec.copy()
            try:
                return self.solve_contact_end()
            except ConvergenceError:
                if k >= 0.0 or approach < 0.1:
                    raise
                self.vec[:] = backup
                self.stretch = lam
                approach *= 0.5
                log.info("fold path: the K = 0 solve failed from lambda = %.5f; on to K >= %.3e first", lam,
                         approach * k_seed)

    def cusp_traction(self) -> float:
        self._fold_fixed()
        tv, _ = self.contact.nodal_tractions(self.residual())
        return float(tv[self.cusp_vertex])

    def carried_to(self, domain: BlockDomain | None = None, mesh_options: FoldGrading | None = None,
                   *, scale: float = 1.0, stretch_guess: float | None = None,
                   material: Material | None = None, variants: int = 3) -> "CreaseModel":
        """A model on a new mesh (finer at C, or for another fold length), or of another ``material``,
        whose state is this one carried over by the similarity map (``transfer_state``) and solved again
        for its end of contact (``solve_contact_end``: K = 0, or the adhesive balance).

        With ``stretch_guess`` the carried state is also compressed homogeneously to that stretch
        (``transfer_state``). Why: at the old lambda a smaller crease has K != 0, and the singular
        traction at C stalls the first Newton solve (X_C 0.045 -> 0.0405 H: residual stuck at 2e-5 at C);
        from the old lambda the bordered solve must change lambda by ~1e-3 at once, and its line search
        stalls too (0.0429 -> 0.0407 H). Near the predicted lambda, K is small and the bordered solve
        converges in 4 iterations. ``variants``: how many neighbouring meshes to try
        (``crease.geometry.grading.mesh_variants``)."""
        domain = domain or self.domain
        mesh_options = mesh_options or self.mesh_options
        material = material or self.material

        def build(variant):
            new = type(self)(domain, variant, material, self.options)
            new.adhesion = self.adhesion
            transfer_state(self, new, scale, stretch=stretch_guess)
            # straight to the bordered solve: a Newton solve at fixed lambda first stalls at C whenever
            # the guessed lambda leaves K != 0 (X_C 0.0194 -> 0.0174 H: residual stuck at 9e-6 at C)
            new.solve_contact_end()
            return new

        return solved_on_a_mesh(mesh_variants(mesh_options, variants), build,
                                f"the crease of X_C = {domain.fold_reference_length:.6g} H")


# --- carrying a state to another mesh / fold length -------------------------------------------------
def _node_points(space, mesh):
    """Vertex points and edge midpoints of a mesh, with the DOF numbers of ``space`` at them."""
    verts = np.array([v.point for v in mesh.vertices])
    vdofs = np.array([space.GetDofNrs(ngs.NodeId(ngs.VERTEX, i))[0] for i in range(mesh.nv)], dtype=int)
    edges = list(mesh.edges)
    ev = np.array([[v.nr for v in e.vertices] for e in edges], dtype=int)
    mids = 0.5 * (verts[ev[:, 0]] + verts[ev[:, 1]])
    if space.globalorder >= 2:
        edofs = np.array([space.GetDofNrs(e)[0] for e in edges], dtype=int)
    else:
        edofs = np.zeros(0, dtype=int)
    return verts, vdofs, ev, mids, edofs


def transfer_state(old: CreaseModel, new: CreaseModel, scale: float, *, stretch: float | None = None) -> None:
    """Set ``new``'s state from ``old``'s, for a crease scaled by ``s = scale`` at the compression
    ``stretch`` (default: the old one).

    The old state is split into the homogeneous compression about the bottom on the axis,
    ``H(X) = (lambda X, -D + lambda_y (Y + D))`` (``Material.plane_strain``), and the crease's own field ``delta = x - H(X)``. The new
    state is ``H_new(X) + w s delta_old(X/s) + (1 - w) s delta_old(X)``:

    * near T (``|X| < R1``, ``w = 1``) the similarity map: the fold and the cusp are scale-free;
    * far from it (``|X| > R2``, ``w = 0``) the old far field with its amplitude scaled by ``s``: far away
      the crease acts like a dislocation whose Burgers vector is ~L, and this field already satisfies
      the wall and bottom conditions (the similarity map alone does not: it moved the bottom by
      ``(1 - s) D (1/lambda - 1)`` and left a kink at ``Y = -sD`` that the first Newton steps had to
      remove, exciting the soft surface modes next to C);
    * a smooth window between. The pressure is carried the same way, about the homogeneous one.
    For ``s = 1`` at the old stretch this is the interpolation of the old state.
    """
    s = float(scale)
    d = old.domain
    lam_o = old.stretch
    lam_n = lam_o if stretch is None else float(stretch)
    xc = max(d.fold_reference_length, new.domain.fold_reference_length)
    r2 = min(0.25, 0.45 * min(s, 1.0) * min(d.half_width, d.depth))
    r1 = min(3.0 * xc, 0.5 * r2)
    ux_o, uy_o, p_o = old.state.components[:3]

    def crease_field(Q):
        """delta_old (x, y) and the pressure perturbation at reference points Q (clipped to the domain)."""
        Qc = np.column_stack([np.clip(Q[:, 0], 0.0, d.half_width), np.clip(Q[:, 1], -d.depth, 0.0)])
        mp = old.mesh(Qc[:, 0], Qc[:, 1])
        bx, by, bp = old.uncreased_field(Qc, lam_o)
        return (np.array(ux_o(mp)).ravel() - bx, np.array(uy_o(mp)).ravel() - by,
                np.array(p_o(mp)).ravel() - bp)

    def phi(P):
        rad = np.hypot(P[:, 0], P[:, 1])
        t = np.clip((rad - r1) / (r2 - r1), 0.0, 1.0)
        w = np.cos(0.5 * np.pi * t) ** 2
        near, far = crease_field(P / s), crease_field(P)
        dx = s * (w * near[0] + (1.0 - w) * far[0])
        dy = s * (w * near[1] + (1.0 - w) * far[1])
        dp = w * near[2] + (1.0 - w) * s * far[2]  # stresses: scale-free near T, ~ L/r far away
        bx, by, bp = new.uncreased_field(P, lam_n)
        return dx + bx, dy + by, dp + bp

    set_nodal_state(new, phi)
    new.impose_supports(lam_n)


def set_nodal_state(model: CreaseModel, field) -> None:
    """The state of ``model`` interpolated from ``field(points) -> (u_x, u_y, p)`` at reference points (n, 2):
    P2 at the vertices and edge midpoints (NGSolve's hierarchical edge DOF ``8 ((u_a + u_b)/2 - u_mid)``),
    the pressure at the vertices."""
    vec = model.vec
    verts, vdofs, ev, mids, edofs = _node_points(model.vx, model.mesh)
    uxv, uyv, pv = field(verts)
    uxm, uym, _ = field(mids)
    off_y, off_p = model.space.Range(1).start, model.space.Range(2).start
    _, vdofs_y, _, _, edofs_y = _node_points(model.vy, model.mesh)
    _, vdofs_p, _, _, _ = _node_points(model.vp, model.mesh)
    vec[vdofs] = uxv
    vec[edofs] = 8.0 * (0.5 * (uxv[ev[:, 0]] + uxv[ev[:, 1]]) - uxm)
    vec[off_y + vdofs_y] = uyv
    vec[off_y + edofs_y] = 8.0 * (0.5 * (uyv[ev[:, 0]] + uyv[ev[:, 1]]) - uym)
    vec[off_p + vdofs_p] = pv


def _boundary_dofs(space, boundary: str) -> np.ndarray:
    """The DOFs of ``space`` on the boundary ``boundary`` (vertices and edges), sorted."""
    dofs = set()
    for el in space.mesh.Elements(ngs.BND):
        if el.mat == boundary:
            dofs.update(space.GetDofNrs(el))
    return np.array(sorted(dofs), dtype=int)


COARSE_CUSP = 1e-2  # element size at C (units of X_C) for seeding, following and rescaling
COARSE_TIP = 1e-3  # element size at T (units of X_C), the same
# The path to the crease. None of these changes the crease of a given X_C, only how many solves reach
# it: the seeded crease is the same to 1e-14 in lambda with these steps as with those of 10 to 20 more
# solves (lambda in 0.02/0.005, K = 0 solved from K = 0.2 K_seed), a crease rescaled to the same X_C in
# one, two or three steps is the same to 1e-12, and refined in one mesh or in two to 1e-11 (the
# `crease fold` default, docs/crease.md, "Cost"). A step that fails is still cut: refine_crease refines
# by the square root, rescaled_crease halves its step, carried_to tries neighbouring meshes,
# solve_fixed_to and solve_equilibrium halve theirs.
SEED_STEPS = 6  # the seed's fold pushed onto the symmetry line in this many steps
FOLLOW_STEP = 0.05  # lambda followed from the seed in these steps ...
FINE_FOLLOW_STEP = 0.005  # ... and these below 0.66
# X_C rescaled by at most this factor per step; by at most SEED_RESCALE_RATIO in the first step from a
# crease that was not itself rescaled (the seed). Measured from the seed (X_C = 0.05 H): by 2 and 2.4
# in 5 bordered iterations, by 3.7 in 20 (damped), by 3.4 not on the first mesh (19 iterations, then 7 on
# its neighbour); from a rescaled crease by 3.7, 6.9 and 8.6 in 4-6 iterations.
RESCALE_RATIO = 8.0
SEED_RESCALE_RATIO = 2.0
REFINE_FACTOR = 100.0  # C and T refined by this factor per mesh ...
# ... or, for folds up to REFINE_AT_ONCE_BELOW, to their final sizes in one mesh (REFINE_AT_ONCE: from
# 1e-2 X_C at C and 1e-3 X_C at T to 1e-6 X_C), tried on one mesh before the steps of REFINE_FACTOR.
# Measured: in 4-6 bordered iterations at seven X_C from 0.0029 to 0.00366 H (the same lambda to 1e-11
# as in two steps); at X_C = 0.0146 H on one of two neighbouring X_C, the line search stalling at a merit
# of 2e-7 on the other; at 0.025 and 0.05 H it stalls at 1e-6.
REFINE_AT_ONCE = 1e4
REFINE_AT_ONCE_BELOW = 0.005


def solve_crease(fold_reference_length: float, *, cusp_size: float = COARSE_CUSP, tip_size: float = COARSE_TIP,
                 seed_stretch: float = 0.75, material: Material | None = None,
                 domain: BlockDomain | None = None, model_class: type[CreaseModel] | None = None,
                 grading: FoldGrading | None = None, seed_steps: int = SEED_STEPS,
                 follow_step: float = FOLLOW_STEP, approach: float = 0.6) -> CreaseModel:
    """The equilibrium crease of reference fold length X_C (units of H): seed (the fold pushed onto the
    symmetry line in ``seed_steps`` steps), follow lambda (steps of ``follow_step``) until K is
    ``approach`` times its seeded value, then solve K = 0
    on a mesh graded to ``COARSE_CUSP * X_C`` at C and ``COARSE_TIP * X_C`` at T, then ``refine_crease``
    to ``cusp_size`` and ``tip_size``. ``domain`` (its fold length replaced) and ``model_class`` give
    another creased block (the bent block of ``crease.scenarios.bend``), ``grading`` the other sizes of
    the mesh (its sizes at C and T replaced).

    Every material is seeded as the neo-Hookean solid and carried to its own energy at K = 0 on the
    coarse mesh (one bordered solve, 1-2 s). Why: seeded directly, Mooney-Rivlin (C2 fraction 0.2) and
    the compressible solid at K = inf stall in the first step of the push onto the symmetry line
    (merit 1e-7 and 1e-2), where the elements at T are distorted most."""
    domain = replace(domain or BlockDomain(), fold_reference_length=fold_reference_length)
    model = (model_class or CreaseModel)(domain, replace(grading or FoldGrading(), tip_size=max(tip_size, COARSE_TIP),
                                                         cusp_size=max(cusp_size, COARSE_CUSP)))
    model.seed(seed_stretch, steps=seed_steps)
    model.solve_equilibrium(first_step=follow_step, fine_step=FINE_FOLLOW_STEP, approach=approach)
    if material is not None and material != model.material:
        log.info("carrying the crease to %s", material)
        model = model.carried_to(material=material)
    return refine_crease(model, cusp_size, tip_size)


def refine_crease(model: CreaseModel, cusp_size: float, tip_size: float | None = None, *,
                  factor: float | None = None) -> CreaseModel:
    """Refine the mesh at C (and at T) by ``factor`` at a time down to ``cusp_size`` (``tip_size``), each
    state carried over and solved again for K = 0; a refinement that does not converge is made again in
    steps of the square root of its factor, down to 10. The default factor is ``REFINE_AT_ONCE`` for
    X_C <= ``REFINE_AT_ONCE_BELOW`` (tried on one mesh only), ``REFINE_FACTOR`` above. (The regular
    K = 0 field survives the interpolation, and near T the carried fold solution does; the seeding
    fails on meshes graded below 1e-2 X_C at C and 1e-3 X_C at T, docs/crease.md.)"""
    mo = model.mesh_options
    cusp, tip = mo.cusp_size, mo.tip_size
    tip_size = tip if tip_size is None else tip_size
    if factor is None:
        small = model.domain.fold_reference_length <= REFINE_AT_ONCE_BELOW * (1 + 1e-9)
        factor = REFINE_AT_ONCE if small else REFINE_FACTOR
    while cusp > cusp_size * (1 + 1e-9) or tip > tip_size * (1 + 1e-9):
        new_cusp, new_tip = max(cusp / factor, cusp_size), max(tip / factor, tip_size)
        log.info("refining: C to %.3g X_C, T to %.3g X_C (on to %.3g and %.3g)", new_cusp, new_tip, cusp_size,
                 tip_size)
        try:
            model = model.carried_to(mesh_options=replace(mo, tip_size=new_tip, cusp_size=new_cusp),
                                     variants=1 if factor > REFINE_FACTOR * (1 + 1e-9) else 3)
        except ConvergenceError:
            if factor <= 10.0 * (1 + 1e-9):
                raise
            factor = min(max(math.sqrt(factor), 10.0), REFINE_FACTOR)
            log.info("refining C and T by %g at a time", factor)
            continue
        cusp, tip = new_cusp, new_tip
    return model


def rescaled_crease(model: CreaseModel, fold_reference_length: float, *, max_ratio: float = RESCALE_RATIO,
                    depth: int = 4, max_steps: int | None = None) -> CreaseModel:
    """The crease of another reference fold length, from ``model`` by the similarity map (K = 0 again).

    Taken in equal steps (in ln X_C) of at most ``max_ratio`` in X_C, after a first step of at most
    ``SEED_RESCALE_RATIO`` from a crease that was not rescaled itself (the seed); a step that fails is
    halved (in ln X_C), ``depth`` times at most. ``max_steps``: stop after that many steps on the way (the caller aims
    again from there). (Measured from X_C = 0.05 H down to 0.0029 H: steps of 10 % and of 50 % all
    converge, 3-7 bordered iterations each; docs/crease.md.)"""
    x1 = math.log(fold_reference_length)
    steps = 0
    while True:
        x0 = math.log(model.domain.fold_reference_length)
        d = x1 - x0
        if model.rescaled_from is None and max_ratio > SEED_RESCALE_RATIO:
            n = 1 if abs(d) <= math.log(SEED_RESCALE_RATIO) else 2
            x = x0 + math.copysign(math.log(SEED_RESCALE_RATIO), d)
        else:
            n = max(1, math.ceil(abs(d) / math.log(max_ratio) - 1e-9))
            x = x0 + d / n
        last = n == 1
        x = x1 if last else x
        model = _rescale_step(model, math.exp(x), depth)
        steps += 1
        log.info("rescaled: X_C = %.5g H, lambda = %.5f (step %d on to X_C = %.5g H)",
                 model.domain.fold_reference_length, model.stretch, steps, fold_reference_length)
        if last or (max_steps is not None and steps >= max_steps):
            return model


def stretch_predictor(stretch: float, scale: float, vanishing_stretch: float = VANISHING_STRETCH) -> float:
    """lambda of the crease rescaled by ``scale`` in X_C, by the fold-length law:
    ``lambda_0 - lambda ~ L^2 ~ X_C^2``."""
    return vanishing_stretch - (vanishing_stretch - stretch) * scale**2


def branch_vanishing_stretch(model: CreaseModel) -> float:
    """lambda_0 of the fold-length law through this crease and the one it was rescaled from (another
    material's lambda_0 is not the neo-Hookean ``VANISHING_STRETCH``); that value before a rescaling."""
    if model.rescaled_from is None:
        return VANISHING_STRETCH
    x0, lam0 = model.rescaled_from
    x1, lam1 = model.domain.fold_reference_length, model.stretch
    if abs(x1 - x0) < 0.05 * max(x0, x1):
        return VANISHING_STRETCH
    return (lam1 * x0**2 - lam0 * x1**2) / (x0**2 - x1**2)


def _rescale_step(model: CreaseModel, xc: float, depth: int) -> CreaseModel:
    xc = quantized_length(xc)
    s = xc / model.domain.fold_reference_length
    try:
        new = model.carried_to(replace(model.domain, fold_reference_length=xc), scale=s,
                               stretch_guess=stretch_predictor(model.stretch, s, branch_vanishing_stretch(model)))
        new.rescaled_from = (model.domain.fold_reference_length, model.stretch)
        return new
    except ConvergenceError:
        if depth == 0:
            raise
    mid = math.sqrt(xc * model.domain.fold_reference_length)
    return _rescale_step(_rescale_step(model, mid, depth - 1), xc, depth - 1)
