"""Flags made from a config's fields: the field's type, check, default and help, and only the
flags given reach the config (so that they go over a file's values)."""

import argparse
import re
from dataclasses import dataclass
from typing import Literal

import pytest

from agent.cli import Parser
from agent.cli.options import add_flags, given
from agent.learn.settings import Range, check_fields, setting


@dataclass(frozen=True)
class Inner:
    rate: float = setting(0.5, "a share", Range(0, 1, high_open=True))

    def __post_init__(self) -> None:
        check_fields(self)


@dataclass(frozen=True)
class Toy:
    mode: Literal["fast", "slow"] = setting("fast", "how")
    count: int = setting(2, "how many", Range(low=1))
    keep: bool = setting(False, "keep them")
    inner: Inner = setting(help="a table", factory=Inner)

    def __post_init__(self) -> None:
        check_fields(self)


FLAGS = {"--mode": "mode", "--count": "count", "--keep": "keep", "--rate": "inner.rate"}


def _parser() -> argparse.ArgumentParser:
    parser = Parser(prog="toy", exit_on_error=False)
    add_flags(parser, Toy, FLAGS)
    return parser


def test_only_the_flags_given_reach_the_config():
    args = _parser().parse_args(["--count", "3", "--rate", "0.25", "--keep"])
    assert given(args, FLAGS) == {"count": 3, "inner.rate": 0.25, "keep": True}
    assert given(_parser().parse_args([]), FLAGS) == {}


def test_help_shows_each_fields_help_and_default():
    text = " ".join(_parser().format_help().split())
    for shown in ("--mode {fast,slow} how (default: fast)", "--count COUNT how many (default: 2)"):
        assert shown in text
    assert "--rate RATE a share (default: 0.5)" in text and "--keep keep them" in text


@pytest.mark.parametrize(
    "argv,says",
    [
        (["--count", "0"], "must be >= 1, got 0"),
        (["--count", "two"], "expected an integer, got 'two'"),
        (["--rate", "1"], "must be in [0, 1), got 1.0"),
        (["--mode", "medium"], "invalid choice: 'medium'"),
    ],
)
def test_a_bad_flag_is_refused_by_its_fields_check(argv, says):
    with pytest.raises(argparse.ArgumentError, match=re.escape(says)):
        _parser().parse_args(argv)
