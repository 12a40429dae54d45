"""The DP optimum is exact: equal to exhaustive search, never beaten by another policy."""

import itertools

import numpy as np
import pytest
import torch

from agent.contract import LANE_DELTA, DrivingConfig
from agent.evaluation.conditions import FreewayCondition
from agent.evaluation.evaluate import run_condition
from agent.policy.model import QNetwork
from agent.policy.policies import KeepPolicy, QPolicy
from agent.sim.dp import DPPolicy, Traffic, clear_actions, solve
from agent.sim.env import FreewayVectorEnv
from agent.sim.freeway import FreewayBatch
from agent.sim.scenario import TrafficConfig, draw_scenario, episode_rng


def exhaustive_best(scenario, traffic, cfg, first: int | None = None) -> float:
    """The best return over all 7^H action sequences (those that start with ``first``)."""
    seqs = np.array(list(itertools.product(range(7), repeat=cfg.horizon_steps)))
    if first is not None:
        seqs = seqs[seqs[:, 0] == first]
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


def exhaustive_clear(scenario, traffic, cfg) -> np.ndarray:
    """(7,) per first action: whether some sequence of feasible actions starting with it
    meets nothing through the horizon, by stepping all 7^H of them in the simulator."""
    seqs = np.array(list(itertools.product(range(7), repeat=cfg.horizon_steps)))
    b = FreewayBatch(len(seqs), traffic, cfg)
    b.load(range(len(seqs)), [scenario] * len(seqs))
    ok = np.ones(len(seqs), bool)
    for k in range(cfg.horizon_steps):
        res = b.step(seqs[:, k])
        ok &= ~res.terminated & (res.applied == seqs[:, k])
    return np.array([ok[seqs[:, 0] == a].any() for a in range(7)])


@pytest.mark.parametrize("horizon", [3, 4])
def test_clear_actions_equal_exhaustive_search(horizon):
    """The supervisor's plan of the lane ahead (:func:`clear_actions`) against every action
    sequence the simulator can step, in scenes dense enough that some in-lane actions are
    doomed and others not."""
    cfg = DrivingConfig(horizon_steps=horizon)
    mixed = 0
    for interval, episode in itertools.product((1.0, 2.0), range(12)):
        traffic = TrafficConfig(entry_interval_s=interval)
        sc = draw_scenario(episode_rng(11, episode), traffic, cfg.horizon_steps)
        ahead = sc.entry_times_s < 0
        sc.entry_times_s[ahead] = sc.entry_times_s[ahead] / 4
        known = Traffic(sc.lanes, sc.speeds_mps, np.zeros(len(sc.lanes)), sc.entry_times_s)
        clear = clear_actions(known, sc.ego_lane, sc.ego_speed_mps, traffic.n_lanes, horizon, cfg)
        assert np.array_equal(clear, exhaustive_clear(sc, traffic, cfg)), (interval, episode)
        in_lane = clear[LANE_DELTA == 0]  # always feasible at these speeds
        mixed += in_lane.any() and not in_lane.all()
    assert mixed >= 2


class RandomPolicy:
    name = "random"

    def __init__(self, seed: int):
        self.rng = np.random.default_rng(seed)

    def act(self, grids):
        return self.rng.integers(0, 7, len(grids))


def test_dp_plan_replays_to_its_value_and_beats_other_policies():
    cond = FreewayCondition(1.0)
    dp = DPPolicy()
    dp_records = run_condition(dp, cond, episodes=6, seed=5)
    torch.manual_seed(0)
    others = [KeepPolicy(), QPolicy(QNetwork())] + [RandomPolicy(s) for s in range(5)]
    other_returns = [[r.ret for r in run_condition(p, cond, episodes=6, seed=5)] for p in others]
    for k, d in enumerate(dp_records):
        assert d.ret == pytest.approx(dp.values[k], abs=1e-6)
        assert all(d.ret >= returns[k] for returns in other_returns)
        assert d.collisions == 0


def follow_table(sc, traffic, cfg, first: int) -> float:
    """Return of taking ``first``, then the DP table's action in every state reached."""
    sol = solve(sc, traffic, cfg, keep_table=True)
    b = FreewayBatch(1, traffic, cfg)
    b.load([0], [sc])
    ret = 0.0
    for t in range(cfg.horizon_steps):
        a = first if t == 0 else sol.action_at(t, b.ego_lane[0], b.ego_v[0], b.ego_x[0])
        res = b.step(np.array([a]))
        ret += float(res.reward[0])
        if res.terminated[0] or res.truncated[0]:
            break
    return ret


@pytest.mark.parametrize("interval", [1.0, 2.0])
def test_table_labels_states_off_the_optimal_path_optimally(interval):
    cfg = DrivingConfig(horizon_steps=4)
    traffic = TrafficConfig(entry_interval_s=interval)
    for episode in range(3):
        sc = draw_scenario(episode_rng(13, episode), traffic, cfg.horizon_steps)
        ahead = sc.entry_times_s < 0
        sc.entry_times_s[ahead] = sc.entry_times_s[ahead] / 4  # close traffic: choices matter
        for first in range(7):
            assert follow_table(sc, traffic, cfg, first) == pytest.approx(
                exhaustive_best(sc, traffic, cfg, first), abs=1e-9
            )


def test_clear_actions_hold_wherever_the_sensor_error_lets_each_vehicle_be():
    """With a sensor error bound, an action is clear only if it is clear with every vehicle
    anywhere in its span of true fronts, each placed on its own (checked exactly, at error 0,
    with each vehicle at an end or the middle of its span, drawn per vehicle), vehicles behind
    the ego too; and some action clear without the error is not with it."""
    cfg = DrivingConfig()
    error, narrower, behind = 0.15, 0, 0
    rng = np.random.default_rng(3)
    env = FreewayVectorEnv(num_envs=8, entry_interval_s=1.0, stream="validate")
    env.reset(seed=5)
    for _ in range(15):  # mid-episode: vehicles ahead and behind the ego
        env.step(np.full(8, 6))
    scene = env.scene()
    for i in range(8):
        known = Traffic.sensed(scene, i)
        behind += int((known.front_m < 0).sum())
        ego = (int(scene.ego_lane[i]), float(scene.ego_speed_mps[i]), 3, 20, cfg)
        wide = clear_actions(Traffic.sensed(scene, i, error), *ego)
        scales = np.array([1 / (1 + error), 1.0, 1 / (1 - error)])
        for draw in range(6):
            scale = rng.choice(scales, len(known.front_m)) if draw > 1 else scales[2 * draw]
            at = Traffic(known.lanes, known.speeds_mps, known.front_m * scale, known.since_s)
            assert not (wide & ~clear_actions(at, *ego)).any(), (i, draw)
        narrower += int((clear_actions(known, *ego) & ~wide).any())
    assert narrower >= 1 and behind >= 8
