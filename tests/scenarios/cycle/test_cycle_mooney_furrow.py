"""The Mooney-Rivlin furrow of the default cycle ends by its tip creasing, not by a solver failure.

In plane strain Mooney-Rivlin is neo-Hookean up to the discrete C2 (J - 1)^2. Past the creasing threshold
of a flat surface its tip-controlled furrow turns in the control (the stretch next to the tip stops
falling while d still grows: the tip creases at the scale of its elements), where Newton stalls at every
step (docs/materials.md, "The cycle"). The furrow run names that stall ``surface_folding`` at the axis,
and the cycle ends its stable furrow at the last state before it. Run as ``crease cycle`` runs its
furrow (``CycleRun._furrow``), on the default furrow mesh.
"""

import pytest

from crease.geometry.inclusion import inclusion_mesh
from crease.scenarios.block.config import VANISHING_STRETCH
from crease.scenarios.cycle.config import CycleConfig
from crease.scenarios.cycle.job import DRAINED, CycleRun
from crease.scenarios.furrow.branch import MIN_DET_F, TIP_TURN_FRACTION, FurrowBranch
from crease.scenarios.furrow.model import InclusionModel

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def furrow():
    cfg = CycleConfig.with_overrides(material="mooney-rivlin", mooney_fraction=0.2)
    mesh = inclusion_mesh(cfg.domain, tip_size=cfg.tip_size, surface_size=cfg.surface_size,
                          refine_width=cfg.refine_width, order=2)
    model = InclusionModel(mesh=mesh, domain=cfg.domain, geometry="plane", wall_tension=cfg.wall_tension_nd,
                           material=cfg.gel)
    branch = FurrowBranch(model, final_volume=DRAINED, max_curvature=1e4, initial_step=min(0.02, cfg.max_step),
                          max_step=cfg.max_step, min_step=1e-6, max_steps=500, control="tip",
                          stop_at_volume_minimum=True)
    recs = [branch.observe(0, 1.0, 0)]
    end = branch.run(prev=recs[0], on_step=recs.append)
    return branch, recs, end


def test_the_stall_is_the_tip_control_turning_beyond_the_creasing_threshold(furrow):
    branch, recs, end = furrow
    assert end.reason == "surface_folding", end.message
    assert end.where[0] == 0.0  # at the axis: the tip
    last = recs[-1]
    assert end.details["last_unfolded_step"] == last.step
    # d still grows as V falls (no limit point of V or d), the control no longer follows it
    assert end.details["dd_dvolume"] < 0
    assert abs(end.details["dcontrol_dd"]) < TIP_TURN_FRACTION * branch._slope0
    # beyond the flat surface's creasing threshold, with no inverted element (not a fold the monitors see)
    assert last.tip_stretch < VANISHING_STRETCH
    assert last.min_det_F > MIN_DET_F
    # V still falls: the furrow has not reached its minimum of V
    assert all(b.volume_fraction < a.volume_fraction for a, b in zip(recs, recs[1:]))


def test_the_cycle_ends_its_stable_furrow_at_the_last_state(furrow):
    _, recs, end = furrow
    k = CycleRun._last_unfolded(end, recs)
    assert k == len(recs) - 1
    assert CycleRun._tip_creased(end, recs[k])
