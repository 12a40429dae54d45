"""``freeway/Sumo-v0``: the SUMO scenarios behind the same gymnasium interface as our simulator.

The observation is the flat 525-tile grid, the action one of the 7 of the contract, the reward
the contract's (a collision terminates and charges the undriven steps, so crashing never pays).
Episode k after ``reset(seed=S)`` is episode k of the batch runner with seed S: the same traffic.

Vectorising: libsumo allows one simulation per process, so either use
``gymnasium.vector.AsyncVectorEnv([lambda: gym.make("freeway/Sumo-v0") for _ in range(n)])``
(one libsumo per subprocess, the fast way) or construct several envs in one process with
``sumo_mode="traci"`` (each starts its own ``sumo`` process).
"""

import shutil
import tempfile
import weakref
from dataclasses import replace
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from agent.contract import Action, DrivingConfig
from agent.sim.env import observation_space
from agent.sumo.bridge import SumoEpisode, episode_spec
from agent.sumo.config import EgoDriver, RunnerConfig, SumoConfig, SumoMode
from agent.sumo.runner import SumoRunner
from agent.sumo.scenario import DEFAULT_NET, write_variant


class SumoEnv(gym.Env):
    """One SUMO (reloaded per episode) driving the ego with the agent's actions.

    :param slow_speed_mps: desired speed of the slow manual drivers (18 or 16 in the paper).
    :param sigma: driver imperfection of the manual drivers.
    :param net_file: network; ``None`` is our 3-lane freeway.
    :param sumo_mode: ``"libsumo"`` (one env per process) or ``"traci"``.
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        slow_speed_mps: float = 18.0,
        sigma: float = 0.0,
        net_file: str | Path | None = None,
        sumo_mode: str = "libsumo",
        sumo_port: int | None = None,
        delta0_m: float = DrivingConfig.delta0_m,
    ):
        # delta0_m: the ego's collision gap and the danger term's delta0, wider than the
        # contract's for a training margin (the manual drivers keep their own minGap)
        self.cfg = replace(DrivingConfig(), delta0_m=delta0_m)
        base = SumoConfig()
        traffic = replace(base.traffic, slow_speed_mps=slow_speed_mps, sigma=sigma)
        self.sumo_cfg = replace(base, traffic=traffic, net_file=Path(net_file or DEFAULT_NET))
        self.observation_space = observation_space(self.cfg)
        self.action_space = spaces.Discrete(len(Action))
        self._tmp = Path(tempfile.mkdtemp(prefix="freeway-sumo-env-"))
        # an env that is never closed (gymnasium leaves that to the user) still cleans up
        self._cleanup = weakref.finalize(self, shutil.rmtree, self._tmp, ignore_errors=True)
        files = write_variant(self._tmp, self.sumo_cfg, self.cfg)
        mode = SumoMode.ATTACH if sumo_port is not None else SumoMode(sumo_mode)
        self.runner = SumoRunner(RunnerConfig(mode=mode, port=sumo_port))
        self.episode = SumoEpisode(self.runner, files, EgoDriver.POLICY, self.sumo_cfg, self.cfg)
        self._seed, self._index = 0, 0
        self._seeded = False

    def _obs(self) -> np.ndarray:
        return self.episode.last.grid.reshape(-1).astype(np.float32)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self._seed, self._index, self._seeded = int(seed), 0, True
        elif not self._seeded:
            self._seed, self._seeded = int(self.np_random.integers(2**31)), True
        n_lanes = self.episode.files.road.n_lanes
        spec = episode_spec(f"sumo-{self._seed}-{self._index}", self._seed, self._index, n_lanes)
        self._index += 1
        self.episode.reset(spec)
        return self._obs(), {"action_mask": self.episode.action_mask()}

    def step(self, action):
        out = self.episode.step(int(action))
        info: dict[str, Any] = {
            "applied_action": out.applied,
            "reward_terms": out.terms,
            "collided_with": list(out.collided_with),
        }
        if out.truncated and not out.terms:  # the ego left a short network: no new state
            return np.zeros(self.observation_space.shape, np.float32), 0.0, False, True, info
        info["action_mask"] = self.episode.action_mask()
        return self._obs(), out.reward, out.terminated, out.truncated, info

    def close(self) -> None:
        self.runner.close()
        self._cleanup()


def register() -> None:
    """Register ``freeway/Sumo-v0`` (idempotent); call from ``agent/__init__.py``."""
    if "freeway/Sumo-v0" not in gym.registry:
        gym.register(
            id="freeway/Sumo-v0", entry_point="agent.sumo.env:SumoEnv", max_episode_steps=None
        )


#: (slow speed m/s, sigma) of the paper's four SUMO conditions; training cycles through them.
TRAIN_CONDITIONS: tuple[tuple[float, float], ...] = (
    (18.0, 0.0),
    (16.0, 0.0),
    (18.0, 0.5),
    (16.0, 0.5),
)


def make_vector_env(
    num_envs: int, seed: int = 0, delta0_m: float = DrivingConfig.delta0_m
) -> gym.vector.VectorEnv:
    """``num_envs`` Sumo-v0 envs, one libsumo per subprocess, cycling through the conditions.

    Autoreset in the same step and episode statistics in ``info["episode"]``, as
    :class:`agent.sim.env.FreewayVectorEnv` gives them, so the trainer drives either unchanged.
    """
    from functools import partial

    from gymnasium.vector import AsyncVectorEnv, AutoresetMode
    from gymnasium.wrappers.vector import RecordEpisodeStatistics

    fns = [
        # partial is spawn-picklable, unlike gym.make
        partial(SumoEnv, slow_speed_mps=slow, sigma=sigma, delta0_m=delta0_m)
        for slow, sigma in (TRAIN_CONDITIONS[k % len(TRAIN_CONDITIONS)] for k in range(num_envs))
    ]
    env = AsyncVectorEnv(fns, autoreset_mode=AutoresetMode.SAME_STEP, context="spawn")
    return RecordEpisodeStatistics(env)


def validation_rollouts(policy, episodes: int, seed: int) -> list[dict[str, float]]:
    """Greedy episodes of ``policy`` in SUMOs of this process, spread over the four conditions."""
    out = []
    for k, (slow, sigma) in enumerate(TRAIN_CONDITIONS):
        share = episodes // len(TRAIN_CONDITIONS) + (k < episodes % len(TRAIN_CONDITIONS))
        if share == 0:
            continue
        env = SumoEnv(slow, sigma)
        try:
            obs, _ = env.reset(seed=seed + k)
            for _ in range(share):
                out.append(_greedy_episode(env, policy, obs))
                obs, _ = env.reset()
        finally:
            env.close()
    return out


def _greedy_episode(env: "SumoEnv", policy, obs: np.ndarray) -> dict[str, float]:
    """Drive one episode from ``obs`` with ``policy``; its return and metrics."""
    done = False
    while not done:
        obs, _, terminated, truncated, _ = env.step(int(policy.act(obs[None])[0]))
        done = terminated or truncated
    s = env.episode.stats
    return {
        "ret": s.ret,
        "collisions": s.collisions,
        "lane_changes": s.lane_changes,
        "desired_speed_pct": 100.0 * s.at_desired_speed / max(1, s.steps),
    }
