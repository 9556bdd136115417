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
