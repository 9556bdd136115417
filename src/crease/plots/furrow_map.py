"""The stable furrow over R/ell, from a saved furrow study over the inclusion radius
(``examples/furrow_map_pdms.toml``): where it ends and its divergence fit, with and without surface tension.

- :func:`furrow_map_rows`: one row per point: R/ell, gamma/(mu ell), the end of the stable furrow
  (d_b/ell, V_b/V0, kappa ell and the tip stretch there: ``crease.analysis.furrow.saved_furrow_end``),
  the fit of paper eq. (1) (``k``, ``d_c`` with ``n`` = 2 fixed, and ``n`` free), the stop reason,
  steps, DOFs, wall time;
- :func:`furrow_map_table`: those rows as a Markdown table;
- :func:`furrow_map_figure`: (a) d_b/ell and d_c/ell, (b) kappa ell and the tip stretch at d_b, against
  R/ell, beside the values of a reference without surface tension where given.
"""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path
from typing import Any

import numpy as np

from crease.analysis.furrow import saved_furrow_end
from crease.plots.style import (legend_below, new_figure, not_determined, panel_title, run_columns, save,
                                table_cell, table_head)
from crease.study.dataset import saved_points

FIGSIZE = (8.4, 3.6)


def _number(value: Any) -> float:
    return math.nan if value is None else float(value)


def furrow_map_rows(study_dir: Path | str) -> list[dict[str, Any]]:
    """The rows of a furrow study over ``radius``, ordered by R/ell (see the module)."""
    rows = []
    for p, point in saved_points(study_dir):
        status = str(p["status"].values)
        row: dict[str, Any] = {"status": status, "point": point.name}
        if status != "done":
            rows.append(row | {"criterion": None, "reason": f"the point {status}: {p['failure'].values}"})
            continue
        cfg = tomllib.loads((point / "config.toml").read_text())
        summary = json.loads((point / "summary.json").read_text())
        fit = (summary.get("fits") or {}).get("curvature") or {}
        row.update(saved_furrow_end(point), radius_over_ell=cfg["radius"] / cfg["gap"],
                   gamma_over_mu_ell=float(summary["units"]["gamma_over_mu_ell"]),
                   k_n2=_number(fit.get("k_fixed_exponent")), d_c_n2=_number(fit.get("d_c_fixed_exponent")),
                   k=_number(fit.get("k")), d_c=_number(fit.get("d_c")), exponent=_number(fit.get("exponent")),
                   kappa_decades=_number(fit.get("kappa_decades")), **run_columns(summary))
        rows.append(row)
    return sorted(rows, key=lambda r: r.get("radius_over_ell", math.inf))


def furrow_map_table(rows: list[dict[str, Any]]) -> str:
    """Markdown: R/ell, the end of the stable furrow, d_b/ell, V_b/V0, kappa ell and the tip stretch at d_b,
    k and d_c/ell (n = 2), n free, the stop reason, steps, DOFs, wall time."""
    lines = table_head("$R/\\ell$", "end of the stable furrow", "$d_b/\\ell$", "$V_b/V_0$", "$\\kappa\\ell$ at $d_b$",
                       "tip stretch at $d_b$", "$k$ ($n$ = 2)", "$d_c/\\ell$ ($n$ = 2)",
                       "$n$ free (decades of $\\kappa$)", "the run's stop", "steps", "DOFs", "wall (s)")
    for r in rows:
        if r["status"] != "done":
            lines.append(f"| | not run: {r['reason']} | | | | | | | | | | | |")
            continue
        crit = r["criterion"] or f"not determined: {r['reason']}"
        n = f"{r['exponent']:.2f} ({r['kappa_decades']:.2f})" if math.isfinite(r["exponent"]) else ""
        lines.append(f"| {r['radius_over_ell']:g} | {crit} | {table_cell(r['d_over_ell'], '.4f')} "
                     f"| {table_cell(r['volume_fraction'], '.4f')} | {table_cell(r['kappa_ell'], '.3g')} "
                     f"| {table_cell(r['tip_stretch'], '.3f')} | {table_cell(r['k_n2'], '.3g')} "
                     f"| {table_cell(r['d_c_n2'], '.3f')} "
                     f"| {n} | `{r['stop_reason']}` | {r['steps']} | {r['dofs']} | {r['wall_s']:.0f} |")
    return "\n".join(lines)


def furrow_map_figure(rows: list[dict[str, Any]], path: Path | str, **kwargs) -> Path:
    """Write :func:`build_furrow_map_figure` of ``rows`` (``kwargs``: its reference) to ``path``."""
    return save(build_furrow_map_figure(rows, **kwargs), path)


def build_furrow_map_figure(rows: list[dict[str, Any]], *, reference: dict[float, tuple[float, float]] | None = None,
                            reference_label: str = r"$\gamma = 0$"):
    """(a) d_b/ell and d_c/ell (n = 2), (b) kappa ell and the tip stretch at d_b, against R/ell. The points
    whose d_b is not determined are listed in the legend with their reason, not drawn (nor their d_c). ``reference``:
    R/ell -> (d_b/ell, kappa ell at d_b) without surface tension, marked."""
    from crease.scenarios.block.config import VANISHING_STRETCH

    done = [r for r in rows if r["status"] == "done"]
    a = np.array([r["radius_over_ell"] for r in done], float)
    gamma = sorted({round(r["gamma_over_mu_ell"], 12) for r in done})
    label = ", ".join(rf"$\gamma/\mu\ell$ = {g:g}" for g in gamma)

    def col(key):
        return np.array([r[key] for r in done], float)

    fig = new_figure(FIGSIZE)
    ax, bx = fig.subplots(1, 2)
    ax.plot(a, col("d_over_ell"), "o-", color="k", ms=5, lw=1, label=rf"$d_b$, {label}")
    ended = np.array([bool(r["criterion"]) for r in done])  # eq. (1) describes a sharpening tip only
    ax.plot(a[ended], col("d_c_n2")[ended], "s--", color="tab:blue", mfc="none", ms=5, lw=1,
            label=r"$d_c$ of eq. (1), $n$ = 2")
    bx.plot(a, col("kappa_ell"), "o-", color="k", ms=5, lw=1, label=rf"$\kappa\ell$ at $d_b$, {label}")
    tx = bx.twinx()
    tx.plot(a, col("tip_stretch"), "^:", color="tab:green", ms=5, lw=1, label=r"tip stretch at $d_b$ (right)")
    tx.axhline(VANISHING_STRETCH, color="tab:green", ls="--", lw=0.7,
               label=rf"creasing stretch $\lambda_0$ = {VANISHING_STRETCH} (right)")
    tx.set_ylabel(r"tip stretch at $d_b$", color="tab:green")
    if reference:
        ra = np.array(sorted(reference), float)
        ax.plot(ra, [reference[x][0] for x in ra], "x", color="tab:red", ms=8, mew=1.5,
                label=rf"$d_b$, {reference_label}")
        bx.plot(ra, [reference[x][1] for x in ra], "x", color="tab:red", ms=8, mew=1.5,
                label=rf"$\kappa\ell$ at $d_b$, {reference_label}")
    reasons: dict[str, list[str]] = {}
    for r in done:
        if not r["criterion"]:
            reasons.setdefault(r["reason"], []).append(f"{r['radius_over_ell']:g}")
    for reason, at in reasons.items():
        not_determined(ax, f"d_b at R/ell = {', '.join(at)}", reason)
    for x, ylabel, letter, title in ((ax, r"deflection / $\ell$", "a", r"$d_b$ and $d_c$"),
                                     (bx, r"$\kappa\ell$ at $d_b$", "b", r"the tip at $d_b$")):
        x.set_xlabel(r"$R/\ell$")
        x.set_ylabel(ylabel)
        panel_title(x, letter, title)
    bx.set_yscale("log")
    legend_below(fig, ncols=2)
    return fig
