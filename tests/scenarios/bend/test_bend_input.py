"""``crease bend``: bad input is a one-line error and a non-zero exit, and leaves no summary."""

import subprocess
import sys

import pytest

CREASE = [sys.executable, "-m", "crease"]


@pytest.mark.parametrize("args, name", [
    (["--fold-lengths", "0.01", "0.2", "4"], "--fold-lengths STOP"),
    (["--fold-lengths", "0", "0.01", "4"], "--fold-lengths START"),
    (["--fold-lengths", "0.01", "0.005", "1"], "--fold-lengths N"),
    (["--fold-lengths", "0.01", "0.01", "4"], "--fold-lengths START and STOP"),
    (["--half-length", "0.1"], "--half-length"),
    (["--cusp-size", "0.5"], "--cusp-size"),
    (["--material", "gent"], "--gent-jm"),
    (["--bulk-modulus", "10"], "--bulk-modulus"),
    (["--half-length", "x"], "error: Invalid value for '--half-length'"),
])
def test_bad_input_is_one_line_error(tmp_path, args, name):
    out = tmp_path / "run"
    proc = subprocess.run(CREASE + ["bend", "--out", str(out)] + args, capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and name in lines[0], proc.stderr
    assert not (out / "summary.json").exists()
