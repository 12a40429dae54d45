"""Flags made from a config's fields: the field's type, check, default and help, and only the
flags given reach the config (so that they go over a file's values)."""

import argparse
import re

import pytest

from agent.cli import Parser
from agent.cli.options import add_flags, given
from agent.learn.config import TrainConfig

FLAGS = {
    "--sim": "sim",
    "--steps": "total_env_steps",
    "--keep": "keep_checkpoints",
    "--gamma": "learner.gamma",
}


def _parser() -> argparse.ArgumentParser:
    parser = Parser(prog="toy", exit_on_error=False)
    add_flags(parser, TrainConfig, FLAGS)
    return parser


def test_only_the_flags_given_reach_the_config():
    args = _parser().parse_args(["--steps", "3", "--gamma", "0.9", "--keep"])
    assert given(args, FLAGS) == {
        "total_env_steps": 3,
        "learner.gamma": 0.9,
        "keep_checkpoints": True,
    }
    assert given(_parser().parse_args([]), FLAGS) == {}


def test_help_shows_each_fields_help_and_default():
    text = " ".join(_parser().format_help().split())
    assert "--sim {freeway,sumo} the simulator to train on (default: freeway)" in text
    assert "--steps STEPS environment steps in all (default: 3000000)" in text
    assert "the next 20 s (default: 0.95)" in text and "--keep also keep every" in text


@pytest.mark.parametrize(
    "argv,says",
    [
        (["--steps", "0"], "must be >= 1, got 0"),
        (["--steps", "many"], "expected an integer, got 'many'"),
        (["--gamma", "1"], "must be in (0, 1), got 1.0"),
        (["--sim", "carla"], "invalid choice: 'carla'"),
    ],
)
def test_a_bad_flag_is_refused_by_its_fields_check(argv, says):
    with pytest.raises(argparse.ArgumentError, match=re.escape(says)):
        _parser().parse_args(argv)
