"""Every setting of a training run, typed and checked: :class:`TrainConfig` and its
:class:`LearnerConfig`, and :func:`train_config`, which reads them from a TOML file and flags.

No torch: ``freeway train`` parses, checks and describes its options from these fields
before it loads the trainer.
"""

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from agent.learn.settings import (
    Range,
    SettingError,
    build,
    check_fields,
    merged,
    read_toml,
    setting,
)
from agent.policy.encoding import ENCODINGS, Encoding, extends

#: The simulators the trainer drives (:data:`agent.learn.simulators.SIMULATORS` builds them).
Sim = Literal["freeway", "sumo"]
#: Those whose traffic is left-right symmetric, so that mirrored replay is sound.
SYMMETRIC: tuple[Sim, ...] = ("freeway",)
#: Those whose envs can run as Ray actors; ours steps its envs in one numpy batch.
ON_RAY: tuple[Sim, ...] = ("sumo",)

NOT_SYMMETRIC = (
    "mirrored replay needs left-right symmetric traffic, and SUMO's drivers keep right and "
    "overtake on the left"
)
NOT_ON_RAY = "our simulator steps its envs in one numpy batch in this process: ray is for SUMO"

AT_LEAST_0, AT_LEAST_1 = Range(low=0), Range(low=1)
SHARE = Range(0, 1)  # [0, 1]
POSITIVE_SHARE = Range(0, 1, low_open=True)  # (0, 1]


def _conditions(pairs: tuple[tuple[float, float], ...]) -> None:
    if not pairs:
        raise ValueError("expected at least one [interval, noise] pair")
    for interval, noise in pairs:
        if not (interval > 0 and 0 <= noise < 1):
            raise ValueError(
                f"[{interval}, {noise}]: the interval must be > 0 s, the noise in [0, 1)"
            )


def _ray_address(address: str | None) -> None:
    if address is not None:
        from agent.evaluation.schedulers import parse_ray_address

        parse_ray_address(address)


@dataclass(frozen=True)
class LearnerConfig:
    """The Double-DQN learner's settings (:class:`agent.learn.ddqn.DoubleDQN`)."""

    learning_rate: float = setting(3e-4, "initial learning rate", Range(0, 1, low_open=True))
    gamma: float = setting(
        0.95,
        "discount per 1 s step, in (0, 1): the paper leaves it open; 0.95 weighs about the next "
        "20 s",
        Range(0, 1, low_open=True, high_open=True),
    )
    n_step: int = setting(3, "steps per transition (n-step returns)", AT_LEAST_1)
    target_sync_updates: int = setting(
        1000, "updates between target-net syncs (the paper's 1000)", AT_LEAST_1
    )
    max_grad_norm: float = setting(10.0, "gradient norm clip", Range(0, low_open=True))
    reward_scale: float = setting(
        0.01,
        "rewards are multiplied by this before learning; a crash costs thousands of units",
        Range(0, low_open=True),
    )
    crash_weight: float = setting(
        1.0,
        "learn as if a crash cost this many times the contract's crash penalty, in (0, 100]; "
        "below 1 the learner trades safety for speed; validation and selection keep the "
        "contract's reward",
        Range(0, 100, low_open=True),
    )
    crash_margin_m: float = setting(
        0.0,
        "the learner's traffic counts a gap of delta0 + this many metres as a collision (in "
        "SUMO: the ego's gap to the car ahead, its minGap) and reckons its danger term from it, "
        "in [0, 10]: a margin for the 1 m tiles and sensor noise; validation and selection keep "
        "the contract's delta0",
        Range(0, 10),
    )
    value_rescaling: bool = setting(True, "learn h(Q) (value_rescale) rather than Q")
    lr_final_fraction: float = setting(
        0.1, "the learning rate falls linearly to this fraction of itself over the run", SHARE
    )
    mirror: bool = setting(
        True,
        "replay each sampled transition mirrored (left and right swapped) with probability 1/2; "
        "only where traffic is left-right symmetric (a file that leaves it out: on with sim "
        "freeway, off with sim sumo)",
    )
    action_gap: float = setting(
        0.9,
        "advantage learning's alpha in [0, 1): widen the gap between the best action and the "
        "others; 0 = plain Double DQN",
        Range(0, 1, high_open=True),
    )
    input_encoding: Encoding = setting(
        "speed-detail",
        "how the nets encode a grid: scaled; speed-detail, with a channel that resolves each "
        "vehicle's speed; speed-relative, with one more for its speed relative to the ego's. "
        "With init_model: its own unless given, and a wider one starts the new inputs at zero",
    )

    def __post_init__(self) -> None:
        check_fields(self)


@dataclass(frozen=True)
class TrainConfig:
    """A training run (:func:`agent.learn.train.train`); ``freeway train`` fills it."""

    sim: Sim = setting("freeway", "the simulator to train on")
    total_env_steps: int = setting(3_000_000, "environment steps in all", AT_LEAST_1)
    num_envs: int = setting(64, "environments stepped side by side", AT_LEAST_1)
    #: The paper trains at one vehicle every 2 s; the mix adds other densities and sensor noise.
    conditions: tuple[tuple[float, float], ...] = setting(
        help="the trained traffic: [entry interval s, noise] per equal share of the envs "
        "(sim freeway; SUMO trains on its own four conditions)",
        check=_conditions,
        factory=lambda: (
            (2.0, 0.0),
            (2.0, 0.0),
            (1.0, 0.0),
            (4.0, 0.0),
            (8.0, 0.0),
            (2.0, 0.1),
            (1.0, 0.05),
            (2.0, 0.15),
        ),
    )
    buffer_size: int = setting(300_000, "replay buffer capacity (transitions)", AT_LEAST_1)
    batch_size: int = setting(256, "transitions per gradient update", AT_LEAST_1)
    learning_starts: int = setting(
        10_000, "transitions in the buffer before the first update", AT_LEAST_0
    )
    updates_per_step: int = setting(4, "gradient updates per step of all environments", AT_LEAST_1)
    per_alpha: float = setting(0.6, "prioritised replay's exponent in [0, 1], 0 = uniform", SHARE)
    per_beta_start: float = setting(
        0.4, "prioritised replay's importance weight exponent at the start (annealed to 1)", SHARE
    )
    eps_start: float = setting(1.0, "initial exploration rate in [0, 1]", SHARE)
    eps_end: float = setting(
        0.02, "exploration rate reached after eps_fraction of the steps and kept, in [0, 1]", SHARE
    )
    eps_fraction: float = setting(
        0.25, "share of the steps over which exploration falls to eps_end", POSITIVE_SHARE
    )
    eval_every_steps: int = setting(100_000, "environment steps between validations", AT_LEAST_1)
    eval_episodes: int = setting(100, "validation episodes (shared among the cells)", AT_LEAST_1)
    seed: int = setting(0, "seeds the learner, exploration and the training envs", AT_LEAST_0)
    torch_threads: int = setting(1, "torch's threads", AT_LEAST_1)
    max_wall_s: float = setting(
        0.0, "stop early after this many seconds of wall time (0 = no limit)", AT_LEAST_0
    )
    keep_checkpoints: bool = setting(
        False,
        "also keep every validated checkpoint in OUT/checkpoints/ (validation is noisy), to "
        "compare them again on more episodes (freeway evaluate / table3 --model)",
    )
    init_model: str | None = setting(
        None, "start from this checkpoint's weights (fine-tuning, e.g. in SUMO from ours)"
    )
    learner: LearnerConfig = setting(help="the learner's settings", factory=LearnerConfig)
    ray: str | None = setting(
        None,
        "with sim sumo: run the envs as actors on a running Ray cluster, one CPU each (the "
        "learner and validation stay here): auto or HOST:PORT of its head; needs pip install "
        "'.[ray]' on every node (left out: subprocesses here)",
        _ray_address,
    )

    def __post_init__(self) -> None:
        check_fields(self)
        if self.learner.mirror and self.sim not in SYMMETRIC:
            raise ValueError(f"learner.mirror with sim {self.sim}: {NOT_SYMMETRIC}")
        if self.ray is not None and self.sim not in ON_RAY:
            raise ValueError(f"ray with sim {self.sim}: {NOT_ON_RAY}")


def train_config(path: Path | None = None, given: Mapping[str, Any] | None = None) -> TrainConfig:
    """The run a TOML file (keys: :class:`TrainConfig`'s, ``[learner]`` its table) and settings
    given by dotted key (``learner.gamma``; the flags, which win) describe. Where neither sets
    them, mirrored replay is on where the simulator's traffic is symmetric, and the encoding is
    ``init_model``'s. A bad file, an unknown key or a bad value is a ValueError naming it."""
    values = merged(read_toml(path) if path is not None else {}, given or {})
    learner = values.setdefault("learner", {})
    if isinstance(learner, dict):
        learner.setdefault("mirror", values.get("sim", TrainConfig.sim) in SYMMETRIC)
        if isinstance(values.get("init_model"), str):
            _start_from(values["init_model"], learner)
    return build(TrainConfig, values)


def _start_from(init_model: str, learner: dict[str, Any]) -> None:
    """The init model's encoding unless one is asked for; refuse one its weights cannot widen to."""
    from agent.policy.weights import CheckpointError, load_weights

    try:
        own = load_weights(init_model).encoding
    except CheckpointError as exc:
        raise SettingError("init_model", str(exc)) from None
    wanted = learner.setdefault("input_encoding", own)
    if wanted != own and wanted in ENCODINGS and not extends(wanted, own):
        raise SettingError(
            "learner.input_encoding",
            f"{wanted}: init_model {init_model} encodes grids as {own}, which does not extend "
            f"to {wanted}",
        )
