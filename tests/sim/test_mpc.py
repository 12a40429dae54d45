"""The MPC: the DP's recursion over what is sensed now; the list sensor it reads."""

import gymnasium as gym
import numpy as np
import pytest

from agent.contract import Action, DrivingConfig
from agent.contract.grid import build_grids
from agent.contract.streams import Stream
from agent.evaluation.conditions import FreewayCondition
from agent.evaluation.evaluate import run_condition
from agent.evaluation.rollout import rollout
from agent.policy.registry import make_policy
from agent.policy.shield import sensed_vehicles
from agent.sim.dp import solve
from agent.sim.env import FreewayEnv, FreewayVectorEnv
from agent.sim.freeway import FreewayBatch
from agent.sim.mpc import MPCPolicy
from agent.sim.scenario import Scenario, TrafficConfig, n_manual


def _scenario(
    ego_lane: int, ego_speed: float, lanes, speeds, ahead_m, traffic: TrafficConfig, cfg
) -> Scenario:
    """These vehicles, their fronts ``ahead_m`` ahead of the ego's as it enters; the batch's
    other slots hold vehicles that never enter."""
    m = n_manual(traffic, cfg.horizon_steps * cfg.step_s)
    pad = m - len(lanes)
    return Scenario(
        ego_lane,
        ego_speed,
        np.r_[lanes, np.zeros(pad, int)],
        np.r_[speeds, np.full(pad, 15.0)],
        np.r_[-np.asarray(ahead_m) / speeds, np.full(pad, 1e6)],
    )


def _scene_run(
    scenario: Scenario, traffic: TrafficConfig, cfg: DrivingConfig, sensed: int
) -> float:
    """The MPC's return on one scenario, stepped by hand, ``sensed`` vehicles in its window
    throughout."""
    batch = FreewayBatch(1, traffic, cfg)
    batch.load([0], [scenario])
    mpc, total = MPCPolicy(workers=1, cfg=cfg), 0.0
    grids = batch.observe()
    for _ in range(cfg.horizon_steps):
        scene = batch.scene()
        assert scene.sensed.sum() == sensed  # none has left the window
        res = batch.step(mpc.act(grids, scene))
        grids, total = res.obs, total + float(res.reward[0])
        if res.terminated[0] or res.truncated[0]:
            break
    return total


def test_where_everything_is_sensed_the_mpc_drives_as_the_dp():
    """No vehicle enters after the ego, and none leaves the window within the horizon: the
    MPC knows what the DP knows, and its receding plans add up to the DP's optimum."""
    cfg = DrivingConfig(horizon_steps=8)
    traffic = TrafficConfig(entry_interval_s=1.0)
    rng = np.random.default_rng(5)
    for ego_lane in (0, 1, 2, 0):  # from an edge lane the lane two over matters
        lanes = rng.integers(0, 3, 6)
        speeds = rng.uniform(12.0, 17.0, 6)
        ahead_m = rng.uniform(15.0, 40.0, 6)  # fronts ahead of the ego's at its entry
        scenario = _scenario(ego_lane, 16.0, lanes, speeds, ahead_m, traffic, cfg)
        dp = solve(scenario, traffic, cfg).value
        assert dp > -100.0  # no crash the optimum could not avoid
        assert _scene_run(scenario, traffic, cfg, 6) == pytest.approx(dp, abs=1e-6)


def test_the_list_sensor_shows_the_lane_two_over_where_the_grid_shows_it():
    """The scene lists a vehicle two lanes over, which the grid cannot show, and places every
    vehicle the grid shows where the grid shows it (the same sensor error)."""
    cfg = DrivingConfig()
    traffic = TrafficConfig(noise=0.1)
    # the ego in lane 0; cars 30 m ahead in lanes 0, 1 and 2
    scenario = _scenario(0, 15.0, [0, 1, 2], np.full(3, 14.0), np.full(3, 30.0), traffic, cfg)
    batch = FreewayBatch(1, traffic, cfg)
    batch.load([0], [scenario], noise_rngs=[np.random.default_rng(3)])
    grid = batch.observe()[0]
    scene = batch.scene()
    listed = scene.sensed[0]
    assert listed.sum() == 3 and set(scene.lane[0][listed]) == {0, 1, 2}
    shown = sensed_vehicles(grid.reshape(3, -1), cfg)  # rows: 0 left, 1 the ego's, 2 right
    assert sorted(shown[:, 0]) == [0.0, 1.0]  # lanes 1 and 0; lane 2 is off the grid
    for row, lane in ((0, 1), (1, 0)):
        front = shown[shown[:, 0] == row, 2][0]  # a run of tiles: within a tile of the truth
        at = scene.front_m[0][listed & (scene.lane[0] == lane)][0]
        assert front - cfg.grid.tile_m <= at <= front + 1e-9
    assert abs(scene.front_m[0][0] - 30.0) > 1e-3  # the error applied, as on the grid


def test_the_mpc_runs_through_the_rollout_without_a_collision():
    records = run_condition(
        make_policy("mpc"), FreewayCondition(4.0), 2, 999983, stream=Stream.VALIDATE
    )
    assert [r.to_json()["collisions"] for r in records] == [0, 0]
    assert all(r.to_json()["desired_speed_pct"] > 50 for r in records)


def test_the_vector_env_scene_rebuilds_its_grids_exactly_through_noise_and_autoresets():
    """At every step, autoresets included, the scene's vehicles painted by the contract's grid
    builder are exactly the grids the env showed (the same sensor error), and its clock counts
    down from the horizon."""
    cfg = DrivingConfig()
    env = FreewayVectorEnv(num_envs=4, entry_interval_s=1.0, noise=0.1)
    obs, _ = env.reset(seed=3)
    age = np.zeros(4, dtype=int)
    resets = 0
    for _ in range(70):
        scene = env.scene()
        rebuilt = build_grids(
            ego_lane=scene.ego_lane,
            ego_front_m=np.zeros(4),
            ego_speed_mps=scene.ego_speed_mps,
            ego_length_m=cfg.vehicle_length_m,
            veh_lane=scene.lane,
            veh_front_m=scene.front_m,
            veh_length_m=scene.length_m,
            veh_speed_mps=scene.speed_mps,
            veh_valid=scene.sensed,
            n_lanes=3,
            spec=cfg.grid,
        ).reshape(4, -1)
        assert np.array_equal(rebuilt, obs)
        assert np.array_equal(scene.steps_left, cfg.horizon_steps - age)
        obs, _, terminated, truncated, _ = env.step(np.full(4, int(Action.KEEP)))
        done = terminated | truncated
        age = np.where(done, 0, age + 1)
        resets += int(done.sum())
    assert resets >= 4  # every slot restarted at least once (60 s episodes)


def test_a_policy_that_plans_over_a_scene_is_refused_an_env_without_one():
    env = gym.vector.SyncVectorEnv([lambda: FreewayEnv(entry_interval_s=4.0)])
    with pytest.raises(ValueError, match="mpc plans over a sensed scene, which this env lacks"):
        rollout(env, MPCPolicy(workers=1), 1, 0)
