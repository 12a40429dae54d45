"""Conditions: what a cell's records name, the episode ids, who drives the ego in SUMO, and a
SUMO condition's road."""

from dataclasses import replace
from pathlib import Path

import pytest

from agent.evaluation.conditions import FreewayCondition, SumoCondition, ego_driver
from agent.sumo.config import DEFAULT_NET, EgoDriver, SumoConfig


def test_a_freeway_cells_ids_differ_by_policy_seed_condition_and_index():
    ids = {
        FreewayCondition(i, n).episode_id(p, s, k)
        for i in (8.0, 1.0)
        for n in (0.0, 0.05)
        for p in ("rl", "rl-shield")
        for s in (0, 1)
        for k in (0, 9)
    }
    assert len(ids) == 2 * 2 * 2 * 2 * 2
    assert FreewayCondition(2.0, 0.1).episode_id("rl", 3, 7) == "rl-s3-i2-n0.1-e0007"


def test_a_sumo_condition_names_its_network_by_file_name_and_carries_where_it_is(tmp_path):
    net = tmp_path / "ramp.net.xml"
    cond = SumoCondition.on(net, 16.0, 0.5, ("a", "b"), None)
    assert cond.as_dict() == {"slow_speed_mps": 16.0, "sigma": 0.5, "net": "ramp.net.xml"}
    assert cond.episode_id("sumo-manual", 2, 1) == "sumo-manual-ramp-s2-v16-g0.5-e0001"
    # the same cell on another route is another condition, with the same records' name
    other = SumoCondition.on(net, 16.0, 0.5, ("a",), None)
    assert other != cond and other.as_dict() == cond.as_dict()


def test_a_net_name_that_is_not_its_files_is_refused():
    with pytest.raises(ValueError, match="is not the name of net_file"):
        SumoCondition(18.0, 0.0, "freeway.net.xml", Path("/x/ramp.net.xml"))


def test_a_conditions_sumo_settings_are_its_traffic_on_its_network(tmp_path):
    base = SumoConfig(instant_lane_changes=True)
    base = replace(base, traffic=replace(base.traffic, fast_fraction=0.3))
    ours = SumoCondition(16.0, 0.5).sumo_config(base)
    assert (ours.traffic.slow_speed_mps, ours.traffic.sigma) == (16.0, 0.5)
    assert ours.net_file == DEFAULT_NET and ours.instant_lane_changes
    # the traffic's other settings are the base's
    assert ours.traffic.fast_fraction == 0.3
    theirs = SumoCondition.on(tmp_path / "grid.net.xml", 18.0, 0.0).sumo_config(base)
    assert theirs.net_file == tmp_path / "grid.net.xml"


def test_sumo_drives_the_ego_for_its_own_drivers_only():
    assert ego_driver("sumo-default") is EgoDriver.SUMO_DEFAULT
    assert ego_driver("sumo-manual") is EgoDriver.SUMO_MANUAL
    assert {ego_driver(p) for p in ("rl", "rl-shield", "keep", "a-name-of-a-test")} == {
        EgoDriver.POLICY
    }


def test_a_sumo_condition_runs_one_episode_at_a_time():
    with pytest.raises(ValueError, match="one SUMO episode at a time"):
        SumoCondition(18.0, 0.0).make_env(2)
