"""Does the plane-strain furrow crease before the inclusion drains? From a saved furrow study over the
inclusion radius R and the wall tension Gamma (``examples/wall_tension_threshold.toml``).

- :func:`furrow_outcome`: how one furrow ended: ``crease`` (the stable furrow ends, by the cycle's
  criterion ``crease.analysis.furrow.stable_furrow_end``), ``drained`` (still a furrow at the run's
  final volume, the drained one), ``wall collapses`` (``wall_instability`` first), or the stop reason;
- :func:`threshold_rows`: one row per point, with its tip stretch lambda_tip against V/V0;
- :func:`threshold_table`: those rows as a Markdown table;
- :func:`threshold_figure`: lambda_tip against V/V0 for each Gamma, with the flat surface's creasing
  stretch lambda_0 and the drained volume, and the outcome of each (R/ell, Gamma).
"""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path
from typing import Any

import numpy as np

from crease.analysis.furrow import converged_steps, saved_furrow_end
from crease.io import read_dataset
from crease.plots.style import (legend_below, new_figure, panel_title, run_columns, save, table_cell,
                                table_head)
from crease.study.dataset import saved_points

FIGSIZE = (8.4, 6.6)
#: marker of each outcome in the figure
OUTCOME_MARKERS = {"crease": ("*", "tab:red"), "drained": ("o", "tab:blue"), "wall collapses": ("v", "0.3")}


def furrow_outcome(stop_reason: str, end: dict[str, Any], final_volume: float, target: float) -> str:
    """How a furrow run ended: ``crease`` where ``end`` (``stable_furrow_end``) has a criterion,
    ``drained`` where it reached its target volume (V/V0 = ``target``) still a furrow, ``wall collapses``
    on ``wall_instability``, else the stop reason."""
    if end.get("criterion"):
        return "crease"
    if stop_reason == "target_reached" and final_volume <= target * (1 + 1e-9):
        return "drained"
    if stop_reason == "wall_instability":
        return "wall collapses"
    return stop_reason


def threshold_rows(study_dir: Path | str) -> list[dict[str, Any]]:
    """The rows of a plane-strain furrow study over ``radius`` and ``wall_tension``, ordered by Gamma,
    then R/ell: R/ell, Gamma (N/m), Gamma/(mu ell), the outcome, V/V0, d/ell, the tip stretch at the end
    (at d_b for a crease), the smallest tip stretch, the wall's smallest hoop stretch, the stop reason,
    steps, DOFs, wall time, the target volume, and ``volume_fraction_steps``/``tip_stretch_steps``: the
    converged steps."""
    rows = []
    for p, point in saved_points(study_dir):
        status = str(p["status"].values)
        if status != "done":
            rows.append({"status": status, "point": point.name, "outcome": f"the point {status}"})
            continue
        cfg = tomllib.loads((point / "config.toml").read_text())
        summary = json.loads((point / "summary.json").read_text())
        ds = read_dataset(point / "branch.nc")
        end = saved_furrow_end(point, ds)
        ok = converged_steps(ds)
        v, lam = ds["volume_fraction"].values[ok], ds["tip_stretch"].values[ok]
        outcome = furrow_outcome(summary["stop_reason"], end, float(v[-1]), cfg["final_volume"])
        at = ({"volume_fraction": end["volume_fraction"], "d_over_ell": end["d_over_ell"],
               "tip_stretch": end["tip_stretch"]} if outcome == "crease" else
              {"volume_fraction": float(v[-1]), "d_over_ell": summary["final"]["d_over_ell"],
               "tip_stretch": float(lam[-1])})
        gamma, units = cfg["wall_tension"], summary["units"]
        rows.append({"status": status, "point": point.name, "radius_over_ell": cfg["radius"] / cfg["gap"],
                     "wall_tension": gamma, "wall_tension_over_mu_ell": gamma / (units["mu_Pa"] * units["ell_m"]),
                     "outcome": outcome, **at, "tip_stretch_min": float(np.min(lam)),
                     "wall_stretch": float(ds["wall_min_stretch"].values[ok][-1]),
                     "target_volume": cfg["final_volume"], **run_columns(summary), "volume_fraction_steps": v,
                     "tip_stretch_steps": lam})
    return sorted(rows, key=lambda r: (r.get("wall_tension", math.inf), r.get("radius_over_ell", math.inf)))


def threshold_table(rows: list[dict[str, Any]]) -> str:
    """Markdown: Gamma, R/ell, the outcome, V/V0, d/ell and the tip stretch there, the smallest tip
    stretch, the wall stretch, the stop reason, steps, DOFs, wall time."""
    lines = table_head("$\\Gamma$ (N/m)", "$\\Gamma/(\\mu\\ell)$", "$R/\\ell$", "the furrow", "$V/V_0$", "$d/\\ell$",
                       "tip stretch", "smallest tip stretch", "wall stretch", "the run's stop", "steps", "DOFs",
                       "wall (s)")
    for r in rows:
        if r["status"] != "done":
            lines.append(f"| | | | {r['outcome']} ({r['point']}) | | | | | | | | | |")
            continue
        lines.append(f"| {r['wall_tension']:g} | {r['wall_tension_over_mu_ell']:.3g} | {r['radius_over_ell']:.3g} "
                     f"| {r['outcome']} | {table_cell(r['volume_fraction'], '.4f')} "
                     f"| {table_cell(r['d_over_ell'], '.3f')} "
                     f"| {table_cell(r['tip_stretch'], '.3f')} | {table_cell(r['tip_stretch_min'], '.3f')} "
                     f"| {table_cell(r['wall_stretch'], '.3f')} | `{r['stop_reason']}` | {r['steps']} | {r['dofs']} "
                     f"| {table_cell(r['wall_s'], '.0f')} |")
    return "\n".join(lines)


def threshold_figure(rows: list[dict[str, Any]], path: Path | str) -> Path:
    """Write :func:`build_threshold_figure` of ``rows`` to ``path``."""
    return save(build_threshold_figure(rows), path)


def build_threshold_figure(rows: list[dict[str, Any]]):
    """(a)-(c) the tip stretch against V/V0 for each wall tension, up to three (one curve per R/ell, its
    end marked by its outcome), with the flat surface's creasing stretch lambda_0; the next letter, the
    outcome of each (R/ell, Gamma). Unused panels are hidden."""
    from crease.scenarios.block.config import VANISHING_STRETCH

    done = [r for r in rows if r["status"] == "done"]
    gammas = sorted({r["wall_tension"] for r in done})
    radii = sorted({r["radius_over_ell"] for r in done})
    colours = {a: c for a, c in zip(radii, ("tab:green", "tab:orange", "tab:purple", "tab:brown", "tab:pink",
                                            "tab:olive", "tab:cyan", "tab:gray"))}
    fig = new_figure(FIGSIZE)
    axes = fig.subplots(2, 2).ravel()
    for ax, (k, gamma) in zip(axes[:3], enumerate(gammas[:3])):
        for r in (r for r in done if r["wall_tension"] == gamma):
            colour = colours.get(r["radius_over_ell"], "k")
            ax.plot(r["volume_fraction_steps"], r["tip_stretch_steps"], "-", color=colour, lw=1.2,
                    label=rf"$R/\ell$ = {r['radius_over_ell']:g}")
            marker, mc = OUTCOME_MARKERS.get(r["outcome"], ("x", "k"))
            ax.plot([r["volume_fraction"]], [r["tip_stretch"]], marker, color=mc, ms=10 if marker == "*" else 7,
                    mec="k", mew=0.6, label=r["outcome"])
        ax.axhline(VANISHING_STRETCH, color="k", ls="--", lw=0.8, label=rf"$\lambda_0$ = {VANISHING_STRETCH}")
        for target in {r["target_volume"] for r in done if r["wall_tension"] == gamma}:
            ax.axvline(target, color="tab:blue", ls=":", lw=0.8, label=rf"drained, $V/V_0$ = {target:g}")
        ax.set_xlim(1.02, 0.0)
        ax.set_xlabel(r"$V/V_0$ (deflating $\rightarrow$)")
        ax.set_ylabel(r"tip stretch $\lambda_{tip}$")
        g_nd = next(r["wall_tension_over_mu_ell"] for r in done if r["wall_tension"] == gamma)
        panel_title(ax, "abc"[k], rf"$\Gamma$ = {gamma:g} N/m ($\Gamma/\mu\ell$ = {g_nd:.2g})")
    ax = axes[3]
    for r in done:
        marker, mc = OUTCOME_MARKERS.get(r["outcome"], ("x", "k"))
        ax.plot([r["radius_over_ell"]], [r["wall_tension"]], marker, color=mc, ms=13 if marker == "*" else 9,
                mec="k", mew=0.6, label=r["outcome"])
    ax.set_yscale("log")
    ax.set_yticks(gammas, [f"{g:g}" for g in gammas])
    ax.minorticks_off()
    ax.set_xticks(radii, [f"{a:g}" for a in radii])
    ax.margins(0.15)
    ax.set_xlabel(r"$R/\ell$")
    ax.set_ylabel(r"wall tension $\Gamma$ (N/m)")
    panel_title(ax, "abcd"[len(gammas[:3])], "the outcome of each furrow")
    for extra in axes[len(gammas[:3]):3]:
        extra.set_visible(False)
    legend_below(fig, ncols=3)
    return fig
