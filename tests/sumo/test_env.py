"""``freeway/Sumo-v0`` passes gymnasium's checker and runs several at once in traci mode."""

import gymnasium as gym
import numpy as np
from gymnasium.utils.env_checker import check_env

from agent.sumo.env import register


def test_sumo_env_check_env_and_two_in_one_process():
    register()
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
