"""The equilibrium crease of the compressed block (paper Fig. 4): cusp, traction, contact, fold length.

One seeded crease (X_C = 0.05 H, coarse at C and T, ~30 s) is shared by the module. From it: one run of
``crease fold --fold-length 0.0429`` (C and T graded to 1e-6 X_C, ~16k DOFs) for the tests of the run
directory and of the two power laws, a branch of rescaled creases for the fold-length law, a refinement
at T for the fold solution, and a killed and resumed sweep.
"""

import json

import numpy as np
import pytest

from crease import io
from crease.analysis.block import block_units
from crease.scenarios.block.config import CreaseConfig
from crease.scenarios.block.job import run_fold
from crease.scenarios.block.model import rescaled_crease, solve_crease
from crease.fold.observables import edge_intensity, fold_observables
from crease.theory.fits import fit_fold_length


@pytest.fixture(scope="module")
def coarse_crease():
    """The crease every branch starts from: X_C = 0.05 H, C graded to 1e-2 X_C (seeded, K = 0)."""
    return solve_crease(0.05)


@pytest.fixture(scope="module")
def crease_run(tmp_path_factory, coarse_crease):
    """``crease fold --fold-length 0.0429``, its seeding shared with the other tests of the module."""
    import crease.scenarios.block.job as fj

    out = tmp_path_factory.mktemp("fold") / "run"
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(fj, "solve_crease", lambda *a, **k: coarse_crease)
        summary = run_fold(CreaseConfig(fold_length=0.0429), out, threads=2)
    return out, summary


def test_cusp_above_C_is_the_two_thirds_power_over_four_decades(crease_run):
    _, s = crease_run
    cusp = s["fits"]["cusp"]
    assert cusp["exponent"] == pytest.approx(2.0 / 3.0, rel=0.01)
    assert cusp["decades"] >= 4.0
    assert cusp["a"] > 0


def test_contact_traction_is_the_half_power_over_two_decades(crease_run):
    _, s = crease_run
    tr = s["fits"]["traction"]
    assert tr["exponent"] == pytest.approx(0.5, rel=0.03)
    assert tr["decades"] >= 2.0


def test_signorini_conditions_hold(crease_run):
    out, s = crease_run
    assert s["contact"]["max_penetration"] < 1e-12
    ds = block_units(io.read_dataset(out / "branch.nc"))
    # the traction along T-C reaches tens of mu near T; the largest tension is a discretisation
    # remainder at C, four orders below it
    assert s["contact"]["max_tension"] < 1e-3 * np.nanmax(ds.traction.values)
    assert abs(float(ds.edge_intensity[-1])) < 1e-10


def test_run_directory_is_complete_and_round_trips(crease_run):
    out, s = crease_run
    summary = json.loads((out / "summary.json").read_text())
    assert summary == json.loads(json.dumps(s))
    ds = block_units(io.read_dataset(out / "branch.nc"))
    for name in ("stretch", "fold_length", "energy", "energy_difference", "profile_x", "profile_y",
                 "traction", "traction_distance"):
        assert "units" in ds[name].attrs
    assert (out / "figures" / "crease.png").stat().st_size > 10_000
    assert (out / "fields" / "crease.pvd").exists()
    raw = io.read_dataset(out / "branch.nc")  # CF conventions, as every scenario's branch.nc
    assert raw.attrs["Conventions"].startswith("CF-") and raw.attrs["H_units"] == "m"
    for name in list(raw.data_vars) + list(raw.coords):
        assert raw[name].attrs.get("units") and raw[name].attrs.get("long_name"), name
    # ParaView: every saved .vtu in the .pvd, 3-component displacement, every field finite
    import xml.etree.ElementTree as ET

    import meshio

    listed = [d.get("file") for d in ET.parse(out / "fields" / "crease.pvd").getroot().iter("DataSet")]
    assert listed == sorted(p.name for p in (out / "fields").glob("*.vtu")) and listed
    for name in listed:
        m = meshio.read(out / "fields" / name)
        assert m.point_data["displacement"].shape[1] == 3
        for values in [*m.point_data.values(), *(c[0] for c in m.cell_data.values())]:
            assert np.all(np.isfinite(values)), name
    # the fold length was requested and reached to 1e-3
    assert float(ds.fold_length[-1]) == pytest.approx(0.0429, rel=2e-3)
    # the compressed block is below the Maxwell stretch of a small crease, and the crease lowers E
    assert 0.6 < summary["stretch"] < 0.646
    assert summary["energy_difference"] < 0


def _figure_checks():
    import importlib.util
    from pathlib import Path

    spec = importlib.util.spec_from_file_location("_figure_checks",
                                                  Path(__file__).parents[2] / "plots" / "figure_checks.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_the_crease_figure_shows_its_laws_and_says_when_one_is_not_determined(crease_run, tmp_path):
    import shutil

    from crease.plots.block import build_crease_figure

    checks = _figure_checks()
    out, s = crease_run
    fig = build_crease_figure(out)
    checks.check_layout(fig)
    texts = checks.legend_texts(fig)
    assert any(f"n = {s['fits']['cusp']['exponent']:.4f}" in t for t in texts), texts
    assert any(f"m = {s['fits']['traction']['exponent']:.3f}" in t for t in texts), texts
    # a profile cut to three points above C: the cusp law is not determined, and says so
    cut = tmp_path / "cut"
    shutil.copytree(out, cut)
    ds = io.read_dataset(cut / "branch.nc")
    px = ds["profile_x"].values.copy()
    above = np.flatnonzero(np.isfinite(px[-1]) & (px[-1] > 0))
    px[-1, above[3:]] = np.nan
    io.write_dataset_atomic(cut / "branch.nc", ds.assign(profile_x=(ds["profile_x"].dims, px,
                                                                      ds["profile_x"].attrs)))
    fig = build_crease_figure(cut)
    checks.check_layout(fig)
    texts = checks.legend_texts(fig)
    assert any(t.startswith("y = A x^n above C: not determined (cusp exponent:") for t in texts), texts
    assert not [ln for ln in fig.axes[1].lines if ln.get_gid() == "fit-cusp"]


def test_fold_solution_at_T_is_approached_under_refinement(coarse_crease):
    """(SP) is not imposed at T: as the mesh is refined there (1e-3 ... 1e-6 X_C, carried from the
    coarse crease), the principal stretches near T go to sqrt2 and 1/sqrt2, the stretch along the fold
    to 1/sqrt2, and p + (3/2) ln r becomes constant, down to a few elements from T."""
    from crease.scenarios.block.model import FoldGrading
    from crease.fold.observables import tip_fields

    xc = coarse_crease.domain.fold_reference_length
    window = xc * np.logspace(-4, -3, 5)  # 100-1000 finest elements from T
    angles = (np.pi / 8, np.pi / 4, 3 * np.pi / 8)
    errors, model = [], coarse_crease
    for tip in (1e-3, 1e-4, 1e-5, 1e-6):
        if tip != model.mesh_options.tip_size:
            model = model.carried_to(mesh_options=FoldGrading(tip_size=tip, cusp_size=1e-2))
        assert abs(edge_intensity(model)) < 1e-10
        e = []
        for ang in angles:
            st = tip_fields(model, window, angle=ang).stretches
            e += [st[:, 0] / np.sqrt(2) - 1, st[:, 1] * np.sqrt(2) - 1]
        errors.append(np.sqrt(np.mean(np.square(e))))
    # measured RMS 0.37, 0.19, 0.016, 0.010 (largest single deviation on the finest mesh 2.7 %, the
    # point-wise P2 gradient): the window is resolved from 1e-5 X_C on
    assert errors[-1] < 0.015
    assert errors[0] > 10 * errors[-1]
    assert np.all(np.diff(errors) < 0)
    tf = tip_fields(model, window, angle=np.pi / 4)
    np.testing.assert_allclose(tf.fold_stretch, 1 / np.sqrt(2), rtol=0.02)
    # the pressure: p changes by (3/2) ln 10^4 = 13.8 mu over 1e-5 ... 1e-1 X_C, p + (3/2) ln r by
    # 0.07 mu (measured; 4.2, 1.6, 0.33 mu on the coarser meshes)
    wide = tip_fields(model, xc * np.logspace(-5, -1, 9), angle=np.pi / 4)
    assert np.ptp(wide.pressure) > 13.0
    assert np.ptp(wide.log_offset) < 0.15


def test_killed_sweep_resumes_after_its_last_finished_step(coarse_crease, tmp_path, monkeypatch):
    import crease.scenarios.block.job as fj

    out = tmp_path / "sweep"
    cfg = CreaseConfig(stretch_range=(0.628, 0.634, 2), cusp_size=1e-2)
    monkeypatch.setattr(fj, "solve_crease", lambda *a, **k: coarse_crease)
    calls = []

    def killed_at_second(model, *a, **k):
        calls.append(model.stretch)
        if len(calls) == 2:
            raise KeyboardInterrupt  # the run is killed while refining its second step
        return model

    monkeypatch.setattr(fj, "refine_crease", killed_at_second)
    with pytest.raises(KeyboardInterrupt):
        fj.run_fold(cfg, out, threads=2)
    assert not (out / "summary.json").exists()
    # the first crease of the sweep is checkpointed, the second is not
    assert (out / "checkpoint" / "step000000" / "state.npz").exists()
    assert not (out / "checkpoint" / "step000001").exists()

    def no_seed(*a, **k):
        raise AssertionError("a resumed sweep must not start the branch again")

    monkeypatch.setattr(fj, "solve_crease", no_seed)
    monkeypatch.setattr(fj, "refine_crease", lambda model, *a, **k: model)
    summary = fj.run_fold(cfg, out, threads=2)
    ds = block_units(io.read_dataset(out / "branch.nc"))
    np.testing.assert_allclose(ds.stretch.values, [0.628, 0.634], atol=1e-4)
    assert float(ds.stretch[0]) == calls[0]  # the first step is the one saved before the kill
    assert np.all(np.diff(ds.fold_length.values) < 0)
    assert summary["stretch"] == pytest.approx(0.634, abs=1e-4)
    assert not (out / "checkpoint").exists()
    assert (out / "figures" / "branch.png").stat().st_size > 10_000


def test_fold_length_follows_the_square_root_law_down_to_where_the_crease_vanishes(coarse_crease):
    """L = c sqrt(H (lambda_0 - lambda)) on the branch from L = H/23 down to H/180, and the crease
    vanishes at the Maxwell stretch of a small crease in a half-space, lambda_0 ~ 0.646 (Hong, Zhao &
    Suo 2009; Hohlfeld & Mahadevan 2011). Landau: Delta E(L) = alpha (lambda - lambda_0) L^2 + beta L^4
    has its minimum on that branch with Delta E = -beta L^4, so Delta E ~ -L^4 there."""
    model = coarse_crease
    lam, L, dE = [], [], []
    for k in range(6):
        if k:
            model = rescaled_crease(model, 0.05 / 1.5**k, max_ratio=1.5001)
        assert abs(edge_intensity(model)) < 1e-10
        lam.append(model.stretch)
        L.append(fold_observables(model).fold_length)
        dE.append(model.energy_difference())
    lam, L, dE = np.array(lam), np.array(L), np.array(dE)
    assert L.max() / L.min() > 7  # 0.043 H ... 0.0056 H
    assert np.all(np.diff(lam) > 0)  # a shorter fold at a smaller compression
    fit = fit_fold_length(-lam, L, 1.0)
    lam0 = -fit.d0
    assert lam0 == pytest.approx(0.646, abs=0.002)
    # measured 0.290 (0.2886-0.3011 over sub-ranges of L = 0.0025-0.043 H, docs/crease.md)
    assert fit.c == pytest.approx(0.29, rel=0.05)
    # lambda carries a remeshing noise of ~2e-5, i.e. ~1.5 % of L at the smallest fold
    assert fit.residual < 0.03 * L.min()
    assert np.all(dE < 0)
    slope = np.polyfit(np.log(L), np.log(-dE), 1)[0]
    assert slope == pytest.approx(4.0, abs=0.2)
