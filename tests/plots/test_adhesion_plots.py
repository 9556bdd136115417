"""The adhesion figure reads a fold study's study.nc and shows its points: every crease in (a), the
shift of the compression in (b), the fold-length law of the crease without adhesion."""

import numpy as np
import pytest
import xarray as xr

from crease import io
from crease.plots.adhesion import build_adhesion_figure
from crease.study.config import Study
from crease.study.runner import PointState
from tests.plots.figure_checks import check_layout, legend_texts, write_study

LAMBDA_0, C = 0.6474, 0.29
X = np.logspace(-3, 0.5, 30)  # x / X_C above C


def _branch(path, L: float, power: float) -> None:
    """A one-step branch.nc (H = mu = 1) whose surface above C is y = X_C (x / X_C)^power."""
    from crease.analysis.block import LENGTHS, STRESSES

    xc = L
    data = {name: (("step",), [L]) for name in (*LENGTHS, *STRESSES, "energy", "energy_difference",
                                                "edge_intensity") if name not in ("profile_x", "profile_y")}
    data["fold_reference_length"] = (("step",), [xc])
    data["profile_x"] = (("step", "profile"), [xc * X])
    data["profile_y"] = (("step", "profile"), [xc * X**power])
    path.mkdir(parents=True)
    io.write_dataset_atomic(path / "branch.nc", xr.Dataset(data, attrs={"H": 1.0, "mu": 1.0}))


@pytest.fixture
def study_dir(tmp_path):
    """A study of the law lambda = lambda_0 - (L/c)^2 + 0.1 sqrt(w / L) H (one point failed)."""
    study = Study.from_dict({"scenario": "fold", "parameters": {"adhesion": [0.0, 1e-4, 1e-3],
                                                                 "fold-length": [0.003, 0.006, 0.012, 0.024]}})
    states, summaries = [], {}
    for p in study.points():
        w, L = p.values["adhesion"], p.values["fold_length"]
        failed = w == 1e-3 and L == 0.003
        states.append(PointState(point=p, path=tmp_path / p.name, status="failed" if failed else "done"))
        if not failed:
            summaries[p.name] = {"stretch": LAMBDA_0 - (L / C) ** 2 + 0.1 * np.sqrt(w / L), "fold_length": L}
            if L == 0.012:
                _branch(tmp_path / "points" / p.name, L, 2 / 3 if w == 0 else 2.0)
    return write_study(tmp_path, study, states, summaries)


def test_figure_shows_every_crease_and_the_shift(study_dir):
    fig = build_adhesion_figure(study_dir)
    check_layout(fig)
    ax, bx, cx = fig.axes
    lines = [ln for ln in ax.lines if ln.get_marker() == "o"]
    assert [len(ln.get_xdata()) for ln in lines] == [4, 4, 3]  # the failed point is not drawn
    for ln in lines:
        lam, L = ln.get_xdata(), ln.get_ydata()
        w = 0.0 if "no adhesion" in ln.get_label() else float(ln.get_label().split()[2])
        assert lam == pytest.approx(LAMBDA_0 - (L / C) ** 2 + 0.1 * np.sqrt(w / L))
    shifts = [ln for ln in bx.lines]
    assert len(shifts) == 2
    for ln, w in zip(shifts, (1e-4, 1e-3)):
        assert ln.get_ydata() == pytest.approx(0.1 * np.sqrt(w / ln.get_xdata()))
    # (c) the middle fold length's profiles above C, in units of X_C, as saved (x < X_C)
    data = [ln for ln in cx.lines if ln.get_marker() == "."]
    assert len(data) == 3
    for ln, power in zip(data, (2 / 3, 2, 2)):
        assert ln.get_xdata() == pytest.approx(X[X < 1])
        assert ln.get_ydata() == pytest.approx(X[X < 1] ** power)
    law = [t for t in legend_texts(fig) if t.startswith("L = ")]
    assert law and "lambda_0 = 0.6474" in law[0]
