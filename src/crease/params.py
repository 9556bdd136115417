"""Parameters declared once: a config dataclass field carries its help, unit and allowed range, and its
command-line option, its validation and its documentation are made from that declaration.

    @dataclass(frozen=True, kw_only=True)
    class FurrowConfig(Config):
        radius: float = param(2.1, "inclusion radius R", unit="mm", gt=0)

``validate(cfg)`` checks every field against its declaration and raises a one-line ``ConfigError``
naming the option and the allowed range; a config class adds the rules between fields in ``check()``.
``options(cls)`` gives the typer options of a command, ``table(cls)`` a Markdown table for the docs.
"""

from __future__ import annotations

import dataclasses
import inspect
import math
import numbers
import typing
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np
import typer

from crease.errors import ConfigError


@dataclass(frozen=True)
class Spec:
    """What a parameter is and which values it may take."""

    help: str
    unit: str = ""
    gt: float | None = None
    ge: float | None = None
    lt: float | None = None
    le: float | None = None
    choices: tuple | None = None
    flag: str | None = None  # for a bool: "--name/--other-name"
    cli: bool = True
    option: str | None = None  # the command-line name, where it is not the field's: "--axis"

    @staticmethod
    def _num(v: float) -> str:
        """``v`` short (``%g``); an integer in full where ``%g`` would round it (2^63 - 1)."""
        if float(v).is_integer() and float(f"{v:g}") != v:
            return str(int(v))
        return f"{v:g}"

    def allowed(self) -> str:
        """The allowed values in words, e.g. 'in (0, 1]', '> 0 mm', 'one of plane, axisym'."""
        if self.choices is not None:
            return "one of " + ", ".join(str(c) for c in self.choices)
        lo = self.gt if self.gt is not None else self.ge
        hi = self.lt if self.lt is not None else self.le
        unit = f" {self.unit}" if self.unit else ""
        if lo is not None and hi is not None:
            return (f"in {'(' if self.gt is not None else '['}{self._num(lo)}, {self._num(hi)}"
                    f"{')' if self.lt is not None else ']'}{unit}")
        if lo is not None:
            return f"{'>' if self.gt is not None else '>='} {self._num(lo)}{unit}"
        if hi is not None:
            return f"{'<' if self.lt is not None else '<='} {self._num(hi)}{unit}"
        return "any value"

    def accepts(self, v: float) -> bool:
        return ((self.gt is None or v > self.gt) and (self.ge is None or v >= self.ge)
                and (self.lt is None or v < self.lt) and (self.le is None or v <= self.le))

    def check(self, name: str, value: Any, tp: Any = float) -> Any:
        """``value`` if it is a ``tp`` this spec allows, else a one-line ConfigError naming ``name``."""
        check_value(name, self, tp, value)
        return value


def need(cond: bool, option: str, allowed: str, value: Any) -> None:
    """A one-line ``ConfigError`` naming ``--option`` and what it must be, unless ``cond``."""
    if not cond:
        raise ConfigError(f"--{option} must be {allowed} (got {value})")


def param(default: Any, help: str, **spec: Any) -> Any:
    """A dataclass field declared with its ``Spec`` (help, unit, bounds gt/ge/lt/le, choices)."""
    return field(default=default, metadata={"spec": Spec(help=help, **spec)})


def option_name(name: str, spec: Spec | None = None) -> str:
    """The option of field ``name`` (``spec.option`` if it names one); a name given as an option stays."""
    if spec is not None and spec.option:
        return spec.option
    return name if name.startswith("-") else "--" + name.replace("_", "-")


def specs(cls) -> dict[str, tuple[Spec, Any, Any]]:
    """{field name: (spec, type, default)} of the declared fields of ``cls``."""
    hints = typing.get_type_hints(cls)
    return {f.name: (f.metadata["spec"], hints[f.name], f.default) for f in dataclasses.fields(cls)
            if "spec" in f.metadata}


def _base(tp) -> tuple[Any, bool]:
    """(the non-None type, whether None is allowed) of an annotation like ``float | None``."""
    args = typing.get_args(tp)
    if type(None) in args:
        rest = [a for a in args if a is not type(None)]
        return (rest[0] if len(rest) == 1 else typing.Union[tuple(rest)]), True
    return tp, False


def _is_number(v) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, (bool, np.bool_))


def check_value(name: str, spec: Spec, tp, value: Any) -> None:
    """One declared field; raises a one-line ConfigError naming ``--name``."""
    base, nullable = _base(tp)
    opt = option_name(name, spec)
    if value is None:
        if nullable:
            return
        raise ConfigError(f"{opt} must be given ({spec.allowed()})")
    if spec.choices is not None:
        if value not in spec.choices:
            raise ConfigError(f"{opt} must be {spec.allowed()} (got {value!r})")
        return
    origin = typing.get_origin(base)
    if base is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{opt} must be true or false (got {value!r})")
        return
    if origin is tuple:
        items = typing.get_args(base)
        if not isinstance(value, (tuple, list)) or len(value) != len(items):
            raise ConfigError(f"{opt} must be {len(items)} values (got {value!r})")
        for v, t in zip(value, items):
            if not _is_number(v) or not math.isfinite(v) or (t is int and int(v) != v):
                raise ConfigError(f"{opt} must be {len(items)} finite numbers (got {value!r})")
        return
    if base is int:
        if not (_is_number(value) and float(value).is_integer()):
            raise ConfigError(f"{opt} must be an integer {spec.allowed()} (got {value!r})")
    elif base is float:
        if not _is_number(value) or not math.isfinite(value):
            raise ConfigError(f"{opt} must be a finite number {spec.allowed()} (got {value!r})")
    elif base is str:
        if not isinstance(value, str):
            raise ConfigError(f"{opt} must be text (got {value!r})")
        return
    if not spec.accepts(value):
        kind = "an integer " if base is int else ""
        raise ConfigError(f"{opt} must be {kind}{spec.allowed()} (got {value!r})")


class Config:
    """Base of the config dataclasses: validation from the declarations, dict and TOML round trip."""

    def check(self) -> None:
        """Rules between fields (one-line ConfigError); the declared ranges are checked before."""

    def validate(self) -> None:
        for name, (spec, tp, _) in specs(type(self)).items():
            check_value(name, spec, tp, getattr(self, name))
        self.check()

    def to_dict(self) -> dict[str, Any]:
        d = dataclasses.asdict(self)
        return {k: (list(v) if isinstance(v, tuple) else v) for k, v in d.items()}

    @classmethod
    def from_dict(cls, values: dict[str, Any]):
        """An instance from a dict (as read back from config.toml), validated; unknown names refused."""
        known = {f.name: f for f in dataclasses.fields(cls)}
        unknown = sorted(set(values) - set(known))
        if unknown:
            raise ConfigError(f"unknown parameter(s) {', '.join(unknown)} for {cls.__name__}")
        hints = typing.get_type_hints(cls)
        conv = {}
        for k, v in values.items():
            base, _ = _base(hints[k])
            conv[k] = tuple(v) if typing.get_origin(base) is tuple and isinstance(v, list) else v
        cfg = cls(**conv)
        cfg.validate()
        return cfg


def options(cls, *, defaults: dict[str, Any] | None = None) -> list[inspect.Parameter]:
    """Typer options for the declared fields of ``cls`` (keyword parameters with ``None`` defaults, so
    that an option not given leaves the config's own default, or a preset's, in place)."""
    out = []
    defaults = defaults or {}
    for name, (spec, tp, default) in specs(cls).items():
        if not spec.cli:
            continue
        base, _ = _base(tp)
        decls = [spec.flag] if (base is bool and spec.flag) else [option_name(name, spec)]
        annotation = typing.Optional[base]
        out.append(inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, annotation=annotation,
                                     default=typer.Option(None, *decls, show_default=False,
                                                          help=help_text(spec, base, defaults.get(name, default)))))
    return out


def help_text(spec: Spec, base: Any, shown: Any) -> str:
    """An option's help: meaning, unit, allowed values and default, from its spec."""
    unit = f" ({spec.unit})" if spec.unit else ""
    rng = "" if spec.allowed() == "any value" or base is bool else f"; {spec.allowed()}"
    dflt = "" if shown is None or base is bool else f"; default {shown}"
    return f"{spec.help}{unit}{rng}{dflt}."


def command(cls, body: Callable[..., None], extra: list[inspect.Parameter], *, name: str, doc: str):
    """A function for ``typer`` whose options are those of ``cls`` plus ``extra``; it calls
    ``body(values, **extra_values)`` with ``values`` the options that were given."""
    fields_ = [p.name for p in options(cls)]

    def cmd(**kwargs):
        given = {k: kwargs.pop(k) for k in fields_ if kwargs.get(k) is not None}
        for k in fields_:
            kwargs.pop(k, None)
        return body(given, **kwargs)

    cmd.__signature__ = inspect.Signature(extra + options(cls))
    cmd.__name__ = name
    cmd.__doc__ = doc
    return cmd


def table(cls) -> str:
    """A Markdown table of the declared parameters: option, meaning, unit, allowed values, default."""
    rows = ["| option | meaning | unit | allowed | default |", "|---|---|---|---|---|"]
    for name, (spec, tp, default) in specs(cls).items():
        rows.append(f"| `{option_name(name, spec)}` | {spec.help} | {spec.unit} | {spec.allowed()} | {default} |")
    return "\n".join(rows)
