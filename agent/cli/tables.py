"""``freeway table1`` and ``freeway table2``: the paper's tables on our simulator."""

import argparse

from agent.cli.common import (
    add_overwrite,
    add_workers,
    choice_list,
    chunk_scheduler,
    command_line,
    int_at_least,
    writable_dir,
)
from agent.evaluation.tables import TABLE1_SPEC, TABLE2_SPEC, TableSpec, run_table
from agent.policy.registry import DEFAULT_MODEL, FREEWAY_POLICIES, make_policy


def register(sub: argparse._SubParsersAction) -> None:
    for spec, what in (
        (TABLE1_SPEC, "RL vs DP at four densities"),
        (TABLE2_SPEC, "collisions under position errors"),
    ):
        p = sub.add_parser(spec.name, help=f"reproduce the paper's {spec.name}: {what}")
        p.add_argument("--episodes", type=int_at_least(1), default=100, help="per cell")
        p.add_argument("--seed", type=int_at_least(0), default=0)
        p.add_argument("--out", type=writable_dir, default=f"runs/{spec.name}")
        p.add_argument(
            "--policies",
            type=choice_list(FREEWAY_POLICIES),
            default=list(spec.default_policies),
            help=f"comma-separated rows to compute (default {','.join(spec.default_policies)})",
        )
        p.add_argument("--model", default=str(DEFAULT_MODEL), help="checkpoint of the rl policy")
        add_overwrite(p)
        add_workers(p)
        p.set_defaults(func=run, spec=spec)


def run(args: argparse.Namespace) -> int:
    spec: TableSpec = args.spec
    policies = [make_policy(name, args.model) for name in args.policies]
    scheduler = chunk_scheduler(args)
    try:
        run_table(
            spec,
            policies,
            args.episodes,
            args.seed,
            args.out,
            command_line(),
            args.overwrite,
            scheduler=scheduler,
        )
    finally:
        if scheduler is not None:
            scheduler.close()
    print((args.out / "table.md").read_text())
    return 0
