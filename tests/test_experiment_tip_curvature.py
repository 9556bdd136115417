"""The tip curvature of a measured profile is model-free: furrows that are not the similarity shape.

Gaussian and sech^2 dips (crease.experiment.synthetic.dip_profile), tip radii 30-200 px, 160 px deep,
rendered as the other synthetic shadowgraphs (blur 1.5 px, SNR 20, 16 bit). ``kappa`` is the local fit
at the tip and must be within 2 %; the cusp-curve (similarity-shape) fit, ``kappa_cusp``, is reported
beside it and is biased on these shapes (2-8 %, measured), which is why it is not the measurement.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from crease.experiment.shadowgraph import ShadowgraphOptions, analyse_frame, find_edge, fit_local_tip
from crease.experiment.synthetic import dip_profile, render_shadowgraph

SCALE = 10e-6
SHAPE = (320, 640)
DEPTH_PX = 160.0


def _dip(rng, kind, R_px, snr=20.0):
    prof = dip_profile(kind, tip_radius=R_px * SCALE, depth=DEPTH_PX * SCALE, x_max=700 * SCALE)
    img, truth = render_shadowgraph(prof, SHAPE, scale=SCALE, rng=rng, snr=snr,
                                    axis_col=320 + rng.uniform(-1, 1), ref_row=70 + rng.uniform(-1, 1))
    return img, truth


@pytest.mark.parametrize("kind", ["gaussian", "sech"])
def test_local_tip_curvature_within_two_percent(rng, kind):
    cusp_errors = []
    for R_px in (30.0, 60.0, 100.0, 200.0):
        img, truth = _dip(rng, kind, R_px)
        assert truth.tip_radius_px == pytest.approx(R_px, rel=1e-3)  # the rendered truth
        res = analyse_frame(img, scale=SCALE, ell=2e-3)
        kappa = 1.0 / (R_px * SCALE)
        assert res.kappa_reason == ""
        assert abs(res.kappa / kappa - 1) < 0.02, (kind, R_px, res.kappa / kappa - 1)
        # a standard error of the right size: the error is within 4 of them, and they are below 2 %
        assert abs(res.kappa / kappa - 1) < 4 * res.kappa_err / res.kappa
        assert res.kappa_err / res.kappa < 0.02
        # the tip position is model-free too
        assert abs(res.tip_row - truth.tip_row) < 0.3 and abs(res.tip_col - truth.axis_col) < 0.5
        cusp_errors.append(abs(res.kappa_cusp / kappa - 1))
    assert max(cusp_errors) > 0.02  # the similarity shape does not fit these furrows


def test_local_fit_window_follows_the_tip_radius(rng):
    """The window is set by the tip radius (4 radii above the tip) until the depth caps it."""
    opts = ShadowgraphOptions()
    heights = {}
    for R_px in (5.0, 10.0, 60.0):
        img, _ = _dip(rng, "gaussian", R_px, snr=math.inf)
        edge = find_edge(img, opts)
        fit = fit_local_tip(edge, opts, depth_px=DEPTH_PX)
        assert fit.ok
        heights[R_px] = fit.window_px
    assert heights[5.0] == pytest.approx(4 * 5.0, rel=0.05)
    assert heights[10.0] == pytest.approx(4 * 10.0, rel=0.05)
    assert heights[60.0] < 4 * 60.0  # capped by the depth


def test_local_fit_not_determined_is_said(rng):
    """A tip of 1 px radius leaves too few edge points in its window: no curvature, and the reason."""
    img, _ = _dip(rng, "gaussian", 1.0)
    res = analyse_frame(img, scale=SCALE, ell=2e-3)
    assert res.ok and math.isnan(res.kappa) and "local tip fit" in res.kappa_reason
    assert math.isfinite(res.kappa_cusp)  # the shape fit is still reported beside it
