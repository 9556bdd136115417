"""Where the stable furrow ends (crease.analysis.furrow.stable_furrow_end), on synthetic branches with
exact answers: V/V0 a parabola in the tip stretch, d linear and quadratic in it."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from crease.analysis.furrow import stable_furrow_end

ELL = 2.4e-3  # m
V_B, LAM_B = 0.44, 0.55  # the exact minimum of V/V0 and the tip stretch there


def branch(lam: np.ndarray, *, d_of=lambda lam: 1.27 + 2.0 * (0.6 - lam) - 3.0 * (lam - LAM_B) ** 2,
           v_of=lambda lam: V_B + 4.0 * (lam - LAM_B) ** 2, converged=None) -> xr.Dataset:
    """A furrow branch (SI, as branch.nc) along the tip stretch ``lam`` (falling, as under tip control)."""
    d, v = d_of(lam), v_of(lam)
    n = lam.size
    data = {"d": ("step", d * ELL), "volume_fraction": ("step", v), "kappa": ("step", 1.0 / (lam - 0.4) / ELL),
            "tip_stretch": ("step", lam),
            "converged": ("step", np.ones(n, np.int8) if converged is None else np.asarray(converged, np.int8))}
    return xr.Dataset(data, coords={"step": np.arange(n)}, attrs={"ell": ELL})


def test_first_minimum_of_v_and_the_vertex_between_steps():
    lam = np.array([1.0, 0.9, 0.8, 0.7, 0.6, 0.57, 0.54, 0.51, 0.48])  # the minimum between 0.57 and 0.54
    end = stable_furrow_end(branch(lam), "max_curvature")
    assert end["criterion"] == "volume_minimum" and end["step"] == 6  # V(0.54) < V(0.57), V(0.51) > V(0.54)
    assert end["volume_fraction"] == pytest.approx(V_B + 4.0 * 0.01**2, rel=1e-12)
    assert end["d_over_ell"] == pytest.approx(1.27 + 2.0 * 0.06 - 3.0 * 0.01**2, rel=1e-12)
    assert end["tip_stretch"] == pytest.approx(0.54) and end["kappa_ell"] == pytest.approx(1 / 0.14)
    assert end["kappa_ell_before"] == pytest.approx(1 / 0.17) and end["kappa_ell_after"] == pytest.approx(1 / 0.11)
    # V and d are exact parabolas in lambda: the vertex is the exact minimum
    assert end["volume_fraction_vertex"] == pytest.approx(V_B, abs=1e-12)
    assert end["d_over_ell_vertex"] == pytest.approx(1.27 + 2.0 * 0.05, abs=1e-12)


def test_a_later_rise_of_v_does_not_count_and_unconverged_steps_are_skipped():
    lam = np.array([1.0, 0.8, 0.6, 0.56, 0.545, 0.53, 0.5])
    # an unconverged step with V above its neighbours is no minimum
    v_of = lambda x: V_B + 4.0 * (x - LAM_B) ** 2 + np.where(np.isclose(x, 0.6), 0.5, 0.0)  # noqa: E731
    end = stable_furrow_end(branch(lam, v_of=v_of, converged=[1, 1, 0, 1, 1, 1, 1]))
    assert end["criterion"] == "volume_minimum" and end["step"] == 4
    assert end["kappa_ell_before"] == pytest.approx(1 / 0.16)  # step 3: the unconverged step 2 is skipped


def test_loss_of_stability_and_the_tip_fold_end_at_the_step_before_the_last():
    lam = np.array([1.0, 0.9, 0.8, 0.7, 0.62])  # V still falling: no minimum
    ds = branch(lam)
    end = stable_furrow_end(ds, "loss_of_stability")
    assert end["criterion"] == "loss_of_stability" and end["step"] == 3 and end["tip_stretch"] == pytest.approx(0.7)
    assert math.isnan(end["volume_fraction_vertex"])
    # the tip folds: the tip stretch before it (0.63) is below the creasing stretch 0.6474
    lam = np.array([1.0, 0.9, 0.8, 0.63, 0.6])
    end = stable_furrow_end(branch(lam), "surface_folding", stop_where_x=0.002)
    assert end["criterion"] == "tip_fold" and end["step"] == 3 and end["kappa_ell_after"] == pytest.approx(5.0)


@pytest.mark.parametrize("reason, where, says", [
    ("surface_folding", 0.5, "not the tip creasing"),  # a fold away from the axis
    ("surface_folding", None, "unknown place"),
    ("wall_instability", None, "no minimum of V"),
    ("target_reached", None, "no minimum of V"),
])
def test_not_determined_with_its_reason(reason, where, says):
    end = stable_furrow_end(branch(np.array([1.0, 0.9, 0.8, 0.63, 0.6])), reason, stop_where_x=where)
    assert end["criterion"] is None and says in end["reason"]
    assert all(math.isnan(end[k]) for k in ("d_over_ell", "volume_fraction", "kappa_ell", "tip_stretch"))


def test_the_tip_stretch_above_the_creasing_stretch_is_no_tip_fold():
    end = stable_furrow_end(branch(np.array([1.0, 0.9, 0.8, 0.7, 0.6])), "surface_folding", stop_where_x=0.0)
    assert end["criterion"] is None and "0.700" in end["reason"]


def test_a_tip_fold_found_by_a_stall_beyond_the_last_step_ends_at_the_last_step():
    # tip control stalled past the last saved step (the stop's last_unfolded_step): that step is unfolded
    lam = np.array([1.0, 0.9, 0.8, 0.7, 0.63])
    end = stable_furrow_end(branch(lam), "surface_folding", stop_where_x=0.0, last_unfolded_step=4)
    assert end["criterion"] == "tip_fold" and end["step"] == 4 and end["tip_stretch"] == pytest.approx(0.63)
    assert math.isnan(end["kappa_ell_after"])
    # the same stop naming an earlier step: the step before the last, whose stretch 0.7 is no tip fold
    end = stable_furrow_end(branch(lam), "surface_folding", stop_where_x=0.0, last_unfolded_step=3)
    assert end["criterion"] is None and "0.700" in end["reason"]
