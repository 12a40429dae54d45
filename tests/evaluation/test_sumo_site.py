"""A worker's SUMO site: one SUMO kept between episodes and cells, each condition's scenario
files written once, empty collision output dropped, its folder gone at close."""

from agent.contract import DrivingConfig
from agent.contract.streams import Stream
from agent.evaluation.conditions import SumoCondition
from agent.evaluation.rollout import rollout
from agent.evaluation.sumo_site import SumoSite
from agent.policy.policies import KeepPolicy
from agent.sumo.config import RunnerConfig, SumoConfig


def test_one_sumo_serves_every_cell_and_its_files_go_at_close(tmp_path):
    site = SumoSite(RunnerConfig(), SumoConfig(), DrivingConfig(), tmp_path / "out", tmp_path)
    runner = site.runner
    cells = [SumoCondition(18.0, 0.0), SumoCondition(16.0, 0.5)]
    ends = []
    try:
        for cond in cells * 2:  # each cell twice: its files are written the first time only
            env = site.env(cond, "sumo-manual", 0, Stream.EVALUATE)
            (end,) = rollout(env, KeepPolicy("sumo-manual"), 1, 0)
            env.close()  # the episode's env, not the site's SUMO
            site.ended(cond.episode_id("sumo-manual", 0, 0))
            ends.append(end)
            assert site.runner is runner
        assert set(site.files) == set(cells)
        assert all(e.metrics["steps"] == 60 and e.metrics["collisions"] == 0 for e in ends)
        # the same cell twice is the same episode on the kept SUMO
        assert ends[0].metrics == ends[2].metrics and ends[1].metrics == ends[3].metrics
        assert ends[0].metrics != ends[1].metrics
    finally:
        site.close()
    assert not site.tmp.exists()
    # no collision: SUMO's collision output was empty and is not kept
    assert not list((tmp_path / "out" / "collisions").glob("*.xml"))
