"""``crease bend``: the bent block whose inner face creases (options from BendConfig)."""

from __future__ import annotations

import typer

from crease import params
from crease.cli.common import job_options, reporting
from crease.scenarios.bend.config import BendConfig

app = typer.Typer()

PROGRESS = ("crease.scenarios.bend.job", "crease.scenarios.block.model")


def report(summary: dict, out) -> None:
    cs = summary["crease_strain"]
    fit = summary["fits"]["crease_strain"]
    strain = (f"crease strain {cs:.5f} +- {fit['crease_strain_err']:.1g} (L -> 0 from {fit['n_points']} creases)"
              if cs is not None else f"crease strain not determined ({summary['crease_strain_reason']})")
    cusp = summary["fits"]["cusp"]
    law = (f"cusp exponent {cusp['exponent']:.4f} over {cusp['decades']:.2f} decades" if cusp["exponent"] is not None
           else f"cusp exponent not determined ({cusp.get('reason')})")
    typer.echo(f"{strain}; {law}")
    typer.echo(f"results: {out}/ (summary.json, branch.nc, fields/, figures/bend.png)")


def run(cfg: BendConfig, *, out, force: bool, threads: int, progress: bool) -> None:
    from crease.scenarios.bend.job import run_bend

    with reporting(PROGRESS if progress else ()):
        summary = run_bend(cfg, out, threads=threads, force=force)
    report(summary, out)


def _bend(values: dict, **job) -> None:
    with reporting():
        cfg = BendConfig.from_dict(values)
    run(cfg, **job)


app.command("bend")(params.command(
    BendConfig, _bend, job_options("runs/bend"), name="bend",
    doc="A block bent in plane strain until its inner face creases: the crease strain, the cusp; writes "
        "config.toml, branch.nc, summary.json, fields/, figures/bend.png."))
