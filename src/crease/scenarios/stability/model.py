"""The compressed layer's second variation for one wavenumber: a 1D mixed problem across the thickness.

The layer (reference thickness H, units of H; stresses in mu) is bonded at Y = 0 and free at Y = 1, and
stretched homogeneously, F0 = diag(lambda, lambda_n) in the plane (lambda_3 out of it; ``crease.theory.
layer`` for the plane-strain and the equibiaxial base), with the solid pressure p0 = 2 W'(I1) lambda_n^2
that makes its surface traction free. The base state is invariant along X, so its Hessian does not
couple reference wavenumbers: a perturbation of wavenumber k is

    w = (a(Y) sin kX, b(Y) cos kX),   p = p0 + c(Y) cos kX,

and the Hessian of the Lagrangian averaged over a wavelength is that of

    L(a, b, c) = L2D(F0 + [[k a, 0], [0, b']], p0 + c) + L2D(F0 + [[0, a'], [-k b, 0]], p0)

(the phases kX = 0 and pi/2: the terms in sin kX cos kX average out, sin^2 and cos^2 to 1/2 each, here
counted twice, as is the mass int a^2 + b^2 dY). L2D = W(I1) - p (J - 1) is the project's mixed density,
and NGSolve differentiates it: the Hessian is never written by hand. a, b in P2 and c in P1 (Taylor-Hood)
on the graded 1D mesh of ``crease.geometry.layer``. Unlike a periodic 2D cell of width 2 pi/k, whose
spectrum holds the harmonics n k as well, this isolates the one wavenumber.
"""

from __future__ import annotations

from dataclasses import dataclass

import ngsolve as ngs
import numpy as np
from scipy.optimize import brentq

from crease.errors import ConvergenceError
from crease.fe.kinematics import invariants
from crease.fe.materials import NeoHookean, mixed_energy_density
from crease.fe.stability import Spectrum, constrained_spectrum
from crease.geometry.layer import layer_mesh, layer_nodes

#: the compressions scanned for the first loss of positive-definiteness, lambda from 0.999 down to 0.01
#: in equal steps of ln lambda (a thin layer, kH = 0.01, is marginal at lambda_c = 0.045)
SCAN = np.exp(np.linspace(np.log(0.999), np.log(0.01), 80))


@dataclass(frozen=True)
class Marginal:
    """The marginal state of one wavenumber: lambda_c and the mode (profiles at ``Y``, max |(a, b)| = 1,
    b(1) > 0; c in mu per unit amplitude and H)."""

    kh: float
    stretch: float
    Y: np.ndarray
    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    unloaded_eigenvalue: float  # lowest constrained eigenvalue at lambda = 1 (mu/H^2)


class LayerModel:
    """The averaged Lagrangian of one reference wavenumber ``kh`` (k H) on ``elements`` elements."""

    def __init__(self, kh: float, *, base: str = "plane", elements: int = 32, order: int = 2):
        self.kh, self.base, self.elements = float(kh), base, int(elements)
        self.mesh = layer_mesh(kh, elements)
        material = NeoHookean()
        self.stretch = ngs.Parameter(1.0)
        lam = self.stretch
        lam3 = ngs.CF(1.0) if base == "plane" else lam
        lam_n = 1.0 / (lam * lam3)
        i1_0 = lam * lam + lam_n * lam_n + lam3 * lam3
        p0 = 2.0 * material.dW_dI1(i1_0, i1_0, 1.0) * lam_n * lam_n

        def density(F, p):
            return mixed_energy_density(material, *invariants(F, lam3), p)

        va = ngs.H1(self.mesh, order=order, dirichlet="base")
        vb = ngs.H1(self.mesh, order=order, dirichlet="base")
        self.space = ngs.FESpace([va, vb, ngs.H1(self.mesh, order=order - 1)])
        a, b, c = self.space.TrialFunction()
        k = self.kh
        da, db = ngs.grad(a)[0], ngs.grad(b)[0]
        phase_0 = ngs.CF((lam + k * a, 0.0, 0.0, lam_n + db), dims=(2, 2))
        phase_1 = ngs.CF((lam, da, -k * b, lam_n), dims=(2, 2))
        self.lagrangian = ngs.BilinearForm(self.space, symmetric=True)
        self.lagrangian += ngs.Variation((density(phase_0, p0 + c) + density(phase_1, p0)) * ngs.dx)
        self.state = ngs.GridFunction(self.space)  # the perturbation, zero: the base state itself

    @property
    def ndof(self) -> int:
        return self.space.ndof

    def spectrum(self, stretch: float, count: int = 1) -> Spectrum:
        """The lowest constrained eigenvalues at the compression ``stretch`` (mu/H^2, per unit mass)."""
        self.stretch.Set(float(stretch))
        return constrained_spectrum(self.lagrangian, self.space, self.state, count=count)

    def lowest(self, stretch: float) -> float:
        return float(self.spectrum(stretch).eigenvalues[0])

    def marginal(self, xtol: float = 1e-13) -> Marginal:
        """lambda_c: the largest lambda < 1 where the lowest eigenvalue crosses zero (a scan of ``SCAN``,
        then brentq), and its mode."""
        unloaded = self.lowest(1.0)
        prev = None
        for lam in SCAN:
            f = self.lowest(lam)
            if f < 0.0:
                break
            prev = lam
        else:
            raise ConvergenceError(f"stability: the layer of kH = {self.kh:g} is stable down to lambda = "
                                   f"{SCAN[-1]:g}", reason="no marginal stretch")
        if prev is None:
            raise ConvergenceError(f"stability: the layer of kH = {self.kh:g} is unstable at lambda = "
                                   f"{SCAN[0]:g}", reason="unstable unloaded")
        lam_c = float(brentq(self.lowest, lam, prev, xtol=xtol, rtol=4 * np.finfo(float).eps))
        Y, (a, b, c) = self.profiles(self.spectrum(lam_c).modes[:, 0])
        scale = max(np.abs(a).max(), np.abs(b).max()) * (1.0 if b[-1] >= 0 else -1.0)
        return Marginal(kh=self.kh, stretch=lam_c, Y=Y, a=a / scale, b=b / scale, c=c / scale,
                        unloaded_eigenvalue=unloaded)

    def profiles(self, vector: np.ndarray) -> tuple[np.ndarray, tuple[np.ndarray, ...]]:
        """(Y, (a, b, c)) of a mode vector at the nodes and the element midpoints."""
        nodes = layer_nodes(self.kh, self.elements)
        Y = np.sort(np.concatenate([nodes, 0.5 * (nodes[1:] + nodes[:-1])]))
        gf = ngs.GridFunction(self.space)
        gf.vec.FV().NumPy()[:] = vector
        return Y, tuple(np.array([gf.components[i](self.mesh(float(y))) for y in Y]) for i in range(3))
