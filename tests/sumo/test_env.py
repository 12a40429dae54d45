"""``freeway/Sumo-v0`` passes gymnasium's checker and runs several at once in traci mode."""

import gc

import gymnasium as gym
import numpy as np
from gymnasium.utils.env_checker import check_env

import agent  # noqa: F401  (registers the environments)
from agent.contract.feasible import feasible_actions


def test_sumo_env_check_env_and_two_in_one_process():
    a = gym.make("freeway/Sumo-v0", sumo_mode="traci")
    b = gym.make("freeway/Sumo-v0", sumo_mode="traci", slow_speed_mps=16.0)
    try:
        check_env(a.unwrapped, skip_render_check=True)
        obs, info = b.reset(seed=2)
        assert obs.shape == (525,) and obs.dtype == np.float32
        assert info["action_mask"].shape == (7,)
        done, steps, total = False, 0, 0.0
        while not done:
            obs, r, term, trunc, info = b.step(6)
            total += r
            steps += 1
            done = term or trunc
        assert 1 <= steps <= 60
        assert a.unwrapped.observation_space.contains(obs)
    finally:
        a.close()
        b.close()


def test_on_our_freeway_the_grid_and_the_bridge_agree_on_feasible_actions():
    """The policy reads feasibility from the grid, the bridge from SUMO: one rule on our road.

    (On other networks the bridge may also refuse a change into a lane that does not lead along
    the route, or on a junction, which the grid cannot show; it then applies keep.)
    """
    env = gym.make("freeway/Sumo-v0")
    rng = np.random.default_rng(0)
    try:
        obs, info = env.reset(seed=3)
        for _ in range(60):
            assert np.array_equal(feasible_actions(obs[None])[0], info["action_mask"].astype(bool))
            obs, _, term, trunc, info = env.step(int(rng.integers(0, 7)))
            if term or trunc:
                obs, info = env.reset(seed=int(rng.integers(1000)))
    finally:
        env.close()


def test_an_env_that_is_never_closed_still_removes_its_scenario_files():
    env = gym.make("freeway/Sumo-v0").unwrapped
    env.reset(seed=0)
    tmp = env._tmp
    assert any(tmp.iterdir())
    del env
    gc.collect()
    assert not tmp.exists()
