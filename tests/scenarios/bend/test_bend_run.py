"""``crease bend`` end to end: the default run (four bent creases of L = 0.012-0.005 H, the last refined to
1e-4 X_C at C and T) and the same branch on a second mesh, both from one seeded crease.

The second mesh is the coarser one: its surface layer, fold and bulk elements are 1.4 times as large
(C and T as the branch's: 1e-2 and 1e-3 X_C); the crease strain of each branch is extrapolated to L -> 0.
"""

import json
from dataclasses import replace

import numpy as np
import pytest

from crease.analysis.bend import crease_strain_fit
from crease.geometry.block import BlockDomain
from crease.scenarios.bend.config import BendConfig
from crease.scenarios.bend.job import SEED_PATH, SEED_REFERENCE_LENGTH, bent_branch, run_bend
from crease.scenarios.bend.model import BendModel
from crease.scenarios.block.model import solve_crease

#: the second mesh's element sizes against the default's (C and T kept)
SECOND_MESH_SCALE = 1.4
#: |crease strain (second mesh) - crease strain (default mesh)| stays below this (measured: docs/bend.md)
STRAIN_BOUND = 1e-4
#: the last crease's face strain on the branch's mesh and refined at C and T agree to this
REFINED_BOUND = 1e-4


@pytest.fixture(scope="module")
def seed():
    cfg = BendConfig()
    return solve_crease(SEED_REFERENCE_LENGTH, domain=BlockDomain(half_width=cfg.half_length, depth=1.0),
                        model_class=BendModel, grading=cfg.grading(), **SEED_PATH)


@pytest.fixture(scope="module")
def bend_run(tmp_path_factory, seed):
    import crease.scenarios.bend.job as bj

    out = tmp_path_factory.mktemp("bend") / "run"
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(bj, "solve_crease", lambda *a, **k: seed)
        summary = run_bend(BendConfig(), out, threads=2)
    return out, summary


@pytest.fixture(scope="module")
def second_mesh(seed):
    cfg = BendConfig()
    grading = replace(BendConfig(mesh_scale=SECOND_MESH_SCALE).grading(), tip_size=seed.mesh_options.tip_size,
                      cusp_size=seed.mesh_options.cusp_size)
    coarse = seed.carried_to(mesh_options=grading)
    a, b, n = cfg.fold_lengths
    records = [r for _, r in bent_branch(coarse, [float(v) for v in np.geomspace(a, b, int(n))])]
    return crease_strain_fit([r["fold_length"] for r in records], [r["face_strain"] for r in records]), records


@pytest.mark.slow
def test_crease_strain_is_converged_on_two_meshes(bend_run, second_mesh):
    _, s = bend_run
    coarse, records = second_mesh
    default = s["fits"]["crease_strain"]
    assert default["crease_strain"] is not None and coarse["crease_strain"] is not None, (default, coarse)
    assert s["mesh"]["branch_dofs"][-1] > 1.4 * records[-1]["dofs"]
    assert abs(coarse["crease_strain"] - default["crease_strain"]) < STRAIN_BOUND
    # the crease first appears where the compressed block's does: 1 - lambda_0 = 0.3526
    assert s["crease_strain"] == pytest.approx(1 - 0.6474, abs=2e-3)
    assert abs(s["mesh_convergence"]["difference"]) < REFINED_BOUND


@pytest.mark.slow
def test_bent_crease_has_the_two_thirds_cusp(bend_run):
    _, s = bend_run
    cusp = s["fits"]["cusp"]
    assert cusp["exponent"] == pytest.approx(2.0 / 3.0, rel=0.01)
    assert cusp["decades"] >= 2.5


@pytest.mark.slow
def test_run_directory_and_figure(bend_run):
    out, s = bend_run
    assert json.loads((out / "summary.json").read_text()) == json.loads(json.dumps(s))
    assert (out / "figures" / "bend.png").stat().st_size > 10_000
    assert (out / "fields" / "crease.pvd").exists()
    assert all(e < 0 for e in s["branch"]["energy_difference"])
    # the branch is ordered and the shorter fold needs the smaller face strain
    assert np.all(np.diff(s["branch"]["face_strain"]) < 0)
