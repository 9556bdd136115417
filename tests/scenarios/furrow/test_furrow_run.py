"""The furrow job end to end: run directory, bad input, checkpoint and resume."""

import json
import re
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from scipy.integrate import cumulative_simpson

from crease.scenarios.furrow.config import FurrowConfig
from crease.errors import ConfigError
from crease.scenarios.furrow.job import run_furrow
from crease.io import read_dataset, read_run

CREASE = [sys.executable, "-m", "crease"]
# a coarse plane-strain run of a few seconds
COARSE = dict(geometry="plane", tip_size=0.01, surface_size=0.05, final_volume=0.85, max_step=0.02)


def _last_checkpoint_step(out):
    """The last complete step in the run directory's checkpoint (-1 if none)."""
    steps = [int(p.name[4:]) for p in (out / "checkpoint").glob("step*") if p.name[4:].isdigit()]
    return max(steps, default=-1)


def _coarse_cli(out):
    return CREASE + ["furrow", "--preset", "fig2-plane", "--tip-size", "0.01", "--surface-size", "0.05",
                     "--final-volume", "0.85", "--max-step", "0.02", "--no-progress", "--out", str(out)]


@pytest.fixture(scope="module")
def coarse_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("coarse")
    return run_furrow(FurrowConfig.from_preset("fig2-plane", **COARSE), out, progress=False)


def test_run_directory_is_complete_and_round_trips(coarse_run):
    res = coarse_run
    cfg, ds, summary = read_run(res.path)
    assert summary["stop_reason"] == "target_reached"
    assert cfg["radius"] == 2.1 and cfg["geometry"] == "plane"
    for var, unit in [("d", "m"), ("kappa", "1/m"), ("pressure", "Pa"), ("volume", "m^2"),
                      ("energy", "J/m"), ("newton_iterations", "1")]:
        assert ds[var].attrs["units"] == unit
    np.testing.assert_array_equal(ds["d"].values, res.branch["d"].values)
    # the volume written is the whole inclusion: a half-disk of radius R on the bottom at step 0
    R = 2.1e-3
    assert ds["volume"].values[0] == pytest.approx(np.pi * R**2 / 2, rel=1e-6)
    assert ds["volume_fraction"].values[-1] == pytest.approx(0.85)
    # deflation pulls the surface in (d > 0) and sucks on the inclusion (P < 0), monotonically
    assert np.all(np.diff(ds["d"].values) > 0) and np.all(np.diff(ds["pressure"].values) < 0)
    # energy balance along the path: dE = P dV (work of the inclusion pressure), integrated with
    # Simpson's rule (the trapezoidal rule is off by 0.4 % here: P(V) is visibly curved)
    E, P, V = ds["energy"].values, ds["pressure"].values, ds["volume"].values
    work = cumulative_simpson(P[::-1], x=V[::-1], initial=0.0)[::-1]
    work = work - work[0]  # = int_V0^V P dV
    assert E[0] == pytest.approx(0.0, abs=1e-15)
    np.testing.assert_allclose(E[2:], work[2:], rtol=2e-4)
    assert summary["mesh"]["dofs"] > 0 and summary["timing"]["wall_s"] > 0
    assert "ngsolve" in summary["versions"]
    assert (res.path / "figures" / "curvature.png").stat().st_size > 0
    assert (res.path / "figures" / "profiles.png").stat().st_size > 0
    assert (res.path / "figures" / "tip_stretch.png").stat().st_size > 0
    # the surface at the tip is compressed more and more as the inclusion deflates
    assert ds["tip_stretch"].attrs["units"] == "1" and np.all(np.diff(ds["tip_stretch"].values) < 0)
    assert any(p.suffix == ".vtu" for p in (res.path / "fields").iterdir())
    assert not (res.path / "checkpoint").exists()


def test_the_fits_in_summary_json_are_determined_or_null_with_a_reason(coarse_run):
    """The fig2-plane run of a few steps: every fitted value in summary.json is either null, its fit
    saying why, or a number larger than its uncertainty (never 774.6 +- 140780)."""
    fits = json.loads((coarse_run.path / "summary.json").read_text())["fits"]
    assert {"curvature", "similarity"} <= set(fits)
    for name, fit in fits.items():
        for key, value in fit.items():
            err = fit.get(f"{key}_err")
            if value is None and f"{key}_err" in fit:
                reason = fit.get("reason_fixed_exponent" if key.endswith("_fixed_exponent") else "reason")
                assert isinstance(reason, str) and reason, (name, key)
            elif isinstance(err, float):
                assert abs(err) < abs(value), (name, key, value, err)
    c = fits["curvature"]
    assert c["exponent"] is None or c["exponent_err"] < c["exponent"]


def test_a_run_that_cannot_progress_stops_with_the_reason(tmp_path, monkeypatch):
    """Newton fails from step 4 on at every step size: the run halves the step down to --min-step and
    stops there, saying so in summary.json, with the three steps it made."""
    from crease.errors import ConvergenceError
    from crease.scenarios.furrow import branch

    real = branch.FurrowBranch.solve

    def solve(self, step):
        if step > 3:
            raise ConvergenceError("Newton did not converge")
        return real(self, step)

    monkeypatch.setattr(branch.FurrowBranch, "solve", solve)
    res = run_furrow(FurrowConfig.from_preset("fig2-plane", **COARSE), tmp_path / "run", progress=False)
    summary = json.loads((res.path / "summary.json").read_text())
    assert summary["stop_reason"] == "solver_failure" and summary["steps"] == 3
    # the smallest step in the control's own units (d/ell here: --min-step scaled by dd/dV)
    assert re.fullmatch(r"Newton did not converge \(step size below [0-9.e+-]+\)", summary["stop_message"])
    assert read_dataset(res.path / "branch.nc").sizes["step"] == 4


def test_tip_control_follows_the_same_branch(coarse_run, tmp_path):
    """Prescribing the surface stretch next to the tip instead of d gives the same equilibria."""
    from scipy.interpolate import CubicSpline

    tip = run_furrow(FurrowConfig.from_preset("fig2-plane", control="tip", **COARSE), tmp_path / "tip",
                     progress=False)
    assert tip.summary["control"] == "tip" and tip.summary["stop_reason"] == "target_reached"
    ref, ds = coarse_run.branch, tip.branch
    assert ds.sizes["step"] > 5 and ds["volume_fraction"].values[-1] == pytest.approx(0.85)
    v_ref = ref["volume_fraction"].values[1:][::-1]  # increasing, for the spline; step 0 has no kappa
    inner = (ds["volume_fraction"].values > v_ref[0]) & (ds["volume_fraction"].values < v_ref[-1])
    assert np.count_nonzero(inner) > 5
    # measured: relative differences 3e-11 (d), 4e-7 (kappa, the spline's error), 2e-10 (P), 5e-11
    for name in ("d", "kappa", "pressure", "tip_stretch"):
        spline = CubicSpline(v_ref, ref[name].values[1:][::-1])
        np.testing.assert_allclose(ds[name].values[inner], spline(ds["volume_fraction"].values[inner]),
                                   rtol=1e-5, err_msg=name)


@pytest.mark.parametrize("args, name", [
    (["--radius", "-1"], "--radius"),
    (["--gap", "20"], "--gap"),
    (["--final-volume", "1.5"], "--final-volume"),
    (["--final-volume", "0"], "--final-volume"),
    (["--tip-size", "0"], "--tip-size"),
    (["--control", "volume"], "--control"),
    # a geometry the mesher cannot build is refused at once: R/ell outside [0.05, 50]
    (["--radius", "1000"], "--radius must be between 0.05 and 50 gaps ell = 2.4 mm"),
    (["--gap", "1e-6"], "--radius must be between 0.05 and 50 gaps ell = 1e-06 mm"),
    # an option that would be ignored is refused
    (["--control", "tip", "--inclusion", "contracting"], "--control must be deflection with --inclusion contracting"),
    (["--max-step", "10"], "--max-step must be in (0, 1) (got 10.0)"),
    (["--threads", "0"], "--threads must be an integer in [1, 256] (got 0)"),
    (["--threads", "-1"], "--threads must be an integer in [1, 256] (got -1)"),
    # click's own usage errors are one line too
    (["--radius", "abc"], "error: Invalid value for '--radius'"),
    (["--config", "x.toml"], "error: No such option: --config"),
    (["--material", "compressible-neo-hookean"], "--bulk-modulus"),
    (["--material", "mooney-rivlin", "--mooney-fraction", "-0.1"], "--mooney-fraction"),
])
def test_bad_input_is_one_line_error(tmp_path, args, name):
    out = tmp_path / "run"
    proc = subprocess.run(CREASE + ["furrow", "--out", str(out)] + args, capture_output=True, text=True)
    assert proc.returncode != 0
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and name in lines[0], proc.stderr
    assert not (out / "summary.json").exists()


def test_unwritable_out_is_one_line_error(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    proc = subprocess.run(CREASE + ["furrow", "--out", str(blocker / "run")], capture_output=True, text=True)
    assert proc.returncode != 0
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "--out" in lines[0], proc.stderr


def test_config_errors_name_the_parameter():
    with pytest.raises(ConfigError, match="--half-width"):
        FurrowConfig.from_preset("fig2", half_width=2.0)
    with pytest.raises(ConfigError, match="--preset"):
        FurrowConfig.from_preset("nope")


def test_interrupted_run_resumes_from_its_checkpoint(tmp_path, coarse_run):
    out = tmp_path / "run"
    cfg = FurrowConfig.from_preset("fig2-plane", **COARSE)

    def interrupt(rec):
        if rec.step == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_furrow(cfg, out, progress=False, on_step=interrupt)
    assert not (out / "summary.json").exists()  # an unfinished run does not look complete
    assert _last_checkpoint_step(out) == 3
    res = run_furrow(cfg, out, progress=False)
    assert res.summary["resumed_from_step"] == 3
    ref = coarse_run.branch
    assert list(res.branch["step"].values) == list(ref["step"].values)
    np.testing.assert_allclose(res.branch["d"].values, ref["d"].values, rtol=1e-8)
    np.testing.assert_allclose(res.branch["pressure"].values, ref["pressure"].values, rtol=1e-8)


def test_killed_process_resumes(tmp_path):
    out = tmp_path / "run"
    proc = subprocess.Popen(_coarse_cli(out), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline and proc.poll() is None:
        if (out / "checkpoint").exists() and _last_checkpoint_step(out) >= 2:
            break
        time.sleep(0.02)
    assert proc.poll() is None, "run finished before it could be killed"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    killed_at = _last_checkpoint_step(out)
    assert not (out / "summary.json").exists()
    done = subprocess.run(_coarse_cli(out), capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["resumed_from_step"] == killed_at
    ds = read_dataset(out / "branch.nc")
    assert np.all(np.diff(ds["step"].values) == 1) and ds["step"].values[0] == 0


def test_fields_are_a_paraview_time_series_in_the_units_of_the_branch(coarse_run):
    import xml.etree.ElementTree as ET

    import meshio

    fields = coarse_run.path / "fields"
    listed = [d.get("file") for d in ET.parse(fields / "fields.pvd").getroot().iter("DataSet")]
    assert listed == sorted(p.name for p in fields.glob("*.vtu")) and len(listed) >= 2
    # the units are stated, and they are those of branch.nc
    assert "lengths in m, pressure in Pa, det_F dimensionless" in (fields / "fields.pvd").read_text()
    ds = coarse_run.branch
    for name in listed:
        m = meshio.read(fields / name)
        u = m.point_data["displacement"]
        assert u.shape[1] == 3 and np.all(u[:, 2] == 0)  # Warp By Vector works on it as it is
        for values in (u, m.point_data["pressure"], m.cell_data["det_F"][0]):
            assert np.all(np.isfinite(values))
        # the vertex on the axis at the free surface moves down by d (metres, as in branch.nc)
        step = int(name.split("_")[1].split(".")[0])
        top = m.points[:, 1].max()
        tip = np.argmin(np.hypot(m.points[:, 0], m.points[:, 1] - top))
        assert -u[tip, 1] == pytest.approx(float(ds["d"].sel(step=step)), rel=1e-10, abs=1e-15)


def test_branch_follows_the_cf_conventions(coarse_run):
    ds = read_dataset(coarse_run.path / "branch.nc")
    assert ds.attrs["Conventions"].startswith("CF-")
    for name in list(ds.data_vars) + list(ds.coords):
        assert ds[name].attrs.get("units"), name
        assert ds[name].attrs.get("long_name"), name
    for flag in ("converged", "kappa_resolved", "past_volume_minimum"):
        assert ds[flag].dtype.kind == "i" and list(ds[flag].attrs["flag_values"]) == [0, 1]
    for param in ("ell", "mu", "radius"):
        assert ds.attrs[f"{param}_units"] in ("m", "Pa")


def test_a_run_is_repeated_from_its_own_config(coarse_run, tmp_path):
    out = tmp_path / "again"
    proc = subprocess.run(CREASE + ["run", str(coarse_run.path / "config.toml"), "--out", str(out),
                                    "--no-progress"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    again = read_dataset(out / "branch.nc")
    np.testing.assert_array_equal(again["step"].values, coarse_run.branch["step"].values)
    np.testing.assert_allclose(again["d"].values, coarse_run.branch["d"].values, rtol=1e-12)
    # the same command on the finished directory itself says it is done and changes nothing
    before = (coarse_run.path / "summary.json").read_text()
    proc = subprocess.run(CREASE + ["run", str(coarse_run.path / "config.toml"), "--no-progress"],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert (coarse_run.path / "summary.json").read_text() == before


def test_version():
    import crease

    proc = subprocess.run(CREASE + ["--version"], capture_output=True, text=True)
    assert proc.returncode == 0 and proc.stdout.strip() == f"crease {crease.__version__}"
