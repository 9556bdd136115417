"""The ``crease`` command: thin, it parses options, calls the library and reports.

Simulation commands take their options from the scenario's config dataclass (``crease.params``);
``crease run DIR/config.toml`` repeats any run from the configuration it wrote.
"""

from __future__ import annotations

import importlib
import tomllib
from pathlib import Path
from typing import Optional

import typer

import crease
from crease.cli.common import job_options, reporting
from crease.errors import ConfigError
from crease.experiment.cli_options import OneLineCommand, OneLineGroup

app = typer.Typer(help="Elastic creases and furrows (Karpitschka et al., PRL 2017).", no_args_is_help=True,
                  cls=OneLineGroup)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"crease {crease.__version__}")
        raise typer.Exit()


@app.callback()
def _root(version: Optional[bool] = typer.Option(None, "--version", callback=_version, is_eager=True,
                                                 help="Print the version and exit.")) -> None:
    """Elastic creases and furrows (Karpitschka, Eggers, Pandey & Snoeijer, PRL 2017)."""


#: kind (as written in config.toml) -> (config class, module with ``run(cfg, out=..., ...)``)
SCENARIOS = {
    "furrow": ("crease.scenarios.furrow.config:FurrowConfig", "crease.cli.furrow"),
    "fold": ("crease.scenarios.block.config:CreaseConfig", "crease.cli.fold"),
    "cycle": ("crease.scenarios.cycle.config:CycleConfig", "crease.cli.cycle"),
    "stability": ("crease.scenarios.stability.config:StabilityConfig", "crease.cli.stability"),
    "bend": ("crease.scenarios.bend.config:BendConfig", "crease.cli.bend"),
    "reproduce": ("crease.reproduce.config:ReproduceConfig", "crease.cli.reproduce"),
    "study": ("crease.study.config:Study", "crease.cli.study"),
}


#: the image analyses (``crease analyze ...``) a config.toml can describe too
ANALYSES = ("shadowgraph", "particles")


def _rerun_analysis(values: dict, out: Path, force: bool) -> None:
    from crease.errors import CreaseError
    from crease.experiment.sequence import rerun

    try:
        res = rerun(values, out, force=force)
    except ConfigError:
        raise
    except CreaseError as exc:  # an unreadable image: one line, as from crease analyze
        raise ConfigError(str(exc)) from None
    typer.echo(f"results: {res.run.path}/ (branch.nc, summary.json)")


def _load(ref: str):
    module, _, attr = ref.partition(":")
    return getattr(importlib.import_module(module), attr)


def run_config(config: Path = typer.Argument(..., help="A run's config.toml (or a TOML file like it)."),
               **options) -> None:
    """Run the scenario a config.toml describes (its ``kind``), into --out (default: its own directory)."""
    with reporting():
        try:
            values = tomllib.loads(config.read_text())
        except (OSError, tomllib.TOMLDecodeError) as exc:
            raise ConfigError(f"CONFIG: cannot read '{config}' ({exc})") from None
        kind = values.pop("kind", None)
        out = options.pop("out")
        out = config.parent if out is None else out
        if kind in ANALYSES:
            return _rerun_analysis({"kind": kind, **values}, out, options["force"])
        if kind not in SCENARIOS:
            raise ConfigError(f"CONFIG: 'kind' must be one of {', '.join([*SCENARIOS, *ANALYSES])} (got {kind!r})")
        cls_ref, module = SCENARIOS[kind]
        cfg = _load(cls_ref).from_dict(values)
        importlib.import_module(module).run(cfg, out=out, **options)


def _register() -> None:
    import inspect

    sig = inspect.signature(run_config)
    extra = job_options("")
    extra[0] = extra[0].replace(default=typer.Option(None, "--out", help="Run directory (default: the "
                                                     "directory of CONFIG, which then resumes or reports done)."))
    params = [sig.parameters["config"], *extra]
    run_config.__signature__ = inspect.Signature(params)
    app.command("run", cls=OneLineCommand)(run_config)


_register()

# (module, attribute, sub-command name)
_SUBAPPS = [
    ("crease.cli.furrow", "app", None),
    ("crease.cli.fold", "app", None),
    ("crease.cli.cycle", "app", None),
    ("crease.cli.stability", "app", None),
    ("crease.cli.bend", "app", None),
    ("crease.cli.reproduce", "app", None),
    ("crease.cli.study", "app", None),
    ("crease.theory.cli", "app", "theory"),
    ("crease.experiment.cli", "analyze_app", "analyze"),
    ("crease.experiment.cli", "synth_app", "synth"),
]

for _module, _attr, _name in _SUBAPPS:
    _sub = getattr(importlib.import_module(_module), _attr)
    if _name is None:
        for _cmd in _sub.registered_commands:
            # click's usage errors (an unknown option, a value that is not a number) in one line too
            _cmd.cls = OneLineCommand
            app.registered_commands.append(_cmd)
    else:
        app.add_typer(_sub, name=_name)


def main() -> None:  # pragma: no cover
    app()
