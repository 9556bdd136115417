"""The end of the stable furrow against the surface tension, from a saved furrow study over ``surface_tension``.

- :func:`furrow_end_rows`: one row per point of the study directory (``study.nc``, and each point's
  ``branch.nc`` and ``summary.json``): gamma/(mu ell), d_b/ell, V_b/V0, kappa ell and the tip stretch at
  d_b (``crease.analysis.furrow.saved_furrow_end``), the stop reason, steps, DOFs, wall time;
- :func:`furrow_end_table`: those rows as a Markdown table;
- :func:`surface_tension_figure`: (a) d_b/ell, (b) kappa ell at d_b, against gamma/(mu ell).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from crease.analysis.furrow import saved_furrow_end
from crease.io import read_dataset
from crease.plots.style import (legend_below, new_figure, not_determined, panel_title, run_columns, save,
                                table_cell, table_head)
from crease.study.dataset import saved_points

FIGSIZE = (8.4, 3.4)
#: one line style per mesh, in the order of the rows
MESH_STYLES = ("o-", "s--", "^:", "d-.")


def furrow_end_rows(study_dir: Path | str) -> list[dict[str, Any]]:
    """The rows of a furrow study with an axis ``surface_tension`` (N/m; other axes, such as a
    ``[[points]]`` list of meshes, crossed with it), ordered by mesh, then gamma."""
    study_dir = Path(study_dir)
    ds = read_dataset(study_dir / "study.nc")
    if ds.attrs.get("scenario") != "furrow" or "surface_tension" not in ds.dims:
        raise ValueError(f"{study_dir}: not a furrow study along surface_tension")
    rows = []
    for p, point in saved_points(study_dir):
        status = str(p["status"].values)
        row: dict[str, Any] = {"surface_tension": float(p["surface_tension"].values), "status": status,
                               "point": point.name}
        if status != "done":
            rows.append(row | stable_furrow_end_not_run(status, str(p["failure"].values)))
            continue
        summary = json.loads((point / "summary.json").read_text())
        row.update(saved_furrow_end(point), gamma_over_mu_ell=float(summary["units"]["gamma_over_mu_ell"]),
                   tip_size=float(summary["mesh"]["tip_size_ell"]),
                   surface_size=float(summary["mesh"]["surface_size_ell"]), **run_columns(summary))
        rows.append(row)
    return sorted(rows, key=lambda r: (-r.get("tip_size", math.inf), -r.get("surface_size", math.inf),
                                       r["surface_tension"]))


def stable_furrow_end_not_run(status: str, failure: str) -> dict[str, Any]:
    reason = f"the point {status}" + (f": {failure}" if failure else "")
    return {"criterion": None, "reason": reason, "d_over_ell": math.nan, "volume_fraction": math.nan,
            "kappa_ell": math.nan, "tip_stretch": math.nan, "gamma_over_mu_ell": math.nan}


def _num(value: Any, fmt: str) -> str:
    return table_cell(value, fmt, "not determined")


def _kappa(r: dict[str, Any]) -> str:
    """kappa ell at d_b, with the steps either side in brackets where they are known."""
    k = _num(r["kappa_ell"], ".3g")
    a, b = r.get("kappa_ell_before", math.nan), r.get("kappa_ell_after", math.nan)
    return f"{k} ({a:.3g}-{b:.3g})" if math.isfinite(r["kappa_ell"]) and math.isfinite(a) and math.isfinite(b) else k


def furrow_end_table(rows: list[dict[str, Any]]) -> str:
    """Markdown: the mesh, gamma/(mu ell), d_b/ell, V_b/V0, kappa ell, tip stretch, criterion, stop reason, steps,
    DOFs, wall time."""
    lines = table_head("mesh: tip, surface ($\\ell$)", "$\\gamma/(\\mu\\ell)$", "$d_b/\\ell$", "$V_b/V_0$",
                       "$\\kappa\\ell$ at $d_b$ (the steps either side)", "tip stretch at $d_b$",
                       "end of the stable furrow", "the run's stop", "steps", "DOFs", "wall (s)")
    for r in rows:
        crit = r.get("criterion") or f"not determined: {r.get('reason')}"
        mesh = f"{r['tip_size']:g}, {r['surface_size']:g}" if "tip_size" in r else ""
        lines.append(f"| {mesh} | {_num(r.get('gamma_over_mu_ell'), 'g')} | {_num(r['d_over_ell'], '.4f')} "
                     f"| {_num(r['volume_fraction'], '.5f')} | {_kappa(r)} "
                     f"| {_num(r['tip_stretch'], '.3f')} | {crit} | `{r.get('stop_reason', r['status'])}` "
                     f"| {r.get('steps', '')} | {r.get('dofs', '')} | {_num(r.get('wall_s'), '.0f')} |")
    return "\n".join(lines)


def surface_tension_figure(rows: list[dict[str, Any]], path: Path | str, *,
                           reference: tuple[float, float] | None = None) -> Path:
    """(a) d_b/ell and (b) kappa ell at d_b (grey: over the steps either side) against gamma/(mu ell), one
    series per mesh; a point whose d_b is not determined is listed in the legend, not drawn. ``reference``: (d_b/ell, kappa ell) of ``crease cycle`` at
    gamma = 0, marked."""
    fig = new_figure(FIGSIZE)
    ax_d, ax_k = fig.subplots(1, 2)
    meshes = list(dict.fromkeys((r.get("tip_size"), r.get("surface_size")) for r in rows))
    for ax, key, label, letter in ((ax_d, "d_over_ell", r"$d_b/\ell$", "a"),
                                   (ax_k, "kappa_ell", r"$\kappa\ell$ at $d_b$", "b")):
        for m, (mesh, style) in enumerate(zip(meshes, MESH_STYLES)):
            sel = [r for r in rows if (r.get("tip_size"), r.get("surface_size")) == mesh]
            g = np.array([r.get("gamma_over_mu_ell", math.nan) for r in sel], float)
            y = np.array([r[key] for r in sel], float)
            ok = np.isfinite(g) & np.isfinite(y)
            name = (f"tip {mesh[0]:g}, surface {mesh[1]:g} " + r"$\ell$") if mesh[0] is not None else "crease furrow"
            ax.plot(g[ok], y[ok], style, ms=5, lw=1, mfc="k" if m == 0 else "none", color="k", label=name)
            if key == "kappa_ell":  # the tip sharpens at an almost fixed load: kappa from one step to the next
                near = np.array([[r.get("kappa_ell_before", math.nan), r[key], r.get("kappa_ell_after", math.nan)]
                                 for r in sel], float)
                span = ok & np.all(np.isfinite(near), axis=1)
                shift = 2e-4 * (m - 0.5 * (len(meshes) - 1))  # side by side, not on top of each other
                ax.vlines(g[span] + shift, near[span].min(axis=1), near[span].max(axis=1), color="0.6", lw=2,
                          zorder=1,
                          label=r"$\kappa\ell$ over the steps either side of $d_b$")
            other = np.array([r.get("criterion") not in (None, "volume_minimum") for r in sel]) & ok
            if other.any():
                ax.plot(g[other], y[other], "o", mfc="none", color="tab:blue", ms=11,
                        label="ended by a loss of stability or the tip fold")
        ax.set_xlabel(r"$\gamma/(\mu\ell)$")
        ax.set_ylabel(label)
        panel_title(ax, letter, label + r" against $\gamma/(\mu\ell)$")
        if reference is not None:
            ax.plot([0.0], [reference[0 if key == "d_over_ell" else 1]], "x", color="tab:red", ms=9, mew=1.5,
                    label=r"crease cycle, $\gamma = 0$")
    for r in rows:
        if not (r.get("criterion") and math.isfinite(r["d_over_ell"])):
            gamma = r.get("gamma_over_mu_ell")
            name = f"gamma/(mu ell) = {gamma:g}" if gamma is not None and math.isfinite(gamma) else r["point"]
            not_determined(ax_d, f"d_b at {name}", r.get("reason"))
    legend_below(fig, ncols=2)
    return save(fig, path)
