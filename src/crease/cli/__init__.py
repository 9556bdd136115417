"""The ``crease`` command: thin, it parses options, calls the library and reports.

Simulation commands take their options from the scenario's config dataclass (``crease.params``);
``crease run DIR/config.toml`` repeats any run from the configuration it wrote.
"""

from __future__ import annotations

import importlib
import logging
import os
import sys
import tomllib
from pathlib import Path
from typing import Optional

import typer

import crease
from crease.cli.common import job_options, reporting
from crease.errors import ConfigError
from crease.experiment.cli_options import OneLineCommand, OneLineGroup

#: the sub-command groups, loaded when asked for (their modules import scipy, xarray and matplotlib,
#: which a simulation command does not need at its start): name -> (module, typer app)
LAZY_GROUPS = {
    "theory": ("crease.theory.cli", "app"),
    "analyze": ("crease.experiment.cli", "analyze_app"),
    "synth": ("crease.experiment.cli", "synth_app"),
}


def _lazy_group(name: str):
    """The group ``name`` of ``LAZY_GROUPS``, as ``app.add_typer(sub, name=name)`` would have made it."""
    module, attr = LAZY_GROUPS[name]
    sub = getattr(importlib.import_module(module), attr)
    return typer.main.get_group_from_info(
        typer.models.TyperInfo(sub, name=name), pretty_exceptions_short=app.pretty_exceptions_short,
        suggest_commands=app.suggest_commands, rich_markup_mode=app.rich_markup_mode)


class _Commands(dict):
    """The root group's commands: a group of ``LAZY_GROUPS`` is made the first time it is looked up."""

    def __missing__(self, name: str):
        if name not in LAZY_GROUPS:
            raise KeyError(name)
        self[name] = group = _lazy_group(name)
        return group

    def get(self, name: str, default=None):
        try:
            return self[name]
        except KeyError:
            return default

    def __contains__(self, name) -> bool:
        return dict.__contains__(self, name) or name in LAZY_GROUPS


class RootGroup(OneLineGroup):
    """The ``crease`` group: the simulation commands registered at import, the groups of
    ``LAZY_GROUPS`` made from their modules the first time they are named (or listed, for --help)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.commands = _Commands(self.commands)

    def list_commands(self, ctx) -> list[str]:
        made = super().list_commands(ctx)
        return [*made, *(n for n in LAZY_GROUPS if n not in made)]


app = typer.Typer(help="Elastic creases and furrows (Karpitschka et al., PRL 2017).", no_args_is_help=True,
                  cls=RootGroup)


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

# the simulation commands (their groups: LAZY_GROUPS)
_COMMANDS = ["crease.cli.furrow", "crease.cli.fold", "crease.cli.cycle", "crease.cli.stability",
             "crease.cli.bend", "crease.cli.reproduce", "crease.cli.study"]

for _module in _COMMANDS:
    for _cmd in importlib.import_module(_module).app.registered_commands:
        # click's usage errors (an unknown option, a value that is not a number) in one line too
        _cmd.cls = OneLineCommand
        app.registered_commands.append(_cmd)


def main() -> None:
    """The ``crease`` command: ``app``, left by ``os._exit`` once a command has succeeded.

    Every result is written, closed and renamed into place before a command returns; what the normal
    interpreter exit adds is the teardown of NGSolve's meshes, spaces, matrices and threads (0.5 s of a
    7 s furrow run at 20k DOFs), which no result needs. A failing command exits normally."""
    try:
        app()
    except SystemExit as exc:
        if exc.code not in (0, None):
            raise
    logging.shutdown()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0)
