"""``freeway train``: Double DQN on our simulator or SUMO.

Its flags are the settings the shipped models' recorded commands use; every other setting of
:class:`~agent.learn.config.TrainConfig` comes from ``--config FILE.toml``.
"""

import argparse
import json
from pathlib import Path

from agent.cli.common import add_command, command_line, existing_file, writable_dir
from agent.cli.options import add_flags, given
from agent.cli.warmup import compile_cold
from agent.contract.errors import UsageError
from agent.learn.config import TrainConfig, train_config
from agent.learn.settings import SettingError

#: Flag -> the setting it gives (dotted: a field of the learner's table).
FLAGS = {
    "--sim": "sim",
    "--seed": "seed",
    "--steps": "total_env_steps",
    "--num-envs": "num_envs",
    "--learning-starts": "learning_starts",
    "--eval-every": "eval_every_steps",
    "--eval-episodes": "eval_episodes",
    "--updates-per-step": "updates_per_step",
    "--eps-start": "eps_start",
    "--eps-end": "eps_end",
    "--init": "init_model",
    "--lr": "learner.learning_rate",
    "--n-step": "learner.n_step",
    "--gamma": "learner.gamma",
    "--crash-weight": "learner.crash_weight",
    "--crash-margin": "learner.crash_margin_m",
    "--input-encoding": "learner.input_encoding",
    "--threads": "torch_threads",
    "--keep-checkpoints": "keep_checkpoints",
}


def register(sub: argparse._SubParsersAction) -> None:
    p = add_command(
        sub,
        "train",
        description="Writes model.pt, train_log.csv and learning_curve.png into --out. Every "
        "setting without a flag (replay, conditions, mirroring, advantage learning, Ray, ...) "
        "is a key of --config's TOML file (docs/training.md); a flag goes over the file.",
    )
    p.add_argument("--out", type=writable_dir, default="runs/train")
    p.add_argument(
        "--config",
        type=existing_file,
        default=None,
        metavar="FILE.toml",
        help="settings of TrainConfig (agent/learn/config.py) by key, the learner's in a "
        "[learner] table, e.g. configs/training/action-gap-0.toml",
    )
    add_flags(p, TrainConfig, FLAGS)
    p.set_defaults(func=run)


def configured(args: argparse.Namespace) -> TrainConfig:
    """The run the flags and ``--config`` describe; a bad setting names its flag or key."""
    flags = given(args, FLAGS)
    try:
        return train_config(args.config, flags)
    except SettingError as exc:
        raise UsageError(f"{_source(exc.key, flags, args.config)}: {exc.problem}") from None
    except ValueError as exc:
        raise UsageError(str(exc)) from None


def _source(key: str, flags: dict, config: Path | None) -> str:
    if key in flags:
        return next(flag for flag, k in FLAGS.items() if k == key)
    return f"{config}: {key}" if config is not None else key


def run(args: argparse.Namespace) -> int:
    cfg = configured(args)
    compile_cold()
    from agent.learn.train import train

    result = train(cfg, args.out, command_line())  # ray: a cluster not there is exit 2 now
    print(json.dumps({"out": str(args.out), "selected": result["best"]}, indent=2, default=float))
    return 0
