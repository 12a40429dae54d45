"""``freeway/Sumo-v0``: the SUMO scenarios behind the same gymnasium interface as our simulator.

The observation is the flat 525-tile grid, the action one of the 7 of the contract, the reward
the contract's (a collision terminates and charges the undriven steps, so crashing never pays).
Episode k after ``reset(seed=S)`` is episode k of the batch runner with seed S: the same traffic.
libsumo allows one simulation per process: vectorise with ``AsyncVectorEnv`` or use
``sumo_mode="traci"`` (docs/sumo.md).
"""

import shutil
import tempfile
import weakref
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from agent.contract import Action, DrivingConfig
from agent.contract.spaces import observation_space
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
    :param driver: ``"policy"`` (the actions drive the ego) or one of SUMO's own drivers
        (``"sumo-default"``, ``"sumo-manual"``), which ignore the actions: the baselines.
    :param record_trajectories: record the trajectory of every episode whose index is below this.
    :param episode: a ready :class:`SumoEpisode` on someone else's SUMO (the batch workers');
        the scenario arguments are then its own and :meth:`close` leaves its SUMO running.
    :param episode_id: names episode (seed, index), e.g. for its collision file.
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
        driver: str = EgoDriver.POLICY.value,
        record_trajectories: int = 0,
        episode: SumoEpisode | None = None,
        episode_id: Callable[[int, int], str] | None = None,
    ):
        self.record_trajectories = record_trajectories
        self.episode_id = episode_id or (lambda seed, index: f"sumo-{seed}-{index}")
        self._owned = episode is None
        if episode is None:
            # delta0_m: the ego's collision gap and the danger term's delta0, wider than the
            # contract's for a training margin (the manual drivers keep their own minGap)
            cfg = replace(DrivingConfig(), delta0_m=delta0_m)
            base = SumoConfig()
            traffic = replace(base.traffic, slow_speed_mps=slow_speed_mps, sigma=sigma)
            sumo_cfg = replace(base, traffic=traffic, net_file=Path(net_file or DEFAULT_NET))
            self._tmp = Path(tempfile.mkdtemp(prefix="freeway-sumo-env-"))
            # an env that is never closed (gymnasium leaves that to the user) still cleans up
            self._cleanup = weakref.finalize(self, shutil.rmtree, self._tmp, ignore_errors=True)
            files = write_variant(self._tmp, sumo_cfg, cfg)
            mode = SumoMode.ATTACH if sumo_port is not None else SumoMode(sumo_mode)
            runner = SumoRunner(RunnerConfig(mode=mode, port=sumo_port))
            episode = SumoEpisode(runner, files, EgoDriver(driver), sumo_cfg, cfg)
        self.episode = episode
        self.runner, self.cfg, self.sumo_cfg = episode.runner, episode.cfg, episode.sumo_cfg
        self.observation_space = observation_space(self.cfg)
        self.action_space = spaces.Discrete(len(Action))
        self._seed, self._index = 0, 0
        self._seeded = False
        self._track: list[dict] | None = None

    def _obs(self) -> np.ndarray:
        return self.episode.last.grid.reshape(-1).astype(np.float32)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Episode ``options["episode"]`` (else the next) of ``seed``."""
        super().reset(seed=seed)
        options = options or {}
        if seed is not None:
            self._seed, self._index, self._seeded = int(seed), 0, True
        elif not self._seeded:
            self._seed, self._seeded = int(self.np_random.integers(2**31)), True
        index = int(options.get("episode", self._index))
        episode_id = self.episode_id(self._seed, index)
        n_lanes = self.episode.files.road.n_lanes
        self._index = index + 1
        self.episode.reset(episode_spec(episode_id, self._seed, index, n_lanes))
        self._track = [] if index < self.record_trajectories else None
        info = {"action_mask": self.action_masks(), "episode_index": index}
        return self._obs(), info

    def action_masks(self) -> np.ndarray:
        """The 7 actions' feasibility now: the contract's rule, with the route's lanes."""
        return self.episode.action_mask()

    def step(self, action):
        ep = self.episode
        chosen = int(action) if ep.driver is EgoDriver.POLICY else None
        if self._track is not None:
            self._track.append(ep.snapshot(ep.applied_action(chosen)))
        out = ep.step(chosen)
        info: dict[str, Any] = {
            "applied_action": out.applied,
            "reward_terms": out.terms,
            "collided_with": list(out.collided_with),
        }
        left = out.truncated and not out.terms  # the ego left a short network: no new state
        if out.terminated or out.truncated:
            # No final state when the ego left its route within the second (that second is
            # not scored either, so a file still holds the episode's steps + 1 states).
            if self._track is not None and ep.stats.steps == len(self._track):
                self._track.append(ep.snapshot(None))
            info["episode"] = self.episode_end()
            if self._track is not None:
                info["trajectory"] = {"header": self.trajectory_header(), "steps": self._track}
                self._track = None
        if left:
            return np.zeros(self.observation_space.shape, np.float32), 0.0, False, True, info
        info["action_mask"] = self.action_masks()
        return self._obs(), out.reward, out.terminated, out.truncated, info

    def episode_end(self) -> dict[str, Any]:
        """The finished episode's metrics (:mod:`agent.contract.stats`) and SUMO's account."""
        ep, s = self.episode, self.episode.stats
        assert ep.spec is not None
        return {
            "r": s.ret,
            "l": s.steps,
            **s.metrics(),
            "sumo_seed": ep.spec.sumo_seed,
            "ego_lane0": ep.spec.ego_lane,
            "ego_depart_s": ep.depart_time_s,
            **ep.end.as_dict(s.collisions, s.lane_changes),
        }

    def trajectory_header(self) -> dict[str, Any]:
        """What a trajectory file states of this SUMO scenario beyond the contract."""
        ep = self.episode
        assert ep.spec is not None
        return {
            "n_lanes": ep.files.road.n_lanes,
            "route": ep.route.describe(),
            "sumo_seed": ep.spec.sumo_seed,
            "sumo_step_s": ep.dt,
            "ego_depart_s": ep.depart_time_s,
        }

    def close(self) -> None:
        if self._owned:
            self.runner.close()
            self._cleanup()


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
