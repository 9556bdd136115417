"""The furrow-crease cycle over R/ell, from a saved cycle study (``examples/parameter_map.toml``): which
numbers of the loop are universal and which are not.

(a) the deflections d_b (end of the stable furrow), d_M (Maxwell) and d0 (the fold vanishes), in ell;
(b) the fold length at d_b and the tip radius that appears at d0, in ell; (c) the exponents of the
crease at d_b, the cusp (2/3) and the contact traction (1/2). Points whose loop did not close are
listed in the legend with their stop reason. Reads only ``study.nc``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from crease import io
from crease.plots.style import legend_below, new_figure, not_determined, panel_title, save


def parameter_map_figure(study: Path | str, out: Path | str | None = None) -> Path:
    """Write ``figures/parameter_map.png`` of the study directory ``study`` (or ``out``)."""
    study = Path(study)
    return save(build_parameter_map_figure(study),
                Path(out) if out is not None else study / "figures" / "parameter_map.png")


def _column(ds, name: str) -> np.ndarray:
    return np.asarray(ds[name].values, dtype=float) if name in ds else np.full(ds.sizes["point"], np.nan)


def build_parameter_map_figure(study: Path | str):
    ds = io.read_dataset(Path(study) / "study.nc")
    gap = float(ds.attrs["fixed_gap"]) if "fixed_gap" in ds.attrs else float(np.asarray(ds["gap"].values)[0])
    ratio = np.asarray(ds["radius"].values, dtype=float) / gap
    done = np.asarray(ds["status"].values) == "done"
    fig = new_figure((11.0, 4.2))
    ax, bx, cx = fig.subplots(1, 3)
    panel_title(ax, "a", "deflections of the loop")
    panel_title(bx, "b", "lengths at the jumps")
    panel_title(cx, "c", "exponents of the crease at d_b")
    for k, (a, name, label, style) in enumerate(((ax, "transition_d_b", "d_b: the stable furrow ends", "o-"),
                                  (ax, "transition_d_maxwell", "d_M: Maxwell point", "s--"),
                                  (ax, "transition_d0", "d0: the fold vanishes", "^:"),
                                  (bx, "transition_fold_length_at_db", "fold length at d_b", "o-"),
                                  (bx, "transition_tip_radius_jump_at_d0", "tip radius at d0", "s--"),
                                  (cx, "transition_crease_at_db_cusp_exponent", "cusp exponent", "o-"),
                                  (cx, "transition_crease_at_db_traction_exponent", "traction exponent", "s--"))):
        y = _column(ds, name)
        ok = done & np.isfinite(y)
        a.plot(ratio[ok], y[ok], style, ms=4, color=f"C{k}", label=label)  # one colour per quantity
    for value, text in ((2 / 3, "2/3"), (0.5, "1/2")):
        cx.axhline(value, color="0.6", lw=0.6)
        cx.annotate(text, (1.0, value), xycoords=("axes fraction", "data"), ha="right", va="bottom", fontsize=7)
    closed = done & np.isfinite(_column(ds, "transition_d0"))
    stops = np.asarray(ds["stop_reason"].values) if "stop_reason" in ds else np.full(ratio.size, "")
    for r, status, stop in zip(ratio[~closed], np.asarray(ds["status"].values)[~closed], stops[~closed]):
        not_determined(ax, f"R/ell = {r:.3g}", stop if status == "done" and stop else status)
    ax.set_ylabel("d / ell")
    bx.set_ylabel("length / ell")
    cx.set_ylabel("exponent")
    for a in (ax, bx, cx):
        a.set_xlabel("R / ell")
    legend_below(fig, ncols=3)
    return fig
