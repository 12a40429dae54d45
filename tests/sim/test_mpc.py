"""The MPC: the DP's recursion over what is sensed now; the list sensor it reads."""

import numpy as np
import pytest

from agent.contract import DrivingConfig
from agent.contract.sensing import SensedScene
from agent.contract.streams import Stream
from agent.evaluation.conditions import FreewayCondition
from agent.evaluation.evaluate import run_condition
from agent.policy.registry import make_policy
from agent.policy.shield import sensed_vehicles
from agent.sim.dp import solve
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


def _scene_run(scenario: Scenario, traffic: TrafficConfig, cfg: DrivingConfig) -> float:
    """The MPC's return on one scenario, stepped by hand."""
    batch = FreewayBatch(1, traffic, cfg)
    batch.load([0], [scenario])
    mpc, total = MPCPolicy(workers=1, cfg=cfg), 0.0
    grids = batch.observe()
    for _ in range(cfg.horizon_steps):
        res = batch.step(mpc.act(grids, batch.scene()))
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
    for _ in range(4):
        lanes = rng.integers(0, 3, 6)
        speeds = rng.uniform(12.0, 17.0, 6)
        ahead_m = rng.uniform(8.0, 40.0, 6)  # fronts ahead of the ego's at its entry
        scenario = _scenario(1, 16.0, lanes, speeds, ahead_m, traffic, cfg)
        dp = solve(scenario, traffic, cfg).value
        assert _scene_run(scenario, traffic, cfg) == pytest.approx(dp, abs=1e-6)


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


def test_the_vector_env_gives_its_scene_every_step_and_an_env_without_one_is_named():
    import gymnasium as gym

    import agent  # noqa: F401  (registers the envs)

    env = gym.make_vec("freeway/Freeway-v0", num_envs=3, entry_interval_s=1.0)
    _, info = env.reset(seed=0)
    for _ in range(3):
        _, _, _, _, info = env.step(np.full(3, 6))
        scene = SensedScene.from_info(info)
        assert scene.sensed.shape == scene.front_m.shape and scene.sensed.shape[0] == 3
        assert ((scene.steps_left >= 1) & (scene.steps_left <= 60)).all()
        inside = scene.front_m[scene.sensed]
        assert ((inside > -75.0) & (inside < 105.0)).all()
    with pytest.raises(ValueError, match=r"no info\['scene'\]"):
        SensedScene.from_info({"road": {}})
