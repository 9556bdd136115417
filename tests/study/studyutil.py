"""What the study tests share: the example study, the command in its own process, the dataset compared."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import xarray as xr

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "study_furrow.toml"
#: the command's processes (and a cluster's workers) import this checkout's crease
ENV = dict(os.environ, MPLBACKEND="agg",
           PYTHONPATH=os.pathsep.join(filter(None, [str(ROOT / "src"), os.environ.get("PYTHONPATH")])))
CREASE = [sys.executable, "-m", "crease"]


def study(*args, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run(CREASE + ["study", *map(str, args), "--no-progress"], capture_output=True, text=True,
                          env=ENV, timeout=timeout)


def dataset(out: Path) -> xr.Dataset:
    from crease.io import read_dataset

    return read_dataset(out / "study.nc")


def assert_same(a: xr.Dataset, b: xr.Dataset) -> None:
    """The same variables, coordinates and attributes; numbers to round-off (a resumed point repeats
    its steps exactly, the tolerance only covers the order of the sums)."""
    assert set(a.variables) == set(b.variables)
    assert a.attrs == b.attrs
    for name in a.variables:
        x, y = a[name].values, b[name].values
        if x.dtype.kind == "f":
            np.testing.assert_allclose(x, y, rtol=1e-10, atol=0, equal_nan=True, err_msg=name)
        else:
            np.testing.assert_array_equal(x, y, err_msg=name)
