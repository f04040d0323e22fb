"""YAML -> frozen dataclass loading with strict validation.

Every config and scenario file in the project goes through :func:`load_yaml` /
:func:`from_mapping`. The rules, checked recursively:

- unknown keys are rejected (with the list of valid ones);
- missing keys without a default are rejected;
- values must match the annotated type (``int`` accepts only integers, ``float``
  accepts integers and floats but not booleans, ``str``, ``bool``, ``Literal``,
  ``Enum`` by value, ``tuple[float, ...]`` / ``tuple[X, Y]``, ``list``/``dict``
  of any supported type, nested dataclasses, ``X | None``);
- numbers are range-checked with ``field(metadata=rng(lo, hi))``;
- floats must be finite.

A failure raises :class:`ConfigError` naming the file, the key path
(``aircraft[2].initial.alt_m``) and what was expected, in one line.
"""

from __future__ import annotations

import argparse
import dataclasses
import enum
import math
import types
import typing
from pathlib import Path
from typing import Any, Literal, TypeVar, get_args, get_origin, get_type_hints

import yaml

T = TypeVar("T")

_MISSING = object()


class ConfigError(ValueError):
    """A config value failed validation: carries file, key path and expectation."""

    def __init__(self, source: str, key_path: str, expected: str, got: Any = _MISSING):
        self.source = source
        self.key_path = key_path or "<root>"
        self.expected = expected
        got_txt = "" if got is _MISSING else f", got {got!r}"
        super().__init__(f"{source}: {self.key_path}: expected {expected}{got_txt}")


def rng(lo: float | None = None, hi: float | None = None, *, lo_open: bool = False,
        hi_open: bool = False) -> dict[str, Any]:
    """Field metadata for an inclusive (or open) numeric range."""
    return {"range": (lo, hi, lo_open, hi_open)}


def _range_text(lo, hi, lo_open, hi_open) -> str:
    parts = []
    if lo is not None:
        parts.append(f"{'>' if lo_open else '>='} {lo}")
    if hi is not None:
        parts.append(f"{'<' if hi_open else '<='} {hi}")
    return " and ".join(parts)


def _check_range(value: float, meta: dict[str, Any], source: str, path: str, what: str) -> None:
    if "range" not in meta:
        return
    lo, hi, lo_open, hi_open = meta["range"]
    bad = (lo is not None and (value <= lo if lo_open else value < lo)) or (
        hi is not None and (value >= hi if hi_open else value > hi))
    if bad:
        raise ConfigError(source, path, f"{what} {_range_text(lo, hi, lo_open, hi_open)}", value)


def _type_name(tp: Any) -> str:
    if isinstance(tp, type):
        return tp.__name__
    return str(tp).replace("typing.", "")


def _convert(tp: Any, value: Any, source: str, path: str, meta: dict[str, Any]) -> Any:
    origin = get_origin(tp)
    if tp is Any:
        return value
    if origin in (typing.Union, types.UnionType):
        args = get_args(tp)
        if value is None and type(None) in args:
            return None
        non_none = [a for a in args if a is not type(None)]
        errors = []
        for arg in non_none:
            try:
                return _convert(arg, value, source, path, meta)
            except ConfigError as exc:
                errors.append(exc.expected)
        raise ConfigError(source, path, " or ".join(errors + (["null"] if type(None) in args else [])),
                          value)
    if origin is Literal:
        choices = get_args(tp)
        if value not in choices:
            raise ConfigError(source, path, "one of " + ", ".join(repr(c) for c in choices), value)
        return value
    if isinstance(tp, type) and issubclass(tp, enum.Enum):
        try:
            return tp(value)
        except ValueError:
            raise ConfigError(source, path, "one of " + ", ".join(repr(m.value) for m in tp),
                              value) from None
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(source, path, "true or false", value)
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(source, path, "an integer", value)
        _check_range(value, meta, source, path, "an integer")
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(source, path, "a number", value)
        value = float(value)
        if not math.isfinite(value):
            raise ConfigError(source, path, "a finite number", value)
        _check_range(value, meta, source, path, "a number")
        return value
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(source, path, "a string", value)
        return value
    if origin is tuple:
        args = get_args(tp)
        if not isinstance(value, (list, tuple)):
            raise ConfigError(source, path, f"a list ({_type_name(tp)})", value)
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_convert(args[0], v, source, f"{path}[{i}]", meta)
                         for i, v in enumerate(value))
        if len(value) != len(args):
            raise ConfigError(source, path, f"a list of {len(args)} items", value)
        return tuple(_convert(a, v, source, f"{path}[{i}]", meta)
                     for i, (a, v) in enumerate(zip(args, value)))
    if origin is list:
        (arg,) = get_args(tp)
        if not isinstance(value, (list, tuple)):
            raise ConfigError(source, path, "a list", value)
        return [_convert(arg, v, source, f"{path}[{i}]", meta) for i, v in enumerate(value)]
    if origin is dict:
        key_tp, val_tp = get_args(tp)
        if not isinstance(value, dict):
            raise ConfigError(source, path, "a mapping", value)
        out = {}
        for k, v in value.items():
            sub = f"{path}.{k}" if path else str(k)
            out[_convert(key_tp, k, source, sub, {})] = _convert(val_tp, v, source, sub, meta)
        return out
    if dataclasses.is_dataclass(tp):
        return from_mapping(tp, value, source, path)
    raise TypeError(f"configio: unsupported annotation {tp!r} at {path}")


def from_mapping(cls: type[T], data: Any, source: str = "<config>", path: str = "") -> T:
    """Build dataclass ``cls`` from a mapping, validating every field (see module doc)."""
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(source, path, f"a mapping for {cls.__name__}", data)
    hints = get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    unknown = sorted(set(map(str, data)) - set(fields))
    if unknown:
        where = f"{path}.{unknown[0]}" if path else unknown[0]
        raise ConfigError(source, where, "one of the keys " + ", ".join(sorted(fields)),
                          "unknown key")
    kwargs = {}
    for name, f in fields.items():
        sub = f"{path}.{name}" if path else name
        if name in data:
            kwargs[name] = _convert(hints[name], data[name], source, sub, dict(f.metadata))
        elif f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            raise ConfigError(source, sub, f"a value ({_type_name(hints[name])})", "missing key")
    try:
        obj = cls(**kwargs)
    except ValueError as exc:  # __post_init__ cross-field checks
        if isinstance(exc, ConfigError):
            raise
        raise ConfigError(source, path, str(exc)) from None
    return obj


# libyaml's safe loader where PyYAML was built with it (the same documents, ~10x faster to parse:
# the f15 envelope table alone took 0.1 s in pure Python, twice per start)
_SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def read_yaml(path: str | Path) -> Any:
    """Parse a YAML file; syntax errors become :class:`ConfigError` with the file named."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(str(p), "", "a readable file", exc.strerror) from None
    return parse_yaml(text, str(p))


def parse_yaml(text: str, source: str) -> Any:
    """Parse YAML text; syntax errors become :class:`ConfigError` naming ``source``."""
    try:
        return yaml.load(text, Loader=_SAFE_LOADER)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark is not None else ""
        raise ConfigError(source, where, "valid YAML", str(getattr(exc, "problem", exc))) from None


def load_yaml(cls: type[T], path: str | Path) -> T:
    """Load and validate YAML file ``path`` into dataclass ``cls``."""
    return from_mapping(cls, read_yaml(path), str(path))


def to_mapping(obj: Any) -> Any:
    """Inverse of :func:`from_mapping`: dataclasses/enums/tuples -> plain YAML-able data."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: to_mapping(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, enum.Enum):
        return obj.value
    if isinstance(obj, (list, tuple)):
        return [to_mapping(v) for v in obj]
    if isinstance(obj, dict):
        return {k: to_mapping(v) for k, v in obj.items()}
    return obj


CONFIG_DIR = Path(__file__).resolve().parent.parent / "config"


def config_path(*parts: str) -> Path:
    """Path of a file under the project's ``config/`` directory."""
    return CONFIG_DIR.joinpath(*parts)


def positive_seconds(text: str) -> float:
    """argparse type: a finite positive number of seconds (``--duration 155``)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected seconds, got {text!r}") from None
    if not (math.isfinite(value) and value > 0.0):
        raise argparse.ArgumentTypeError(f"expected a positive number of seconds, got {text!r}")
    return value
