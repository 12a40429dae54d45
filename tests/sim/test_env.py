"""The gymnasium faces of our simulator."""

import gymnasium as gym
import numpy as np
from gymnasium.utils.env_checker import check_env

import agent  # noqa: F401  (registers the environments)
from agent.sim.env import FreewayVectorEnv


def test_single_env_passes_check_env():
    env = gym.make("freeway/Freeway-v0")
    check_env(env.unwrapped, skip_render_check=True)
    obs, info = env.reset(seed=3)
    assert obs.shape == (525,) and info["action_mask"].shape == (7,)


def test_make_vec_is_natively_batched_and_autoresets():
    env = gym.make_vec("freeway/Freeway-v0", num_envs=16, entry_interval_s=1.0)
    assert isinstance(env, FreewayVectorEnv)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (16, 525)
    finished = 0
    for _ in range(61):
        obs, reward, terminated, truncated, info = env.step(np.full(16, 6))
        if "_final_obs" in info:
            finished += int(info["_final_obs"].sum())
            assert np.array_equal(info["_final_obs"], terminated | truncated)
    assert finished >= 16  # every env ended at least once (60 steps at most)


def test_same_seed_same_episodes():
    def rollout(seed):
        env = gym.make_vec("freeway/Freeway-v0", num_envs=4)
        obs, _ = env.reset(seed=seed)
        rng = np.random.default_rng(0)
        out = [obs]
        for _ in range(70):
            obs, r, *_ = env.step(rng.integers(0, 7, 4))
            out.append(obs)
        return np.stack(out)

    assert np.array_equal(rollout(5), rollout(5))
    assert not np.array_equal(rollout(5), rollout(6))
