"""Particle location, linking, displacement field and fold length against synthetic creases.

The synthetic crease (crease.experiment.synthetic.CreaseField) is the paper's fold solution (SP) about the
fold tip, with the cusp opening as (y - y_C)^(3/2) above the end C of the contact; particles are
Gaussian spots (sigma 1.1 px, spacing 7 px, SNR 20). The issue asks for L within 5 % for L >= 20 px.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

from crease.experiment.images import open_sequence
from crease.experiment.particles import ParticleOptions, measure_fold, pairs, track_particles
from crease.experiment.synthetic import CreaseField, crease_sequence, seed_particles, \
    write_particle_sequence

FIELD = dict(opening=0.06, depth=60.0, rho1=100.0, rho2=300.0)
L_VALUES = [20.0, 25.0, 30.0, 35.0, 40.0]


@pytest.fixture(scope="module")
def crease_images(tmp_path_factory):
    out = tmp_path_factory.mktemp("particles")
    fields = crease_sequence(L_VALUES, n_ramp=40, **FIELD)
    target = write_particle_sequence(out, fields, shape=(256, 256), spacing=7.0, snr=20.0, seed=3)
    return target, json.loads((out / "truth.json").read_text()), xr.open_dataset(out / "truth.nc").load()


@pytest.fixture(scope="module")
def tracked(crease_images):
    target, truth, _ = crease_images
    return track_particles(open_sequence(target), opts=ParticleOptions())


def test_fold_length_within_five_percent(crease_images, tracked):
    _, truth, _ = crease_images
    checked = 0
    for i, m in enumerate(tracked.folds):
        L_true = truth["frames"][i]["L_px"]
        if L_true >= 20:
            assert m is not None and m.ok and m.folded, m
            assert abs(m.L_px / L_true - 1) < 0.05, (i, m.L_px, L_true)
            assert abs(m.tip[1] + truth["frames"][i]["tip_row"]) < 0.5  # T, y = -row
            checked += 1
    assert checked == len(L_VALUES)
    # before any deformation there is no fold
    assert tracked.folds[0].ok and tracked.folds[0].L_px == 0.0


def test_tracks_and_displacements_follow_the_truth(crease_images, tracked):
    _, truth, tr = crease_images
    last = len(truth["frames"]) - 1
    ids, P, p = pairs(tracked.tracks, last, 0)
    assert len(ids) > 500
    # every linked trajectory ends where its reference particle was moved to
    true_ref = np.column_stack([tr["col"].values[0], tr["row"].values[0]])
    true_cur = np.column_stack([tr["col"].values[last], tr["row"].values[last]])
    from scipy.spatial import cKDTree

    dist, j = cKDTree(true_ref).query(P)
    good = dist < 1.0
    assert good.mean() > 0.95
    err = np.hypot(*(p[good] - true_cur[j[good]]).T)
    assert np.median(err) < 0.3
    assert np.mean(err > 2.0) < 0.06  # mislinked trajectories are rare (the fits are robust to them)


def test_measure_fold_on_exact_positions(rng):
    """The estimator alone (no images): sub-pixel, also if the cusp opening decays off the axis."""
    for decay in (np.inf, 30.0):
        for L in (10.0, 30.0):
            f = CreaseField(L=L, opening_decay=decay, **FIELD)
            X, Y = seed_particles(0, 0, spacing=7, rng=rng, x_range=(-200, 200), y_range=(-250, 0))
            x, y = f(X, Y)
            noise = lambda n: rng.normal(0, 0.05, n)  # noqa: E731
            P = np.column_stack([X + noise(X.size), -(Y + noise(X.size))])  # (col, row), O at (0, 0)
            p = np.column_stack([x + noise(X.size), -(y + noise(X.size))])
            m = measure_fold(P, p)
            assert m.ok and m.folded
            assert abs(m.L_px - L) < 1.0
            assert abs(m.tip[1] + f.depth) < 0.1 and abs(m.origin[1]) < 0.1


def test_open_wedge_has_no_long_fold(rng):
    X, Y = seed_particles(0, 0, spacing=7, rng=rng, x_range=(-200, 200), y_range=(-250, 0))
    for t in (0.0, 0.3):
        x, y = CreaseField(L=30.0, t=t, **FIELD)(X, Y)
        m = measure_fold(np.column_stack([X, -Y]), np.column_stack([x, -y]))
        assert not (m.ok and m.L_px > 3.0)


def test_field_from_samples_reproduces_the_field(rng):
    """A simulated displacement field given at nodes (here the analytic crease sampled on a grid)."""
    from crease.experiment.synthetic import field_from_samples

    f = CreaseField(L=25.0, **FIELD)
    Xg, Yg = np.meshgrid(np.linspace(-150, 150, 151), np.linspace(-200, -40, 81))
    x, y = f(Xg, Yg)
    g = field_from_samples(Xg, Yg, x - Xg, y - Yg)
    Xq, Yq = rng.uniform(-100, 100, 200), rng.uniform(-150, -60, 200)
    xq, yq = g(Xq, Yq)
    xe, ye = f(Xq, Yq)
    assert np.nanmax(np.hypot(xq - xe, yq - ye)) < 0.2
