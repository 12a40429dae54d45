"""``freeway table1`` and ``freeway table2``: the paper's tables on our simulator."""

import argparse
from typing import TYPE_CHECKING

from agent.cli.common import (
    add_command,
    add_resume_overwrite,
    add_workers,
    choice_list,
    chunk_scheduler,
    command_line,
    int_at_least,
    resume_or_overwrite,
    writable_dir,
)
from agent.cli.warmup import compile_cold
from agent.policy.registry import DEFAULT_MODEL, FREEWAY_POLICIES

if TYPE_CHECKING:
    from agent.evaluation.tables import TableSpec


def _spec(name: str) -> "TableSpec":
    from agent.evaluation.tables import TABLE1_SPEC, TABLE2_SPEC  # plots and torch: when used

    return {s.name: s for s in (TABLE1_SPEC, TABLE2_SPEC)}[name]


def register(sub: argparse._SubParsersAction) -> None:
    for name in ("table1", "table2"):
        p = add_command(sub, name)
        p.add_argument("--episodes", type=int_at_least(1), default=100, help="per cell")
        p.add_argument("--seed", type=int_at_least(0), default=0)
        p.add_argument("--out", type=writable_dir, default=f"runs/{name}")
        p.add_argument(
            "--policies",
            type=choice_list(FREEWAY_POLICIES),
            default=None,
            # read when --help is shown: the table's module loads what it runs
            help=lambda name=name: (
                "comma-separated rows to compute (default "
                f"{','.join(_spec(name).default_policies)})"
            ),
        )
        p.add_argument("--model", default=str(DEFAULT_MODEL), help="checkpoint of the rl policy")
        add_resume_overwrite(p)
        add_workers(p)
        p.set_defaults(func=run, table=name)


def run(args: argparse.Namespace) -> int:
    from agent.evaluation.batch import BatchConfig
    from agent.evaluation.tables import run_table
    from agent.policy.registry import make_policy

    resume, overwrite = resume_or_overwrite(args)
    spec = _spec(args.table)
    names = args.policies or spec.default_policies
    policies = [make_policy(name, args.model) for name in names]
    scheduler = chunk_scheduler(args)
    compile_cold()
    try:
        run_table(
            spec,
            policies,
            args.episodes,
            args.seed,
            BatchConfig(out=args.out),
            command_line(),
            scheduler=scheduler,
            resume=resume,
            overwrite=overwrite,
        )
    finally:
        if scheduler is not None:
            scheduler.close()
    print((args.out / "table.md").read_text())
    return 0
