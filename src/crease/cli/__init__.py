"""The `crease` command: thin, it parses options, calls the library and reports.

Sub-commands live beside the code they drive (``crease.theory.cli``, ``crease.experiment.cli``) and are
registered here.
"""

from __future__ import annotations

import importlib

import typer

app = typer.Typer(help="Elastic creases and furrows (Karpitschka et al., PRL 2017).", no_args_is_help=True)


@app.callback()
def _root() -> None:
    """Elastic creases and furrows (Karpitschka, Eggers, Pandey & Snoeijer, PRL 2017)."""

# (module, attribute, sub-command name); a missing module is skipped so that partial installs still run.
_SUBAPPS = [
    ("crease.cli.furrow", "app", None),
    ("crease.cli.fold", "app", None),
    ("crease.theory.cli", "app", "theory"),
    ("crease.experiment.cli", "analyze_app", "analyze"),
    ("crease.experiment.cli", "synth_app", "synth"),
]

for _module, _attr, _name in _SUBAPPS:
    try:
        _sub = getattr(importlib.import_module(_module), _attr)
    except ModuleNotFoundError as exc:  # pragma: no cover - only while a part is being built
        if exc.name != _module:
            raise
        continue
    if _name is None:
        for _cmd in _sub.registered_commands:
            app.registered_commands.append(_cmd)
    else:
        app.add_typer(_sub, name=_name)


def main() -> None:  # pragma: no cover
    app()


if __name__ == "__main__":  # pragma: no cover
    app()
