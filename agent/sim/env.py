"""Gymnasium faces of our simulator: ``freeway/Freeway-v0`` and its natively batched vector env.

Episode k after ``reset(seed=S)`` replays scenario k of seed S (``options={"episode": k0}``
starts the count at k0), so the same seed gives the same traffic for every policy. Every step
returns ``info["action_mask"]`` (the contract's feasible actions) and the reward's named terms;
the step an episode ends returns its metrics in ``info["episode"]`` (see
:mod:`agent.contract.stats`) and, when recorded, its trajectory in ``info["trajectory"]``.
"""

from dataclasses import replace
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode

from agent.contract import Action, DrivingConfig
from agent.contract.actions import SUPERVISOR_ACTION_NAMES
from agent.contract.render import Window, render_grid, require_display
from agent.contract.sensing import SensedScene, in_window
from agent.contract.spaces import observation_space
from agent.contract.streams import Stream
from agent.sim.freeway import FreewayBatch
from agent.sim.scenario import TrafficConfig


def _configs(
    entry_interval_s: float, noise: float, delta0_m: float
) -> tuple[TrafficConfig, DrivingConfig]:
    """The traffic, and the contract with ``delta0_m`` (a learner's crash margin widens it)."""
    traffic = TrafficConfig(entry_interval_s=entry_interval_s, noise=noise)
    return traffic, replace(DrivingConfig(), delta0_m=delta0_m)


def snapshot(
    batch: FreewayBatch, i: int, positions: tuple[np.ndarray, np.ndarray] | None = None
) -> dict[str, Any]:
    """Scene ``i`` now, as one step of a trajectory file: the ego and its sensed vehicles.

    :param positions: :meth:`FreewayBatch.positions` now, when the caller snapshots several
        scenes of one step (it covers the whole batch).
    """
    cfg = batch.cfg
    x, exists = batch.positions() if positions is None else positions
    rel = x[i] - batch.ego_x[i]
    sensed = exists[i] & in_window(rel, cfg.vehicle_length_m, cfg.grid.ahead_m, cfg.grid.behind_m)
    return {
        "t": float(batch.t[i]),
        "ego": {
            "x": float(batch.ego_x[i]),
            "lane": int(batch.ego_lane[i]),
            "v": float(batch.ego_v[i]),
            "action": None,
        },
        "vehicles": [
            {
                "id": f"m{j}",
                "x": float(x[i, j]),
                "lane": int(batch.veh_lane[i, j]),
                "v": float(batch.veh_speed[i, j]),
                "length": cfg.vehicle_length_m,
            }
            for j in np.nonzero(sensed)[0]
        ],
    }


class FreewayVectorEnv(gym.vector.VectorEnv):
    """N scenarios stepped together in numpy; finished ones restart in the same step.

    Autoreset is ``SAME_STEP``: the observation of a finished env is already the first of its next
    episode, and the last one is in ``info["final_obs"]`` (an object array, as gymnasium's vector
    envs give it, with ``info["_final_obs"]`` the mask).
    Slots that (re)start an episode are named in ``info["episode_index"]`` and carry their
    ``info["scenario"]`` (the DP, which knows the future, plans from it).

    :param record_trajectories: record the trajectory of every episode whose index is below this.
    :param stream: the scenario stream (:mod:`agent.contract.streams`): train by default,
        validate for checkpoint selection, evaluate for the tables.
    """

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(
        self,
        num_envs: int = 1,
        entry_interval_s: float = 2.0,
        noise: float = 0.0,
        delta0_m: float = DrivingConfig.delta0_m,
        record_trajectories: int = 0,
        stream: str = Stream.TRAIN,
    ):
        self.traffic, self.cfg = _configs(entry_interval_s, noise, delta0_m)
        self.stream = Stream(stream)
        self.num_envs = num_envs
        self.single_observation_space = observation_space(self.cfg)
        self.single_action_space = spaces.Discrete(len(Action))
        self.observation_space = gym.vector.utils.batch_space(
            self.single_observation_space, num_envs
        )
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, num_envs)
        self.batch = FreewayBatch(num_envs, self.traffic, self.cfg, self.stream)
        self.record_trajectories = record_trajectories
        self._seed = 0
        self._next_episode = 0
        self._tracks: dict[int, list[dict]] = {}

    def _load(self, slots: np.ndarray, info: dict[str, Any]) -> None:
        """Start the next episodes in ``slots``; name them (and their scenarios) in ``info``."""
        episodes = np.arange(self._next_episode, self._next_episode + len(slots))
        self._next_episode += len(slots)
        scenarios = self.batch.load_seeded(slots, self._seed, episodes)
        index = np.full(self.num_envs, -1, dtype=np.int64)
        index[slots] = episodes
        started = index >= 0
        scenario = np.full(self.num_envs, None, dtype=object)
        for slot, sc in zip(slots, scenarios, strict=True):
            scenario[slot] = sc
        info.update(
            episode_index=index, _episode_index=started, scenario=scenario, _scenario=started
        )
        tracked = [
            int(slot)
            for slot, e in zip(slots, episodes, strict=True)
            if e < self.record_trajectories
        ]
        now = self.batch.positions() if tracked else None
        for slot in tracked:
            self._tracks[slot] = [snapshot(self.batch, slot, now)]

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            self._seed = int(seed)
        self._next_episode = int((options or {}).get("episode", 0))
        self._tracks = {}
        info: dict[str, Any] = {}
        self._load(np.arange(self.num_envs), info)
        info["action_mask"] = self.batch.action_masks()
        info["road"] = self.road()
        return self.batch.observe(), info

    def road(self) -> dict[str, np.ndarray]:
        """``info["road"]``: the sensor's error bound, for a supervisor (rl-shield); our road
        has no limit and its traffic keeps its speed (:class:`agent.contract.road.RoadContext`)."""
        return {"position_error": np.full(self.num_envs, self.batch.traffic.noise)}

    def scene(self) -> SensedScene:
        """The list sensor now (:class:`~agent.contract.sensing.SensedScene`): the vehicles of
        the last grids' window in every lane, where those grids showed them; for a planner over
        them (``mpc``). Built when asked, not every step."""
        return self.batch.scene()

    def action_masks(self) -> np.ndarray:
        """(N, 7) feasible actions now (the contract's rule), for maskable learners."""
        return self.batch.action_masks()

    def step(self, actions):
        tracked = list(self._tracks)
        res = self.batch.step(np.asarray(actions))
        done = res.terminated | res.truncated
        obs = res.obs
        info: dict[str, Any] = {"applied_action": res.applied, "reward_terms": res.terms._asdict()}
        now = self.batch.positions() if tracked else None
        for slot in tracked:
            track = self._tracks[slot]
            track[-1]["ego"]["action"] = SUPERVISOR_ACTION_NAMES[int(res.applied[slot])]
            track.append(snapshot(self.batch, slot, now))
        if done.any():
            slots = np.nonzero(done)[0]
            info["episode"] = self._episode_info(done)
            info["_episode"] = done
            finished = [int(i) for i in slots if int(i) in self._tracks]
            if finished:
                trajectory = np.full(self.num_envs, None, dtype=object)
                header = {"n_lanes": self.traffic.n_lanes}
                for i in finished:
                    trajectory[i] = {"header": header, "steps": self._tracks.pop(i)}
                info["trajectory"] = trajectory
                info["_trajectory"] = np.array([t is not None for t in trajectory])
            # As gymnasium's own vector envs give it: one array per finished env, None elsewhere
            # (copying all N grids each step would cost as much as the step).
            final = np.full(self.num_envs, None, dtype=object)
            for i in slots:
                final[i] = obs[i].copy()
            info["final_obs"] = final
            info["_final_obs"] = done
            self._load(slots, info)
            obs[slots] = self.batch.observe(slots=slots)  # a fresh array every step
        info["action_mask"] = self.batch.action_masks()
        info["road"] = self.road()
        return obs, res.reward, res.terminated, res.truncated, info

    def _episode_info(self, done: np.ndarray) -> dict[str, np.ndarray]:
        """Every slot's metrics (valid where ``done``): the contract's, and return ``r`` and
        length ``l`` as gymnasium's RecordEpisodeStatistics names them."""
        s = self.batch.stats
        return {"r": s.ret.copy(), "l": s.steps.copy(), **s.metrics(), "_r": done}


class FreewayEnv(gym.Env):
    """One scenario at a time of our simulator (a batch of one, reset by the caller).

    :param render_mode: ``"rgb_array"``: :meth:`render` returns the frame of the grid the policy
        sees and the last action (:mod:`agent.contract.render`); ``"human"``: each reset and step
        shows it in a window, in real time (needs a display).
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 1}

    def __init__(
        self,
        entry_interval_s: float = 2.0,
        noise: float = 0.0,
        delta0_m: float = DrivingConfig.delta0_m,
        stream: str = Stream.TRAIN,
        render_mode: str | None = None,
    ):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None")
        if render_mode == "human":
            require_display()
        self.render_mode = render_mode
        self._window: Window | None = None
        self._shown: tuple[np.ndarray, int | None] | None = None  # the grid and action drawn
        self.traffic, self.cfg = _configs(entry_interval_s, noise, delta0_m)
        self.observation_space = observation_space(self.cfg)
        self.action_space = spaces.Discrete(len(Action))
        self.batch = FreewayBatch(1, self.traffic, self.cfg, Stream(stream))
        self._seed, self._episode = 0, 0

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self._seed, self._episode = seed, 0
        elif self._episode == 0 and self._seed == 0:
            self._seed = int(self.np_random.integers(2**31))
        self._episode = int((options or {}).get("episode", self._episode))
        (scenario,) = self.batch.load_seeded([0], self._seed, [self._episode])
        info = {
            "action_mask": self.action_masks(),
            "episode_index": self._episode,
            "road": self.road(),
        }
        self._episode += 1
        obs = self.batch.observe()[0]
        if self.render_mode is not None:
            self._shown = (obs.copy(), None)
            if self.render_mode == "human":
                self.render()
        return obs, {**info, "scenario": scenario}

    def action_masks(self) -> np.ndarray:
        """The 7 actions' feasibility now (the contract's rule)."""
        return self.batch.action_masks()[0]

    def road(self) -> dict[str, float]:
        """``info["road"]``: the sensor's error bound, as the vector env gives it."""
        return {"position_error": self.batch.traffic.noise}

    def step(self, action):
        res = self.batch.step(np.array([int(action)]))
        info: dict[str, Any] = {
            "action_mask": self.action_masks(),
            "road": self.road(),
            "applied_action": int(res.applied[0]),
            "reward_terms": {k: float(v[0]) for k, v in res.terms._asdict().items()},
        }
        terminated, truncated = bool(res.terminated[0]), bool(res.truncated[0])
        if terminated or truncated:
            info["episode"] = self.batch.stats.metrics(0)
        if self.render_mode is not None:
            self._shown = (res.obs[0].copy(), int(res.applied[0]))
            if self.render_mode == "human":
                self.render()
        return res.obs[0], float(res.reward[0]), terminated, truncated, info

    def render(self) -> np.ndarray | None:
        """The frame (96 x 704 x 3, uint8) of the last observation in ``"rgb_array"`` mode; in
        ``"human"`` mode shows it and returns None. The noise of Table 2 is in it: it is the
        grid the policy was handed."""
        if self.render_mode is None or self._shown is None:
            return None
        grid, action = self._shown
        frame = render_grid(grid, action, f"t {self.batch.t[0]:.0f} s", self.cfg)
        if self.render_mode == "rgb_array":
            return frame
        if self._window is None:
            self._window = Window("freeway/Freeway-v0", self.metadata["render_fps"])
        self._window.show(frame)
        return None

    def close(self) -> None:
        if self._window is not None:
            self._window.close()
            self._window = None
