"""One run directory: ``config.toml``, ``branch.nc``, ``summary.json``, ``fields/``, ``figures/``.

Everything is written atomically (a temporary file in the same directory, then ``os.replace``), and the
summary last, so a directory without ``summary.json`` is recognisably unfinished. The layout is described
in ``docs/run-directory.md``; simulation and experiment write the same format.
"""

from __future__ import annotations

import json
import os
import platform
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import tomli_w

from crease.errors import ConfigError, WriteError

if TYPE_CHECKING:  # xarray (with pandas, 0.5 s) is imported where a dataset is made or read
    import xarray as xr

SUMMARY = "summary.json"
CONFIG = "config.toml"
BRANCH = "branch.nc"
CHECKPOINT = "checkpoint"


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


#: permissions of the files written: what the user's umask gives a new file (mkstemp's are 0600)
FILE_MODE = 0o666 & ~_umask()


def _atomic_write(path: Path, write) -> None:
    """Call ``write(tmp_path)`` and move the result onto ``path`` in one step.

    The file gets the user's umask; a failed write (full disk, file-size limit) raises ``WriteError``
    naming the file, and leaves the old ``path`` (if any) untouched."""
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        os.close(fd)
    except OSError as exc:
        raise WriteError(f"cannot write {path} ({exc.strerror or exc})") from None
    try:
        write(Path(tmp))
        os.chmod(tmp, FILE_MODE)
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise WriteError(f"cannot write {path} ({exc.strerror or exc})") from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_atomic(path: Path, write) -> None:
    """Call ``write(tmp_path)`` and move the file onto ``path`` (atomic, the user's umask)."""
    _atomic_write(Path(path), write)


def write_text_atomic(path: Path, text: str) -> None:
    _atomic_write(Path(path), lambda p: p.write_text(text))


def write_npz_atomic(path: Path, **arrays) -> None:
    """``numpy.savez`` to ``path`` atomically (the file is closed, hence flushed, before the move)."""

    def write(tmp: Path) -> None:
        with open(tmp, "wb") as f:
            np.savez(f, **arrays)

    _atomic_write(Path(path), write)


def jsonable(obj: Any) -> Any:
    """``obj`` with numpy types, tuples and paths made JSON types (NaN and inf become None)."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if np.isfinite(v) else None
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, Path):
        return str(obj)
    return obj


def write_json_atomic(path: Path, obj: dict) -> None:
    """Write ``obj`` as indented JSON (NaN and inf become null)."""
    text = json.dumps(jsonable(obj), indent=2, sort_keys=False) + "\n"
    _atomic_write(Path(path), lambda p: p.write_text(text))


def toml_text(obj: dict) -> str:
    """``obj`` as TOML text (None values are dropped: TOML has no null)."""

    def clean(o):
        if isinstance(o, dict):
            return {k: clean(v) for k, v in o.items() if v is not None}
        return jsonable(o)

    return tomli_w.dumps(clean(obj))


def write_toml_atomic(path: Path, obj: dict) -> None:
    """Write ``obj`` as TOML (None values are dropped: TOML has no null)."""
    text = toml_text(obj)
    _atomic_write(Path(path), lambda p: p.write_bytes(text.encode()))


def write_dataset_atomic(path: Path, ds: xr.Dataset) -> None:
    """Write an xarray dataset to NetCDF4 (h5netcdf engine).

    The file is built in memory and written by Python: HDF5 writing a file itself crashes the process
    (SIGSEGV) when the disk is full or a file-size limit is reached, instead of raising. It is written
    through xarray's h5netcdf store with HDF5's lock given: ``Dataset.to_netcdf`` would first ask dask
    for its scheduler (importing dask.distributed, 0.6 s), and with a Dask client about (a study's, on
    its workers too) take a distributed lock, which an in-memory file cannot have."""
    import io as _io

    from xarray.backends import H5NetCDFStore
    from xarray.backends.locks import HDF5_LOCK

    buf = _io.BytesIO()
    store = H5NetCDFStore.open(buf, mode="w", lock=HDF5_LOCK)
    try:
        ds.dump_to_store(store)
    finally:
        store.close()
    data = buf.getvalue()
    _atomic_write(Path(path), lambda p: p.write_bytes(data))


CF_CONVENTIONS = "CF-1.10"


def branch_dataset(kind: str, steps, variables: dict[str, tuple], *, flags: dict[str, tuple] | None = None,
                   texts: dict[str, tuple] | None = None, parameters: dict[str, tuple] | None = None,
                   attrs: dict[str, Any] | None = None,
                   step_name: str = "step number along the branch") -> xr.Dataset:
    """The ``branch.nc`` dataset of any scenario, with CF attributes.

    ``variables``: ``{name: (values, units, long_name)}`` (values of dims ``("step",)``, or a tuple
    ``(dims, values)`` for profiles along another dimension; integer values stay integers, others are
    float); ``flags``: ``{name: (values, meaning)}`` 0/1 flags, stored as int8 with
    ``flag_values``/``flag_meanings``; ``texts``: ``{name: (values, long_name)}`` one string per step
    (variable-length strings, ``units = "1"``); ``parameters``: ``{name: (value, units, long_name)}``
    global parameters, written as attributes ``name`` and ``name_units`` (and described in
    ``parameters_description``); ``attrs``: other global attributes."""
    import xarray as xr

    import crease

    data: dict[str, Any] = {}
    for name, (values, units, long_name) in variables.items():
        dims, vals = values if isinstance(values, tuple) else (("step",), values)
        arr = np.asarray(vals)
        data[name] = (dims, arr if arr.dtype.kind in "iu" else arr.astype(float),
                      {"units": units, "long_name": long_name})
    for name, (values, long_name) in (texts or {}).items():
        # str objects: h5netcdf writes them as variable-length strings (CF-1.8 and later)
        data[name] = (("step",), np.array([str(v) for v in values], dtype=object),
                      {"units": "1", "long_name": long_name})
    for name, (values, meaning) in (flags or {}).items():
        data[name] = (("step",), np.asarray(np.nan_to_num(np.asarray(values, dtype=float)) != 0, dtype=np.int8),
                      {"units": "1", "long_name": meaning, "flag_values": np.array([0, 1], dtype=np.int8),
                       "flag_meanings": "false true"})
    ds = xr.Dataset(data, coords={"step": ("step", np.asarray(steps, dtype=int),
                                           {"long_name": step_name, "units": "1"})})
    for dim in ds.dims:
        if dim != "step" and dim not in ds.coords:
            ds = ds.assign_coords({dim: (dim, np.arange(ds.sizes[dim]), {"long_name": f"index along {dim}",
                                                                          "units": "1"})})
    glob = {"Conventions": CF_CONVENTIONS, "title": f"crease {kind} branch", "kind": kind,
            "source": f"crease {crease.__version__}", "references": "Karpitschka, Eggers, Pandey & "
            "Snoeijer, Cusp-shaped elastic creases and furrows, Phys. Rev. Lett. (2017)"}
    described = []
    for name, (value, units, long_name) in (parameters or {}).items():
        glob[name] = value
        glob[f"{name}_units"] = units
        described.append(f"{name}: {long_name} [{units}]")
    if described:
        glob["parameters_description"] = "; ".join(described)
    glob.update({k: v for k, v in (attrs or {}).items() if v is not None})
    ds.attrs.update(glob)
    return ds


def read_dataset(path: Path) -> xr.Dataset:
    """Read a NetCDF file fully into memory (the file is closed on return)."""
    import xarray as xr

    with xr.open_dataset(path, engine="h5netcdf") as ds:
        return ds.load()


def versions() -> dict[str, str]:
    """Versions of Python, crease and the libraries a result depends on."""
    import importlib.metadata as md

    out = {"python": sys.version.split()[0], "platform": platform.platform()}
    for pkg in ("crease", "ngsolve", "numpy", "scipy", "xarray", "h5netcdf", "matplotlib",
                "scikit-image", "trackpy"):
        try:
            out[pkg] = md.version(pkg)
        except md.PackageNotFoundError:
            pass
    return out


@dataclass(frozen=True)
class RunDirectory:
    """Paths of one run directory, and the checks made before anything is written into it."""

    path: Path

    def check_writable(self) -> None:
        """Create the directory and try a file in it; a one-line ``ConfigError`` naming --out if not."""
        try:
            self.path.mkdir(parents=True, exist_ok=True)
            probe = self.path / ".write-probe"
            probe.write_text("")
            probe.unlink()
        except OSError as exc:
            raise ConfigError(f"--out: cannot write to run directory '{self.path}' ({exc.strerror})") from None

    @property
    def config(self) -> Path:
        return self.path / CONFIG

    @property
    def branch(self) -> Path:
        return self.path / BRANCH

    @property
    def summary(self) -> Path:
        return self.path / SUMMARY

    @property
    def checkpoint(self) -> Path:
        return self.path / CHECKPOINT

    @property
    def fields(self) -> Path:
        return self.path / "fields"

    @property
    def figures(self) -> Path:
        return self.path / "figures"

    def is_complete(self) -> bool:
        return self.summary.exists()


def read_run(path: Path | str) -> tuple[dict, xr.Dataset, dict]:
    """Read a finished run directory: ``(config, branch, summary)``."""
    import tomllib

    rd = RunDirectory(Path(path))
    if not rd.is_complete():
        raise ConfigError(f"run directory '{rd.path}' is unfinished (no {SUMMARY})")
    config = tomllib.loads(rd.config.read_text()) if rd.config.exists() else {}
    return config, read_dataset(rd.branch), json.loads(rd.summary.read_text())
