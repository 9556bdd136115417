"""Fits on a saved branch (crease.analysis.furrow), checked on synthetic branches built from the theory.

The synthetic branch (:func:`make_branch`) follows the paper exactly, up to added noise:

- furrow steps with ``kappa ell = K ((D_C - d)/ell)^-2`` (paper eq. 1), optionally times
  ``(1 + c1 (D_C - d)/ell)`` (a correction to scaling that fades as d -> d_c);
- their surface profiles from the cusp curve, paper eq. (3), ``x = eps s + s^3/(2^(3/2) A)``,
  ``y = s^2/2`` with ``eps = (kappa ell)^(-1/2)`` (lengths in ell), optionally ``+ b4 s^4`` (the
  next order of the expansion about the tip, which does not change the tip curvature and, in
  similarity variables, fades as ``kappa^(-1/2)``);
- creased steps (kappa NaN) with ``L = C_FOLD sqrt(ell (d - D0))`` (paper eq. 2), on deflation past
  d_b and back on re-inflation, then furrow steps again on the same curvature law.

Tolerances are four standard deviations of the estimators, measured by a Monte-Carlo over 200 seeds
of the same synthetic branch (numbers in the comments next to each tolerance).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from crease.analysis import furrow as analysis
from crease.errors import ConfigError
from crease.io import read_dataset, write_dataset_atomic, write_json_atomic
from crease.theory.similarity import cusp_curve, similarity_function

ELL = 2.4e-3  # m, the paper's Fig. 2 (ell = 2.4 mm)
K = 0.05  # prefactor of eq. (1), dimensionless
D_C = 0.6  # critical deflection d_c / ell
A = 1.2  # opening parameter of the cusp, eq. (3), ell = 1
C_FOLD = 0.2  # eq. (2) prefactor
D0 = 0.57  # d0 / ell, where the fold vanishes on re-inflation
D_B = 0.594  # d_b / ell, furrow -> crease (kappa ell = K / (D_C - D_B)^2 = 1389)
KAPPA_NOISE = 0.01  # relative (log-normal) noise on kappa
Y_NOISE = 1e-4  # absolute noise on surface_y, in units of ell
L_NOISE = 1e-3  # absolute noise on the fold length, in units of ell
S_NODES = np.concatenate([[0.0], np.geomspace(1e-3, 1.3, 300)])  # curve parameter s / ell^(1/2)


def furrow_kappa_ell(d_ell: np.ndarray, c1: float = 0.0) -> np.ndarray:
    """Noise-free tip curvature of the synthetic furrow, ``kappa ell``, eq. (1) (x (1 + c1 gap))."""
    gap = D_C - d_ell
    return K * gap ** -2.0 * (1.0 + c1 * gap)


def furrow_profile(kappa_ell: float, b4: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Tip-centred furrow profile (x, y) in units of ell from the cusp curve, eq. (3), + b4 s^4."""
    x, y = cusp_curve(S_NODES, kappa_ell ** -0.5, A)
    return np.asarray(x, float), np.asarray(y, float) + b4 * S_NODES ** 4


def make_branch(rng: np.random.Generator | None = None, *, n_furrow: int = 100, c1: float = 0.0,
                b4: float = 0.0, kappa_noise: float = KAPPA_NOISE, y_noise: float = Y_NOISE,
                crease: bool = True, junk: bool = False) -> xr.Dataset:
    """A synthetic deflation/re-inflation branch in the format of ``docs/run-directory.md`` (SI).

    Furrow steps with ``d/ell`` from 0.1 to ``D_B``, evenly spaced in ``log(d_c - d)`` (as adaptive
    continuation would place them); with ``crease``, creased steps (kappa NaN) up to ``d/ell =
    0.65`` and back to 0.575, then furrow steps from 0.565 down to 0.3. With ``junk``, the same
    steps (same random draws) plus steps a fit must ignore: a rejected frame (kappa NaN), an
    unconverged step with a wrong kappa (3x the largest) and a distorted profile, and every profile
    padded with NaN nodes.
    """
    rng = rng if rng is not None else np.random.default_rng(0)

    def furrow_row(d_ell, gen, converged=True):
        k_true = float(furrow_kappa_ell(np.array(d_ell), c1))
        x, y = furrow_profile(k_true, b4)
        k_meas = k_true * math.exp(kappa_noise * gen.standard_normal())
        y = y + y_noise * gen.standard_normal(y.size)
        return [d_ell, k_meas, 0.0, converged, x, y]

    # rows: [d/ell, kappa ell, L/ell, converged, x/ell, (y - y_tip)/ell]
    rows = [furrow_row(D_C - g, rng) for g in np.geomspace(D_C - 0.1, D_C - D_B, n_furrow)]
    if crease:
        x_c, y_c = cusp_curve(S_NODES, 0.0, A)  # the ideal cusp above C
        for d_ell in np.concatenate([np.linspace(D_B, 0.65, 8), np.linspace(0.645, 0.575, 10)]):
            L = C_FOLD * math.sqrt(d_ell - D0) + L_NOISE * rng.standard_normal()
            rows.append([d_ell, math.nan, L, True, np.asarray(x_c, float),
                         np.asarray(y_c, float) + L])
        rows += [furrow_row(d_ell, rng) for d_ell in np.linspace(0.565, 0.3, 8)]
    n_nodes = S_NODES.size
    if junk:
        other = np.random.default_rng(12345)
        rejected = furrow_row(rows[n_furrow // 2][0], other)
        rejected[1] = math.nan
        diverged = furrow_row(D_C - 0.5 * (D_C - D_B), other, converged=False)
        diverged[1] = 3.0 * float(furrow_kappa_ell(np.array(D_B)))
        diverged[5] = 1.7 * diverged[5]
        rows.insert(n_furrow // 2, rejected)
        rows.insert(n_furrow, diverged)
        pad = np.full(5, np.nan)
        rows = [r[:4] + [np.concatenate([r[4], pad]), np.concatenate([r[5], pad])] for r in rows]
        n_nodes += pad.size

    d = np.array([r[0] for r in rows]) * ELL
    x = np.array([r[4] for r in rows]).reshape(-1, n_nodes) * ELL
    y = np.array([r[5] for r in rows]).reshape(-1, n_nodes) * ELL - d[:, None]  # tip at y = -d
    return xr.Dataset(
        {
            "d": ("step", d, {"units": "m"}),
            "kappa": ("step", np.array([r[1] for r in rows]) / ELL, {"units": "1/m"}),
            "fold_length": ("step", np.array([r[2] for r in rows]) * ELL, {"units": "m"}),
            "converged": ("step", np.array([r[3] for r in rows], dtype=bool), {"units": "1"}),
            "surface_x": (("step", "node"), x, {"units": "m"}),
            "surface_y": (("step", "node"), y, {"units": "m"}),
        },
        attrs={"kind": "furrow", "geometry": "plane", "ell": ELL},
    )


def write_run(tmp_path: Path, ds: xr.Dataset, summary: dict | None = None) -> Path:
    """Write ``ds`` (and ``summary``) as a run directory with the io helpers; return its path."""
    run = tmp_path / "run"
    write_dataset_atomic(run / "branch.nc", ds)
    if summary is not None:
        write_json_atomic(run / "summary.json", summary)
    return run


pytestmark = pytest.mark.usefixtures("raise_on_fp_errors")


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20170404)


@pytest.fixture
def saved_branch(tmp_path, rng) -> xr.Dataset:
    """The noisy synthetic branch, after a round trip through ``branch.nc``."""
    run = write_run(tmp_path, make_branch(rng))
    return read_dataset(run / "branch.nc")


# --------------------------------------------------------------------------------------------------
# curvature divergence, eq. (1)
# --------------------------------------------------------------------------------------------------


def test_curvature_fit_recovers_divergence_law(saved_branch):
    fit = analysis.curvature_fits(saved_branch)
    # The default window is the top decade of kappa: kappa ell in [139, 1389], i.e. d/ell >= 0.581.
    kmax = K / (D_C - D_B) ** 2
    assert fit["kappa_decades"] == pytest.approx(1.0, abs=0.1)
    assert fit["window"][1] == pytest.approx(D_B, abs=1e-12)
    assert fit["window"][0] >= D_C - math.sqrt(K / (kmax / 10.0 ** 1.1))
    assert fit["n_points"] >= 20
    # Monte-Carlo (200 seeds, 1 % kappa noise, 26 points): n free: std(n) = 0.041,
    # std(d_c/ell) = 2.0e-4, std(k)/k = 0.14 (k and n are strongly correlated over one decade);
    # n = 2 fixed: std(k)/k = 0.0058, std(d_c/ell) = 2.9e-5. Tolerances: 4 std.
    assert fit["exponent"] == pytest.approx(2.0, abs=0.16)
    assert fit["d_c"] == pytest.approx(D_C, abs=8e-4)
    assert fit["k"] == pytest.approx(K, rel=0.57)
    assert fit["k_fixed_exponent"] == pytest.approx(K, rel=0.024)
    assert fit["d_c_fixed_exponent"] == pytest.approx(D_C, abs=1.2e-4)
    # The reported errors are consistent with the actual deviation (within 4 sigma) ...
    assert abs(fit["exponent"] - 2.0) < 4 * fit["exponent_err"]
    assert abs(fit["d_c"] - D_C) < 4 * fit["d_c_err"]
    # ... and of the size the Monte-Carlo gives (a factor 2 either way).
    assert 0.020 < fit["exponent_err"] < 0.082
    # The critical point lies beyond the last furrow step: the law diverges there, not before.
    assert fit["d_c"] > fit["window"][1]


def test_curvature_fit_is_exact_without_noise():
    ds = make_branch(np.random.default_rng(1), kappa_noise=0.0, y_noise=0.0)
    fit = analysis.curvature_fits(ds)
    assert fit["exponent"] == pytest.approx(2.0, abs=1e-4)
    assert fit["d_c"] == pytest.approx(D_C, abs=1e-6)
    assert fit["k"] == pytest.approx(K, rel=1e-3)
    assert fit["k_fixed_exponent"] == pytest.approx(K, rel=1e-6)
    assert fit["d_c_fixed_exponent"] == pytest.approx(D_C, abs=1e-8)


def test_window_at_sharp_end_beats_whole_branch():
    """With a correction to scaling, kappa ell = K gap^-2 (1 + gap), the asymptotic window wins.

    In the top decade gap <= 0.019, so the local exponent -dln(kappa)/dln(gap) = 2 - gap/(1 + gap)
    is within 0.02 of 2; over the whole branch (gap up to 0.5) it drifts by up to 0.33.
    """
    ds = make_branch(np.random.default_rng(2), c1=1.0, kappa_noise=0.0, y_noise=0.0)
    sharp = analysis.curvature_fits(ds)
    whole = analysis.curvature_fits(ds, window=(0.0, 1.0))
    assert whole["n_window"] > 2 * sharp["n_window"]
    assert whole["window"][0] == pytest.approx(0.1, abs=1e-12)
    gap_top = D_C - sharp["window"][0]  # the largest gap in the window, 0.019
    assert abs(sharp["exponent"] - 2.0) < 1.5 * gap_top / (1 + gap_top)
    assert abs(whole["exponent"] - 2.0) > 5 * abs(sharp["exponent"] - 2.0)
    assert abs(sharp["d_c"] - D_C) < 1e-4


def test_explicit_window_in_units_of_ell(saved_branch):
    fit = analysis.curvature_fits(saved_branch, window=(0.55, 0.59))
    d_ell = saved_branch["d"].values / ELL
    usable = analysis.usable_steps(saved_branch)
    inside = usable & (d_ell >= 0.55) & (d_ell <= 0.59)
    assert fit["n_window"] == np.count_nonzero(inside)
    assert fit["n_points"] <= fit["n_window"]
    assert fit["window"] == [pytest.approx(d_ell[inside].min()), pytest.approx(d_ell[inside].max())]
    assert fit["d_c_fixed_exponent"] == pytest.approx(D_C, abs=2e-4)


def test_nan_and_unconverged_steps_are_ignored(tmp_path):
    clean = make_branch(np.random.default_rng(3))
    dirty = make_branch(np.random.default_rng(3), junk=True)
    assert dirty.sizes["step"] == clean.sizes["step"] + 2
    dirty = read_dataset(write_run(tmp_path, dirty) / "branch.nc")  # bool flag through NetCDF
    assert np.count_nonzero(~analysis.converged_steps(dirty)) == 1
    # Same physical steps in both branches, so the fits agree to round-off.
    fc, fd = analysis.curvature_fits(clean), analysis.curvature_fits(dirty)
    for key in ("k", "d_c", "exponent", "k_fixed_exponent", "d_c_fixed_exponent", "n_points"):
        assert fd[key] == pytest.approx(fc[key], rel=1e-9), key
    sc, sd = analysis.similarity_fit(clean), analysis.similarity_fit(dirty)
    assert sd["a"] == pytest.approx(sc["a"], rel=1e-9)
    assert sd["kappa_ell_by_profile"] == pytest.approx(sc["kappa_ell_by_profile"], rel=1e-12)
    # The unconverged step's kappa (3x the largest) would otherwise set the window.
    kmax = np.nanmax(dirty["kappa"].values[analysis.usable_steps(dirty)]) * ELL
    assert kmax == pytest.approx(np.nanmax(clean["kappa"].values) * ELL)


def test_unresolved_curvature_is_ignored():
    """The furrow solver flags kappa_resolved = 0 where the tip is under-resolved (kappa a lower
    bound): such steps must not set or enter the window."""
    ds = make_branch(np.random.default_rng(3))
    ref = analysis.curvature_fits(ds)
    flagged = ds.copy(deep=True)
    resolved = np.ones(ds.sizes["step"])
    last = int(np.nanargmax(ds["kappa"].values))
    resolved[last] = 0.0
    flagged["kappa_resolved"] = ("step", resolved, {"units": "1"})
    flagged["kappa"].values[last] *= 0.5  # an under-resolved tip looks blunter than it is
    fit = analysis.curvature_fits(flagged)
    assert fit["window"][1] < ref["window"][1]
    without = ds.isel(step=[i for i in range(ds.sizes["step"]) if i != last])
    assert fit["exponent"] == pytest.approx(analysis.curvature_fits(without)["exponent"], rel=1e-12)


def test_creased_steps_do_not_enter_curvature_fit():
    ds = make_branch(np.random.default_rng(4))
    crease = ds["fold_length"].values > 0
    assert crease.any()
    # Even a (spurious) finite kappa on a creased step is not used.
    ds["kappa"].values[crease] = 1e6 / ELL
    fit = analysis.curvature_fits(ds)
    assert fit["window"][1] == pytest.approx(D_B, abs=1e-12)
    assert fit["exponent"] == pytest.approx(2.0, abs=0.15)


def test_too_few_points_give_nans_not_errors():
    ds = make_branch(np.random.default_rng(5), n_furrow=3, crease=False)
    fit = analysis.curvature_fits(ds)
    assert fit["n_window"] == 3 and fit["n_points"] == 0
    for key in ("k", "k_err", "d_c", "d_c_err", "exponent", "exponent_err", "k_fixed_exponent",
                "d_c_fixed_exponent"):
        assert math.isnan(fit[key]), key
    empty = analysis.curvature_fits(ds, window=(0.9, 1.0))
    assert empty["n_points"] == 0 and math.isnan(empty["k"])


# --------------------------------------------------------------------------------------------------
# similarity collapse, eqs. (3)-(4)
# --------------------------------------------------------------------------------------------------


def test_similarity_fit_recovers_opening_parameter(saved_branch):
    fit = analysis.similarity_fit(saved_branch)
    assert fit["n_profiles"] == 8
    kappas = np.array(fit["kappa_ell_by_profile"])
    # Spread over the sharp end (top decade), increasing, the sharpest step included.
    assert np.all(np.diff(kappas) > 0)
    assert kappas.max() / kappas.min() > 10 ** 0.8
    assert kappas.max() == pytest.approx(K / (D_C - D_B) ** 2, rel=4 * KAPPA_NOISE)
    # Monte-Carlo (200 seeds; 1 % kappa noise, 1e-4 ell profile noise): std(a)/a = 0.0020.
    assert fit["a"] == pytest.approx(A, rel=0.008)
    # The fit's own a_err takes kappa as exact (7x too small here: 3.4e-4); the profile-to-profile
    # scatter carries the kappa errors: Monte-Carlo mean 0.0023 (std 0.0006) against std(a) 0.0024.
    assert fit["a_err"] < fit["a_err_profiles"]
    assert 0.0010 < fit["a_err_profiles"] < 0.0050
    assert abs(fit["a"] - A) < 4 * fit["a_err_profiles"]
    # The residual is the noise: 1e-4 ell * (kappa ell)^(1/2) = 0.0012-0.0037 of profile noise, plus
    # 1 % kappa noise mis-scaling eta by 0.5 %. Monte-Carlo: rms 0.0028 +- 0.0002.
    assert 0.0012 < fit["residual"] < 0.0035
    # Every point of every profile lies in the stated cusp window.
    assert fit["xi_max"] == analysis.XI_MAX and fit["x_max"] == analysis.X_MAX


def test_similarity_fit_exact_without_noise():
    ds = make_branch(np.random.default_rng(6), kappa_noise=0.0, y_noise=0.0)
    fit = analysis.similarity_fit(ds)
    assert fit["a"] == pytest.approx(A, rel=1e-5)
    assert fit["residual"] < 1e-6
    assert max(fit["residual_by_profile"]) < 1e-6


def test_collapse_improves_as_kappa_grows():
    """With the next order of the tip expansion, y = s^2/2 + b4 s^4, the misfit fades as kappa^-1/2.

    In similarity variables s = kappa^(-1/4) sigma, so eta = sigma^2/2 + b4 kappa^(-1/2) sigma^4: at
    fixed xi the deviation from Phi scales as kappa^(-1/2) (the tip curvature itself is unchanged).
    """
    ds = make_branch(np.random.default_rng(7), b4=0.05, kappa_noise=0.0, y_noise=1e-6)
    fit = analysis.similarity_fit(ds)
    kap = np.array(fit["kappa_ell_by_profile"])
    # Each profile's own opening converges to the asymptotic A as kappa^(-1/2).
    dev = np.abs(np.array(fit["a_by_profile"]) - A)
    assert np.all(np.diff(dev) < 0)
    assert np.polyfit(np.log(kap), np.log(dev), 1)[0] == pytest.approx(-0.5, abs=0.1)
    # Against the common a the bluntest profile is the worst collapsed, by far ...
    res = np.array(fit["residual_by_profile"])
    assert res[0] == res.max() and res[0] > 1.5 * np.median(res)
    # ... and the common a is a compromise between the profiles' own values.
    assert min(fit["a_by_profile"]) < fit["a"] < max(fit["a_by_profile"])
    # Without the correction the same profiles collapse to round-off.
    exact = analysis.similarity_fit(make_branch(np.random.default_rng(7), kappa_noise=0.0,
                                                y_noise=0.0))
    assert max(exact["residual_by_profile"]) < 1e-3 * res.min()


def test_similarity_window_keeps_local_cusp_region():
    ds = make_branch(np.random.default_rng(8), kappa_noise=0.0, y_noise=0.0)
    step = int(analysis.profile_steps(ds, 8)[0])
    kappa_ell = float(ds["kappa"].values[step]) * ELL
    x, y = analysis.tip_profile(ds, step)
    assert x[0] == 0.0 and y[0] == pytest.approx(0.0, abs=1e-12)  # measured from the tip
    xw, yw = analysis.similarity_window(x, y, kappa_ell, xi_max=3.0, x_max=0.01)
    assert np.all(xw * kappa_ell ** 0.75 <= 3.0) and np.all(xw <= 0.01)
    assert xw.size < x.size
    # Inside the window the rescaled profile is Phi, eq. (4).
    eta = yw * kappa_ell ** 0.5
    assert np.max(np.abs(eta - similarity_function(xw * kappa_ell ** 0.75, A))) < 1e-9


def test_no_profiles_give_nans():
    ds = make_branch(np.random.default_rng(9), crease=False).drop_vars(["surface_x", "surface_y"])
    fit = analysis.similarity_fit(ds)
    assert math.isnan(fit["a"]) and fit["n_profiles"] == 0 and fit["residual_by_profile"] == []


# --------------------------------------------------------------------------------------------------
# fold length, eq. (2), and the whole analysis
# --------------------------------------------------------------------------------------------------


def test_analyse_branch_fits_everything_and_is_json_ready(saved_branch, tmp_path):
    fits = analysis.analyse_branch(saved_branch)
    assert set(fits) == {"curvature", "similarity", "fold_length"}
    fold = fits["fold_length"]
    assert fold["n_points"] == 18
    # Monte-Carlo (200 seeds, 1e-3 ell noise on L): std(c) = 0.0016, std(d0/ell) = 5.6e-4.
    assert fold["c"] == pytest.approx(C_FOLD, abs=0.0063)
    assert fold["d0"] == pytest.approx(D0, abs=2.3e-3)
    assert fold["d0"] < fold["window"][0]  # the fold vanishes below the last creased step
    write_json_atomic(tmp_path / "summary.json", {"fits": fits})
    assert (tmp_path / "summary.json").stat().st_size > 0


def test_no_fold_length_fit_on_a_pure_furrow():
    fits = analysis.analyse_branch(make_branch(np.random.default_rng(10), crease=False))
    assert "fold_length" not in fits
    assert fits["curvature"]["exponent"] == pytest.approx(2.0, abs=0.15)


def test_missing_ell_is_a_config_error():
    ds = make_branch(np.random.default_rng(11), crease=False)
    del ds.attrs["ell"]
    with pytest.raises(ConfigError, match="ell"):
        analysis.curvature_fits(ds)


# --------------------------------------------------------------------------------------------------
# tip-stretch law (beyond the paper)
# --------------------------------------------------------------------------------------------------


def _with_tip_stretch(ds: xr.Dataset, c: float = 3.4, lam_star: float = 0.45) -> xr.Dataset:
    """The synthetic furrow with the tip stretch that the law ``(kappa ell)^-1/2 = c (lam - lam_*)``
    assigns to its curvature, except on the blunt steps (kappa ell < 1), where it is set off the law."""
    k_ell = ds["kappa"].values * ELL
    lam = lam_star + k_ell ** -0.5 / c
    lam = np.where(k_ell < 1.0, lam + 0.2, lam)  # the law is asymptotic: blunt steps must not enter
    return ds.assign(tip_stretch=("step", lam, {"units": "1"}))


@pytest.mark.parametrize("geometry, biot", [("plane", 0.5436890), ("axisym", 0.6661423)])
def test_tip_stretch_fit_recovers_the_law_on_the_sharp_steps(geometry, biot, tmp_path):
    ds = _with_tip_stretch(make_branch(np.random.default_rng(12), crease=False, kappa_noise=0.0))
    ds.attrs["geometry"] = geometry
    ds = read_dataset(write_run(tmp_path, ds) / "branch.nc")
    fit = analysis.tip_stretch_fit(ds)
    k_ell = ds["kappa"].values * ELL
    assert fit["n_points"] == int(np.count_nonzero(k_ell >= 1.0)) > 10
    assert fit["c"] == pytest.approx(3.4, rel=1e-9)
    assert fit["lambda_star"] == pytest.approx(0.45, abs=1e-9)
    assert fit["biot_stretch"] == pytest.approx(biot, abs=1e-6)
    assert fit["kappa_ell_at_biot"] == pytest.approx((3.4 * (fit["biot_stretch"] - 0.45)) ** -2, rel=1e-8)
    assert fit["tip_stretch_at_100"] == pytest.approx(0.45 + 0.1 / 3.4, rel=1e-9)
    assert fit["final_kappa_ell"] == pytest.approx(np.max(k_ell))
    assert "tip_stretch" in analysis.analyse_branch(ds)


def test_no_tip_stretch_fit_without_the_tip_stretch():
    ds = make_branch(np.random.default_rng(13), crease=False)  # an experiment: no material coordinates
    assert analysis.tip_stretch_fit(ds) is None
    assert "tip_stretch" not in analysis.analyse_branch(ds)


# --------------------------------------------------------------------------------------------------
# the branch beyond a minimum of V (--follow-unstable)
# --------------------------------------------------------------------------------------------------

A_RETURN = 0.3  # opening of the synthetic profiles beyond the minimum of V (not the furrow's A)


def _with_return_branch(ds: xr.Dataset, flagged: bool = True) -> xr.Dataset:
    """The furrow followed past a minimum of V: d turns back from D_B while kappa keeps growing (x10),
    the profiles cusp curves of another opening; flagged ``past_volume_minimum`` like the solver's."""
    d_ell = np.linspace(D_B - 0.002, D_B - 0.02, 10)
    k_ell = float(furrow_kappa_ell(np.array(D_B))) * np.geomspace(1.2, 12.0, d_ell.size)
    xy = [cusp_curve(S_NODES, k ** -0.5, A_RETURN) for k in k_ell]
    x = np.array([np.asarray(p[0], float) for p in xy]) * ELL
    y = np.array([np.asarray(p[1], float) for p in xy]) * ELL - d_ell[:, None] * ELL
    extra = xr.Dataset({
        "d": ("step", d_ell * ELL), "kappa": ("step", k_ell / ELL),
        "fold_length": ("step", np.zeros(d_ell.size)), "converged": ("step", np.ones(d_ell.size, bool)),
        "surface_x": (("step", "node"), x), "surface_y": (("step", "node"), y)})
    out = xr.concat([ds, extra], dim="step", data_vars="all")
    past = np.r_[np.zeros(ds.sizes["step"]), np.full(d_ell.size, 1.0 if flagged else 0.0)]
    out["past_volume_minimum"] = ("step", past, {"units": "1"})
    for name in ds.data_vars:
        out[name].attrs = ds[name].attrs
    out.attrs = ds.attrs
    return out


def test_steps_beyond_the_volume_minimum_are_fitted_apart(tmp_path):
    clean = make_branch(np.random.default_rng(21), crease=False)
    ds = read_dataset(write_run(tmp_path, _with_return_branch(clean)) / "branch.nc")
    past = analysis.beyond_volume_minimum(ds)
    assert past.sum() == 10 and not past[: clean.sizes["step"]].any()
    assert not (analysis.usable_steps(ds) & past).any()
    assert (analysis.usable_steps(ds, include_unstable=True) & past).sum() == 10
    # the laws of the paper see the stable furrow only: the same fits as without the return branch
    ref_c, fit_c = analysis.curvature_fits(clean), analysis.curvature_fits(ds)
    assert fit_c["exponent"] == pytest.approx(ref_c["exponent"], rel=1e-12)
    assert fit_c["window"][1] == pytest.approx(D_B, abs=1e-12)
    assert analysis.similarity_fit(ds)["a"] == pytest.approx(analysis.similarity_fit(clean)["a"], rel=1e-12)
    # ... and the return branch is summarised on its own, with its own opening
    beyond = analysis.analyse_branch(ds)["beyond_volume_minimum"]
    assert beyond["n_steps"] == 10
    assert beyond["kappa_ell_max"] == pytest.approx(12.0 * float(furrow_kappa_ell(np.array(D_B))), rel=1e-12)
    assert beyond["d_over_ell_max"] == pytest.approx(D_B - 0.002, abs=1e-12)
    assert beyond["d_over_ell_final"] == pytest.approx(D_B - 0.02, abs=1e-12)
    assert beyond["similarity"]["a"] == pytest.approx(A_RETURN, rel=1e-6)
    assert "beyond_volume_minimum" not in analysis.analyse_branch(clean)
    # unflagged, the same steps would corrupt the divergence fit: the flag is what keeps it clean
    mixed = analysis.curvature_fits(_with_return_branch(clean, flagged=False))
    assert abs(mixed["exponent"] - ref_c["exponent"]) > 0.3
