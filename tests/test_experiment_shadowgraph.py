"""Edge, tip, d and kappa of single shadowgraph frames against the ground truth of synthetic images.

Synthetic frames (crease.experiment.synthetic): the paper's cusp curve near the tip, Gaussian blur of
1.5 px, noise at SNR 20 (|I_air - I_gel| / sigma), exact pixel-area sampling, 16 bit. The issue asks for
an edge RMS error below 0.1 px, d within 0.5 px and kappa within 3 % for tip radii of 10 px and more.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from crease.errors import ImageError
from crease.experiment.images import orient
from crease.experiment.shadowgraph import ShadowgraphOptions, analyse_frame, find_edge
from crease.experiment.synthetic import FurrowShape, edge_errors, render_shadowgraph

SCALE = 10e-6  # m/px
ELL = 200 * SCALE
SHAPE = (320, 400)


def _frame(rng, R_px, *, d_px=80.0, snr=20.0, bit_depth=16, a=1.2):
    sh = FurrowShape(d=d_px * SCALE, kappa=1.0 / (R_px * SCALE), a=a, ell=ELL)
    img, truth = render_shadowgraph(sh, SHAPE, scale=SCALE, snr=snr, bit_depth=bit_depth, rng=rng,
                                    axis_col=200 + rng.uniform(-1, 1), ref_row=80 + rng.uniform(-1, 1))
    return sh, img, truth


def _depth_error_px(res, sh, truth):
    """d measured against the exact reference row (the far-field line of a finite frame of this broad
    furrow is not yet at the reference level; the sequence tests check d against a flat first frame)."""
    return (res.tip_row - truth.ref_row) - sh.d / SCALE


@pytest.mark.parametrize("R_px", [10.0, 20.0, 40.0])
def test_edge_d_and_kappa_accuracy(rng, R_px):
    np.seterr(all="raise", under="ignore")
    try:
        for _ in range(3):
            sh, img, truth = _frame(rng, R_px)
            res = analyse_frame(img, scale=SCALE, ell=ELL, keep_edge=True)
            err = edge_errors(np.column_stack([res.edge.rows, res.edge.cols]), truth)
            assert math.sqrt(np.mean(err ** 2)) < 0.1
            assert abs(_depth_error_px(res, sh, truth)) < 0.5
            assert abs(res.kappa / sh.kappa - 1) < 0.03
            assert abs(res.tip_col - truth.axis_col) < 0.3
            assert res.edge_width_px == pytest.approx(math.sqrt(1.5 ** 2 + 1.0 + 1 / 12), rel=0.08)
    finally:
        np.seterr(all="warn")


def test_kappa_error_grows_as_the_tip_sharpens(rng):
    """Noise-free, the cusp-shape fit: the first-order blur correction leaves < 0.5 % down to R = 5 px,
    a few % at 2 px."""
    errors = {}
    for R_px in (2.0, 5.0, 10.0):
        sh, img, truth = _frame(rng, R_px, snr=math.inf)
        errors[R_px] = analyse_frame(img, scale=SCALE, ell=ELL).kappa_cusp / sh.kappa - 1
    assert abs(errors[10.0]) < 0.005
    assert abs(errors[5.0]) < 0.005
    assert 0.005 < abs(errors[2.0]) < 0.06
    # without the correction the blur flattens the tip: kappa low by sigma^2 kappa^2 / 2 (R = 10 px)
    sh, img, _ = _frame(rng, 10.0, snr=math.inf)
    raw = analyse_frame(img, scale=SCALE, ell=ELL, opts=ShadowgraphOptions(blur_correction=False))
    sigma2 = 1.5 ** 2 + 1.0 + 1 / 12
    assert raw.kappa_cusp / sh.kappa - 1 == pytest.approx(-sigma2 / (2 * 10.0 ** 2), abs=0.004)


def test_opening_parameter_and_profile(rng):
    sh, img, truth = _frame(rng, 10.0)
    res = analyse_frame(img, scale=SCALE, ell=ELL)
    assert res.a == pytest.approx(1.2, rel=0.05)
    # the stored half-profile starts at the tip (y = -d) on the axis and climbs outward
    assert res.profile_x[0] < 0.5 * SCALE
    assert res.profile_y[0] == pytest.approx(-res.d, abs=0.5 * SCALE)
    assert np.all(np.diff(res.profile_x[:50]) > 0)


@pytest.mark.parametrize("down", ["up", "left", "right"])
def test_other_orientations_give_the_same_result(rng, down):
    sh, img, truth = _frame(rng, 15.0)
    ref = analyse_frame(img, scale=SCALE, ell=ELL)
    k = {"up": 2, "left": 3, "right": 1}[down]  # the camera image with the gel toward `down`
    raw = np.rot90(img, k)
    res = analyse_frame(orient(raw, down), scale=SCALE, ell=ELL)
    assert res.kappa == pytest.approx(ref.kappa, rel=1e-9)
    assert res.d == pytest.approx(ref.d, rel=1e-9)


def test_eight_bit_frames(rng):
    sh, img, truth = _frame(rng, 20.0, bit_depth=8)
    assert img.dtype == np.uint8
    res = analyse_frame(img, scale=SCALE, ell=ELL)
    assert abs(res.kappa / sh.kappa - 1) < 0.03
    assert abs(_depth_error_px(res, sh, truth)) < 0.5


def test_frames_without_edge_are_rejected_with_the_reason(rng):
    flat = np.full(SHAPE, 1000, dtype=np.uint16) + rng.integers(0, 20, SHAPE).astype(np.uint16)
    with pytest.raises(ImageError, match=r"run/f\.tif, frame 7: no gel-air edge \(no contrast"):
        find_edge(flat, where="run/f.tif, frame 7")
    # a blob that does not cross the frame is not an edge
    blob = np.full(SHAPE, 200, dtype=np.uint16)
    blob[100:150, 100:150] = 3000
    with pytest.raises(ImageError, match="no gel-air edge across the frame"):
        analyse_frame(blob, scale=SCALE, ell=ELL, where="f.png, frame 0")
    # the furrow tip below the bottom of the frame
    sh = FurrowShape(d=300 * SCALE, kappa=1 / (10 * SCALE), a=1.2, ell=ELL)
    img, _ = render_shadowgraph(sh, (200, 400), scale=SCALE, rng=rng, ref_row=60)
    with pytest.raises(ImageError, match="leaves the frame through the bottom"):
        analyse_frame(img, scale=SCALE, ell=ELL, where="f.png, frame 3")


def test_flat_frame_has_no_curvature(rng):
    flat_profile = (np.array([0.0, 1.0]), np.zeros(2))
    img, truth = render_shadowgraph(flat_profile, SHAPE, scale=SCALE, rng=rng)
    res = analyse_frame(img, scale=SCALE, ell=ELL)
    assert res.ok and math.isnan(res.kappa) and "flat" in res.reason
    assert abs(res.d) < 1.0 * SCALE


def test_render_from_a_simulated_profile(rng):
    """A profile given as arrays (a simulation's surface_x, surface_y) renders and analyses like the
    analytic furrow: here the theory's cusp curve itself, tip radius 12 px, joined to a flat far field."""
    from crease.theory.similarity import cusp_curve

    R = 12 * SCALE
    eps = math.sqrt(R / ELL)
    s = np.linspace(0, 0.9, 3000)
    x, y = cusp_curve(s, eps, 1.2)
    x, y = x * ELL, y * ELL - 60 * SCALE  # tip 60 px below the reference level
    keep = y < 0
    x = np.concatenate([x[keep], [x[keep][-1] + 1e-9, 1.0]])
    y = np.concatenate([y[keep], [0.0, 0.0]])
    img, truth = render_shadowgraph((x, y), SHAPE, scale=SCALE, rng=rng)
    res = analyse_frame(img, scale=SCALE, ell=ELL)
    assert abs(res.kappa_cusp * R - 1) < 0.03
    # the model-free fit of so sharp a tip is noisier; it says so in its standard error
    assert 0.01 < res.kappa_err * R < 0.06
    assert abs(res.kappa * R - 1) < 3 * res.kappa_err * R
    assert abs((res.tip_row - truth.ref_row) - 60) < 0.5
