"""``freeway train``: Double DQN on our simulator or SUMO."""

import argparse
import json
from dataclasses import fields, replace

from agent.cli.common import command_line, float_in, int_at_least, writable_dir
from agent.contract.errors import UsageError
from agent.learn.ddqn import LearnerConfig
from agent.learn.demos import DemoConfig
from agent.learn.train import DEMOS_IN_SUMO, DEMOS_WITH_MARGIN, MIRROR_IN_SUMO, TrainConfig, train
from agent.policy.checkpoint import CheckpointError, load_checkpoint
from agent.policy.model import ENCODINGS, extends

DEFAULTS = TrainConfig()


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "train",
        help="train the DDQN policy",
        description="Writes model.pt, train_log.csv and learning_curve.png into --out.",
    )
    p.add_argument("--sim", choices=("freeway", "sumo"), default="freeway")
    p.add_argument("--out", type=writable_dir, default="runs/train")
    p.add_argument("--seed", type=int_at_least(0), default=DEFAULTS.seed)
    p.add_argument(
        "--steps",
        type=int_at_least(1),
        default=DEFAULTS.total_env_steps,
        help=f"environment steps in all (default {DEFAULTS.total_env_steps})",
    )
    p.add_argument("--num-envs", type=int_at_least(1), default=DEFAULTS.num_envs)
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
        "e.g. 2:0,1:0,1:0.05 (default: the mix in agent/train.py)",
    )
    learner_option(
        p, "--lr", "learning_rate", float_in(0, 1, low_open=True), "initial learning rate"
    )
    learner_option(
        p, "--n-step", "n_step", int_at_least(1), "steps per transition (n-step returns)"
    )
    p.add_argument(
        "--n-step-cut",
        dest="n_step_cut",
        action=argparse.BooleanOptionalAction,
        default=DEFAULTS.learner.n_step_cut,
        help="end each n-step return before the first later exploratory action and bootstrap "
        "there, so random actions' rewards stay out of the greedy policy's targets "
        "(default off)",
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
    learner_option(
        p,
        "--ema-decay",
        "ema_decay",
        float_in(0, 1),
        "validate and save an exponential average of the weights with this decay per update, "
        "in [0, 1); 0 = the online weights",
    )
    demos = DEFAULTS.demos
    p.add_argument(
        "--demo-episodes",
        type=int_at_least(0),
        default=demos.episodes_per_condition,
        help="learn from demonstrations: scenarios driven by the DP optimum per trained "
        f"condition, 0 = none (default {demos.episodes_per_condition}; --sim freeway only)",
    )
    p.add_argument(
        "--demo-perturb",
        type=float_in(0, 1),
        default=demos.perturb,
        help="probability in [0, 1) that a demonstration step takes a random feasible action, "
        f"so the DP also shows how to recover (default {demos.perturb:g})",
    )
    p.add_argument(
        "--demo-fraction",
        type=float_in(0, 1, low_open=True),
        default=demos.batch_fraction,
        help=f"share of every batch from the demonstrations (default {demos.batch_fraction:g})",
    )
    p.add_argument(
        "--demo-fraction-end",
        type=float_in(0, 1),
        default=None,
        help="share at the end of the run, reached linearly (default: --demo-fraction's)",
    )
    p.add_argument(
        "--demo-safety-margin",
        type=float_in(0, 20, high_open=False),
        default=demos.safety_margin_m,
        help="the DP demonstrator plans as if the minimum safe gap were this many metres larger "
        f"(default {demos.safety_margin_m:g})",
    )
    p.add_argument(
        "--demo-pretrain",
        type=int_at_least(0),
        default=demos.pretrain_updates,
        help=f"updates on demonstrations alone before acting (default {demos.pretrain_updates})",
    )
    p.add_argument(
        "--dagger-rounds",
        type=int_at_least(0),
        default=demos.dagger_rounds,
        help="after pre-training, rounds in which the learner drives, the DP labels its states "
        f"and pre-training goes on (default {demos.dagger_rounds})",
    )
    p.add_argument(
        "--dagger-episodes",
        type=int_at_least(1),
        default=None,
        help="scenarios per trained condition in each DAgger round (default: --demo-episodes)",
    )
    learner_option(
        p,
        "--demo-margin",
        "demo_margin",
        float_in(0, 10, high_open=False),
        "margin by which the DP's action should lead the others (the nets' rescaled units)",
    )
    learner_option(
        p,
        "--demo-weight",
        "demo_weight",
        float_in(0, 100, high_open=False),
        "weight of the margin loss",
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
    if args.sim == "sumo" and args.mirror:
        raise UsageError(f"--mirror: {MIRROR_IN_SUMO}")
    if args.sim == "sumo" and args.demo_episodes:
        raise UsageError(f"--demo-episodes: {DEMOS_IN_SUMO}")
    if args.demo_episodes and args.crash_margin_m:
        raise UsageError(f"--demo-episodes with --crash-margin: {DEMOS_WITH_MARGIN}")
    if args.mirror is None:
        args.mirror = args.sim == "freeway"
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
        demos=DemoConfig(
            episodes_per_condition=args.demo_episodes,
            perturb=args.demo_perturb,
            batch_fraction=args.demo_fraction,
            batch_fraction_end=(
                args.demo_fraction if args.demo_fraction_end is None else args.demo_fraction_end
            ),
            safety_margin_m=args.demo_safety_margin,
            pretrain_updates=args.demo_pretrain,
            dagger_rounds=args.dagger_rounds,
            dagger_episodes_per_condition=args.dagger_episodes or args.demo_episodes,
        ),
    )
    result = train(cfg, args.out, command_line())
    print(json.dumps({"out": str(args.out), "selected": result["best"]}, indent=2, default=float))
    return 0
