"""Every example runs at a coarse setting and prints what it promises."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


@pytest.mark.parametrize("script, expect", [
    ("cavity_pressure_volume.py", "rel. error"),
    ("furrow_plane_strain.py", "stop:"),
    ("cusp_exponents.py", "dominant regular 2.500"),
    ("crease_fold_length_law.py", "fold length law"),
    ("furrow_tip_stretch_law.py", "tip-stretch law: (kappa ell)^-1/2"),
])
def test_example_runs(script, expect, tmp_path):
    env = dict(os.environ, CREASE_EXAMPLE_COARSE="1", MPLBACKEND="agg")
    args = [sys.executable, str(EXAMPLES / script)]
    if script in ("furrow_plane_strain.py", "crease_fold_length_law.py", "furrow_tip_stretch_law.py"):
        args.append(str(tmp_path / "run"))
    proc = subprocess.run(args, capture_output=True, text=True, timeout=300, env=env, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert expect in proc.stdout
