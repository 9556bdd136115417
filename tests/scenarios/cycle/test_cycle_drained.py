"""``crease cycle`` where no crease forms: a small inclusion (R/ell = 0.42, below the paper's 2D threshold of
about 0.5) deep under the surface, whose wall a large tension keeps smooth, drains with the furrow still
stable. The run stops with that reason, writes the furrow it computed, and determines no transition."""

import json

import numpy as np
import pytest
import xarray as xr

from crease.scenarios.cycle.config import CycleConfig
from crease.scenarios.cycle.job import BRANCH_CODES, DRAINED, run_cycle
from crease.scenarios.furrow.branch import MIN_DET_F


def test_small_inclusion_drains_before_the_furrow_ends(tmp_path):
    cfg = CycleConfig(radius=1.0, center_height=3.0, wall_tension=1.0, tip_size=1e-3, surface_size=0.01)
    summary = run_cycle(cfg, tmp_path / "run", threads=1)
    assert summary["stop_reason"] == "no_crease_before_drained"
    assert f"V/V0 = {DRAINED:g}" in summary["stop_message"]
    on_disk = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert on_disk["stop_reason"] == "no_crease_before_drained"
    assert on_disk["case"].startswith("R/ell = 0.4167, plane strain, neo-hookean, wall tension 1 N/m")
    ds = xr.open_dataset(tmp_path / "run" / "branch.nc")
    v = ds.volume_fraction.values
    # the furrow written, deflated to the drained volume, monotonically (no minimum of V: no d_b)
    assert set(ds.branch.values) == {BRANCH_CODES["furrow"]}
    assert abs(v[-1] - DRAINED) < 1e-9
    assert np.all(np.diff(v) < 0)
    # the surface stays a shallow, barely compressed dimple: nothing near the creasing threshold
    assert np.nanmin(ds.tip_stretch.values) > 0.9
    for key in ("d_b", "d_maxwell", "d0", "fold_length_at_db"):
        assert on_disk["transition"].get(key) is None
    # the last furrow state with its measured monitors, the same state as branch.nc's last
    last = on_disk["transition"]["furrow_last"]
    assert last["stop_reason"] == "target_reached"
    assert last["volume_fraction"] == pytest.approx(v[-1], abs=1e-12)
    assert last["d_over_ell"] == pytest.approx(ds.d.values[-1] / cfg.ell, rel=1e-9)
    assert last["tip_stretch"] == pytest.approx(ds.tip_stretch.values[-1], rel=1e-9)
    assert last["min_det_F"] > MIN_DET_F and 0 < last["wall_min_stretch"] < 1
    assert "furrow_control_turns" not in on_disk["transition"]
