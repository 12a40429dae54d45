"""``freeway train``: Double DQN on our simulator or SUMO."""

import argparse
import json
from dataclasses import fields, replace

from agent.cli.common import command_line, float_in, int_at_least, ray_address, writable_dir
from agent.contract.errors import UsageError
from agent.learn.ddqn import LearnerConfig
from agent.learn.simulators import SIMULATORS
from agent.learn.train import NOT_ON_RAY, NOT_SYMMETRIC, TrainConfig, train
from agent.policy.checkpoint import CheckpointError, load_checkpoint
from agent.policy.model import ENCODINGS, extends

DEFAULTS = TrainConfig()


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "train",
        help="train the DDQN policy",
        description="Writes model.pt, train_log.csv and learning_curve.png into --out.",
    )
    p.add_argument("--sim", choices=tuple(SIMULATORS), default="freeway")
    p.add_argument("--out", type=writable_dir, default="runs/train")
    p.add_argument("--seed", type=int_at_least(0), default=DEFAULTS.seed)
    p.add_argument(
        "--steps",
        type=int_at_least(1),
        default=DEFAULTS.total_env_steps,
        help=f"environment steps in all (default {DEFAULTS.total_env_steps})",
    )
    p.add_argument("--num-envs", type=int_at_least(1), default=DEFAULTS.num_envs)
    p.add_argument(
        "--ray",
        type=ray_address,
        default=None,
        metavar="ADDRESS",
        help="with --sim sumo: run the --num-envs SUMO envs as actors on a running Ray cluster, "
        "one CPU each (the learner and the validation stay here): auto or HOST:PORT of its "
        "head; needs pip install '.[ray]' on every node (default: subprocesses here)",
    )
    p.add_argument("--learning-starts", type=int_at_least(0), default=DEFAULTS.learning_starts)
    p.add_argument("--eval-every", type=int_at_least(1), default=DEFAULTS.eval_every_steps)
    p.add_argument("--eval-episodes", type=int_at_least(1), default=DEFAULTS.eval_episodes)
    p.add_argument(
        "--updates-per-step",
        type=int_at_least(1),
        default=DEFAULTS.updates_per_step,
        help="gradient updates per step of all environments",
    )
    p.add_argument(
        "--eps-start",
        type=float_in(0, 1, high_open=False),
        default=DEFAULTS.eps_start,
        help="initial exploration rate in [0, 1]",
    )
    p.add_argument(
        "--eps-end",
        type=float_in(0, 1, high_open=False),
        default=DEFAULTS.eps_end,
        help="exploration rate reached after the first quarter of the steps and kept, in [0, 1]"
        f" (default {DEFAULTS.eps_end:g})",
    )
    p.add_argument("--init", default=None, metavar="PATH", help="start from this checkpoint")
    p.add_argument(
        "--per-alpha",
        type=float_in(0, 1, high_open=False),
        default=DEFAULTS.per_alpha,
        help=f"prioritised replay exponent in [0, 1], 0 = uniform (default {DEFAULTS.per_alpha:g})",
    )
    p.add_argument(
        "--conditions",
        type=conditions_arg,
        default=None,
        metavar="I:N,I:N,...",
        help="trained traffic: entry interval (s) and noise per share of the envs, "
        "e.g. 2:0,1:0,1:0.05 (default: the mix in agent/learn/train.py)",
    )
    learner_option(
        p, "--lr", "learning_rate", float_in(0, 1, low_open=True), "initial learning rate"
    )
    learner_option(
        p, "--n-step", "n_step", int_at_least(1), "steps per transition (n-step returns)"
    )
    learner_option(
        p,
        "--gamma",
        "gamma",
        float_in(0, 1, low_open=True),
        "discount per 1 s step, in (0, 1): the paper leaves it open; 0.95 weighs about the "
        "next 20 s",
    )
    p.add_argument(
        "--mirror",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="replay half the samples with left and right swapped, as the freeway is symmetric "
        "(default: on with --sim freeway, off with --sim sumo)",
    )
    learner_option(
        p,
        "--action-gap",
        "action_gap",
        float_in(0, 1),
        "advantage learning's alpha in [0, 1): widen the gap between the best action and the "
        "others; 0 = plain Double DQN",
    )
    learner_option(
        p,
        "--crash-weight",
        "crash_weight",
        float_in(0, 100, low_open=True, high_open=False),
        "learn as if a crash cost this many times the contract's crash penalty, in (0, 100]; "
        "below 1 the learner trades safety for speed; validation and selection keep the "
        "contract's reward",
    )
    learner_option(
        p,
        "--crash-margin",
        "crash_margin_m",
        float_in(0, 10, high_open=False),
        "the learner's traffic counts a gap of delta0 + this many metres as a collision (in "
        "SUMO: the ego's gap to the car ahead, its minGap) and reckons its danger term from it, "
        "in [0, 10]; validation and selection keep the contract's delta0",
    )
    p.add_argument(
        "--input-encoding",
        choices=ENCODINGS,
        default=None,
        help="how the nets encode a grid: scaled; speed-detail, with a channel that resolves "
        "each vehicle's speed; speed-relative, with one more for its speed relative to the "
        "ego's. With --init, a wider encoding than its own starts the new inputs at zero "
        f"(default: --init's, else {DEFAULTS.learner.input_encoding})",
    )
    p.add_argument("--threads", type=int_at_least(1), default=DEFAULTS.torch_threads)
    p.add_argument(
        "--keep-checkpoints",
        action="store_true",
        help="also keep every validated checkpoint in OUT/checkpoints/, to compare them again "
        "on more episodes (freeway evaluate / table3 --model)",
    )
    p.set_defaults(func=run)


def learner_option(p: argparse.ArgumentParser, flag: str, field: str, kind, text: str) -> None:
    """An option stored under the name of the ``LearnerConfig`` field it sets, whose default
    is the config's; :func:`run` hands every such field to the config."""
    default = getattr(DEFAULTS.learner, field)
    p.add_argument(
        flag,
        dest=field,
        type=kind,
        metavar=flag[2:].upper(),
        default=default,
        help=f"{text} (default {default:g})",
    )


def conditions_arg(text: str) -> tuple[tuple[float, float], ...]:
    """``2:0,1:0.05`` -> ((2.0, 0.0), (1.0, 0.05)); intervals > 0, noise in [0, 1)."""
    out = []
    for item in text.split(","):
        interval, _, noise = item.strip().partition(":")
        try:
            pair = (float(interval), float(noise or 0.0))
        except ValueError:
            raise argparse.ArgumentTypeError(f"{item!r} is not INTERVAL:NOISE") from None
        if not pair[0] > 0 or not 0 <= pair[1] < 1:
            raise argparse.ArgumentTypeError(
                f"{item!r}: the interval must be > 0 s and the noise in [0, 1)"
            )
        out.append(pair)
    return tuple(out)


def run(args: argparse.Namespace) -> int:
    if args.ray is not None and not SIMULATORS[args.sim].on_ray:
        raise UsageError(f"--ray with --sim {args.sim}: {NOT_ON_RAY}")
    symmetric = SIMULATORS[args.sim].symmetric
    if args.mirror and not symmetric:
        raise UsageError(f"--mirror: {NOT_SYMMETRIC}")
    if args.mirror is None:
        args.mirror = symmetric
    init_encoding = None
    if args.init:
        try:
            init_encoding = load_checkpoint(args.init)[0].encoding
        except CheckpointError as exc:
            raise UsageError(f"--init: {exc}") from None
        wanted = args.input_encoding
        if wanted not in (None, init_encoding) and not extends(wanted, init_encoding):
            raise UsageError(
                f"--input-encoding {wanted}: --init {args.init} encodes grids as "
                f"{init_encoding}, which does not extend to {wanted}"
            )
    args.input_encoding = args.input_encoding or init_encoding or DEFAULTS.learner.input_encoding
    learner = {f.name: getattr(args, f.name) for f in fields(LearnerConfig) if f.name in args}
    cfg = replace(
        DEFAULTS,
        sim=args.sim,
        seed=args.seed,
        total_env_steps=args.steps,
        num_envs=args.num_envs,
        learning_starts=args.learning_starts,
        eval_every_steps=args.eval_every,
        eval_episodes=args.eval_episodes,
        torch_threads=args.threads,
        keep_checkpoints=args.keep_checkpoints,
        updates_per_step=args.updates_per_step,
        eps_start=args.eps_start,
        eps_end=args.eps_end,
        init_model=args.init,
        per_alpha=args.per_alpha,
        conditions=args.conditions or DEFAULTS.conditions,
        learner=replace(DEFAULTS.learner, **learner),
        ray=args.ray,
    )
    result = train(cfg, args.out, command_line())  # --ray: a cluster not there is exit 2 now
    print(json.dumps({"out": str(args.out), "selected": result["best"]}, indent=2, default=float))
    return 0
