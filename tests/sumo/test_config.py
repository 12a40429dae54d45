"""The SUMO experiments' typed configuration: a user's SUMO options refused where they are the
bridge's, traffic that makes no sense refused, and the numbers derived from it."""

import subprocess
from dataclasses import replace

import pytest
import sumolib

from agent.sumo.config import (
    RESERVED_OPTIONS,
    EpisodeTiming,
    SumoConfig,
    SumoTraffic,
    check_sumo_options,
)


def test_a_users_own_options_pass_as_a_tuple_of_strings():
    given = ["--emergencydecel.warning-threshold", 2, "--ignore-route-errors=true"]
    assert check_sumo_options(given) == (
        "--emergencydecel.warning-threshold",
        "2",
        "--ignore-route-errors=true",
    )
    assert SumoConfig(sumo_options=["--threads", "1"]).sumo_options == ("--threads", "1")


@pytest.mark.parametrize("option", ["--seed", "--seed=7", "-n", "--collision.action"])
def test_an_option_the_bridge_sets_is_refused_by_name(option):
    name = option.split("=")[0]
    with pytest.raises(ValueError, match=f"the SUMO option {name} is the bridge's to set"):
        check_sumo_options(["--threads", "1", option])
    with pytest.raises(ValueError, match=name):
        SumoConfig(sumo_options=(option,))


def test_the_lane_change_duration_points_to_instant_lane_changes():
    with pytest.raises(ValueError, match="--instant-lane-changes"):
        check_sumo_options(["--lanechange.duration", "0"])


def test_every_reserved_option_is_one_sumo_knows():
    """A misspelt reserved name would refuse nothing: each is in ``sumo --help``."""
    help_text = subprocess.run(
        [sumolib.checkBinary("sumo"), "--help"], capture_output=True, text=True, check=True
    ).stdout
    words = set(help_text.replace(",", " ").split())
    assert {o for o in RESERVED_OPTIONS if o not in words} == set()


@pytest.mark.parametrize(
    "kw, message",
    [
        ({"fast_fraction": 1.5}, r"fast_fraction must be in \[0, 1\]"),
        ({"sigma": -0.1}, r"sigma must be in \[0, 1\]"),
        ({"slow_speed_mps": 30.0}, "slow_speed_mps <= fast_speed_mps"),
        ({"slow_speed_mps": 0.0}, "0 < slow_speed_mps"),
    ],
)
def test_traffic_that_makes_no_sense_is_refused(kw, message):
    with pytest.raises(ValueError, match=message):
        SumoTraffic(**kw)


def test_substeps_and_how_lane_changes_are_counted():
    assert EpisodeTiming().substeps == 10  # 0.1 s steps: ten speed set-points a second
    assert EpisodeTiming(step_length_s=0.25).substeps == 4
    cfg = SumoConfig()
    assert cfg.lane_changes_counted.startswith("continuous")
    assert replace(cfg, instant_lane_changes=True).lane_changes_counted.startswith("instant")
