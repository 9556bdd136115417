"""Output folders checked once, before any work, and stated in one line.

The numeric parameters of the experiment pipeline are declared as :class:`crease.params.Spec` (the
options classes as :class:`crease.params.Config` dataclasses), as the simulations' are.
:func:`check_output_folder` checks that a folder can be made and written; the command line
(``crease analyze|synth|theory``) runs the same check while it parses ``--out``
(:mod:`crease.experiment.cli_options`).
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from crease.errors import ConfigError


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
