"""Analysed sequences as run directories: the same fits and figures as a simulation, bad frames, the CLI.

The synthetic sequence follows the paper: a flat first frame, then furrows with
``kappa ell = k ((d_c - d)/ell)^-2`` (k = 0.05, d_c = 0.6 ell, ell = 2.4 mm) whose profiles are the
cusp curve with a = 1.2; 10 um/px, tip radii from 108 px down to 10 px, blur 1.5 px, SNR 20.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import tifffile
from typer.testing import CliRunner

from crease.cli import app
from crease.experiment import sequence
from crease.experiment.images import write_image
from crease.experiment.synthetic import cusp_law_shapes, write_shadowgraph_sequence
from crease.io import read_dataset

ELL = 2.4e-3
SCALE = 10e-6
K, D_C, A = 0.05, 0.6, 1.2
D_ELL = np.linspace(0.45, 0.554, 10)
runner = CliRunner()


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory):
    out = tmp_path_factory.mktemp("shadow")
    shapes = [None] + cusp_law_shapes(D_ELL * ELL, k=K, d_c=D_C * ELL, a=A, ell=ELL)
    target = write_shadowgraph_sequence(out, shapes, shape=(288, 384), scale=SCALE, fmt="png", seed=7)
    return target, json.loads((out / "truth.json").read_text())


@pytest.fixture(scope="module")
def analysed(synthetic, tmp_path_factory):
    target, _ = synthetic
    return sequence.analyse_shadowgraph(target, scale_um=10.0, out=tmp_path_factory.mktemp("run"),
                                        ell_mm=2.4)


def test_run_directory_format(analysed, synthetic):
    run = analysed.run
    for f in ("config.toml", "branch.nc", "summary.json", "figures/curvature.png", "figures/profiles.png",
              "figures/laws.png"):
        assert (run.path / f).exists(), f
    ds = read_dataset(run.branch)
    assert ds.sizes["step"] == len(synthetic[1]["frames"])
    assert ds["d"].attrs["units"] == "m" and ds["kappa"].attrs["units"] == "1/m"
    assert ds["surface_x"].dims == ("step", "node") and ds.attrs["kind"] == "shadowgraph"
    assert ds.attrs["ell"] == pytest.approx(ELL)
    assert math.isnan(float(ds["kappa"][0]))  # the flat reference frame
    summary = json.loads(run.summary.read_text())
    assert summary["stop_reason"] == "completed" and summary["frames"]["rejected"] == []
    assert summary["measurement"]["reference"] == "first"
    assert "numpy" in summary["versions"]


def check_cf(path, kind: str, suffix: str) -> None:
    """The CF attributes of an experiment's ``branch.nc`` (those of the simulations' files)."""
    ds = read_dataset(path)
    assert ds.attrs["Conventions"].startswith("CF-") and ds.attrs["kind"] == kind
    assert ds.attrs["source"].startswith("crease ") and ds.attrs["images"]
    for name in list(ds.data_vars) + list(ds.coords):
        assert ds[name].attrs.get("units"), name
        assert ds[name].attrs.get("long_name"), name
    assert ds["rejected"].dtype.kind == "i" and list(ds["rejected"].attrs["flag_values"]) == [0, 1]
    assert ds["frame"].dtype.kind == "i"
    assert all(isinstance(v, str) for v in ds["file"].values) and ds["file"].values[-1].endswith(suffix)
    for param, units in (("ell", "m"), ("scale", "m/px")):
        assert ds.attrs[f"{param}_units"] == units and ds.attrs[param] > 0


def test_branch_follows_the_cf_conventions(analysed):
    check_cf(analysed.run.branch, "shadowgraph", ".png")
    ds = read_dataset(analysed.run.branch)
    assert ds.attrs["scale"] == pytest.approx(SCALE)
    # the reasons are text, empty where the value is determined
    assert ds["kappa_reason"].values[0] == "flat frame: no tip" and ds["kappa_reason"].values[-1] == ""


def test_an_analysis_is_repeated_from_its_own_config(analysed, tmp_path):
    """``crease run DIR/config.toml``: into another directory the same branch again, into its own it
    is done and changes nothing."""
    config = analysed.run.config
    r = runner.invoke(app, ["run", str(config), "--out", str(tmp_path / "again"), "--no-progress"])
    assert r.exit_code == 0, r.output
    again, first = read_dataset(tmp_path / "again" / "branch.nc"), read_dataset(analysed.run.branch)
    for name in ("d", "kappa", "kappa_cusp", "a", "surface_x"):
        np.testing.assert_array_equal(again[name].values, first[name].values, err_msg=name)
    assert list(again["kappa_reason"].values) == list(first["kappa_reason"].values)
    before = analysed.run.summary.read_text()
    r = runner.invoke(app, ["run", str(config), "--no-progress"])
    assert r.exit_code == 0, r.output
    assert analysed.run.summary.read_text() == before
    # a configuration the analysis does not know is one line naming it
    bad = tmp_path / "bad.toml"
    bad.write_text(config.read_text().replace("[analysis]", "[analysis]\nsmoth_px = 2.0"))
    r = runner.invoke(app, ["run", str(bad), "--out", str(tmp_path / "bad")])
    assert r.exit_code == 2 and r.stderr.strip() == \
        "error: CONFIG: unknown parameter(s) smoth_px for ShadowgraphOptions", r.stderr
    assert not (tmp_path / "bad").exists()


def test_d_and_kappa_per_frame(analysed, synthetic):
    _, truth = synthetic
    ds = analysed.branch
    for i, fr in enumerate(truth["frames"][1:], start=1):
        assert abs(float(ds["d"][i]) - fr["d"]) < 0.5 * SCALE
        assert fr["tip_radius_px"] >= 10
        assert float(ds["kappa"][i]) / fr["kappa"] == pytest.approx(1.0, abs=0.03)


def test_fits_recover_the_constants(analysed):
    fits = analysed.summary["fits"]
    c = fits["curvature"]
    assert c["k_fixed_exponent"] == pytest.approx(K, rel=0.03)
    assert c["d_c_fixed_exponent"] == pytest.approx(D_C, abs=0.002)
    assert c["exponent"] == pytest.approx(2.0, abs=0.1)
    assert fits["similarity"]["a"] == pytest.approx(A, rel=0.03)


def test_bad_frames_are_listed_and_skipped(synthetic, tmp_path):
    target, _ = synthetic
    frames = sorted(target.iterdir())
    folder = tmp_path / "frames"
    folder.mkdir()
    for i, f in enumerate(frames[:5]):
        (folder / f"f{i:02d}.png").write_bytes(f.read_bytes())
    (folder / "f05.png").write_bytes(b"not a png")  # unreadable
    write_image(folder / "f06.png", np.full((288, 384), 3000, dtype=np.uint16))  # no edge
    tifffile.imwrite(folder / "f07.tif", np.zeros((288, 384), dtype=np.float32))  # wrong pixel type
    res = sequence.analyse_shadowgraph(folder, scale_um=10.0, out=tmp_path / "run", ell_mm=2.4,
                                       figures=False)
    rej = {r["frame"]: r["reason"] for r in res.rejected}
    assert sorted(rej) == [5, 6, 7]
    assert "f05.png, frame 5: cannot read image" in rej[5]
    assert "f06.png, frame 6: no gel-air edge" in rej[6]
    assert "f07.tif, frame 7: unsupported pixel type float32" in rej[7]
    ds = res.branch
    assert np.all(np.isnan(ds["d"].values[5:])) and np.all(np.isfinite(ds["d"].values[:5]))
    assert list(ds["rejected"].values) == [0] * 5 + [1] * 3
    assert set(res.summary["frames"]) >= {"total", "analysed", "rejected"}
    # two worker processes give the same branch
    par = sequence.analyse_shadowgraph(folder, scale_um=10.0, out=tmp_path / "run2", ell_mm=2.4,
                                       figures=False, workers=2)
    np.testing.assert_array_equal(par.branch["kappa"].values, ds["kappa"].values)
    assert [r["frame"] for r in par.rejected] == [5, 6, 7]
    # strict: the first bad frame stops the run, exit code 2, one line naming file and frame
    r = runner.invoke(app, ["analyze", "shadowgraph", str(folder), "--scale", "10", "--out",
                            str(tmp_path / "strict"), "--strict", "--no-progress"])
    assert r.exit_code == 2
    assert "f05.png, frame 5: cannot read image" in r.stderr
    assert not (tmp_path / "strict" / "summary.json").exists()
    # overlay of two runs (experiment and experiment here; a simulation's run works the same)
    png = sequence.overlay_figure([res.run.path, res.run.path], tmp_path / "overlay.png")
    assert png.stat().st_size > 1000


def test_cli_bad_input(tmp_path, synthetic):
    target, _ = synthetic
    r = runner.invoke(app, ["analyze", "shadowgraph", str(target), "--scale", "0", "--out",
                            str(tmp_path / "r0")])
    assert r.exit_code == 2 and "--scale" in r.stderr
    assert not (tmp_path / "r0" / "summary.json").exists()
    bad = tmp_path / "bad.tif"
    bad.write_bytes(b"II*\x00garbage")
    r = runner.invoke(app, ["analyze", "shadowgraph", str(bad), "--scale", "10", "--out",
                            str(tmp_path / "r1")])
    assert r.exit_code == 2 and "bad.tif, frame 0: cannot read TIFF" in r.stderr
    assert not (tmp_path / "r1" / "summary.json").exists()
    blank = tmp_path / "blank.png"
    write_image(blank, np.full((64, 64), 100, dtype=np.uint8))
    r = runner.invoke(app, ["analyze", "shadowgraph", str(blank), "--scale", "10", "--out",
                            str(tmp_path / "r2")])
    assert r.exit_code == 2 and "blank.png, frame 0: no gel-air edge" in r.stderr
    assert not (tmp_path / "r2" / "summary.json").exists()


def test_cli_synth_and_analyze_shadowgraph(tmp_path):
    r = runner.invoke(app, ["synth", "shadowgraph", "--out", str(tmp_path / "syn"), "--frames", "3",
                            "--size", "256", "--bits", "8"])
    assert r.exit_code == 0, r.output
    r = runner.invoke(app, ["analyze", "shadowgraph", str(tmp_path / "syn" / "shadowgraph.tif"),
                            "--scale", "10", "--ell", "2.4", "--out", str(tmp_path / "run"),
                            "--no-figures"])
    assert r.exit_code == 0, r.output
    assert "4 of 4 frames analysed" in r.output
    ds = read_dataset(tmp_path / "run" / "branch.nc")
    truth = json.loads((tmp_path / "syn" / "truth.json").read_text())
    for i in (1, 2, 3):
        assert abs(float(ds["d"][i]) - truth["frames"][i]["d"]) < 0.5 * SCALE
        assert float(ds["kappa"][i]) / truth["frames"][i]["kappa"] == pytest.approx(1, abs=0.03)


def test_cli_particles(tmp_path):
    r = runner.invoke(app, ["synth", "particles", "--out", str(tmp_path / "syn"), "--steps", "2",
                            "--L-min", "24", "--L-max", "32"])
    assert r.exit_code == 0, r.output
    r = runner.invoke(app, ["analyze", "particles", str(tmp_path / "syn" / "particles.tif"), "--scale",
                            "10", "--out", str(tmp_path / "run"), "--no-figures", "--no-progress"])
    assert r.exit_code == 0, r.output
    ds = read_dataset(tmp_path / "run" / "branch.nc")
    check_cf(tmp_path / "run" / "branch.nc", "particles", "particles.tif")
    for other in ("tracks.nc", "displacement.nc"):
        extra = read_dataset(tmp_path / "run" / other)
        assert extra.attrs["Conventions"].startswith("CF-")
        for name in list(extra.data_vars) + list(extra.coords):
            assert extra[name].attrs.get("units") and extra[name].attrs.get("long_name"), (other, name)
    truth = json.loads((tmp_path / "syn" / "truth.json").read_text())
    L = ds["fold_length"].values
    for i in (-2, -1):
        assert L[i] == pytest.approx(truth["frames"][i]["L"], rel=0.05)
    assert (tmp_path / "run" / "tracks.nc").exists() and (tmp_path / "run" / "displacement.nc").exists()
    assert (tmp_path / "run" / "summary.json").exists()
    # repeated from its own config.toml: the same fold lengths
    r = runner.invoke(app, ["run", str(tmp_path / "run" / "config.toml"), "--out", str(tmp_path / "again")])
    assert r.exit_code == 0, r.output
    np.testing.assert_array_equal(read_dataset(tmp_path / "again" / "branch.nc")["fold_length"].values, L)


def test_an_analysis_directory_is_a_job_run_directory(analysed, synthetic, tmp_path):
    """One writer; the same analysis finished is done; another is refused unless --force; summary last."""
    import os
    import shutil
    import socket

    target, _ = synthetic
    out = tmp_path / "run"
    shutil.copytree(analysed.run.path, out)
    before = (out / "summary.json").read_text()
    again = sequence.analyse_shadowgraph(target, scale_um=10.0, out=out, ell_mm=2.4)
    assert (out / "summary.json").read_text() == before and again.summary == json.loads(before)
    r = runner.invoke(app, ["analyze", "shadowgraph", str(target), "--scale", "10", "--ell", "2.0",
                            "--out", str(out), "--no-progress"])
    lines = r.output.strip().splitlines()
    assert r.exit_code == 2 and len(lines) == 1, r.output
    assert "--out" in lines[0] and "another configuration" in lines[0] and "physics" in lines[0]
    assert (out / "summary.json").read_text() == before  # refused: nothing touched
    (out / ".lock").write_text(f"{os.getpid()} {socket.gethostname()}\n")
    r = runner.invoke(app, ["analyze", "shadowgraph", str(target), "--scale", "10", "--ell", "2.0",
                            "--out", str(out), "--no-progress", "--force"])
    assert r.exit_code == 2 and "another crease run" in r.output, r.output
    (out / ".lock").unlink()
    forced = sequence.analyse_shadowgraph(target, scale_um=10.0, out=out, ell_mm=2.0, force=True, figures=False)
    assert forced.summary["measurement"]["ell_m"] == pytest.approx(2.0e-3)
    assert not (out / "figures").exists() and not (out / ".lock").exists()
    # the summary is the last file written
    newest = max((p for p in out.rglob("*") if p.is_file()), key=lambda p: p.stat().st_mtime_ns)
    assert newest.name == "summary.json"
