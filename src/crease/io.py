"""One run directory: ``config.toml``, ``branch.nc``, ``summary.json``, ``fields/``, ``figures/``.

Everything is written atomically (a temporary file in the same directory, then ``os.replace``), and the
summary last, so a directory without ``summary.json`` is recognisably unfinished. The layout is described
in ``docs/run-directory.md``; simulation and experiment write the same format.
"""

from __future__ import annotations

import json
import os
import platform
import shutil
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import tomli_w
import xarray as xr

from crease.errors import ConfigError

SUMMARY = "summary.json"
CONFIG = "config.toml"
BRANCH = "branch.nc"
CHECKPOINT = "checkpoint"


def _atomic_write(path: Path, write) -> None:
    """Call ``write(tmp_path)`` and move the result onto ``path`` in one step."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        write(Path(tmp))
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_npz_atomic(path: Path, **arrays) -> None:
    """``numpy.savez`` to ``path`` atomically (the file is closed, hence flushed, before the move)."""

    def write(tmp: Path) -> None:
        with open(tmp, "wb") as f:
            np.savez(f, **arrays)

    _atomic_write(Path(path), write)


def _jsonable(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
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
    text = json.dumps(_jsonable(obj), indent=2, sort_keys=False) + "\n"
    _atomic_write(Path(path), lambda p: p.write_text(text))


def write_toml_atomic(path: Path, obj: dict) -> None:
    """Write ``obj`` as TOML (None values are dropped: TOML has no null)."""

    def clean(o):
        if isinstance(o, dict):
            return {k: clean(v) for k, v in o.items() if v is not None}
        return _jsonable(o)

    _atomic_write(Path(path), lambda p: p.write_bytes(tomli_w.dumps(clean(obj)).encode()))


def write_dataset_atomic(path: Path, ds: xr.Dataset) -> None:
    """Write an xarray dataset to NetCDF4 (h5netcdf engine)."""
    _atomic_write(Path(path), lambda p: ds.to_netcdf(p, engine="h5netcdf"))


def read_dataset(path: Path) -> xr.Dataset:
    """Read a NetCDF file fully into memory (the file is closed on return)."""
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

    @classmethod
    def prepare(cls, path: Path | str, *, resume: bool = True) -> "RunDirectory":
        """Create (or reopen) ``path``; raise ``ConfigError`` if it cannot be written.

        A finished run (one with ``summary.json``) is moved aside only if ``resume`` is False; with
        ``resume`` an unfinished run keeps its checkpoint so the job continues where it stopped.
        """
        p = Path(path)
        try:
            p.mkdir(parents=True, exist_ok=True)
            probe = p / ".write-probe"
            probe.write_text("")
            probe.unlink()
        except OSError as exc:
            raise ConfigError(f"--out: cannot write to run directory '{p}' ({exc.strerror})") from None
        rd = cls(p)
        if rd.is_complete():
            # A new job in a finished directory starts afresh: the old summary must not describe it.
            rd.summary.unlink()
            if rd.checkpoint.exists():
                shutil.rmtree(rd.checkpoint)
        elif not resume and rd.checkpoint.exists():
            shutil.rmtree(rd.checkpoint)
        return rd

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
