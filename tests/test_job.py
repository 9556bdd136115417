"""The run-directory contract of every job (crease.job): lock, overwrite refusal, force, resume, umask,
checkpoint units that are complete or absent."""

import os

import numpy as np
import pytest

from crease import io
from crease.errors import ConfigError
from crease.job import Checkpoint, Job


def _finish(job, value=1.0):
    io.write_json_atomic(job.run.path / "result.json", {"value": value})
    job.finish({"kind": job.kind, "value": value})


def test_a_second_writer_is_refused_and_a_stale_lock_taken_over(tmp_path):
    with Job("toy", {"a": 1}, tmp_path / "run"):
        with pytest.raises(ConfigError, match="another crease run"):
            with Job("toy", {"a": 1}, tmp_path / "run"):
                pass
    assert not (tmp_path / "run" / ".lock").exists()
    # a lock left by a process that no longer exists
    (tmp_path / "run" / ".lock").write_text("999999999 " + os.uname().nodename + "\n")
    with Job("toy", {"a": 1}, tmp_path / "run") as job:
        assert job.status in ("new", "resume")


def test_finished_run_same_config_is_done_other_config_refused_force_replaces(tmp_path):
    out = tmp_path / "run"
    with Job("toy", {"a": 1}, out) as job:
        (out / "fields").mkdir()
        (out / "fields" / "old.vtu").write_text("x")
        _finish(job)
    with Job("toy", {"a": 1}, out) as job:
        assert job.status == "done" and job.finished_summary()["value"] == 1.0
    with pytest.raises(ConfigError, match="another configuration.*differs in a.*--force"):
        with Job("toy", {"a": 2}, out):
            pass
    assert (out / "summary.json").exists()  # refused: nothing was touched
    with Job("toy", {"a": 2}, out, force=True) as job:
        assert job.status == "new"
        assert not (out / "summary.json").exists() and not (out / "fields").exists()


def test_files_get_the_users_umask(tmp_path):
    old = os.umask(0o027)
    try:
        import importlib

        importlib.reload(io)  # FILE_MODE is read from the umask at import
        with Job("toy", {"a": 1}, tmp_path / "run") as job:
            _finish(job)
        for name in ("summary.json", "config.toml"):
            assert (tmp_path / "run" / name).stat().st_mode & 0o777 == 0o640
    finally:
        os.umask(old)
        importlib.reload(io)


def _save_steps(cp, n):
    for k in range(n):
        cp.save(k, {"step": k, "x": np.arange(3.0) * k}, {"vec": np.full(4, float(k))}, {"size": 0.1 * k})


def test_checkpoint_keeps_the_last_states_and_resumes_from_the_last_step(tmp_path):
    cp = Checkpoint(tmp_path / "checkpoint", {"config": {"a": 1}})
    _save_steps(cp, 5)
    res = cp.load()
    assert res.step == 4 and len(res.records) == 5 and res.controller == {"size": pytest.approx(0.4)}
    np.testing.assert_array_equal(res.state["vec"], np.full(4, 4.0))
    # older states are dropped (disk), the records kept
    assert sorted(p.parent.name for p in (tmp_path / "checkpoint").glob("*/state.npz")) == \
        ["step000003", "step000004"]
    assert Checkpoint(tmp_path / "checkpoint", {"config": {"a": 2}}).load() is None


@pytest.mark.parametrize("damage", ["truncate", "flip", "empty", "json"])
def test_a_damaged_step_is_discarded_and_the_run_resumes_from_the_step_before(tmp_path, damage, caplog):
    cp = Checkpoint(tmp_path / "checkpoint", {"config": {"a": 1}})
    _save_steps(cp, 5)
    last = tmp_path / "checkpoint" / "step000004"
    target = last / ("controller.json" if damage == "json" else "state.npz")
    data = bytearray(target.read_bytes())
    if damage == "truncate":
        data = data[: len(data) // 2]
    elif damage == "flip":
        data[len(data) // 2] ^= 0x10
    elif damage == "empty":
        data = bytearray()
    else:
        data = bytearray(b"{ not json")
    target.write_bytes(bytes(data))
    res = cp.load()
    assert res.step == 3, damage
    np.testing.assert_array_equal(res.state["vec"], np.full(4, 3.0))
    assert "damaged" in caplog.text


def test_a_torn_step_is_not_a_step(tmp_path):
    cp = Checkpoint(tmp_path / "checkpoint", {"config": {"a": 1}})
    _save_steps(cp, 3)
    torn = tmp_path / "checkpoint" / ".step000003.tmp"
    torn.mkdir()
    (torn / "record.npz").write_bytes(b"partial")
    assert cp.load().step == 2
