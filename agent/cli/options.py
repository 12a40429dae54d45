"""Flags made from the fields of a typed config: each flag's type, check, default and help are
its field's (:mod:`agent.learn.settings`), so the two cannot disagree."""

import argparse
from collections.abc import Mapping
from dataclasses import Field, fields, is_dataclass
from typing import Any, Literal, get_args, get_origin

from agent.cli.common import checked
from agent.learn.settings import annotation, help_of


def field_at(cls: type, key: str) -> tuple[type, Field, Any]:
    """The dataclass that holds dotted ``key``, its field, and the field's default value."""
    owner, default = cls, cls()
    *tables, name = key.split(".")
    for table in tables:
        owner, default = annotation(owner, table), getattr(default, table)
    (found,) = (f for f in fields(owner) if f.name == name)
    return owner, found, getattr(default, name)


def add_flags(parser: argparse.ArgumentParser, cls: type, flags: Mapping[str, str]) -> None:
    """One flag per ``flags`` entry (flag -> dotted key of ``cls``), stored under its key and
    only when given (:func:`given`), so that the flags go over a config file's values."""
    for flag, key in flags.items():
        owner, f, default = field_at(cls, key)
        kind = annotation(owner, f.name)
        text = help_of(f) + ("" if default is None else f" (default: {default})")
        if kind is bool:
            parser.add_argument(
                flag, dest=key, action="store_true", default=argparse.SUPPRESS, help=help_of(f)
            )
            continue
        assert not is_dataclass(kind), f"{flag}: a table is set from a file, not a flag"
        choices = get_args(kind) if get_origin(kind) is Literal else None
        parser.add_argument(
            flag,
            dest=key,
            type=str if choices else checked(kind, f.metadata.get("check"), f.name),
            choices=choices,
            default=argparse.SUPPRESS,
            metavar=None if choices else flag[2:].upper().replace("-", "_"),
            help=text,
        )


def given(args: argparse.Namespace, flags: Mapping[str, str]) -> dict[str, Any]:
    """The dotted keys the command line set, with their values."""
    return {key: getattr(args, key) for key in flags.values() if hasattr(args, key)}
