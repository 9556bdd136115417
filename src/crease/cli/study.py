"""``crease study``: a scenario over a grid of parameters on Dask (``crease.study``), and ``--status``."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from crease.cli.common import reporting
from crease.errors import ConfigError

app = typer.Typer()


class Display:
    """One rich display: points done / failed / running of the total, and below it a line per running
    point with its own progress (its last checkpoint step). Use ``with display.live:``."""

    def __init__(self, total: int):
        from rich.console import Console, Group
        from rich.live import Live
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
        from rich.text import Text

        console = Console(stderr=True)
        self.bar = Progress(TextColumn("{task.description}"), BarColumn(bar_width=20), MofNCompleteColumn(),
                            TimeElapsedColumn(), console=console)
        self.total = self.bar.add_task("points", total=total)
        self.running = Text()
        self.live = Live(Group(self.bar, self.running), console=console, refresh_per_second=4)
        self.reported: set[str] = set()

    def __call__(self, states, running: dict[str, str]) -> None:
        done = sum(st.status == "done" for st in states)
        failed = [st for st in states if st.status == "failed"]
        going = {name: text for name, text in running.items() if text != "waiting"}
        self.bar.update(self.total, completed=done + len(failed),
                        description=f"done {done}  failed {len(failed)}  running {len(going)}")
        for st in failed:
            if st.point.name not in self.reported:
                self.reported.add(st.point.name)
                self.live.console.print(f"point {st.point.name} failed: {st.reason}", markup=False,
                                        highlight=False)
        self.running.plain = "\n".join(f"  {name}: {text}"[:100] for name, text in going.items())


def report(summary: dict, out: Path) -> None:
    if summary.get("found_finished"):
        typer.echo(f"{out} holds this finished study: {summary['points']} points, {summary['done']} done "
                   f"(--force reruns it)")
        typer.echo(f"results: {out}/ ({summary['dataset']}, summary.json, points/)")
        return
    typer.echo(f"{summary['points']} points: {summary['done']} done ({summary['reused']} found finished), "
               f"{summary['failed']} failed; {summary['timing']['wall_s']:.1f} s")
    for f in summary["failures"]:
        typer.echo(f"failed: {f['point']}: {f['reason']}")
    typer.echo(f"results: {out}/ ({summary['dataset']}, summary.json, points/)")


def print_status(status: dict) -> None:
    state = ("running" if status["running_now"] else "finished" if status["finished"] else "unfinished")
    typer.echo(f"study of {status['scenario']} in {status['path']}: {state}; {status['points']} points: "
               f"{status['done']} done, {status['failed']} failed, {status['running']} running, "
               f"{status['unfinished']} unfinished, {status['not started']} not started")
    for p in status["by_point"]:
        if p["status"] == "failed":
            typer.echo(f"failed: {p['point']}: {p['reason']}")
        elif p["status"] == "running":
            typer.echo(f"running: {p['point']}: {p['progress']}")


def run(spec, *, out, force: bool, threads: int, progress: bool, scheduler: str | None = None,
        workers: int | None = None) -> None:
    """Run a study (``crease run DIR/config.toml`` too; the points' threads are the study's own)."""
    from crease.study.runner import run_study

    if not progress:
        summary = run_study(spec, out, scheduler=scheduler, workers=workers, force=force)
    else:
        display = Display(len(spec.points()))
        with display.live:
            summary = run_study(spec, out, scheduler=scheduler, workers=workers, force=force, progress=display)
    report(summary, out)
    if summary["failed"]:
        raise typer.Exit(1)


@app.command("study")
def study_command(
    study: Optional[Path] = typer.Argument(None, metavar="STUDY", help="The study file (TOML: the scenario "
                                           "and its parameters; docs/study.md)."),
    out: Path = typer.Option(Path("runs/study"), "--out", help="Study directory: points/, study.nc, "
                             "summary.json."),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", help="Address of a running Dask scheduler "
                                            "(e.g. tcp://host:8786); default: a local cluster."),
    workers: Optional[int] = typer.Option(None, "--workers", help="Processes of the local cluster, one "
                                          "thread each; default: the cores."),
    force: bool = typer.Option(False, "--force", help="Replace a study of another configuration, or rerun "
                               "this one, every point afresh."),
    progress: bool = typer.Option(True, "--progress/--no-progress", help="Show progress."),
    status: Optional[Path] = typer.Option(None, "--status", help="Summarise the study in this directory "
                                          "without running anything."),
) -> None:
    """Run a scenario over a grid of parameters on Dask, one run directory per point; a rerun computes
    only what is not finished. Writes study.nc (all points' numbers) and summary.json."""
    from crease.study.config import Study
    from crease.study.runner import study_status

    with reporting(("crease.study.runner",) if not progress else ()):
        if status is not None:
            if study is not None:
                raise ConfigError("--status takes the study directory only (no STUDY file)")
            print_status(study_status(status))
            return
        if study is None:
            raise ConfigError("STUDY: give a study file (or --status DIR)")
        run(Study.read(study), out=out, force=force, threads=1, progress=progress, scheduler=scheduler,
            workers=workers)
