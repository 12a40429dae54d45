"""Conditions: the cells of the tables, one idea for both simulators.

A condition names a simulator's traffic (``as_dict`` is the ``condition`` of every result row,
BRIEF section 3), builds the env that runs it, and gives each of its episodes an id that is
unique within an output folder: the same (seed, index) is the same traffic for every policy.
"""

from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar, Protocol

import gymnasium as gym
from gymnasium.vector import AutoresetMode, SyncVectorEnv

from agent.contract.streams import Stream
from agent.policy.registry import POLICIES
from agent.sim.env import FreewayVectorEnv
from agent.sumo.config import DEFAULT_NET, EgoDriver, SumoConfig

#: The network of ``SumoCondition.net`` when none is given (our freeway).
DEFAULT_NET_NAME = DEFAULT_NET.name


class SumoSite(Protocol):
    """A worker's SUMO that SUMO conditions run on, kept between episodes and cells
    (:class:`agent.evaluation.sumo_site.SumoSite`)."""

    def env(
        self,
        cond: "SumoCondition",
        policy: str,
        record_trajectories: int,
        stream: Stream,
    ) -> gym.vector.VectorEnv: ...


@dataclass(frozen=True)
class Condition:
    """One cell of a table."""

    def as_dict(self) -> dict[str, Any]:
        raise NotImplementedError

    def episode_id(self, policy: str, seed: int, index: int) -> str:
        raise NotImplementedError

    #: Most envs one process steps at once for this condition.
    max_envs: ClassVar[int] = 1

    def make_env(
        self,
        num_envs: int,
        record_trajectories: int = 0,
        policy: str = "rl",
        stream: Stream = Stream.EVALUATE,
        site: SumoSite | None = None,
    ) -> gym.vector.VectorEnv:
        """The env of this cell: ``num_envs`` scenarios at once of ``stream``, driven by
        ``policy`` (SUMO's own drivers for its baselines); ``site``: a worker's SUMO that a
        SUMO condition runs on (:class:`agent.evaluation.sumo_site.SumoSite`)."""
        raise NotImplementedError


@dataclass(frozen=True)
class FreewayCondition(Condition):
    """A cell of Table 1 or 2: our simulator's entry interval and sensor noise."""

    entry_interval_s: float
    noise: float = 0.0

    def as_dict(self) -> dict[str, Any]:
        return {"entry_interval_s": self.entry_interval_s, "noise": self.noise}

    def episode_id(self, policy: str, seed: int, index: int) -> str:
        return f"{policy}-s{seed}-i{self.entry_interval_s:g}-n{self.noise:g}-e{index:04d}"

    max_envs: ClassVar[int] = 256

    def make_env(
        self,
        num_envs: int,
        record_trajectories: int = 0,
        policy: str = "rl",
        stream: Stream = Stream.EVALUATE,
        site: SumoSite | None = None,
    ) -> FreewayVectorEnv:
        return FreewayVectorEnv(
            num_envs,
            entry_interval_s=self.entry_interval_s,
            noise=self.noise,
            record_trajectories=record_trajectories,
            stream=stream,
        )


@dataclass(frozen=True)
class SumoCondition(Condition):
    """A cell of Table 3, or of a batch on any network: the slow drivers' desired speed, sigma,
    and the road it runs on. Its records name the network by file name (``as_dict``); the
    condition also carries where that file is, the ego's route and the user's own traffic
    (``--net``, ``--route``, ``--routes``), so that any worker can build its scenario."""

    slow_speed_mps: float
    sigma: float
    #: The network's file name, as records name it.
    net: str = DEFAULT_NET_NAME
    #: Where the network is; None: ours (``sumo_scenarios/``).
    net_file: Path | None = None
    #: The ego's route (edge ids); None: the network's longest multi-lane route.
    route_edges: tuple[str, ...] | None = None
    #: The user's own traffic (a SUMO routes file); None: flows along the ego's route.
    routes_file: Path | None = None

    def __post_init__(self) -> None:
        if self.net_file is not None and Path(self.net_file).name != self.net:
            raise ValueError(f"net {self.net!r} is not the name of net_file {self.net_file}")

    @classmethod
    def on(
        cls,
        net_file: Path,
        slow_speed_mps: float,
        sigma: float,
        route_edges: tuple[str, ...] | None = None,
        routes_file: Path | None = None,
    ) -> "SumoCondition":
        """A condition on the network at ``net_file`` (named by its file name)."""
        return cls(slow_speed_mps, sigma, net_file.name, net_file, route_edges, routes_file)

    def as_dict(self) -> dict[str, Any]:
        return {"slow_speed_mps": self.slow_speed_mps, "sigma": self.sigma, "net": self.net}

    def episode_id(self, policy: str, seed: int, index: int) -> str:
        stem = self.net.removesuffix(".xml").removesuffix(".net")
        return f"{policy}-{stem}-s{seed}-v{self.slow_speed_mps:g}-g{self.sigma:g}-e{index:04d}"

    def sumo_config(self, base: SumoConfig) -> SumoConfig:
        """``base`` with this cell's traffic on its network: the one place a condition becomes
        SUMO's settings."""
        return base.for_condition(self.slow_speed_mps, self.sigma, self.net_file or DEFAULT_NET)

    def make_env(
        self,
        num_envs: int = 1,
        record_trajectories: int = 0,
        policy: str = "rl",
        stream: Stream = Stream.EVALUATE,
        site: SumoSite | None = None,
    ) -> gym.vector.VectorEnv:
        """One SUMO episode at a time: on ``site`` (a worker's SUMO, kept between episodes and
        cells), else on a SUMO of its own; SUMO's own driver for the baselines."""
        if num_envs != 1:
            raise ValueError("a SUMO condition runs one SUMO episode at a time (num_envs=1)")
        if site is not None:
            return site.env(self, policy, record_trajectories, stream)
        from agent.sumo.env import SumoEnv  # SUMO loads only when a SUMO condition runs

        env = SumoEnv(
            self.slow_speed_mps,
            self.sigma,
            net=self.net_file,
            route=self.route_edges,
            routes=self.routes_file,
            driver=ego_driver(policy).value,
            record_trajectories=record_trajectories,
            stream=stream,
        )
        return single_env(env)


def ego_driver(policy: str) -> EgoDriver:
    """Who drives the ego in SUMO for ``policy``: SUMO itself for its baselines, else the policy."""
    kind = POLICIES.get(policy)
    return EgoDriver(policy) if kind is not None and kind.sumo_drives else EgoDriver.POLICY


def single_env(env: gym.Env) -> gym.vector.VectorEnv:
    """One env as a vector env that never resets by itself: the rollout starts each episode
    it wants, so no SUMO warms up an episode that nobody asked for."""
    return SyncVectorEnv([lambda: env], autoreset_mode=AutoresetMode.DISABLED)
