"""Scenarios of the paper's first set of experiments, drawn reproducibly from a seed."""

from dataclasses import dataclass

import numpy as np

from agent.contract.streams import Stream, seed_sequence


@dataclass(frozen=True)
class TrafficConfig:
    """Traffic of our simulator: constant-speed manual vehicles that never change lanes."""

    n_lanes: int = 3
    #: One vehicle enters the road (at x = 0, a random lane) every this many seconds.
    entry_interval_s: float = 2.0
    entry_speed_min_mps: float = 12.0
    entry_speed_max_mps: float = 17.0
    #: The ego is the 10th vehicle to enter; its entry is t = 0, the start of the 60 s.
    ego_entry_index: int = 9
    #: The ego's entry speed, drawn like everyone's, is rounded to a whole m/s: with whole-m/s
    #: actions its speed can then be exactly the desired 21 m/s (and the DP lattice is integral).
    ego_whole_speed: bool = True
    #: Measurement error on sensed positions, a fraction of the distance to the ego (Table 2).
    noise: float = 0.0

    def __post_init__(self) -> None:
        if self.n_lanes < 1:
            raise ValueError(f"n_lanes must be >= 1, got {self.n_lanes}")
        if not self.entry_interval_s > 0:
            raise ValueError(f"entry_interval_s must be > 0, got {self.entry_interval_s}")
        if not 0 <= self.noise < 1:
            raise ValueError(f"noise must be in [0, 1), got {self.noise}")


@dataclass(frozen=True)
class Scenario:
    """One scenario: the ego and every manual vehicle that enters during its 60 s."""

    ego_lane: int
    ego_speed_mps: float
    lanes: np.ndarray  # (M,) int, SUMO numbering (0 = rightmost)
    speeds_mps: np.ndarray  # (M,)
    entry_times_s: np.ndarray  # (M,) relative to the ego's entry


def n_manual(traffic: TrafficConfig, horizon_s: float) -> int:
    """Manual vehicles per scenario: those entering before the ego and during its horizon."""
    after = int(np.ceil(horizon_s / traffic.entry_interval_s))
    return traffic.ego_entry_index + after


def episode_rng(
    seed: int, episode: int, part: int = 0, stream: Stream | str = Stream.TRAIN
) -> np.random.Generator:
    """Independent generator for one episode of ``stream``; part 0 = traffic, 1 = sensor noise."""
    return np.random.default_rng(seed_sequence(stream, seed, episode, part))


def draw_scenario(rng: np.random.Generator, traffic: TrafficConfig, horizon_s: float) -> Scenario:
    """Draw the entry lanes and speeds of the vehicles, the ego among them."""
    m = n_manual(traffic, horizon_s)
    lanes = rng.integers(0, traffic.n_lanes, size=m + 1)
    speeds = rng.uniform(traffic.entry_speed_min_mps, traffic.entry_speed_max_mps, size=m + 1)
    order = np.arange(m + 1) - traffic.ego_entry_index
    ego = traffic.ego_entry_index
    others = np.arange(m + 1) != ego
    ego_speed = float(np.rint(speeds[ego])) if traffic.ego_whole_speed else float(speeds[ego])
    return Scenario(
        ego_lane=int(lanes[ego]),
        ego_speed_mps=ego_speed,
        lanes=lanes[others],
        speeds_mps=speeds[others],
        entry_times_s=order[others] * traffic.entry_interval_s,
    )
