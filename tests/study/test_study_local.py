"""A study on a LocalCluster of two workers: it finishes into one dataset, a rerun recomputes nothing,
and a point lost is the only one run again."""

import json
import shutil
import subprocess
import time

import numpy as np
import pytest
from studyutil import CREASE, ENV, EXAMPLE, dataset, study


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    out = tmp_path_factory.mktemp("study") / "run"
    t = time.perf_counter()
    proc = study(EXAMPLE, "--out", out, "--workers", "2")
    assert proc.returncode == 0, proc.stderr[-3000:]
    return out, time.perf_counter() - t, proc


def _mtimes(out):
    return {p: p.stat().st_mtime_ns for p in [out / "study.nc", out / "summary.json",
                                              *sorted(out.glob("points/*/summary.json"))]}


def test_four_points_finish_into_one_dataset(finished):
    out, wall, _ = finished
    summary = json.loads((out / "summary.json").read_text())
    assert summary["points"] == 4 and summary["done"] == 4 and summary["failed"] == 0
    assert summary["cluster"] == {"scheduler": "local", "workers": 2}
    ds = dataset(out)
    assert ds.sizes == {"radius": 2, "gap": 2}
    np.testing.assert_array_equal(ds["radius"].values, [1.5, 2.1])
    assert ds["radius"].attrs["units"] == "mm" and ds.attrs["Conventions"].startswith("CF-")
    assert (ds["status"].values == "done").all() and (ds["stop_reason"].values == "target_reached").all()
    # each point is an ordinary run directory whose summary the dataset holds
    for name, d in zip(ds["point_name"].values.ravel(), ds["final_d_over_ell"].values.ravel()):
        point = json.loads((out / "points" / name / "summary.json").read_text())
        assert point["final"]["d_over_ell"] == d
        assert (out / "points" / name / "branch.nc").exists()
    # a fit that is not determined is NaN with its reason beside it
    assert np.isnan(ds["fits_curvature_k"].values).all()
    assert ds["fits_curvature_k"].attrs["ancillary_variables"] == "fits_curvature_reason"
    assert all(ds["fits_curvature_reason"].values.ravel())
    # the deeper the inclusion (ell), the smaller d/ell at the same V/V0
    assert (ds["final_d_over_ell"].sel(gap=3.0) < ds["final_d_over_ell"].sel(gap=2.4)).all()


def test_rerun_recomputes_nothing(finished):
    out, wall, _ = finished
    before = _mtimes(out)
    t = time.perf_counter()
    proc = study(EXAMPLE, "--out", out, "--workers", "2")
    rerun = time.perf_counter() - t
    assert proc.returncode == 0, proc.stderr
    assert "holds this finished study" in proc.stdout
    assert _mtimes(out) == before  # nothing rewritten
    print(f"study of 4 points: {wall:.1f} s; rerun: {rerun:.2f} s")
    assert rerun < wall
    # the study's config.toml repeats it, as any run's does
    again = subprocess.run(CREASE + ["run", str(out / "config.toml"), "--no-progress"], capture_output=True,
                           text=True, env=ENV, timeout=120)
    assert again.returncode == 0 and "holds this finished study" in again.stdout, again.stderr
    assert _mtimes(out) == before


def test_a_lost_point_is_the_only_one_run_again(finished, tmp_path):
    out = tmp_path / "copy"
    shutil.copytree(finished[0], out)
    shutil.rmtree(out / "points" / "radius=2.1,gap=3.0")
    kept = {p: p.read_text() for p in out.glob("points/*/summary.json")}
    proc = study(EXAMPLE, "--out", out, "--workers", "2")
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["done"] == 4 and summary["reused"] == 3
    assert {p: p.read_text() for p in kept} == kept


def test_another_study_in_the_directory_is_refused(finished, tmp_path):
    out = finished[0]
    before = _mtimes(out)
    other = tmp_path / "other.toml"
    other.write_text(EXAMPLE.read_text().replace("final-volume = 0.8", "final-volume = 0.7"))
    proc = study(other, "--out", out)
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [f"error: --out: '{out}' holds another study (differs in "
                                                "parameters); use --force to replace it (its points too), "
                                                "or another --out"]
    assert _mtimes(out) == before
