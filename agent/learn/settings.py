"""Typed settings checked where they are declared: a field's help and its allowed values live
beside its default, so a config built in Python, read from a TOML file or set by a flag is
checked by the same rule and described by the same words.

Imports nothing heavy: ``freeway train --help`` reads these fields without loading torch.
"""

import copy
import math
import tomllib
from collections.abc import Callable, Mapping
from dataclasses import MISSING, Field, dataclass, field, fields, is_dataclass
from pathlib import Path
from types import NoneType, UnionType
from typing import Any, Literal, Union, get_args, get_origin, get_type_hints


class SettingError(ValueError):
    """A bad value or an unknown key; ``key`` names the setting (dotted for a nested one)."""

    def __init__(self, key: str, problem: str):
        super().__init__(f"{key}: {problem}" if key else problem)
        self.key, self.problem = key, problem


@dataclass(frozen=True)
class Range:
    """Allowed numbers: ``low`` and ``high`` bounds, each closed unless said open; NaN never."""

    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False

    def __call__(self, value: float) -> None:
        below = self.low is not None and (value <= self.low if self.low_open else value < self.low)
        above = self.high is not None and (
            value >= self.high if self.high_open else value > self.high
        )
        if not (below or above or math.isnan(value)):
            return
        if self.high is None:
            raise ValueError(f"must be {'>' if self.low_open else '>='} {self.low:g}, got {value}")
        lo, hi = "(" if self.low_open else "[", ")" if self.high_open else "]"
        raise ValueError(f"must be in {lo}{self.low:g}, {self.high:g}{hi}, got {value}")


def setting(
    default: Any = MISSING,
    help: str = "",
    check: Callable[[Any], None] | None = None,
    factory: Callable[[], Any] | None = None,
) -> Any:
    """A dataclass field with its help and its check (raises ValueError on a bad value)."""
    meta = {"help": help, "check": check}
    if factory is not None:
        return field(default_factory=factory, metadata=meta)
    return field(default=default, metadata=meta)


def check_fields(obj: Any) -> None:
    """Every field's check, and a Literal field's choices (``__post_init__`` calls it); a
    failure is a :class:`SettingError`."""
    kinds = get_type_hints(type(obj))
    for f in fields(obj):
        value, check = getattr(obj, f.name), f.metadata.get("check")
        try:
            if get_origin(kinds[f.name]) is Literal:
                coerce(kinds[f.name], value)
            if check is not None:
                check(value)
        except ValueError as exc:
            raise SettingError(f.name, str(exc)) from None


def help_of(f: Field) -> str:
    return f.metadata.get("help", "")


def annotation(cls: type, name: str) -> Any:
    """The type a field of ``cls`` is declared with (string annotations resolved)."""
    return get_type_hints(cls)[name]


#: A scalar setting's type: the values a TOML file may give for it, and its name in an error.
_SCALARS: dict[type, tuple[tuple[type, ...], str]] = {
    bool: ((bool,), "true or false"),
    int: ((int,), "an integer"),
    float: ((int, float), "a number"),
    str: ((str,), "a string"),
}


def coerce(kind: Any, value: Any) -> Any:
    """``value`` as ``kind`` (int, float, bool, str, a Literal, ``X | None``, a tuple of
    them), as TOML gives it or as text from the command line; ValueError if it is not one."""
    origin, args = get_origin(kind), get_args(kind)
    if origin in (Union, UnionType):
        (inner,) = (a for a in args if a is not NoneType)
        return None if value is None else coerce(inner, value)
    if origin is Literal:
        if value not in args:
            raise ValueError(f"{value!r} is not one of {', '.join(map(str, args))}")
        return value
    if origin is tuple:
        if not isinstance(value, list | tuple):
            raise ValueError(f"expected a list, got {value!r}")
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(coerce(args[0], v) for v in value)
        if len(value) != len(args):
            raise ValueError(f"expected {len(args)} values, got {value!r}")
        return tuple(coerce(a, v) for a, v in zip(args, value, strict=True))
    if kind in _SCALARS:
        accepted, word = _SCALARS[kind]
        if isinstance(value, str) and kind in (int, float):  # text from the command line
            try:
                return kind(value)
            except ValueError:
                pass
        elif isinstance(value, accepted) and (kind is bool or not isinstance(value, bool)):
            return kind(value)
        raise ValueError(f"expected {word}, got {value!r}")
    raise TypeError(f"no rule for settings of type {kind!r}")


def build(cls: type, values: Mapping[str, Any], key: str = "") -> Any:
    """A ``cls`` from a nested mapping (a TOML document): a nested dataclass from a table, every
    other field coerced and checked; an unknown key or a bad value names its dotted key."""
    by_name = {f.name: f for f in fields(cls)}
    kwargs = {}
    for name, value in values.items():
        where = f"{key}{name}"
        if name not in by_name:
            known = ", ".join(by_name)
            raise SettingError(where, f"unknown key; {cls.__name__}'s keys are {known}")
        kind = annotation(cls, name)
        if is_dataclass(kind):
            if not isinstance(value, Mapping):
                raise SettingError(where, f"expected a table of {kind.__name__}'s keys")
            kwargs[name] = build(kind, value, f"{where}.")
            continue
        try:
            kwargs[name] = coerce(kind, value)
        except ValueError as exc:
            raise SettingError(where, str(exc)) from None
    try:
        return cls(**kwargs)
    except SettingError as exc:
        raise SettingError(f"{key}{exc.key}", exc.problem) from None


def read_toml(path: Path) -> dict[str, Any]:
    """A TOML file as a dict; a file that is missing or not TOML is a ValueError naming it."""
    try:
        with path.open("rb") as file:
            return tomllib.load(file)
    except OSError as exc:
        raise ValueError(f"{path}: {exc.strerror}") from None
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{path}: not TOML: {exc}") from None


def merged(base: Mapping[str, Any], dotted: Mapping[str, Any]) -> dict[str, Any]:
    """``base`` (nested) with the ``dotted`` keys (``learner.gamma``) set over it."""
    out = copy.deepcopy(dict(base))
    for key, value in dotted.items():
        *tables, last = key.split(".")
        node = out
        for table in tables:
            node = node.setdefault(table, {})
        node[last] = value
    return out
