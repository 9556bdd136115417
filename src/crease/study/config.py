"""A study file: one scenario over a grid (or a list) of its parameters, checked before anything runs.

    scenario = "furrow"          # furrow, fold or cycle
    preset = "fig2-plane"        # furrow only (default: fig2, as crease furrow)
    threads = 1                  # NGSolve threads of each point (default 1)
    [parameters]                 # names as the scenario's options, values in their units
    radius = [1.5, 2.1]          # a list is an axis of the grid: the lists are crossed
    tip-size = 0.01              # a single value holds for every point
    [[points]]                   # optional: a list of points (each a table), crossed with the grid
    gap = 2.4

Every value is checked against its declaration (``crease.params``) here: an unknown name, a value out
of its range or an empty list is a one-line ``ConfigError``. The rules between parameters
(``Config.check``) are checked per point: a point that breaks one is recorded as failed with its line.
"""

from __future__ import annotations

import difflib
import importlib
import itertools
import tomllib
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from crease.errors import ConfigError
from crease.params import _base, check_value, option_name, specs

#: scenario -> its config class (the same table as ``crease run``'s)
SCENARIOS = {
    "furrow": "crease.scenarios.furrow.config:FurrowConfig",
    "fold": "crease.scenarios.block.config:CreaseConfig",
    "cycle": "crease.scenarios.cycle.config:CycleConfig",
}
KEYS = ("scenario", "preset", "threads", "parameters", "points")
#: the name of the axis of a ``[[points]]`` list in the dataset
POINT_AXIS = "point"


def config_class(scenario: str):
    module, _, attr = SCENARIOS[scenario].partition(":")
    return getattr(importlib.import_module(module), attr)


def _value_text(v: Any) -> str:
    """A value as it appears in a point's name (shortest round trip for floats)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return ":".join(_value_text(x) for x in v)
    return repr(v) if isinstance(v, float) else str(v)


@dataclass(frozen=True)
class Point:
    """One point: its name (its directory under ``points/``), its index in the grid, its values."""

    name: str
    index: tuple[int, ...]
    values: dict[str, Any]


@dataclass(frozen=True)
class Study:
    """A checked study: the scenario, the fixed values, the axes of the grid (name -> values, in the
    order of the file; the ``[[points]]`` list is the axis ``point`` of dicts)."""

    scenario: str
    preset: str | None
    threads: int
    fixed: dict[str, Any]
    axes: dict[str, list]

    @classmethod
    def read(cls, path: Path | str) -> "Study":
        path = Path(path)
        try:
            values = tomllib.loads(path.read_text())
        except (OSError, tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
            raise ConfigError(f"STUDY: cannot read '{path}' ({exc})") from None
        return cls.from_dict(values, source=path.name)

    @classmethod
    def from_dict(cls, values: dict[str, Any], *, source: str = "study") -> "Study":
        def fail(text: str):
            raise ConfigError(f"{source}: {text}")

        unknown = sorted(set(values) - set(KEYS))
        if unknown:
            fail(f"unknown key(s) {', '.join(unknown)} (allowed: {', '.join(KEYS)})")
        scenario = values.get("scenario")
        if scenario not in SCENARIOS:
            fail(f"scenario must be one of {', '.join(SCENARIOS)} (got {scenario!r})")
        declared = {n: s for n, s in specs(config_class(scenario)).items() if s[0].cli}
        preset = values.get("preset")
        if scenario == "furrow":
            from crease.scenarios.furrow.config import PRESETS

            preset = "fig2" if preset is None else preset
            if preset not in PRESETS:
                fail(f"preset must be one of {', '.join(PRESETS)} (got {preset!r})")
        elif preset is not None:
            fail(f"preset is for the furrow only (scenario {scenario} has none)")
        threads = values.get("threads", 1)
        from crease.fe.parallel import check_threads

        try:
            check_threads(threads)
        except ConfigError as exc:
            fail(f"threads: {exc}".replace("--threads ", ""))

        def name_of(key: str, where: str) -> str:
            name = key.replace("-", "_")
            if name not in declared:
                close = difflib.get_close_matches(name, declared, n=1)
                hint = f" (did you mean {option_name(close[0])[2:]}?)" if close else ""
                fail(f"{where}: unknown parameter '{key}' for {scenario}{hint}; the names are those of "
                     f"crease {scenario} --help")
            return name

        def check(name: str, value: Any, where: str) -> None:
            spec, tp, _ = declared[name]
            try:
                check_value(name, spec, tp, value)
            except ConfigError as exc:
                fail(f"{where}: {exc}")

        params = values.get("parameters", {})
        if not isinstance(params, dict):
            fail("[parameters] must be a table of name = value or name = [values]")
        fixed: dict[str, Any] = {}
        axes: dict[str, list] = {}
        for key, value in params.items():
            name = name_of(key, "parameters")
            where = f"parameters.{key}"
            if _is_axis(declared[name][1], value):
                if not value:
                    fail(f"{where}: an empty list (give at least one value)")
                for v in value:
                    check(name, v, where)
                if len({_value_text(v) for v in value}) != len(value):
                    fail(f"{where}: a value is repeated (each point once)")
                axes[name] = list(value)
            else:
                check(name, value, where)
                fixed[name] = value
        points = values.get("points")
        if points is not None:
            if not isinstance(points, list) or not points or not all(isinstance(p, dict) for p in points):
                fail("points must be a non-empty list of tables ([[points]] name = value ...)")
            rows = []
            for i, p in enumerate(points):
                row = {}
                for key, value in p.items():
                    name = name_of(key, f"points[{i}]")
                    if name in fixed or name in axes:
                        fail(f"points[{i}].{key}: also given in [parameters]")
                    check(name, value, f"points[{i}].{key}")
                    row[name] = value
                rows.append(row)
            if len({_point_text(r) for r in rows}) != len(rows):
                fail("points: a point is repeated (each point once)")
            axes[POINT_AXIS] = rows
        return cls(scenario=scenario, preset=preset, threads=threads, fixed=fixed, axes=axes)

    def to_dict(self) -> dict[str, Any]:
        """The study as its file would say it, every default filled in (``study.toml`` of DIR)."""
        params = {**self.fixed, **{k: v for k, v in self.axes.items() if k != POINT_AXIS}}
        out: dict[str, Any] = {"scenario": self.scenario, "threads": self.threads, "parameters": params}
        if self.preset is not None:
            out["preset"] = self.preset
        if POINT_AXIS in self.axes:
            out["points"] = self.axes[POINT_AXIS]
        return out

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(len(v) for v in self.axes.values())

    def points(self) -> list[Point]:
        """Every point of the grid, in the order of the file (the last axis fastest)."""
        names = list(self.axes)
        out = []
        for index in itertools.product(*(range(len(v)) for v in self.axes.values())):
            varying: dict[str, Any] = {}
            for name, i in zip(names, index):
                v = self.axes[name][i]
                varying.update(v if name == POINT_AXIS else {name: v})
            out.append(Point(name=_point_text(varying) or "default", index=index,
                             values={**self.fixed, **varying}))
        return out

    def _base(self) -> dict[str, Any]:
        if self.scenario != "furrow":
            return {}
        from crease.scenarios.furrow.config import PRESETS

        return dict(PRESETS[self.preset], preset=self.preset)

    def default(self, name: str) -> Any:
        """The value of a parameter that a point does not give: the preset's, or the declared default."""
        base = self._base()
        return base[name] if name in base else specs(config_class(self.scenario))[name][2]

    def point_config(self, point: Point):
        """The scenario's config of a point, validated (a ``ConfigError`` if it breaks a rule)."""
        return config_class(self.scenario).from_dict({**self._base(), **point.values})


def _is_axis(tp, value: Any) -> bool:
    """A list is an axis of the grid, but for a parameter that is itself a tuple (a list of lists is)."""
    if not isinstance(value, list):
        return False
    base, _ = _base(tp)
    if typing.get_origin(base) is tuple:
        return bool(value) and all(isinstance(v, list) for v in value) or not value
    return True


#: the longest name of a point's directory; a longer one is cut and ends in a hash of the whole
NAME_MAX = 120


def _point_text(values: dict[str, Any]) -> str:
    name = ",".join(f"{option_name(k)[2:]}={_value_text(v)}" for k, v in values.items())
    if len(name) <= NAME_MAX:
        return name
    import hashlib

    return f"{name[:NAME_MAX - 17]},sha1={hashlib.sha1(name.encode()).hexdigest()[:10]}"
