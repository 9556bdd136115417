"""``crease bend`` end to end on a short branch: the crease strain, its convergence on two meshes, the
2/3 cusp of the bent crease, the run directory and the figure."""

import json

import pytest

from crease.scenarios.bend.config import BendConfig
from crease.scenarios.bend.job import run_bend

#: the face strain of one crease on the branch's mesh and on the refined one agree to this (H = 1)
MESH_BOUND = 2e-4


@pytest.fixture(scope="module")
def bend_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("bend") / "run"
    return out, run_bend(BendConfig(fold_lengths=(0.012, 0.005, 4)), out, threads=2)


@pytest.mark.slow
def test_crease_strain_is_converged_on_two_meshes(bend_run):
    _, s = bend_run
    conv = s["mesh_convergence"]
    assert conv["dofs"][1] > conv["dofs"][0]
    assert abs(conv["difference"]) < MESH_BOUND
    # the crease strain is that of a crease on a compressed face: near the block's 1 - lambda_0
    assert s["crease_strain"] == pytest.approx(1 - 0.6474, abs=0.01)


@pytest.mark.slow
def test_bent_crease_has_the_two_thirds_cusp(bend_run):
    _, s = bend_run
    cusp = s["fits"]["cusp"]
    assert cusp["exponent"] == pytest.approx(2.0 / 3.0, rel=0.01)
    assert cusp["decades"] >= 2.0


@pytest.mark.slow
def test_run_directory_and_figure(bend_run):
    out, s = bend_run
    assert json.loads((out / "summary.json").read_text()) == json.loads(json.dumps(s))
    assert (out / "figures" / "bend.png").stat().st_size > 10_000
    assert s["contact"]["max_penetration"] < 1e-12
    assert all(e < 0 for e in s["branch"]["energy_difference"])
