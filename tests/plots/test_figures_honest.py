"""What every figure must show, read off the matplotlib objects: a fit the data do not determine is
"not determined" (never a curve or a number), the axes hold the data they are about, axes are labelled
(with the length unit), panels are lettered, and neither the legend nor an inset covers data."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from crease.analysis import furrow as analysis
from crease.plots import furrow as plots
from crease.plots.style import NOT_DETERMINED

_spec = importlib.util.spec_from_file_location("_synthetic_branch",
                                               Path(__file__).parents[1] / "analysis" / "test_furrow_analysis.py")
_syn = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_syn)
make_branch = _syn.make_branch
_spec = importlib.util.spec_from_file_location("_figure_checks", Path(__file__).parent / "figure_checks.py")
_checks = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_checks)
legend_texts, check_layout = _checks.legend_texts, _checks.check_layout


def test_undetermined_fits_are_said_so_in_every_furrow_figure():
    ds = _syn._with_tip_stretch(make_branch(np.random.default_rng(44), n_furrow=3, crease=False))
    fits = analysis.analyse_branch(ds)
    assert fits["curvature"]["k"] is None
    # three profiles do fit a: as the honest fits write an a whose error exceeds it
    fits["similarity"].update(a=None, a_err=None, a_err_profiles=None,
                              reason="similarity fit not determined: a: error above its value")
    for build in (plots.build_curvature_figure, plots.build_profiles_figure, plots.build_tip_stretch_figure):
        fig = build(ds, fits)
        texts = legend_texts(fig)
        said = [t for t in texts if "not determined" in t]
        assert said, (build.__name__, texts)
        # no fitted curve, and no number of an undetermined fit
        gids = {ln.get_gid() for ax in fig.axes for a in (ax, *ax.child_axes) for ln in a.lines}
        assert not gids & {"fit-free", "fit-n2", "phi", "fit-tip-stretch", "inset-fit"}, build.__name__
        assert not any("n = 1" in t or "a = " in t for t in texts)
        check_layout(fig)
    curvature = legend_texts(plots.build_curvature_figure(ds, fits))
    assert any(t.startswith("eq. (1), n free: not determined (only") for t in curvature)


def test_a_failed_fold_fit_is_not_determined_in_panel_b():
    ds = make_branch(np.random.default_rng(42))
    fits = analysis.analyse_branch(ds)
    fits["fold_length"] = {**fits["fold_length"], "c": None, "d0": None, "reason": "d0/ell: no fit"}
    fig = plots.build_curvature_figure(ds, fits)
    assert "(b) eq. (2): not determined (d0/ell: no fit)" in legend_texts(fig)
    assert not [ln for ln in fig.axes[1].lines if ln.get_gid() == "fit-fold"]
    check_layout(fig)


def test_determined_fits_are_drawn_with_their_values():
    ds = make_branch(np.random.default_rng(42))
    fits = analysis.analyse_branch(ds)
    for build in (plots.build_curvature_figure, plots.build_profiles_figure):
        fig = build(ds, fits)
        assert not [t for t in legend_texts(fig) if "not determined" in t]
        check_layout(fig)
    texts = legend_texts(plots.build_profiles_figure(ds, fits))
    assert any(f"a = {fits['similarity']['a']:.4g}" in t for t in texts)


def test_the_collapse_panel_shows_the_data():
    """Blunt furrows (kappa ell < 3) put their rescaled profiles at |xi| < 1.5: the axes are theirs,
    not Phi's +-5 (xi_max)."""
    ds = make_branch(np.random.default_rng(42), crease=False).isel(step=slice(0, 40))
    fits = analysis.analyse_branch(ds)
    fig = plots.build_profiles_figure(ds, fits)
    col = fig.axes[1]
    data = [ln for ln in col.lines if ln.get_gid() not in ("phi", NOT_DETERMINED)]
    xi = np.concatenate([np.abs(ln.get_xdata()) for ln in data])
    eta = np.concatenate([ln.get_ydata() for ln in data])
    assert xi.max() < 0.3 * analysis.XI_MAX
    lo, hi = col.get_xlim()
    assert lo == pytest.approx(-hi) and xi.max() <= hi <= 1.15 * xi.max()
    assert eta.max() <= col.get_ylim()[1] <= 1.15 * eta.max()
    check_layout(fig)


def test_unresolved_tips_are_drawn_not_fitted():
    """A coarse mesh that resolves no tip: the curvature panel shows those steps (a lower bound), the
    profiles panel their profiles, and both fits say why they are not determined."""
    ds = make_branch(np.random.default_rng(42), crease=False)
    ds = ds.assign(kappa_resolved=("step", np.zeros(ds.sizes["step"], dtype=np.int8)))
    fits = analysis.analyse_branch(ds)
    curvature = plots.build_curvature_figure(ds, fits)
    unresolved = next(ln for ln in curvature.axes[0].lines if ln.get_gid() == "unresolved")
    assert len(unresolved.get_xdata()) == ds.sizes["step"]
    profiles = plots.build_profiles_figure(ds, fits)
    assert len(profiles.axes[0].lines) == 16  # 8 profiles, mirrored
    assert any("not determined" in t for t in legend_texts(profiles))



def test_the_overlay_of_runs_is_lettered_and_honest(tmp_path):
    """Experiment and simulation overlaid: lettered, labelled panels, the legend under them, Phi only
    for a determined opening a, and the profile axes those of the rescaled data."""
    from crease.experiment.sequence import build_overlay_figure
    from crease.io import write_dataset_atomic

    ds = make_branch(np.random.default_rng(42), crease=False).isel(step=slice(0, 40))
    runs = []
    for name, a in (("measured", 1.2), ("undetermined", np.nan)):
        (tmp_path / name).mkdir()
        write_dataset_atomic(tmp_path / name / "branch.nc", ds.assign(a=("step", np.full(ds.sizes["step"], a))))
        runs.append(tmp_path / name)
    fig = build_overlay_figure(runs)
    check_layout(fig)
    texts = legend_texts(fig)
    assert "Phi, a = 1.2" in texts and not [t for t in texts if "not determined" in t]
    profiles = fig.axes[1]
    xi = np.concatenate([np.abs(ln.get_xdata()) for ln in profiles.lines if ln.get_gid() != "phi"])
    assert xi.max() <= profiles.get_xlim()[1] <= 1.15 * xi.max()
    fig = build_overlay_figure(runs[1:])
    check_layout(fig)
    assert "(b) Phi: not determined (no run determines a)" in legend_texts(fig)
    assert not [ln for ln in fig.axes[1].lines if ln.get_gid() == "phi"]


def test_the_cycle_figure_is_lettered_and_says_what_is_not_determined():
    """Paper Fig. 2 of a cycle (furrow down, crease down, crease up, furrow up), with d_b and a fold law
    that are not determined: said so in the legend, no curve drawn."""
    import xarray as xr

    from crease.plots.cycle import build_cycle_figure

    ell, d_c, k = 2.4e-3, 0.6, 0.05
    d_f = np.linspace(0.3, 0.55, 12)
    d_cr = np.linspace(0.5, 0.7, 8)
    d = np.concatenate([d_f, d_cr, d_cr[::-1], d_f[::-1]])
    crease = np.r_[np.zeros(12), np.ones(16), np.zeros(12)]
    up = np.r_[np.zeros(20), np.ones(20)]
    kappa = np.where(crease == 0, k * (d_c - d) ** -2.0, np.inf) / ell
    L = np.where(crease == 1, 0.3 * np.sqrt(np.clip(d - 0.45, 0, None)), 0.0) * ell
    ds = xr.Dataset({"d": ("step", d * ell), "kappa": ("step", kappa), "fold_length": ("step", L),
                     "branch": ("step", crease.astype(np.int8)), "direction": ("step", up.astype(np.int8))},
                    attrs={"ell": ell})
    fits = {"curvature": {"k_fixed_exponent": k, "d_c_fixed_exponent": d_c, "window": [0.3, 0.55]},
            "fold": {"c": None, "d0": None, "reason": "d0: the uncertainty is larger than the value"}}
    transition = {"d_b": None, "d_b_reason": "no jump seen", "d_maxwell": 0.52, "d0": 0.45}
    fig = build_cycle_figure(ds, fits, transition)
    check_layout(fig)
    texts = [" ".join(t.split()) for t in legend_texts(fig)]  # long entries are wrapped
    assert "(b) eq. (2): not determined (d0: the uncertainty is larger than the value)" in texts, texts
    assert "(b) d_b: not determined (no jump seen)" in texts, texts
    assert any(t.startswith("eq. (1), n = 2: k = 0.05") for t in texts), texts
    assert "d_M = 0.52 ell" in texts and "furrow, re-inflation" in texts


def test_the_crease_branch_figure_is_lettered_and_says_when_the_fold_law_is_not_determined(tmp_path):
    """``crease fold --stretch-range``: L(lambda) on the square-root law and Delta E ~ L^4; with three
    creases the law is not determined, and says why."""
    from crease.io import branch_dataset, write_dataset_atomic
    from crease.plots.block import build_branch_figure

    H, mu = 1e-2, 1e3
    for n, determined in ((6, True), (3, False)):
        lam = np.linspace(0.6, 0.64, n)
        L = 0.5 * np.sqrt(0.6474 - lam)
        variables = {"stretch": (lam, "1", "compression"), "fold_length": (L * H, "m", "fold length"),
                     "energy": (np.zeros(n), "J/m", "E"),
                     "energy_difference": (-2.0 * L**4 * mu * H**2, "J/m", "E - E_h"),
                     "edge_intensity": (np.zeros(n), "Pa m^(1/2)", "K at C")}
        if determined:  # the first-order tension shift of each crease but one (not in the other branch)
            variables["tension_shift"] = (np.where(np.arange(n) == 2, np.nan, 0.07 + 0.4 * L), "1", "A")
        for name, units in (("fold_reference_length", "m"), ("y_T", "m"), ("y_C", "m"), ("max_penetration", "m"),
                            ("profile_x", "m"), ("profile_y", "m"), ("traction_distance", "m"),
                            ("max_tension", "Pa"), ("traction", "Pa")):  # not drawn here
            variables[name] = (np.full(n, np.nan), units, name)
        ds = branch_dataset("fold", np.arange(n), variables,
                            parameters={"H": (H, "m", "block size"), "mu": (mu, "Pa", "shear modulus")})
        run = tmp_path / f"run{n}"
        run.mkdir()
        write_dataset_atomic(run / "branch.nc", ds)
        fig = build_branch_figure(run)
        check_layout(fig)
        texts = [" ".join(t.split()) for t in legend_texts(fig)]  # long entries are wrapped
        fitted = [ln for ln in fig.axes[0].lines if ln.get_gid() == "fit-fold"]
        shift = [ln for ln in fig.axes[2].lines if ln.get_gid() == "tension-shift"]
        if determined:
            assert fitted and any("lambda_0 = 0.6474" in t for t in texts), texts
            kept = np.arange(n) != 2
            np.testing.assert_allclose(shift[0].get_xdata(), L[kept], rtol=1e-14)
            np.testing.assert_array_equal(shift[0].get_ydata(), (0.07 + 0.4 * L)[kept])
            assert "(c) A of 1 of 6 creases: not determined (not linear in gamma on its mesh, or its solve failed)" in texts, texts
        else:
            assert not fitted and not shift
            assert "(a) L = c sqrt(H (lambda_0 - lambda)): not determined (3 creases (need 4))" in texts, texts
            assert "(c) A of lambda(gamma) = lambda - A gamma / (mu L): not determined (not in this branch)" in texts


def test_a_tip_stretch_that_follows_no_law_is_not_determined():
    """A tip stretch of noise about 0.6, unrelated to the curvature: c and lambda_* are null with the
    reason, and the figure says so instead of drawing the law."""
    ds = make_branch(np.random.default_rng(12), crease=False)
    noise = 0.6 + 0.05 * np.random.default_rng(5).standard_normal(ds.sizes["step"])
    ds = ds.assign(tip_stretch=("step", noise, {"units": "1"}))
    fits = analysis.analyse_branch(ds)
    fit = fits["tip_stretch"]
    assert fit["c"] is None and fit["lambda_star"] is None and fit["kappa_ell_at_biot"] is None
    assert fit["reason"] == "tip-stretch fit not determined: c: the uncertainty is larger than the value"
    fig = plots.build_tip_stretch_figure(ds, fits)
    check_layout(fig)
    assert not [ln for ax in fig.axes for ln in ax.lines if ln.get_gid() == "fit-tip-stretch"]
    assert any("not determined (tip-stretch fit not determined: c:" in " ".join(t.split())
               for t in legend_texts(fig)), legend_texts(fig)
