"""The simulators the trainer drives, behind one face: training envs and validation cells.

The training loop (:func:`agent.learn.train.train`) never asks which simulator it drives: it
takes a :class:`Simulator` and uses its vector envs and its validation conditions. SUMO is
imported only when a SUMO simulator builds its envs.
"""

from collections.abc import Callable
from dataclasses import dataclass
from functools import partial

import gymnasium as gym

from agent.evaluation.conditions import Condition, FreewayCondition, SumoCondition
from agent.learn.config import ON_RAY, SYMMETRIC, TrainConfig

#: Validation scenarios come from this seed (SUMO's condition k from this + k).
VALIDATION_SEED = 999_983


@dataclass(frozen=True)
class Validation:
    """One validation cell: ``episodes`` scenarios of ``condition`` from ``seed``."""

    condition: Condition
    episodes: int
    seed: int


@dataclass(frozen=True)
class Simulator:
    """What the trainer needs of a simulator."""

    name: str
    #: The training envs for a config and the learner's delta0 (widened by a crash margin).
    make_envs: Callable[[TrainConfig, float], list[gym.vector.VectorEnv]]
    #: The held-out cells a checkpoint is validated on.
    validation: Callable[[TrainConfig], list[Validation]]
    #: Left-right symmetric traffic, so mirrored replay is sound.
    symmetric: bool
    #: Its envs can run as Ray actors (``TrainConfig.ray``); ours step in one numpy batch.
    on_ray: bool = False


def _freeway_envs(cfg: TrainConfig, delta0_m: float) -> list[gym.vector.VectorEnv]:
    """One natively batched env per trained condition, an equal share of the envs each."""
    share = max(1, cfg.num_envs // len(cfg.conditions))
    return [
        gym.make_vec(
            "freeway/Freeway-v0",
            num_envs=share,
            entry_interval_s=interval,
            noise=noise,
            delta0_m=delta0_m,
        )
        for interval, noise in cfg.conditions
    ]


def _freeway_validation(cfg: TrainConfig) -> list[Validation]:
    """Every distinct trained condition: selecting on one density alone picked models that
    crash at the others."""
    return [
        Validation(FreewayCondition(*c), cfg.eval_episodes, VALIDATION_SEED)
        for c in dict.fromkeys(cfg.conditions)
    ]


def _sumo_envs(cfg: TrainConfig, delta0_m: float) -> list[gym.vector.VectorEnv]:
    """One libsumo per subprocess, or per Ray actor on the cluster at ``cfg.ray``."""
    from agent.sumo.env import make_vector_env

    vectorise = None
    if cfg.ray is not None:
        from agent.learn.ray_envs import RayVectorEnv

        vectorise = partial(RayVectorEnv, address=cfg.ray)
    return [make_vector_env(cfg.num_envs, seed=cfg.seed, delta0_m=delta0_m, vectorise=vectorise)]


def _sumo_validation(cfg: TrainConfig) -> list[Validation]:
    """The paper's four SUMO conditions, the episodes shared out among them."""
    from agent.sumo.env import TRAIN_CONDITIONS

    n = len(TRAIN_CONDITIONS)
    cells = [
        Validation(
            SumoCondition(slow, sigma),
            cfg.eval_episodes // n + (k < cfg.eval_episodes % n),
            VALIDATION_SEED + k,
        )
        for k, (slow, sigma) in enumerate(TRAIN_CONDITIONS)
    ]
    return [c for c in cells if c.episodes > 0]


#: Each simulator's training envs and validation cells; what it allows is the config's (which
#: checks a run against it without loading any simulator).
_BUILDERS = {
    "freeway": (_freeway_envs, _freeway_validation),
    "sumo": (_sumo_envs, _sumo_validation),
}
SIMULATORS: dict[str, Simulator] = {
    name: Simulator(name, envs, cells, symmetric=name in SYMMETRIC, on_ray=name in ON_RAY)
    for name, (envs, cells) in _BUILDERS.items()
}
