"""``crease stability``: bad input is a one-line error naming the option, exit 2, no summary."""

import subprocess
import sys

import pytest

CREASE = [sys.executable, "-m", "crease"]


@pytest.mark.parametrize("args, name", [
    (["--wavenumbers", "0", "1", "5"], "--wavenumbers START"),
    (["--wavenumbers", "0.1", "100", "5"], "--wavenumbers STOP"),
    (["--wavenumbers", "2", "1", "5"], "--wavenumbers START"),
    (["--wavenumbers", "0.1", "1", "1"], "--wavenumbers N"),
    (["--elements", "1"], "--elements"),
    (["--base", "axisym"], "--base"),
])
def test_bad_input_is_one_line_error(tmp_path, args, name):
    out = tmp_path / "run"
    proc = subprocess.run(CREASE + ["stability", "--out", str(out)] + args, capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and name in lines[0], proc.stderr
    assert not (out / "summary.json").exists()
