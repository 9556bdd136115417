"""The study in processes of its own: killed mid-way (SIGKILL of its whole process group) and run again
it finishes the rest, loses no finished point and gives the dataset of an uninterrupted study; on a
scheduler and two workers started as separate processes (``dask scheduler``, ``dask worker``) it gives
the same dataset."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from studyutil import CREASE, ENV, EXAMPLE, assert_same, dataset, study

pytestmark = pytest.mark.slow

DASK = Path(sys.executable).with_name("dask")


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The example study, uninterrupted, on a LocalCluster of two workers."""
    out = tmp_path_factory.mktemp("reference") / "run"
    proc = study(EXAMPLE, "--out", out, "--workers", "2")
    assert proc.returncode == 0, proc.stderr[-3000:]
    return dataset(out)


def _group_gone(pgid: int, timeout: float = 20) -> bool:
    deadline = time.time() + timeout
    while time.time() < deadline:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.1)
    return False


def _points(out: Path) -> tuple[list[Path], list[Path]]:
    """(the points finished, the points with a checkpoint and no summary)."""
    dirs = sorted((out / "points").glob("*")) if (out / "points").exists() else []
    done = [d for d in dirs if (d / "summary.json").exists()]
    going = [d for d in dirs if d not in done and any((d / "checkpoint").glob("step*"))]
    return done, going


def test_killed_study_loses_no_finished_point_and_resumes(tmp_path, reference):
    out = tmp_path / "run"
    proc = subprocess.Popen(CREASE + ["study", str(EXAMPLE), "--out", str(out), "--workers", "2", "--no-progress"],
                            env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.time() + 240
    try:
        while time.time() < deadline and proc.poll() is None:
            done, going = _points(out)
            if done and going:
                break
            time.sleep(0.05)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    assert done and going, "the study ended before a point was finished and another one running"
    assert _group_gone(proc.pid), "a process of the killed study outlived it"
    assert not (out / "summary.json").exists()
    kept = {d.name: (d / "summary.json").read_text() for d in done}

    rerun = study(EXAMPLE, "--out", out, "--workers", "2")
    assert rerun.returncode == 0, rerun.stderr[-3000:]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["done"] == 4 and summary["reused"] == len(kept)
    assert {n: (out / "points" / n / "summary.json").read_text() for n in kept} == kept
    # the point that was running went on from its own checkpoint
    for d in going:
        assert json.loads((d / "summary.json").read_text())["resumed_from_step"] is not None, d.name
    assert_same(dataset(out), reference)


@pytest.fixture
def cluster(tmp_path):
    """A ``dask scheduler`` and two ``dask worker`` processes (one thread each) on localhost."""
    sched_file = tmp_path / "scheduler.json"
    procs = [subprocess.Popen([str(DASK), "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                               "--scheduler-file", str(sched_file)], env=ENV, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL, start_new_session=True, cwd=tmp_path)]
    try:
        deadline = time.time() + 60
        while not sched_file.exists() and time.time() < deadline:
            time.sleep(0.1)
        for i in range(2):
            procs.append(subprocess.Popen([str(DASK), "worker", "--scheduler-file", str(sched_file), "--nthreads",
                                           "1", "--no-dashboard", "--local-directory", str(tmp_path / f"w{i}")],
                                          env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                          start_new_session=True, cwd=tmp_path))
        address = json.loads(sched_file.read_text())["address"]
        from distributed import Client

        with Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=90)
        yield address
    finally:
        for p in procs[::-1]:
            os.killpg(p.pid, signal.SIGTERM)
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()


def test_external_scheduler_gives_the_same_dataset(tmp_path, cluster, reference):
    out = tmp_path / "run"
    proc = study(EXAMPLE, "--out", out, "--scheduler", cluster)
    assert proc.returncode == 0, proc.stderr[-3000:]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["cluster"] == {"scheduler": cluster, "workers": 2} and summary["done"] == 4
    assert_same(dataset(out), reference)
