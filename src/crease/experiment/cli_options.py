"""Options and the command class of ``crease analyze|synth|theory``: every bad option is one line
``error: <message>`` on stderr and exit status 2, before any work.

A numeric option is declared by a :class:`crease.params.Spec` (the library's own, checked where it is
used too): :func:`option` makes its typer option, help text and check while click parses from it.
Click's own usage errors (a missing option, ``--frames nan``) are shortened to one line by
:class:`OneLineCommand`.
"""

from __future__ import annotations

import typer
from typer.core import TyperCommand, TyperGroup

from typing import Any

from crease.errors import ConfigError
from crease.experiment.checks import check_output_folder
from crease.params import Spec, help_text


def _usage_errors() -> tuple[type, ...]:
    """The usage-error classes of the click that typer runs on (its own copy in newer typer)."""
    out = []
    for module in ("typer._click.exceptions", "click.exceptions"):
        try:
            out.append(__import__(module, fromlist=["UsageError"]).UsageError)
        except (ImportError, AttributeError):
            pass
    return tuple(out)


_USAGE_ERRORS = _usage_errors()


def _one_line(call, *args, **kwargs):
    """``call(*args, **kwargs)``, a click usage error printed as one line ``error: ...`` (exit status 2)."""
    try:
        return call(*args, **kwargs)
    except _USAGE_ERRORS as exc:
        typer.echo(f"error: {' '.join(exc.format_message().split())}", err=True)
        raise typer.Exit(2) from None


class OneLineCommand(TyperCommand):
    """A typer command whose usage errors are one line ``error: ...`` (exit status 2)."""

    def make_context(self, info_name, args, parent=None, **extra):
        return _one_line(super().make_context, info_name, args, parent=parent, **extra)


class OneLineGroup(TyperGroup):
    """A typer group whose usage errors (no such command, no such option) are one line too."""

    def make_context(self, info_name, args, parent=None, **extra):
        return _one_line(super().make_context, info_name, args, parent=parent, **extra)

    def resolve_command(self, ctx, args):
        return _one_line(super().resolve_command, ctx, args)


def fail(exc: Exception) -> None:
    """Print ``error: <exc>`` (one line) on stderr and exit with status 2."""
    typer.echo(f"error: {' '.join(str(exc).split())}", err=True)
    raise typer.Exit(2)


def option_check(check):
    """A typer option callback running ``check(option_name, value)`` on a given value (not on
    ``None``; each of a repeated option's values); a :class:`ConfigError` becomes ``error: <message>``
    on stderr and exit status 2."""

    def callback(ctx: typer.Context, param: typer.CallbackParam, value):
        if value is None or ctx.resilient_parsing:
            return value
        name = max(param.opts, key=len) if param.opts else param.name
        try:
            for v in value if isinstance(value, (list, tuple)) else [value]:
                check(name, v)
        except ConfigError as exc:
            fail(exc)
        return value

    return callback


def option(default: Any, spec: Spec, *decls: str, tp: Any = float) -> Any:
    """A typer option declared by ``spec``: its help (meaning, unit, range, default) and its check while
    click parses (a value of type ``tp`` that ``spec`` allows, each value of a repeated option)."""
    shown = None if default is ... or default is None else default
    return typer.Option(default, *decls, help=help_text(spec, tp, shown), show_default=False,
                        callback=option_check(lambda name, value: spec.check(name, value, tp)))


def output_folder():
    """Option callback: the value must be a writable output folder (:func:`check_output_folder`)."""
    return option_check(lambda name, value: check_output_folder(value, name))
