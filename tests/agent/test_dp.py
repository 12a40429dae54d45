"""The DP optimum is exact: equal to exhaustive search, never beaten by another policy."""

import itertools

import numpy as np
import pytest
import torch

from agent.contract import DrivingConfig
from agent.dp import DPPolicy, solve
from agent.evaluate import Condition, run_condition
from agent.model import QNetwork
from agent.policies import KeepPolicy, QPolicy
from agent.sim.freeway import FreewayBatch
from agent.sim.scenario import TrafficConfig, draw_scenario, episode_rng


def exhaustive_best(scenario, traffic, cfg) -> float:
    seqs = np.array(list(itertools.product(range(7), repeat=cfg.horizon_steps)))
    b = FreewayBatch(len(seqs), traffic, cfg)
    b.load(range(len(seqs)), [scenario] * len(seqs))
    ret, alive = np.zeros(len(seqs)), np.ones(len(seqs), bool)
    for k in range(cfg.horizon_steps):
        res = b.step(seqs[:, k])
        ret += np.where(alive, res.reward, 0.0)
        alive &= ~(res.terminated | res.truncated)
    return float(ret.max())


@pytest.mark.parametrize("horizon", [3, 4])
@pytest.mark.parametrize("interval", [1.0, 2.0])
def test_dp_equals_exhaustive_search(horizon, interval):
    cfg = DrivingConfig(horizon_steps=horizon)
    traffic = TrafficConfig(entry_interval_s=interval)
    for episode in range(4):
        sc = draw_scenario(episode_rng(11, episode), traffic, horizon)
        # Start the ego close behind traffic so that collisions and lane changes matter.
        ahead = sc.entry_times_s < 0
        sc.entry_times_s[ahead] = sc.entry_times_s[ahead] / 4
        assert solve(sc, traffic, cfg).value == pytest.approx(
            exhaustive_best(sc, traffic, cfg), abs=1e-9
        )


class RandomPolicy:
    name = "random"

    def __init__(self, seed: int):
        self.rng = np.random.default_rng(seed)

    def act(self, grids):
        return self.rng.integers(0, 7, len(grids))


def test_dp_plan_replays_to_its_value_and_beats_other_policies():
    cond = Condition(1.0)
    dp = DPPolicy()
    dp_records = run_condition(dp, cond, episodes=6, seed=5)
    torch.manual_seed(0)
    others = [KeepPolicy(), QPolicy(QNetwork())] + [RandomPolicy(s) for s in range(5)]
    other_returns = [[r.ret for r in run_condition(p, cond, episodes=6, seed=5)] for p in others]
    for k, d in enumerate(dp_records):
        assert d.ret == pytest.approx(dp.values[k], abs=1e-6)
        assert all(d.ret >= returns[k] for returns in other_returns)
        assert d.collisions == 0
