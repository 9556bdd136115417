"""What every simulation command shares: the run-directory options and one way of reporting failures.

A failure is one line on stderr and a non-zero exit: 2 for bad input (``ConfigError``), 1 for a solve
that did not converge or a file that could not be written, 130 for an interrupted run (which says how to
resume it).
"""

from __future__ import annotations

import inspect
import logging
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

import typer

from crease.errors import ConfigError, ConvergenceError, WriteError
from crease.job import Interrupted


def job_options(out: str) -> list[inspect.Parameter]:
    """--out, --force, --threads, --progress."""
    def opt(name, annotation, default):
        return inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, annotation=annotation, default=default)

    return [
        opt("out", Path, typer.Option(Path(out), "--out", help="Run directory.")),
        opt("force", bool, typer.Option(False, "--force", help="Replace a run of another configuration "
                                        "(or rerun a finished one) in --out.")),
        opt("threads", int, typer.Option(2, "--threads", help="NGSolve threads for assembly (the BLAS "
                                         "runs on one).")),
        opt("progress", bool, typer.Option(True, "--progress/--no-progress", help="Show progress.")),
    ]


@contextmanager
def reporting(progress_loggers: tuple[str, ...] = ()) -> Iterator[None]:
    """Turn the library's errors into one line on stderr and an exit code."""
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    for name in progress_loggers:
        logging.getLogger(name).setLevel(logging.INFO)
    try:
        yield
    except ConfigError as exc:
        typer.echo(f"error: {exc}", err=True)
        raise typer.Exit(2)
    except ConvergenceError as exc:
        typer.echo(f"error: the solve did not converge ({exc}); the checkpoint of the last converged step "
                   f"is kept", err=True)
        raise typer.Exit(1)
    except WriteError as exc:
        typer.echo(f"error: {exc}; the run is unfinished (no summary.json)", err=True)
        raise typer.Exit(1)
    except Interrupted as exc:
        typer.echo(f"error: {exc}", err=True)
        raise typer.Exit(130)
