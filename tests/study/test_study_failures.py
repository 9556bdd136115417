"""Failed points: one that breaks a rule between parameters and one whose run is refused on its worker
are recorded with their one-line reasons while the others finish; ``--status`` says so without running
anything, and a rerun tries the failed points again."""

import json
import os
import socket

import numpy as np
from studyutil import EXAMPLE, dataset, study


def test_failed_points_are_recorded_and_the_others_finish(tmp_path):
    spec = tmp_path / "study.toml"
    spec.write_text(EXAMPLE.read_text().replace("radius = [1.5, 2.1]", "radius = [1.5, 2.1, 200.0]")
                    .replace("gap = [2.4, 3.0]", "gap = 2.4"))
    out = tmp_path / "run"
    # radius=2.1: its directory is held by a live process (this one), so its job refuses it on the worker
    held = out / "points" / "radius=2.1"
    held.mkdir(parents=True)
    (held / ".lock").write_text(f"{os.getpid()} {socket.gethostname()}\n")
    proc = study(spec, "--out", out, "--workers", "1")
    assert proc.returncode == 1, proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["done"] == 1 and summary["failed"] == 2
    reasons = {f["point"]: f["reason"] for f in summary["failures"]}
    # radius=200.0 breaks R/ell <= 50: refused as its run would refuse it, one line naming the option
    assert reasons["radius=200.0"].startswith("--radius must be between 0.05 and 50 gaps ell")
    assert reasons["radius=2.1"].startswith(f"--out: another crease run (pid {os.getpid()})")
    assert all("\n" not in r for r in reasons.values())
    ds = dataset(out)
    assert list(ds["status"].values) == ["done", "failed", "failed"]
    assert ds["failure"].values[2] == reasons["radius=200.0"]
    assert np.isnan(ds["final_d_over_ell"].values[1:]).all() and ds["final_d_over_ell"].values[0] > 0
    # --status: the held directory is being written by a live process
    status = study("--status", out)
    assert status.returncode == 0 and "finished; 3 points: 1 done, 1 failed, 1 running" in status.stdout
    (held / ".lock").unlink()
    status = study("--status", out)
    assert "3 points: 1 done, 2 failed" in status.stdout and "failed: radius=2.1: --out: another" in status.stdout
    # a rerun tries the failed points again: the one that was held finishes now
    proc = study(spec, "--out", out, "--workers", "1")
    summary = json.loads((out / "summary.json").read_text())
    assert summary["done"] == 2 and summary["reused"] == 1 and [f["point"] for f in summary["failures"]] == [
        "radius=200.0"]
    # what is left failing breaks a rule: it would fail again, so the study is finished
    assert "holds this finished study" in study(spec, "--out", out, "--workers", "1").stdout
