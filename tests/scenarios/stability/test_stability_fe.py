"""``crease stability`` by finite elements: the thick layer's lambda_c is the derived half-space value, the
thin-layer trend is the exact determinant's, with the mesh convergence measured (P2/P1: order 4)."""

import json

import numpy as np
import pytest

from crease.scenarios.stability.model import LayerModel
from crease.theory import layer

MESHES = (8, 16, 32, 64)


def critical(kh, elements, base="plane"):
    return LayerModel(kh, base=base, elements=elements).marginal()


@pytest.mark.parametrize("base", ["plane", "equibiaxial"])
def test_thick_layer_is_the_half_space(base):
    # kH = 10: the base changes lambda_c by e^(-2 kH) ~ 3e-9; on 64 elements the FE error is 1e-8
    m = critical(10.0, 64, base)
    assert abs(m.stretch - layer.half_space_stretch(base)) < 2e-8
    # the mode lives under the surface (depth 1/k = 0.1 H): nothing left at the base
    top, deep = np.abs(m.b[m.Y > 0.9]).max(), np.abs(m.b[m.Y < 0.3]).max()
    assert top == pytest.approx(1.0, abs=0.2) and deep < 2e-2


@pytest.mark.parametrize("kh", [1.0, 10.0])
def test_mesh_convergence_against_the_exact_determinant(kh):
    exact = layer.layer_stretch(kh)
    err = np.array([abs(critical(kh, n).stretch - exact) for n in MESHES])
    order = np.log2(err[:-1] / err[1:])
    print(f"kH = {kh}: |lambda_c - exact| = {err} on {MESHES} elements, orders {order}")
    assert np.all(order > 0)
    # the eigenvalue error of P2/P1 is O(h^4) (2 x the energy-norm order 2): the finest pair shows it
    assert order[-1] == pytest.approx(4.0, abs=0.5)
    assert err[-1] < 2e-8


def test_thin_layer_trend():
    kh = np.array([0.05, 0.2, 1.0, 3.0, 10.0])
    fe = np.array([critical(k, 32).stretch for k in kh])
    exact = np.array([layer.layer_stretch(k) for k in kh])
    assert np.all(np.diff(fe) > 0), "less compression is needed as kH grows"
    assert np.max(np.abs(fe - exact)) < 3e-7
    # the thin layer: lambda_c^2 = kH/q_* (1 + O(kH^2)); 0.05^2 x 0.06 = 1.5e-4
    assert fe[0] ** 2 * layer.thin_layer_wavenumber() / kh[0] == pytest.approx(1.0, abs=3e-4)
    # and the thick one reaches the half-space value from below
    assert 0 < layer.half_space_stretch() - fe[-1] < 2e-7


@pytest.mark.parametrize("kh", [0.1, 1.0, 10.0])
def test_mode_is_the_exact_one(kh):
    zeta = float(layer.stretch_ratio(layer.layer_stretch(kh)))
    err = []
    for n in (16, 32):
        m = critical(kh, n)
        a, b = layer.layer_mode(zeta, kh, m.Y)
        err.append(max(np.abs(m.a - a).max(), np.abs(m.b - b).max()))
    # measured 1.7e-5 at most on 32 elements, order 3.5-3.9 from 16 to 32 (P2 at the nodes and midpoints)
    assert err[1] < 2e-5 and err[0] / err[1] > 2**3


def test_equibiaxial_mode_is_the_plane_one():
    # the incremental problem depends on zeta = lambda_1/lambda_n and kH only: at the two bases' own
    # lambda_c the modes agree, although lambda_3 (1 or lambda) enters the FE energy
    p, e = critical(1.0, 32, "plane"), critical(1.0, 32, "equibiaxial")
    assert e.stretch**3 == pytest.approx(p.stretch**2, rel=1e-7)
    assert np.max(np.abs(p.a - e.a)) < 1e-6 and np.max(np.abs(p.b - e.b)) < 1e-6


def test_run_directory(tmp_path, monkeypatch):
    from crease import io
    from crease.scenarios.stability import job
    from crease.scenarios.stability.config import StabilityConfig

    cfg = StabilityConfig(wavenumbers=(0.5, 8.0, 4), elements=16)
    out = tmp_path / "run"
    real, calls = job.solve_wavenumber, []

    def killed_after_two(kh, config):
        if len(calls) == 2:
            raise KeyboardInterrupt
        calls.append(kh)
        return real(kh, config)

    monkeypatch.setattr(job, "solve_wavenumber", killed_after_two)
    with pytest.raises(KeyboardInterrupt):
        job.run_stability(cfg, out)
    assert not (out / "summary.json").exists()
    monkeypatch.setattr(job, "solve_wavenumber", lambda kh, config: calls.append(kh) or real(kh, config))
    summary = job.run_stability(cfg, out)
    assert np.allclose(calls, cfg.wavenumber_values()), "the resumed sweep solves each kH once"
    assert json.loads((out / "summary.json").read_text()) == io.jsonable(summary)
    assert (out / "figures" / "stability.png").stat().st_size > 0
    ds = io.read_dataset(out / "branch.nc")
    assert np.allclose(ds.critical_stretch.values, ds.exact_stretch.values, rtol=0, atol=1e-5)
    # lambda_c increases to the last kH: no finite critical wavenumber, said so
    assert summary["critical_wavenumber"] is None and "kH -> infinity" in summary["critical_wavenumber_reason"]
    assert summary["critical_stretch"] == float(ds.critical_stretch.values[-1])
    assert summary["half_space"]["stretch"] == layer.half_space_stretch()
    assert job.run_stability(cfg, out) == summary  # finished: reported, not rerun
    # branch.nc follows the CF conventions as every scenario's does
    assert ds.attrs["Conventions"].startswith("CF-") and ds.attrs["kind"] == "stability"
    for name in list(ds.data_vars) + list(ds.coords):
        assert ds[name].attrs.get("units") and ds[name].attrs.get("long_name"), name
    # the figure: lettered, labelled panels, the legend under them
    import importlib.util
    from pathlib import Path

    from crease.plots.stability import build_stability_figure

    spec = importlib.util.spec_from_file_location("_figure_checks",
                                                  Path(__file__).parents[2] / "plots" / "figure_checks.py")
    checks = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(checks)
    checks.check_layout(build_stability_figure(out))


def test_critical_wavenumber_inside_the_sweep_is_refined(monkeypatch):
    # a dispersion with a maximum inside the sweep (a compliant substrate would give one): the bounded
    # minimisation finds it between the neighbours of the sweep's best point; at an end it is null
    from crease.scenarios.stability import job
    from crease.scenarios.stability.config import StabilityConfig

    def law(kh):
        return 0.5 - 0.01 * (np.log(kh) - np.log(2.2)) ** 2

    monkeypatch.setattr(job, "solve_wavenumber", lambda kh, config: {"critical_stretch": law(kh)})
    cfg = StabilityConfig(wavenumbers=(0.5, 8.0, 5))
    records = [{"wavenumber": k, "critical_stretch": law(k)} for k in cfg.wavenumber_values()]
    found = job.critical_over_wavenumbers(records, cfg)
    assert found["critical_wavenumber"] == pytest.approx(2.2, rel=1e-5)
    assert found["critical_stretch"] == pytest.approx(0.5, abs=1e-12)
    falling = [{"wavenumber": r["wavenumber"], "critical_stretch": -r["wavenumber"]} for r in records]
    edge = job.critical_over_wavenumbers(falling, cfg)
    assert edge["critical_wavenumber"] is None and "smallest kH" in edge["reason"]
