"""The stability analysis on the homogeneously compressed block (no fold): stable above the surface
instability, unstable below it. (The discrete flat block of this mesh, with its isotropic surface layer,
loses stability between 0.55 and 0.545; the continuum at Biot's 0.544.)"""

import ngsolve as ngs

from crease.scenarios.block.model import CreaseModel, FoldGrading
from crease.geometry.block import BlockDomain
from crease.fe.stability import StabilityAnalysis


def _block(stretch):
    model = CreaseModel(BlockDomain(fold_reference_length=0.05), FoldGrading(tip_size=1e-3, cusp_size=1e-2))
    model.set_homogeneous(stretch)
    return model


def test_the_block_beyond_the_surface_instability_is_unstable():
    ngs.SetNumThreads(1)
    report = StabilityAnalysis(_block(0.54), n_eigenvalues=2)()
    assert not report.stable
    # its mode lives on the free surface
    assert report.mode_location[1] > -0.05


def test_the_compressed_block_above_the_surface_instability_is_stable():
    report = StabilityAnalysis(_block(0.70), n_eigenvalues=2)()
    assert report.stable
    assert report.eigenvalues[0] > 10.0


def _coarse_furrow():
    """The plane-strain furrow on a coarse mesh (about 2k DOFs) and its Newton solver."""
    from crease.fe.newton import Newton, NewtonOptions
    from crease.geometry.inclusion import inclusion_mesh
    from crease.scenarios.furrow.config import FurrowConfig
    from crease.scenarios.furrow.model import InclusionModel

    cfg = FurrowConfig.from_preset("fig2-plane", tip_size=0.01, surface_size=0.05)
    mesh = inclusion_mesh(cfg.domain, tip_size=cfg.tip_size, surface_size=cfg.surface_size,
                          refine_width=cfg.refine_width, order=cfg.order, surface_layer=cfg.surface_layer)
    model = InclusionModel(mesh=mesh, domain=cfg.domain, geometry=cfg.geometry,
                           surface_tension=cfg.surface_tension_nd, wall_tension=cfg.wall_tension_nd,
                           inclusion=cfg.inclusion, order=cfg.order, material=cfg.gel)
    return model, Newton(model.lagrangian, model.state, NewtonOptions(inverse="sparsecholesky"))


def test_the_newton_factorisation_gives_the_eigenvalues_of_the_solved_state():
    """Shift-invert with the last Newton iterate's factorisation, corrected by Rayleigh quotients, gives
    the lowest constrained eigenvalues of the solved state: those of the dense solve, and of a new
    factorisation; a factorisation of a distant state fails the residual check instead."""
    import numpy as np

    from crease.fe.stability import constrained_spectrum

    model, newton = _coarse_furrow()
    flat = newton.last_factorisation  # None: no solve yet
    assert flat is None
    model.v_target.Set(0.99 * model.reference_volume)
    newton.solve()
    distant = newton.last_factorisation
    model.v_target.Set(0.85 * model.reference_volume)
    newton.solve()
    analysis = StabilityAnalysis(model)
    pairs = analysis._eigsh_factorised(newton.last_factorisation[0])
    assert pairs is not None
    reused = np.sort(pairs[0])
    fresh = StabilityAnalysis(model)().eigenvalues[:3]
    dense = constrained_spectrum(model.lagrangian, model.space, model.state, count=3).eigenvalues
    assert dense[0] > 0
    # measured: 7e-12 (the Rayleigh quotients are of the exact tangent) and 8e-10 (the regularised one)
    assert np.allclose(reused, dense, rtol=1e-9, atol=0.0)
    assert np.allclose(fresh, dense, rtol=1e-8, atol=0.0)
    # the factorisation of V/V0 = 0.99 at the state of 0.85 (its eigenvalues 2e-4 off): rejected, and
    # the call makes its own
    assert analysis._eigsh_factorised(distant[0]) is None
    assert np.allclose(analysis(factorisation=distant).eigenvalues[:3], dense, rtol=1e-8, atol=0.0)
