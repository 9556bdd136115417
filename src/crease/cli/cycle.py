"""``crease cycle``: the hysteresis loop of paper Fig. 2 (options from CycleConfig)."""

from __future__ import annotations

import typer

from crease import params
from crease.cli.common import job_options, reporting
from crease.scenarios.cycle.config import CycleConfig

app = typer.Typer()


def report(summary: dict, out) -> None:
    t = summary["transition"]

    def num(key, fmt=".5g"):
        v = t.get(key)
        return "not determined" if v is None else format(v, fmt)

    typer.echo(f"stop: {summary['stop_reason']} ({summary['stop_message']})")
    typer.echo(f"d_b/ell = {num('d_b')}, d_M/ell = {num('d_maxwell')}, d0/ell = {num('d0')}; fold length at "
               f"d_b {num('fold_length_at_db')} ell; {summary['steps']} states, {summary['timing']['wall_s']:.0f} s")
    if (end := t.get("deflation_end")) is not None:
        typer.echo(f"the crease's deflation ended at V/V0 = {end['volume_fraction']:.5g}, X_C = "
                   f"{end['fold_reference_length']:.5g} ell, before --final-volume: {end['reason']}")
    typer.echo(f"results: {out}/ (summary.json, branch.nc, figures/cycle.png)")


def run(cfg: CycleConfig, *, out, force: bool, threads: int, progress: bool) -> None:
    from crease.scenarios.cycle.job import run_cycle

    report(run_cycle(cfg, out, threads=threads, force=force), out)


def _cycle(values: dict, *, out, force: bool, threads: int, progress: bool) -> None:
    with reporting(("crease.scenarios.cycle",) if progress else ()):
        run(CycleConfig.with_overrides(**values), out=out, force=force, threads=threads, progress=progress)


app.command("cycle")(params.command(
    CycleConfig, _cycle, job_options("runs/cycle"), name="cycle",
    doc="The hysteresis loop of paper Fig. 2: the furrow snaps into a crease at d_b, the crease shrinks back "
        "on re-inflation and vanishes at d0; writes summary.json, branch.nc, figures/cycle.png."))
