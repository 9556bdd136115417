"""The uncreased bent block: the end platen turned to the pure bending of lambda_i gives Rivlin's
pure bending, its inner face shortened by 1 - lambda_i (the face strain the crease strain is made of)."""

import numpy as np
import pytest

from crease.geometry.block import BlockDomain
from crease.geometry.grading import FoldGrading
from crease.scenarios.bend.model import BendModel, curvature, pure_bending


def test_pure_bending_is_area_preserving_with_free_faces():
    # lambda_o = 1/lambda_i, J = 1: the outer face at Y = -H has the hoop stretch 1/lambda_i
    lam = 0.65
    alpha = curvature(lam)
    X = np.array([[0.3, -1.0], [0.3, 0.0]])
    ux, uy, _ = pure_bending(X, lam)
    r = np.hypot(X[:, 0] + ux, X[:, 1] + uy - lam / alpha)
    assert alpha * r == pytest.approx([1 / lam, lam], rel=1e-12)


@pytest.mark.parametrize("stretch", [0.75, 0.65])
def test_uncreased_face_strain_is_one_minus_lambda(stretch):
    m = BendModel(BlockDomain(fold_reference_length=0.05, half_width=0.5, depth=1.0),
                  FoldGrading(tip_size=1e-3, cusp_size=1e-2))
    m.set_stretch(stretch)
    un = m.uncreased()
    # P2 on elements of 0.1 H in the bulk: the face strain to 1e-6
    assert un["face_strain"] == pytest.approx(1.0 - stretch, abs=1e-6)
