"""The combined dataset of a study (``study.nc``): the points' summaries on the grid of its parameters.

One dimension per axis of the study (a parameter's values, with its unit and meaning; ``point`` for a
``[[points]]`` list, its values as coordinates along it). Each number of the points' summaries is a
variable named by its path (``final.d_over_ell`` -> ``final_d_over_ell``), NaN where it is not
determined or the point is not done; its ``ancillary_variables`` names the variable with the reason
(the summary's ``reason`` beside it, e.g. ``fits_curvature_reason``) where there is one. Strings
(``stop_reason``, the reasons) are string variables, "" where absent; flags are 0/1. ``status`` says done, failed or pending, ``failure``
the failed point's one-line reason. Run history (timing, versions, the step a run resumed from) is
left out: the same study gives the same dataset however often it was interrupted.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import xarray as xr

from crease import io
from crease.params import specs
from crease.study.config import POINT_AXIS, Study, _value_text, config_class

#: summary entries that are the history of a run, not its result
SKIP = {"kind", "timing", "versions", "resumed_from_step"}


def flatten(summary: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """The entries of a summary by their dotted path (``final.d_over_ell``), nested dicts flattened."""
    out: dict[str, Any] = {}
    for key, value in summary.items():
        if not prefix and key in SKIP:
            continue
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, f"{name}."))
        else:  # a list is kept to tell that the entry is not a scalar in every point
            out[name] = value
    return out


def _kind(values: list) -> str:
    given = [v for v in values if v is not None]
    if any(isinstance(v, (list, dict)) for v in given):
        return "list"
    if given and all(isinstance(v, bool) for v in given):
        return "flag"
    if given and len(given) == len(values) and all(type(v) is int for v in given):
        return "integer"
    if given and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in given):
        return "number"
    if not given:
        return "number"
    return "text" if all(isinstance(v, str) for v in given) else "mixed"


def _coords(study: Study) -> dict[str, Any]:
    declared = specs(config_class(study.scenario))
    coords: dict[str, Any] = {}
    for name, values in study.axes.items():
        if name == POINT_AXIS:
            coords[POINT_AXIS] = (POINT_AXIS, np.arange(len(values)),
                                  {"long_name": "index of the point in the study file's [[points]]", "units": "1"})
            for key in dict.fromkeys(k for row in values for k in row):
                col = [row.get(key, study.default(key)) for row in values]
                coords[key] = (POINT_AXIS, _array(col), _param_attrs(declared[key][0]))
            continue
        coords[name] = (name, _array(values), _param_attrs(declared[name][0]))
    return coords


def _param_attrs(spec) -> dict[str, str]:
    attrs = {"long_name": spec.help}
    if spec.unit:
        attrs["units"] = spec.unit
    return attrs


def _array(values: list) -> np.ndarray:
    kind = _kind(values)
    if kind == "integer":
        return np.array(values, dtype=np.int64)
    if kind == "number":
        return np.array([np.nan if v is None else v for v in values], dtype=float)
    if kind == "flag":
        return np.array([bool(v) for v in values])
    return np.array(["" if v is None else v if isinstance(v, str) else _value_text(v) for v in values],
                    dtype=object)


def study_dataset(study: Study, states: list, summaries: dict[str, dict]) -> xr.Dataset:
    """The dataset of ``study`` from its point states (``crease.study.runner.PointState``, in the order
    of ``study.points()``) and the summaries of the points done (name -> summary)."""
    import crease

    dims = tuple(study.axes)
    shape = study.shape
    flat = {st.point.name: flatten(summaries[st.point.name]) for st in states
            if st.status == "done" and st.point.name in summaries}
    paths = list(dict.fromkeys(k for f in flat.values() for k in f))

    def grid(values: list, dtype) -> np.ndarray:
        return np.array(values, dtype=dtype).reshape(shape)

    coords = _coords(study)
    data: dict[str, Any] = {
        "status": (dims, grid([st.status for st in states], object),
                   {"long_name": "state of the point: done, failed or pending (not run to its end)"}),
        "failure": (dims, grid([st.reason or "" for st in states], object),
                    {"long_name": "why the point failed (one line; empty unless failed)"}),
        "point_name": (dims, grid([st.point.name for st in states], object),
                       {"long_name": "the point's run directory under points/"}),
    }
    for path in paths:
        col = [flat.get(st.point.name, {}).get(path) for st in states]
        kind = _kind(col)
        if kind == "list":  # not a number of the grid (a list in some point's summary)
            continue
        attrs = {"long_name": f"{path} in the point's summary.json"}
        reason = path.rsplit(".", 1)[0] + ".reason" if "." in path else None
        if reason in paths and reason != path:
            attrs["ancillary_variables"] = reason.replace(".", "_")
        if kind == "number":
            values = grid([np.nan if v is None else v for v in col], float)
        elif kind == "integer":
            values = grid(col, np.int64)
        elif kind == "flag":
            values = grid([-1 if v is None else int(v) for v in col], np.int8)
            attrs.update(flag_values=np.array([-1, 0, 1], dtype=np.int8),
                         flag_meanings="not_determined false true")
        else:
            values = grid(["" if v is None else str(v) for v in col], object)
        name = path.replace(".", "_")
        # a number named as a parameter (the fold's fold_length, as computed) is kept beside it
        data["summary_" + name if name in data or name in coords else name] = (dims, values, attrs)
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update({"Conventions": io.CF_CONVENTIONS, "title": f"crease study of {study.scenario}",
                     "kind": "study", "scenario": study.scenario, "source": f"crease {crease.__version__}",
                     "references": "Karpitschka, Eggers, Pandey & Snoeijer, Cusp-shaped elastic creases and "
                     "furrows, Phys. Rev. Lett. (2017)",
                     "comment": "one point per run directory points/<point_name>/; the variables are the "
                     "numbers of their summary.json, in the units that summary states; NaN: not "
                     "determined (see ancillary_variables) or the point not done (status)"})
    if study.preset is not None:
        ds.attrs["preset"] = study.preset
    for name, value in study.fixed.items():
        ds.attrs[f"fixed_{name}"] = value if isinstance(value, (int, float, str)) and not isinstance(
            value, bool) else _value_text(value)
    return ds


def saved_points(study_dir) -> list[tuple[xr.Dataset, Any]]:
    """Each point of a saved study: its slice of ``study.nc`` (``status``, ``failure``, the parameters)
    and its run directory, ``points/<point_name>``."""
    from pathlib import Path

    study_dir = Path(study_dir)
    ds = io.read_dataset(study_dir / "study.nc")
    dims = ds["status"].dims
    out = []
    for index in np.ndindex(*(ds.sizes[d] for d in dims)):
        p = ds.isel(dict(zip(dims, index)))
        out.append((p, study_dir / "points" / str(p["point_name"].values)))
    return out
