"""``freeway/Sumo-v0``: the SUMO scenarios behind the same gymnasium interface as our simulator.

The observation is the flat 525-tile grid, the action one of the 7 of the contract, the reward
the contract's (a collision terminates and charges the undriven steps, so crashing never pays).
Episode k after ``reset(seed=S)`` is episode k of the batch runner with seed S: the same traffic.
libsumo allows one simulation per process: vectorise with ``AsyncVectorEnv`` or use
``sumo_mode="traci"`` (docs/sumo.md).
"""

import shlex
import shutil
import tempfile
import weakref
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from agent.contract import Action, DrivingConfig
from agent.contract.render import render_grid, require_display
from agent.contract.spaces import observation_space
from agent.contract.streams import Stream
from agent.sumo.bridge import EGO_ID, SumoEpisode, episode_spec
from agent.sumo.config import EgoDriver, RunnerConfig, SumoConfig, SumoMode
from agent.sumo.network import parse_route_option
from agent.sumo.runner import SumoRunner
from agent.sumo.scenario import DEFAULT_NET, write_variant


class SumoEnv(gym.Env):
    """One SUMO (reloaded per episode) driving the ego with the agent's actions.

    :param slow_speed_mps: desired speed of the slow manual drivers (18 or 16 in the paper).
    :param sigma: driver imperfection of the manual drivers.
    :param net_file: network; ``None`` is our 3-lane freeway.
    :param sumo_mode: ``"libsumo"`` (one env per process) or ``"traci"``.
    :param sumo_port: attach to a SUMO already listening there (``sumo --remote-port``).
    :param sumo_shared_dir: with ``sumo_port``, a folder that SUMO sees under the same path (a
        volume both containers mount): the env's scenario files are written there, as
        ``--sumo-shared`` does for a batch; ``None``: SUMO sees this process's files.
    :param driver: ``"policy"`` (the actions drive the ego) or one of SUMO's own drivers
        (``"sumo-default"``, ``"sumo-manual"``), which ignore the actions: the baselines.
    :param record_trajectories: record the trajectory of every episode whose index is below this.
    :param episode: a ready :class:`SumoEpisode` on someone else's SUMO (the batch workers');
        the scenario arguments are then its own and :meth:`close` leaves its SUMO running.
    :param episode_id: names episode (seed, index), e.g. for its collision file.
    :param stream: the scenario stream (:mod:`agent.contract.streams`), train by default.
    :param net: the network, as ``freeway scenario --net`` (``net_file`` is its older name).
    :param route: the ego's route, edge ids in driving order (a list or ``"A,B,C"``), as
        ``--route``; ``None``: the network's longest multi-lane route.
    :param routes: your own traffic (a SUMO routes file), as ``--routes``; ``None``: flows along
        the ego's route.
    :param gui: run sumo-gui (in traci mode: libsumo has no GUI); needs a display.
    :param instant_lane_changes: the paper's SUMO, whose lane changes are instantaneous;
        default: SUMO's continuous lane change lasting the contract's second, for every vehicle.
    :param sumo_options: your own SUMO options (a list, or one string as a shell would split
        it), appended to every episode's command line; each episode's ``info["episode"]``
        names the command that ran (``sumo_command``).
    :param render_mode: ``"human"``: sumo-gui, following the ego (``gui=True``);
        ``"rgb_array"``: :meth:`render` returns the frame of the grid the policy sees and the
        last action, as ``freeway/Freeway-v0`` draws it (:mod:`agent.contract.render`).
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 1}

    def __init__(
        self,
        slow_speed_mps: float = 18.0,
        sigma: float = 0.0,
        net_file: str | Path | None = None,
        sumo_mode: str = "libsumo",
        sumo_port: int | None = None,
        sumo_shared_dir: str | Path | None = None,
        delta0_m: float = DrivingConfig.delta0_m,
        driver: str = EgoDriver.POLICY.value,
        record_trajectories: int = 0,
        episode: SumoEpisode | None = None,
        episode_id: Callable[[int, int], str] | None = None,
        stream: str = Stream.TRAIN,
        net: str | Path | None = None,
        route: str | Sequence[str] | None = None,
        routes: str | Path | None = None,
        gui: bool = False,
        render_mode: str | None = None,
        instant_lane_changes: bool = False,
        sumo_options: str | Sequence[str] = (),
    ):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None")
        if net is not None and net_file is not None and Path(net) != Path(net_file):
            raise ValueError(f"net={net!r} and net_file={net_file!r}: give one of them")
        net_file = net if net is not None else net_file
        self.render_mode = render_mode
        self.gui = gui = (gui or render_mode == "human") and episode is None
        if gui and sumo_port is not None:
            raise ValueError("gui with sumo_port: start the SUMO you attach to in sumo-gui")
        if sumo_shared_dir is not None and sumo_port is None:
            raise ValueError("sumo_shared_dir is the folder shared with the SUMO of sumo_port")
        if gui:
            require_display("sumo-gui (gui=True or render_mode='human')")
        self._last_action: int | None = None
        self.record_trajectories = record_trajectories
        self.stream = Stream(stream)
        self.episode_id = episode_id or (lambda seed, index: f"sumo-{seed}-{index}")
        self._owned = episode is None
        if episode is None:
            # delta0_m: the ego's collision gap and the danger term's delta0, wider than the
            # contract's for a training margin (the manual drivers keep their own minGap)
            cfg = replace(DrivingConfig(), delta0_m=delta0_m)
            if isinstance(sumo_options, str):
                sumo_options = shlex.split(sumo_options)
            base = SumoConfig(
                instant_lane_changes=instant_lane_changes, sumo_options=tuple(sumo_options)
            )
            sumo_cfg = base.for_condition(slow_speed_mps, sigma, Path(net_file or DEFAULT_NET))
            shared = Path(sumo_shared_dir) if sumo_shared_dir is not None else None
            self._tmp = Path(tempfile.mkdtemp(prefix="freeway-sumo-env-", dir=shared))
            edges = parse_route_option(route) if isinstance(route, str) else route
            files = write_variant(
                self._tmp,
                sumo_cfg,
                cfg,
                route_edges=list(edges) if edges else None,
                routes_file=Path(routes) if routes else None,
                self_contained=shared is not None,
            )
            mode = SumoMode.ATTACH if sumo_port is not None else SumoMode(sumo_mode)
            if gui:
                runner = SumoRunner(RunnerConfig(mode=SumoMode.TRACI, gui=True))
            else:
                runner = SumoRunner(RunnerConfig(mode=mode, port=sumo_port, shared_dir=shared))
            # an env that is never closed (gymnasium leaves that to the user) still frees its
            # SUMO (libsumo holds one a process) and its scenario files
            self._cleanup = weakref.finalize(self, _release, runner, self._tmp)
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
        self.episode.reset(episode_spec(episode_id, self._seed, index, n_lanes, self.stream))
        self._track = [] if index < self.record_trajectories else None
        self._last_action = None
        if self.runner.cfg.gui:
            self.runner.follow(EGO_ID)
        info = {
            "action_mask": self.action_masks(),
            "episode_index": index,
            "road": self.episode.road(),
        }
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
        self._last_action = out.applied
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
        info["road"] = self.episode.road()  # for a supervisor (rl-shield)
        return self._obs(), out.reward, out.terminated, out.truncated, info

    def render(self) -> np.ndarray | None:
        """The frame (96 x 704 x 3, uint8) of the grid last observed and the action last carried
        out in ``"rgb_array"`` mode (None before the first reset); sumo-gui draws ``"human"``."""
        if self.render_mode != "rgb_array":
            return None
        ep = self.episode
        try:
            grid = ep.last.grid
        except RuntimeError:  # not reset yet
            return None
        text = f"t {ep.stats.steps * self.cfg.step_s:.0f} s"
        if ep.driver is not EgoDriver.POLICY:
            text += f"  {ep.driver.value} drives"
        return render_grid(grid, self._last_action, text, self.cfg)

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
            "sumo_command": shlex.join(ep.runner.command),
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
            self._cleanup()


def _release(runner: SumoRunner, tmp: Path) -> None:
    runner.close()
    shutil.rmtree(tmp, ignore_errors=True)


#: (slow speed m/s, sigma) of the paper's four SUMO conditions; training cycles through them.
TRAIN_CONDITIONS: tuple[tuple[float, float], ...] = (
    (18.0, 0.0),
    (16.0, 0.0),
    (18.0, 0.5),
    (16.0, 0.5),
)


def make_vector_env(
    num_envs: int,
    seed: int = 0,
    delta0_m: float = DrivingConfig.delta0_m,
    vectorise: Callable[[list[Callable[[], gym.Env]]], gym.vector.VectorEnv] | None = None,
) -> gym.vector.VectorEnv:
    """``num_envs`` Sumo-v0 envs, one libsumo per subprocess, cycling through the conditions.

    Autoreset in the same step and episode statistics in ``info["episode"]``, as
    :class:`agent.sim.env.FreewayVectorEnv` gives them, so the trainer drives either unchanged.
    ``vectorise`` runs the envs' makers elsewhere, with the same autoreset (``freeway train
    --ray``: :class:`agent.learn.ray_envs.RayVectorEnv`, one Ray actor each); default an
    ``AsyncVectorEnv`` of spawned subprocesses.
    """
    from functools import partial

    from gymnasium.vector import AsyncVectorEnv, AutoresetMode
    from gymnasium.wrappers.vector import RecordEpisodeStatistics

    fns: list[Callable[[], gym.Env]] = [
        # partial is spawn-picklable, unlike gym.make
        partial(SumoEnv, slow_speed_mps=slow, sigma=sigma, delta0_m=delta0_m)
        for slow, sigma in (TRAIN_CONDITIONS[k % len(TRAIN_CONDITIONS)] for k in range(num_envs))
    ]
    if vectorise is not None:
        return RecordEpisodeStatistics(vectorise(fns))
    env = AsyncVectorEnv(fns, autoreset_mode=AutoresetMode.SAME_STEP, context="spawn")
    return RecordEpisodeStatistics(env)
