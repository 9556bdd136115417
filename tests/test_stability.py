"""The stability analysis finds a negative eigenvalue even when positive ones lie nearer zero.

State: the homogeneously compressed block (no fold) at lambda = 0.545, just past the plane-strain
surface instability of the discretisation (the discrete flat block of this mesh, with its isotropic
surface layer, loses stability between 0.55 and 0.545; the continuum at Biot's 0.544). Measured: the
four eigenvalues nearest zero are 0.76, 3.11, 7.01, 12.5 mu/H^2, all positive, while the lowest are
-549, -258, -199 (mesh-scale surface modes): a nearest-to-zero search alone calls it stable.
"""

import ngsolve as ngs

from crease.crease_block import CreaseModel, MeshOptions
from crease.geometry.block import BlockDomain
from crease.stability import StabilityAnalysis


def _block(stretch):
    model = CreaseModel(BlockDomain(fold_reference_length=0.05), MeshOptions(tip_size=1e-3, cusp_size=1e-2))
    model.set_homogeneous(stretch)
    return model


def test_negative_eigenvalue_beyond_the_nearest_ones_is_found():
    ngs.SetNumThreads(1)
    report = StabilityAnalysis(_block(0.545), n_eigenvalues=2)()
    assert not report.stable
    assert report.eigenvalues[0] < -100.0


def test_the_compressed_block_above_the_surface_instability_is_stable():
    report = StabilityAnalysis(_block(0.70), n_eigenvalues=2)()
    assert report.stable
    assert report.eigenvalues[0] > 10.0
