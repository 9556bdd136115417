"""Resume with real signals: ``crease furrow`` killed (SIGKILL, SIGINT, SIGTERM) at several points and run
again equals the uninterrupted run value by value; one writer per run directory; a write failure is
one line and leaves no finished-looking directory.

The run is the default path (the axisymmetric Fig. 2 cavity, followed in d until the inclusion wall
creases) on a coarse mesh: 21 steps, the first 17 at the largest step, then smaller ones as the wall
instability is located.
"""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from crease.io import read_dataset

pytestmark = pytest.mark.slow

CREASE = [sys.executable, "-m", "crease"]
COARSE = ["--tip-size", "0.01", "--surface-size", "0.05", "--no-progress"]
ENV = dict(os.environ, MPLBACKEND="agg")
#: the variables that are not the solution (wall times)
TIMING = ("step_wall_s",)


def _cli(out: Path, *extra: str) -> list[str]:
    return CREASE + ["furrow", *COARSE, *extra, "--out", str(out)]


def _last_step(out: Path) -> int:
    steps = [int(p.name[4:]) for p in (out / "checkpoint").glob("step*") if p.name[4:].isdigit()]
    return max(steps, default=-1)


def _run(out: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run(_cli(out, *extra), capture_output=True, text=True, env=ENV, timeout=300)


def _kill_when(out: Path, ready, sig: signal.Signals, *extra: str, command: list[str] | None = None
               ) -> subprocess.CompletedProcess:
    """Start the run (``command``, default the CLI), send ``sig`` as soon as ``ready(out)`` holds, and
    return the ended process."""
    proc = subprocess.Popen(command or _cli(out, *extra), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=ENV)
    deadline = time.time() + 120
    while proc.poll() is None and time.time() < deadline and not ready(out):
        time.sleep(0.005)
    assert proc.poll() is None, "the run ended before it could be killed"
    proc.send_signal(sig)
    stdout, stderr = proc.communicate(timeout=60)
    return subprocess.CompletedProcess(proc.args, proc.returncode, stdout, stderr)


def _assert_same_branch(ds, ref, steps: int | None = None):
    n = ref.sizes["step"] if steps is None else steps + 1
    np.testing.assert_array_equal(ds["step"].values, ref["step"].values[:n])
    for name in ref.data_vars:
        if name in TIMING:
            continue
        a, b = ds[name].values, ref[name].values[:n]
        if a.dtype.kind == "f":
            # NaN where the uninterrupted run has NaN (a skipped stability check), equal elsewhere
            np.testing.assert_array_equal(np.isnan(a), np.isnan(b), err_msg=name)
            np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-300, equal_nan=True, err_msg=name)
        else:
            np.testing.assert_array_equal(a, b, err_msg=name)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("reference") / "run"
    proc = _run(out)
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    ds = read_dataset(out / "branch.nc")
    sizes = np.abs(np.diff(ds["volume_fraction"].values))
    # the kill points below lie where they are meant to: steps 3-5 at the largest step (in d), 6-12 at
    # the step of the approach to the wall instability, the located wall instability in smaller ones
    assert summary["stop_reason"] == "wall_instability" and summary["steps"] == 16, summary["steps"]
    assert sizes[2:5].min() > 1.5 * sizes[5:12].max() and sizes[12:].max() < 0.2 * sizes[5:12].min(), sizes
    return summary, ds


def _at_step(n):
    ready = lambda out: _last_step(out) >= n  # noqa: E731
    ready.pause = str(n + 1)  # the run waits for the signal at the start of the next step
    return ready


def _during_figures(out):
    return (out / "figures").exists()


_during_figures.pause = "figures"


#: the CLI with the run held where the test's signal is to arrive: at the start of step ``n`` (before its
#: solve), or in the figures stage. The run's last steps and its figures take a second or two, and a test
#: process that was not scheduled for that long (a busy machine) signalled a run that had finished.
PAUSED = """
import sys, time
import crease.scenarios.furrow.branch as branch
import crease.scenarios.furrow.job as job
from crease.cli import app
where = sys.argv[1]
if where == "figures":
    figures = job._figures
    def paused(rd, *args, **kwargs):
        rd.figures.mkdir(exist_ok=True)
        time.sleep(120)
        return figures(rd, *args, **kwargs)
    job._figures = paused
else:
    solve, held = branch.FurrowBranch.solve, []
    def paused(self, step):
        if step == int(where) and not held:
            held.append(step)
            time.sleep(120)
        return solve(self, step)
    branch.FurrowBranch.solve = paused
sys.argv = ["crease"] + sys.argv[2:]
app()
"""


@pytest.mark.parametrize("sig, when, name", [
    (signal.SIGKILL, _at_step(1), "right after step 1"),
    (signal.SIGINT, _at_step(3), "inside the largest-step region"),
    (signal.SIGKILL, _at_step(6), "inside the approach region"),
    (signal.SIGTERM, _at_step(12), "where the step size changes"),
    (signal.SIGKILL, _at_step(14), "after the step size has changed"),
    (signal.SIGTERM, _during_figures, "during the figures"),
], ids=lambda v: v if isinstance(v, str) else None)
def test_a_killed_run_resumes_to_the_uninterrupted_one(tmp_path, reference, sig, when, name):
    ref_summary, ref = reference
    out = tmp_path / "run"
    killed = _kill_when(out, when, sig, command=[sys.executable, "-c", PAUSED, when.pause, *_cli(out)[3:]])
    assert not (out / "summary.json").exists()
    if sig != signal.SIGKILL:
        # Ctrl-C and SIGTERM: one error line that says how to resume (after the fits' warnings, if
        # the signal came during the figures), exit status 130
        errors = [line for line in killed.stderr.splitlines() if line.startswith("error")]
        assert killed.returncode == 130 and len(errors) == 1, killed.stderr
        assert signal.Signals(sig).name in errors[0] and "again to resume" in errors[0]
        assert "Traceback" not in killed.stderr
    at = _last_step(out)
    done = _run(out)
    assert done.returncode == 0, done.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["resumed_from_step"] == at, name
    assert summary["stop_reason"] == ref_summary["stop_reason"] and summary["steps"] == ref_summary["steps"]
    assert summary["instabilities"] == ref_summary["instabilities"]
    _assert_same_branch(read_dataset(out / "branch.nc"), ref)
    assert not (out / "checkpoint").exists() and not (out / ".lock").exists()


def test_a_torn_and_damaged_step_resumes_from_the_last_good_one(tmp_path, reference):
    _, ref = reference
    out = tmp_path / "run"
    _kill_when(out, _at_step(8), signal.SIGKILL)
    at = _last_step(out)
    # the last step's state cut in half, and a step half-written when the process died
    state = out / "checkpoint" / f"step{at:06d}" / "state.npz"
    state.write_bytes(state.read_bytes()[: state.stat().st_size // 2])
    torn = out / "checkpoint" / f".step{at + 1:06d}.tmp"
    torn.mkdir()
    (torn / "record.npz").write_bytes(b"PK\x03\x04 partial")
    done = _run(out)
    assert done.returncode == 0, done.stderr
    warned = [line for line in done.stderr.splitlines() if "checkpoint" in line]
    assert len(warned) == 1 and "damaged" in warned[0] and f"step {at}" in warned[0], done.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["resumed_from_step"] == at - 1
    _assert_same_branch(read_dataset(out / "branch.nc"), ref)


def test_the_step_budget_counts_the_steps_of_the_whole_run(tmp_path, reference):
    _, ref = reference
    out = tmp_path / "run"
    killed = _kill_when(out, _at_step(6), signal.SIGINT, "--max-steps", "12")
    assert killed.returncode == 130
    done = _run(out, "--max-steps", "12")
    assert done.returncode == 0, done.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["stop_reason"] == "max_steps" and summary["steps"] == 12
    assert summary["resumed_from_step"] >= 6
    _assert_same_branch(read_dataset(out / "branch.nc"), ref, steps=12)


def test_a_second_writer_on_one_directory_is_refused(tmp_path):
    out = tmp_path / "run"
    first = subprocess.Popen(_cli(out), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=ENV)
    try:
        deadline = time.time() + 120
        while first.poll() is None and time.time() < deadline and _last_step(out) < 1:
            time.sleep(0.01)
        assert first.poll() is None
        second = _run(out)
        lines = second.stderr.strip().splitlines()
        assert second.returncode == 2 and len(lines) == 1, second.stderr
        assert "--out" in lines[0] and f"pid {first.pid}" in lines[0]
        assert first.poll() is None  # the first writer goes on undisturbed
    finally:
        first.kill()
        first.wait()
    assert not (out / "summary.json").exists()


def _no_temporary_files(out: Path) -> bool:
    return not [p for p in out.rglob("*") if p.name.endswith(".tmp")]


def test_a_file_size_limit_in_the_checkpoint_is_one_line_and_unfinished(tmp_path):
    """``ulimit -f 40`` (40 KiB): step 0's state fits, step 1's (with the predictor's previous vector
    and the stability modes) does not."""
    out = tmp_path / "run"
    cmd = " ".join(f"'{a}'" for a in _cli(out))
    proc = subprocess.run(["bash", "-c", f"ulimit -f 40; exec {cmd}"], capture_output=True, text=True, env=ENV,
                          timeout=300)
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 1 and len(lines) == 1, proc.stderr
    assert "cannot write the checkpoint of step 1" in lines[0] and "File too large" in lines[0]
    assert not (out / "summary.json").exists() and _no_temporary_files(out)
    assert _last_step(out) == 0


#: the CLI with a file-size limit set when the run reaches ``crease.scenarios.furrow.job.<hook>``
LIMITED = """
import resource, sys
import crease.scenarios.furrow.job as job
from crease.cli import app
name, limit = sys.argv[1], int(sys.argv[2])
hook = getattr(job, name)
def limited(*args, **kwargs):
    resource.setrlimit(resource.RLIMIT_FSIZE, (limit, resource.getrlimit(resource.RLIMIT_FSIZE)[1]))
    return hook(*args, **kwargs)
setattr(job, name, limited)
sys.argv = ["crease"] + sys.argv[3:]
app()
"""


@pytest.mark.parametrize("hook, limit, file", [
    ("records_to_dataset", 25_000, "branch.nc"),  # 69 kB: HDF5 writing it itself crashed the process
    ("_figures", 5_000, "/figures/"),  # every figure is larger: the first one written fails
])
def test_a_full_disk_at_the_end_is_one_line_and_the_rerun_finishes(tmp_path, reference, hook, limit, file):
    _, ref = reference
    out = tmp_path / "run"
    proc = subprocess.run([sys.executable, "-c", LIMITED, hook, str(limit), *_cli(out)[3:]], capture_output=True,
                          text=True, env=ENV, timeout=300)
    errors = [line for line in proc.stderr.splitlines() if not line.startswith("WARNING crease.analysis")]
    assert proc.returncode == 1 and len(errors) == 1, proc.stderr
    assert file in errors[0] and "File too large" in errors[0] and "no summary.json" in errors[0]
    assert not (out / "summary.json").exists() and _no_temporary_files(out)
    done = _run(out)
    assert done.returncode == 0, done.stderr
    assert json.loads((out / "summary.json").read_text())["resumed_from_step"] == ref.sizes["step"] - 1
    _assert_same_branch(read_dataset(out / "branch.nc"), ref)
