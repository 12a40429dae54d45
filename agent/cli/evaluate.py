"""``freeway evaluate``: one condition of our simulator, any of our policies."""

import argparse
import json

from agent.cli.common import (
    add_command,
    add_resume_overwrite,
    add_workers,
    chunk_scheduler,
    command_line,
    float_in,
    int_at_least,
    resume_or_overwrite,
    writable_dir,
)
from agent.cli.warmup import compile_cold
from agent.policy.registry import DEFAULT_MODEL, FREEWAY_POLICIES


def register(sub: argparse._SubParsersAction) -> None:
    p = add_command(sub, "evaluate")
    p.add_argument("--policy", choices=FREEWAY_POLICIES, default="rl")
    p.add_argument("--model", default=str(DEFAULT_MODEL), help="checkpoint of the rl policies")
    p.add_argument(
        "--entry-interval",
        type=float_in(0, 3600, low_open=True),
        default=2.0,
        metavar="SECONDS",
        help="one vehicle enters every SECONDS (> 0)",
    )
    p.add_argument(
        "--noise",
        type=float_in(0, 1),
        default=0.0,
        metavar="FRACTION",
        help="position error, a fraction of distance in [0, 1)",
    )
    p.add_argument("--episodes", type=int_at_least(1), default=100)
    p.add_argument("--seed", type=int_at_least(0), default=0)
    p.add_argument("--out", type=writable_dir, default="runs/evaluate")
    p.add_argument("--trajectories", action="store_true", help="write trajectories/EPISODE.json")
    add_resume_overwrite(p)
    add_workers(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from agent.evaluation.conditions import FreewayCondition
    from agent.evaluation.evaluate import cell_keys, run_cells
    from agent.evaluation.results import ResultsDir, model_checksums, run_description
    from agent.policy.checkpoint import git_commit
    from agent.policy.registry import make_policy

    resume, overwrite = resume_or_overwrite(args)
    policy = make_policy(args.policy, args.model)
    results = ResultsDir(args.out)
    cond = FreewayCondition(args.entry_interval, args.noise)
    cells = [(policy, cond)]
    run = run_description(model_checksums([policy]), args.seed, [cond], command_line())
    scheduler = chunk_scheduler(args)  # --ray: a cluster that cannot be reached fails here
    compile_cold()
    results.begin(run, resume=resume, overwrite=overwrite)
    order = cell_keys(cells, args.episodes, args.seed)
    resumed = len(set(order) & results.done_keys())
    with tqdm(
        total=args.episodes, initial=resumed, desc=f"{args.policy} {cond.as_dict()}", unit="ep"
    ) as bar:
        try:
            run_cells(
                cells,
                args.episodes,
                args.seed,
                results=results,
                trajectories=args.trajectories,
                on_episodes=bar.update,
                provenance={"commit": git_commit(), "command": command_line()},
                scheduler=scheduler,
            )
        finally:
            if scheduler is not None:
                scheduler.close()
    summary = results.write_summary(args.seed, command_line(), order=order)
    print(json.dumps(summary["rows"], indent=2))
    return 0
