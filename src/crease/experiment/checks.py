"""Allowed ranges of numeric parameters and of output folders, checked once, stated in one line.

A :class:`Range` is declared beside the parameter it limits (``ParticleOptions``, the synthetic
renderers, the command options); :meth:`Range.check` raises :class:`crease.errors.ConfigError` with a
message that names the option and the range, e.g.::

    --separation: must be a number in (0, 1000] px, got -3

:func:`check_output_folder` checks, before any work, that a folder can be made and written.
The command line (``crease analyze|synth|theory``) runs the same checks while it parses its options
(:mod:`crease.experiment.cli_options`).
"""

from __future__ import annotations

import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

from crease.errors import ConfigError


@dataclass(frozen=True)
class Range:
    """A closed or open interval of finite numbers, optionally integers, with its unit."""

    lo: float
    hi: float
    lo_open: bool = False
    hi_open: bool = False
    unit: str = ""
    integer: bool = False

    def describe(self) -> str:
        kind = "an integer" if self.integer else "a number"
        lo = f"{self.lo:g}" if not self.integer else f"{int(self.lo)}"
        hi = f"{self.hi:g}" if not self.integer else f"{int(self.hi)}"
        text = f"{kind} in {'(' if self.lo_open else '['}{lo}, {hi}{')' if self.hi_open else ']'}"
        return f"{text} {self.unit}" if self.unit else text

    def contains(self, value) -> bool:
        try:
            v = float(value)
        except (TypeError, ValueError, OverflowError):
            return False
        if not math.isfinite(v):
            return False
        if self.integer and v != int(v):
            return False
        above = v > self.lo if self.lo_open else v >= self.lo
        below = v < self.hi if self.hi_open else v <= self.hi
        return above and below

    def check(self, option: str, value):
        """Return ``value`` if it lies in the range, else raise ``ConfigError`` naming ``option``."""
        if not self.contains(value):
            raise ConfigError(f"{option}: must be {self.describe()}, got {value!r}")
        return value


def check_output_folder(path: Path | str, option: str = "--out") -> Path:
    """Check that ``path`` is, or can be made as, a writable folder; make nothing.

    The parent of a folder that does not exist yet must exist (only the last level is created).

    Raises
    ------
    ConfigError
        ``--out: ...`` naming the folder and what is wrong (a file, a missing parent, not writable).
    """
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise ConfigError(f"{option}: '{p}' is a file, not a folder")
    probe_dir = p if p.exists() else p.parent
    if not probe_dir.exists():
        raise ConfigError(f"{option}: the parent folder '{probe_dir}' of '{p}' does not exist")
    if not probe_dir.is_dir():
        raise ConfigError(f"{option}: '{probe_dir}' is a file, not a folder")
    try:
        with tempfile.TemporaryFile(dir=probe_dir):
            pass
    except OSError as exc:
        raise ConfigError(f"{option}: cannot write to '{probe_dir}' ({exc.strerror or exc})") from None
    return p
