"""The parameter-map figure reads a cycle study's study.nc and shows, against R/ell, the numbers of the
points whose loop closed; the others are named in the legend with their stop reason."""

import numpy as np
import pytest

from crease.plots.parameter_map import build_parameter_map_figure
from crease.study.config import Study
from crease.study.runner import PointState
from tests.plots.figure_checks import check_layout, legend_texts, write_study

GAP = 2.4


@pytest.fixture
def study_dir(tmp_path):
    """Three closed loops (R/ell = 1.5, 2, 3), one furrow that failed, one point not run."""
    study = Study.from_dict({"scenario": "cycle", "parameters": {"gap": GAP},
                             "points": [{"radius": r} for r in (2.4, 3.6, 4.8, 7.2, 9.6)]})
    states, summaries = [], {}
    for p in study.points():
        r = p.values["radius"] / GAP
        status = "pending" if r > 3.5 else "done"
        states.append(PointState(point=p, path=tmp_path / p.name, status=status))
        if status != "done":
            continue
        if r < 1.2:
            summaries[p.name] = {"stop_reason": "solver_failure", "transition": {}}
            continue
        summaries[p.name] = {"stop_reason": "complete", "transition": {
            "d_b": 0.6 * r, "d_maxwell": 0.5 * r, "d0": 0.5 * r, "fold_length_at_db": 0.01 * r,
            "tip_radius_jump_at_d0": 0.4 + 0.01 * r,
            "crease_at_db": {"cusp_exponent": 0.667, "traction_exponent": 0.505}}}
    return write_study(tmp_path, study, states, summaries)


def test_figure_shows_the_closed_loops_and_names_the_others(study_dir):
    fig = build_parameter_map_figure(study_dir)
    check_layout(fig)
    ax, bx, cx = fig.axes
    closed = np.array([1.5, 2.0, 3.0])
    series = {ln.get_label(): ln for a in (ax, bx, cx) for ln in a.lines if ln.get_label()[0] != "_"}
    for label, law in (("d_b: the stable furrow ends", 0.6 * closed), ("d0: the fold vanishes", 0.5 * closed),
                       ("fold length at d_b", 0.01 * closed), ("cusp exponent", 0 * closed + 0.667)):
        assert series[label].get_xdata() == pytest.approx(closed)
        assert series[label].get_ydata() == pytest.approx(law)
    texts = legend_texts(fig)
    assert any("R/ell = 1: not determined (solver_failure)" in t for t in texts)
    assert any("R/ell = 4: not determined (pending)" in t for t in texts)
