"""A worker's SUMO, kept between episodes and cells: the runner, each condition's scenario files
and its collision output.

libsumo holds one simulation per process, and starting SUMO costs more than an episode's
reload, so a worker of the episode pipeline (:mod:`agent.evaluation.batch`) keeps one
:class:`SumoSite` for every SUMO episode it is given, whatever its condition.
"""

import shutil
import tempfile
import time
from pathlib import Path

import gymnasium as gym

from agent.contract import DrivingConfig
from agent.contract.streams import Stream
from agent.evaluation.conditions import SumoCondition, ego_driver, single_env
from agent.sumo.bridge import SumoEpisode
from agent.sumo.config import RunnerConfig, SumoConfig, SumoMode
from agent.sumo.env import SumoEnv
from agent.sumo.runner import SumoRunner
from agent.sumo.scenario import ScenarioFiles, write_variant


class SumoSite:
    """One SUMO for one worker process; :meth:`restart` after it dies, :meth:`close` at the end.

    :param runner: how SUMO runs; ``sumo``: the batch's SUMO settings (a condition sets its
        traffic and network); ``driving``: the contract.
    :param out: the results folder, whose ``collisions/`` keeps SUMO's collision output (None:
        nothing is kept).
    :param scratch: the batch's scratch folder (the parent removes it even when this process is
        killed before :meth:`close`); the scenario files go in a folder of this site's there, or
        in the folder shared with an attached SUMO.
    """

    def __init__(
        self,
        runner: RunnerConfig,
        sumo: SumoConfig,
        driving: DrivingConfig,
        out: Path | None = None,
        scratch: Path | None = None,
    ):
        self.runner_cfg, self.sumo, self.driving, self.out = runner, sumo, driving, out
        if scratch is not None:
            scratch.mkdir(parents=True, exist_ok=True)
        where = scratch if scratch is not None else runner.shared_dir
        self.tmp = Path(tempfile.mkdtemp(prefix="freeway-sumo-", dir=where))
        self.runner = SumoRunner(runner)
        self.files: dict[SumoCondition, ScenarioFiles] = {}
        self._last_collision_file: Path | None = None
        self._episode: SumoEpisode | None = None

    def sumo_config(self, cond: SumoCondition) -> SumoConfig:
        return cond.sumo_config(self.sumo)

    def _files(self, cond: SumoCondition) -> ScenarioFiles:
        if cond not in self.files:
            self.files[cond] = write_variant(
                self.tmp,
                self.sumo_config(cond),
                self.driving,
                route_edges=cond.route_edges,
                routes_file=cond.routes_file,
                self_contained=self.runner_cfg.shared_dir is not None,
            )
        return self.files[cond]

    def env(
        self, cond: SumoCondition, policy: str, record_trajectories: int, stream: Stream
    ) -> gym.vector.VectorEnv:
        """An env on this site's SUMO for one episode of ``cond`` (the previous episode's
        collision output is kept or dropped now: SUMO closed it when it reloaded)."""
        self._prune_collision_file()
        episode = SumoEpisode(
            self.runner,
            self._files(cond),
            ego_driver(policy),
            self.sumo_config(cond),
            self.driving,
            collision_dir=self._collision_dir(),
        )
        env = SumoEnv(
            episode=episode,
            record_trajectories=record_trajectories,
            episode_id=lambda s, index: cond.episode_id(policy, s, index),
            stream=stream,
        )
        self._episode = episode
        return single_env(env)

    def ended(self, episode_id: str) -> None:
        """The last env's episode ``episode_id`` ended: its collision file is pruned next."""
        if self._episode is not None:
            self._last_collision_file = self._episode.collision_file(episode_id)

    def restart(self) -> None:
        """A fresh SUMO after the last one died."""
        self.runner.close()
        self.runner = SumoRunner(self.runner_cfg)

    def _collision_dir(self) -> Path:
        """Where SUMO writes collision output: the results' ``collisions/``, or this worker's
        folder in the shared one where SUMO sees only that (kept files are moved out)."""
        if self.runner_cfg.shared_dir is None:
            return self._out / "collisions"
        return self.tmp / "collisions"

    @property
    def _out(self) -> Path:
        return self.out if self.out is not None else self.tmp

    def _prune_collision_file(self, wait_s: float = 0.0) -> None:
        """SUMO closes an episode's collision output on the next load: drop it if empty, else
        keep it in the results' ``collisions/``. ``wait_s``: for the file's end after a close,
        which an attached SUMO writes after it answered."""
        p, self._last_collision_file = self._last_collision_file, None
        if p is None or not p.exists():
            return
        deadline = time.monotonic() + wait_s
        while not (text := p.read_text()).rstrip().endswith("</collisions>"):
            if time.monotonic() >= deadline:
                break
            time.sleep(0.02)
        kept = self._out / "collisions" / p.name
        if "<collision " not in text:
            p.unlink()
        elif p != kept:
            kept.parent.mkdir(parents=True, exist_ok=True)
            shutil.move(p, kept)

    def close(self) -> None:
        self.runner.close()
        attached = self.runner_cfg.mode is SumoMode.ATTACH
        self._prune_collision_file(wait_s=5.0 if attached else 0.0)
        shutil.rmtree(self.tmp, ignore_errors=True)
