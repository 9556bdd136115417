"""A crease that fails on the deflation beyond V_b ends that deflation, not the loop: the re-inflation goes on
from the last crease recorded, and a resume from the rewritten checkpoint step does the same. Failures of
the other crease phases still end the run (``crease_failure``). No FE solve: the creases are stand-ins on
the fold-length law V/V0 = 0.6 - 10 X_C^2."""

from types import SimpleNamespace

import numpy as np
import pytest

import crease.geometry.inclusion as inclusion
import crease.scenarios.furrow.crease as furrow_crease
import crease.scenarios.furrow.model as furrow_model
from crease import io
from crease.errors import ConvergenceError
from crease.geometry.grading import FoldGrading, quantized_length
from crease.job import Checkpoint
from crease.scenarios.cycle import job as cycle_job
from crease.scenarios.cycle import stages
from crease.scenarios.cycle.config import CycleConfig
from crease.scenarios.cycle.job import CycleRun
from crease.scenarios.cycle.stages import CreaseBranch, CycleRecord

XC_JUMP = 0.05  # X_C of the crease at V_b (ell)


class Interrupted(Exception):
    """Stands for a kill: not a ConvergenceError, so nothing catches it."""


class Volume:
    def __init__(self, v=0.0):
        self.v = v

    def Get(self):
        return self.v

    def Set(self, v):
        self.v = float(v)


class FakeCrease:
    """An InclusionCrease as far as the cycle uses it; ``rules`` decides which X_C fail (class-wide, as a
    resumed run rebuilds its crease through the constructor)."""

    rules: dict = {}
    solved: list = []  # X_C of every crease that converged

    def __init__(self, domain, xc, grading=None, **kw):
        self.fold_reference_length = xc
        self.mesh_options = grading or FoldGrading()
        self.ndof = 2
        self.vec = np.zeros(2)
        self.model = SimpleNamespace(v_target=Volume(0.6 - 10 * xc**2))

    @property
    def volume_fraction(self):
        return self.model.v_target.Get()

    @property
    def fold_length(self):
        return self.fold_reference_length / 3

    def carried_to(self, xc, volume_guess=None):
        grow = xc > self.fold_reference_length
        if grow and xc > self.rules.get("deflate_above", np.inf) or not grow and self.rules.get("inflate_fails"):
            raise ConvergenceError(f"the crease of X_C = {xc:.6g} ell did not converge on 2 meshes (fold solve)")
        if not grow and self.rules.pop("interrupt_inflate", False):
            raise Interrupted
        FakeCrease.solved.append(xc)
        new = FakeCrease(None, xc, self.mesh_options)
        new.vec[:] = xc
        return new


def fake_record(step, crease, direction):
    return CycleRecord(step=step, branch="crease", direction=direction, volume_fraction=crease.volume_fraction,
                       pressure=0.0, d=1.0 + crease.fold_reference_length, energy=0.0,
                       fold_length=crease.fold_length, fold_reference_length=crease.fold_reference_length,
                       dofs=crease.ndof)


@pytest.fixture
def make_run(monkeypatch, tmp_path):
    monkeypatch.setattr(inclusion, "inclusion_mesh", lambda *a, **k: None)
    monkeypatch.setattr(furrow_model, "InclusionModel", lambda **k: SimpleNamespace())
    monkeypatch.setattr(furrow_crease, "InclusionCrease", FakeCrease)
    monkeypatch.setattr(stages, "fold_observables", lambda c: SimpleNamespace(fold_length=c.fold_length))
    monkeypatch.setattr(cycle_job, "crease_record", fake_record)
    monkeypatch.setattr(FakeCrease, "solved", [])
    cfg = CycleConfig()
    ckpt = tmp_path / "checkpoint"
    ckpt.mkdir()
    io.write_npz_atomic(ckpt / "furrow_states.npz", states=np.zeros((1, 2)), volumes=np.ones(1))
    job = SimpleNamespace(checkpoint=Checkpoint(ckpt, {}), run=SimpleNamespace(checkpoint=ckpt))

    def make(rules):
        monkeypatch.setattr(FakeCrease, "rules", dict(rules))
        run = CycleRun(cfg, job, lambda text: None)
        run._return = lambda: setattr(run, "phase", "done")
        return run

    def start(rules):
        """A run just past the jump: the crease at V_b its only record, phase 'deflate'."""
        run = make(rules)
        run.crease = FakeCrease(None, XC_JUMP)
        run.walk = CreaseBranch(run.crease, ratio=cfg.fold_step)
        run.transition = {"d_b": 1.4, "volume_fraction_b": run.crease.volume_fraction}
        run.phase = "deflate"
        run.save_crease(fake_record(0, run.crease, "deflate"), in_cycle=True)
        return run

    return SimpleNamespace(make=make, start=start, cfg=cfg, job=job)


def rows(records):
    """The records as dicts, NaN as None (NaN != NaN)."""
    return [{k: None if v != v else v for k, v in r.to_dict().items()} for r in records]


def xc_of(records, direction):
    return [r.fold_reference_length for r in records if r.direction == direction]


def test_failed_deflation_ends_at_the_last_crease_and_the_loop_closes(make_run):
    run = make_run.start({"deflate_above": 0.11})
    run.run()
    deflated, inflated = xc_of(run.records, "deflate"), xc_of(run.records, "inflate")
    last = run.records[len(deflated) - 1]
    assert run.stop["reason"] == "complete" and run.phase == "done"
    assert deflated == [XC_JUMP, 0.06, 0.072, 0.0864, 0.10368]  # the next, 0.124416, fails
    # a halved step beyond the last record converged before its step failed: the walk is not left there
    assert max(FakeCrease.solved[:FakeCrease.solved.index(inflated[0])]) > deflated[-1]
    assert inflated[0] == quantized_length(deflated[-1] * (1 - make_run.cfg.fold_step))
    assert inflated[-1] / 3 <= make_run.cfg.min_fold_length < inflated[-2] / 3
    end = run.transition["deflation_end"]
    assert end["volume_fraction"] == last.volume_fraction > make_run.cfg.final_volume
    assert end["fold_reference_length"] == deflated[-1]
    assert "did not converge" in end["reason"] and "\n" not in end["reason"]
    assert [r.step for r in run.records] == list(range(len(run.records)))


def test_the_rewritten_step_resumes_into_the_reinflation(make_run):
    full = make_run.start({"deflate_above": 0.11})
    full.run()
    make_run.job.checkpoint.clear()
    make_run.job.run.checkpoint.mkdir()
    io.write_npz_atomic(make_run.job.run.checkpoint / "furrow_states.npz", states=np.zeros((1, 2)),
                        volumes=np.ones(1))

    run = make_run.start({"deflate_above": 0.11, "interrupt_inflate": True})
    with pytest.raises(Interrupted):
        run.run()
    res = make_run.job.checkpoint.load()
    assert res.controller["phase"] == "inflate"
    assert res.controller["transition"]["deflation_end"] == full.transition["deflation_end"]
    assert res.controller["crease"]["xc"] == full.transition["deflation_end"]["fold_reference_length"]

    resumed = make_run.make({})
    resumed.restore(res)
    assert resumed.walk.crease.fold_reference_length == res.controller["crease"]["xc"]
    resumed.run()
    assert rows(resumed.records) == rows(full.records)
    assert resumed.transition == full.transition and resumed.stop == full.stop


def test_a_deflation_that_reaches_the_final_volume_has_no_end_record(make_run):
    run = make_run.start({})
    run.run()
    assert run.stop["reason"] == "complete"
    assert "deflation_end" not in run.transition
    assert min(r.volume_fraction for r in run.records) <= make_run.cfg.final_volume


@pytest.mark.parametrize("phase", ["jump", "inflate"])
def test_other_crease_phases_still_end_the_run(make_run, phase):
    run = make_run.start({"deflate_above": 0.0, "inflate_fails": True})
    run.phase = phase
    run.run()
    assert run.stop["reason"] == "crease_failure" and run.stop["message"].startswith(f"{phase}: ")
    assert "deflation_end" not in run.transition
    assert len(run.records) == 1
