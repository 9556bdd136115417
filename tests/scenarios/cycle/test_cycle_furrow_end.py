"""The end of the cycle's stable furrow by its tip creasing: a fold at the axis with the tip compressed
beyond the flat surface's creasing threshold ends it, a fold elsewhere or at a less compressed tip not."""

from types import SimpleNamespace

import pytest

from crease.fe.continuation import StopInfo
from crease.scenarios.block.config import VANISHING_STRETCH
from crease.scenarios.cycle.config import TIP_FOLD
from crease.scenarios.cycle.job import CycleRun


def _end(reason, x):
    return StopInfo(reason, "", (x, 6.0))


@pytest.mark.parametrize("reason, x, stretch, creased", [
    ("surface_folding", 1e-4, 0.58, True),  # the whole-disc inclusion of R/ell = 2 (docs/study.md)
    ("surface_folding", 1e-4, 0.83, False),  # a tip still far from the threshold: the mesh fails
    ("surface_folding", 2 * TIP_FOLD, 0.58, False),  # a fold off the axis
    ("wall_instability", 1e-4, 0.58, False),
    ("surface_folding", 1e-4, VANISHING_STRETCH + 1e-6, False),
])
def test_tip_creased(reason, x, stretch, creased):
    assert CycleRun._tip_creased(_end(reason, x), SimpleNamespace(tip_stretch=stretch)) is creased


def test_no_state_before_the_fold():
    assert not CycleRun._tip_creased(_end("surface_folding", 1e-4), None)


def test_the_last_unfolded_state_of_a_stall_is_the_last_state():
    """A fold found by a stall beyond the last state (tip control turning) ends the furrow at that state;
    a fold found at an accepted state ends it at the state before."""
    recs = [SimpleNamespace(step=i, tip_stretch=0.6) for i in range(4)]
    stall = StopInfo("surface_folding", "", (0.0, 6.0), {"last_unfolded_step": 3})
    assert CycleRun._last_unfolded(stall, recs) == 3
    assert CycleRun._last_unfolded(_end("surface_folding", 1e-4), recs) == 2
    assert CycleRun._last_unfolded(_end("surface_folding", 1e-4), recs[:1]) is None
