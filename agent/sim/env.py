"""Gymnasium faces of our simulator: ``freeway/Freeway-v0`` and its natively batched vector env.

Episode k after ``reset(seed=S)`` replays scenario k of seed S, so the same seed gives the same
traffic for every policy. Each step returns ``info["action_mask"]`` (feasible actions) and the
reward's named components.
"""

from dataclasses import replace
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode

from agent.contract import Action, DrivingConfig
from agent.sim.freeway import FreewayBatch
from agent.sim.scenario import TrafficConfig


def observation_space(cfg: DrivingConfig) -> spaces.Box:
    g = cfg.grid
    return spaces.Box(g.off_road_value, g.max_value, shape=(g.size,), dtype=np.float32)


def _configs(
    entry_interval_s: float, noise: float, delta0_m: float
) -> tuple[TrafficConfig, DrivingConfig]:
    """The traffic, and the contract with ``delta0_m`` (a learner's crash margin widens it)."""
    traffic = TrafficConfig(entry_interval_s=entry_interval_s, noise=noise)
    return traffic, replace(DrivingConfig(), delta0_m=delta0_m)


class FreewayEnv(gym.Env):
    """One scenario at a time of our simulator (a batch of one)."""

    metadata = {"render_modes": []}

    def __init__(
        self,
        entry_interval_s: float = 2.0,
        noise: float = 0.0,
        delta0_m: float = DrivingConfig.delta0_m,
    ):
        self.traffic, self.cfg = _configs(entry_interval_s, noise, delta0_m)
        self.observation_space = observation_space(self.cfg)
        self.action_space = spaces.Discrete(len(Action))
        self.batch = FreewayBatch(1, self.traffic, self.cfg)
        self._seed, self._episode = 0, 0

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self._seed, self._episode = seed, 0
        elif self._episode == 0 and self._seed == 0:
            self._seed = int(self.np_random.integers(2**31))
        self.batch.load_seeded([0], self._seed, [self._episode])
        self._episode += 1
        return self.batch.observe()[0], {"action_mask": self.batch.action_masks()[0]}

    def step(self, action):
        res = self.batch.step(np.array([int(action)]))
        info: dict[str, Any] = {
            "action_mask": self.batch.action_masks()[0],
            "applied_action": int(res.applied[0]),
            "reward_terms": {k: float(v[0]) for k, v in res.terms._asdict().items()},
        }
        return (
            res.obs[0],
            float(res.reward[0]),
            bool(res.terminated[0]),
            bool(res.truncated[0]),
            info,
        )


class FreewayVectorEnv(gym.vector.VectorEnv):
    """N scenarios stepped together in numpy; finished ones restart in the same step.

    Autoreset is ``SAME_STEP``: the observation of a finished env is already the first of its next
    episode, and the last one is in ``info["final_obs"]`` (with ``info["_final_obs"]`` the mask).
    """

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(
        self,
        num_envs: int = 1,
        entry_interval_s: float = 2.0,
        noise: float = 0.0,
        delta0_m: float = DrivingConfig.delta0_m,
    ):
        self.traffic, self.cfg = _configs(entry_interval_s, noise, delta0_m)
        self.num_envs = num_envs
        self.single_observation_space = observation_space(self.cfg)
        self.single_action_space = spaces.Discrete(len(Action))
        self.observation_space = gym.vector.utils.batch_space(
            self.single_observation_space, num_envs
        )
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, num_envs)
        self.batch = FreewayBatch(num_envs, self.traffic, self.cfg)
        self._seed = 0
        self._next_episode = 0

    def _load(self, slots: np.ndarray) -> None:
        episodes = range(self._next_episode, self._next_episode + len(slots))
        self._next_episode += len(slots)
        self.batch.load_seeded(slots, self._seed, episodes)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            self._seed = int(seed)
        self._next_episode = 0
        self._load(np.arange(self.num_envs))
        return self.batch.observe(), {"action_mask": self.batch.action_masks()}

    def step(self, actions):
        res = self.batch.step(np.asarray(actions))
        done = res.terminated | res.truncated
        obs = res.obs
        info: dict[str, Any] = {"applied_action": res.applied, "reward_terms": res.terms._asdict()}
        if done.any():
            slots = np.nonzero(done)[0]
            s = self.batch.stats
            info["episode"] = {
                "r": s.ret.copy(),
                "l": s.steps.copy(),
                "collisions": s.collisions.copy(),
                "_r": done,
            }
            info["final_obs"] = obs.copy()
            info["_final_obs"] = done
            self._load(slots)
            obs = obs.copy()
            obs[slots] = self.batch.observe(slots=slots)
        info["action_mask"] = self.batch.action_masks()
        return obs, res.reward, res.terminated, res.truncated, info


def register() -> None:
    """Register our environments with gymnasium (idempotent; done on ``import agent``)."""
    if "freeway/Freeway-v0" not in gym.registry:
        gym.register(
            id="freeway/Freeway-v0",
            entry_point="agent.sim.env:FreewayEnv",
            vector_entry_point="agent.sim.env:FreewayVectorEnv",
            max_episode_steps=None,
        )
