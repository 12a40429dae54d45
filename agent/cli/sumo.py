"""``freeway scenario`` and ``freeway table3``: batches of SUMO episodes (paper, Table 3).

Part of the ``freeway`` command line (``python -m agent.cli`` runs it too).
"""

import argparse
import os
import sys
from pathlib import Path

from tqdm import tqdm

from agent.cli.common import (
    add_overwrite,
    add_ray,
    add_sumo_options,
    choice_list,
    command_line,
    float_in,
    int_at_least,
    sumo_config,
    tcp_port,
    writable_dir,
)
from agent.contract.errors import UsageError
from agent.evaluation.batch import (
    MAX_ATTEMPTS,
    BatchConfig,
    Task,
    make_tasks,
    run_batch,
    write_summary,
)
from agent.evaluation.conditions import SumoCondition
from agent.evaluation.results import ResultsDir, run_description
from agent.evaluation.schedulers import scheduler
from agent.evaluation.table3 import chart, conditions, markdown
from agent.policy.checkpoint import CheckpointError, git_commit
from agent.policy.policies import policy_provenance
from agent.policy.registry import SUMO_POLICIES
from agent.sumo.config import RunnerConfig, SumoMode
from agent.sumo.network import choose_route, load_network, parse_route_option
from agent.sumo.runner import display_available
from agent.sumo.scenario import DEFAULT_NET, NetworkError, check_user_routes


def _common(p: argparse.ArgumentParser, episodes: int, workers: int) -> None:
    p.add_argument("--net", default=str(DEFAULT_NET), help="SUMO network (.net.xml)")
    p.add_argument(
        "--model",
        default=None,
        metavar="PATH|NAME",
        help="checkpoint of the rl policy, or a shipped model's name (freeway, sumo; default "
        "sumo: models/sumo/model.pt); with --service, the model the service must serve",
    )
    p.add_argument("--episodes", type=int_at_least(1), default=episodes)
    p.add_argument("--seed", type=int_at_least(0), default=0)
    p.add_argument(
        "--workers",
        type=int_at_least(1),
        default=None,
        help=f"processes, one SUMO each (default {workers}; with --ray, one per CPU of the "
        "cluster)",
    )
    add_ray(p)
    p.set_defaults(local_workers=workers)
    p.add_argument(
        "--resume",
        action="store_true",
        help="finish the run --out holds: skip its finished episodes (refused if the policies, "
        "seed, conditions or model differ)",
    )
    add_overwrite(p)
    p.add_argument("--trajectories", action="store_true", help="write trajectories/EPISODE.json")
    p.add_argument(
        "--sumo-mode",
        choices=[SumoMode.LIBSUMO.value, SumoMode.TRACI.value],
        default=SumoMode.LIBSUMO.value,
        help="libsumo in-process (default) or sumo as its own process",
    )
    p.add_argument(
        "--sumo-port",
        type=tcp_port,
        default=None,
        metavar="P",
        help="attach to a SUMO started with --remote-port P (implies one worker)",
    )
    p.add_argument(
        "--sumo-shared",
        type=Path,
        default=None,
        metavar="DIR",
        help="with --sumo-port: a folder that SUMO sees under the same path (a volume both "
        "containers mount); every file SUMO reads or writes is put there (default: SUMO sees "
        "this machine's files)",
    )
    p.add_argument("--gui", action="store_true", help="watch in sumo-gui (needs a display)")
    p.add_argument(
        "--service",
        default=None,
        metavar="URL",
        help="take the rl policy's actions from the HTTP service (freeway serve) at URL",
    )
    p.add_argument(
        "--api-key",
        default=None,
        help="X-API-Key for --service (default: $FREEWAY_API_KEY, which keeps it out of ps)",
    )
    p.add_argument(
        "--max-attempts",
        type=int_at_least(1),
        default=MAX_ATTEMPTS,
        help="tries per episode when SUMO dies",
    )
    add_sumo_options(p)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("scenario", help="a batch of SUMO scenarios on any network")
    p.add_argument("--policy", choices=SUMO_POLICIES, default="rl")
    p.add_argument(
        "--slow-speed",
        type=float_in(0, 25, low_open=True, high_open=False),
        default=18.0,
        metavar="V",
        help="desired speed of slow drivers (m/s)",
    )
    p.add_argument(
        "--sigma",
        type=float_in(0, 1, high_open=False),
        default=0.0,
        help="SUMO driver imperfection of the manual drivers",
    )
    p.add_argument(
        "--route",
        default=None,
        metavar="EDGE,EDGE,...",
        help="the ego's route (edge ids in driving order); default: the longest route through "
        "multi-lane edges",
    )
    p.add_argument(
        "--routes",
        default=None,
        metavar="FILE.rou.xml",
        help="your own traffic (SUMO routes file); default: flows along the ego's route",
    )
    p.add_argument("--out", type=writable_dir, default="runs/scenario")
    _common(p, episodes=100, workers=1)
    p.set_defaults(func=run_scenario)

    t = sub.add_parser("table3", help="the paper's Table 3 in SUMO (12 rows)")
    t.add_argument("--policies", type=choice_list(SUMO_POLICIES), default=list(SUMO_POLICIES))
    t.add_argument("--out", type=writable_dir, default="runs/table3")
    _common(t, episodes=100, workers=2)
    t.set_defaults(func=run_table3)


def batch_config(args: argparse.Namespace, policies: list[str]) -> tuple[BatchConfig, dict]:
    """Validate the network, the route, the model and the SUMO options; a problem is a UsageError.
    Returns the batch's settings and the road its conditions run on (:meth:`SumoCondition.on`'s
    keywords).

    Sets ``args.route_info`` (the ego's route, reported in summary.json).
    """
    if args.resume and args.overwrite:
        raise UsageError(
            "--resume keeps the results --out holds, --overwrite replaces them: give one of them"
        )
    net_path = Path(args.net)
    routes_file = Path(args.routes) if getattr(args, "routes", None) else None
    try:
        net = load_network(net_path)
        route = choose_route(net, parse_route_option(getattr(args, "route", None)))
        if routes_file is not None:
            check_user_routes(net, routes_file)
    except NetworkError as exc:
        raise UsageError(str(exc)) from None
    args.route_info = {**route.describe(), "routes_file": str(routes_file) if routes_file else None}
    from agent.policy.registry import DEFAULT_SUMO_MODEL, MODEL_POLICIES, make_policy, model_path

    model = model_path(args.model) if args.model else None
    args.service_info = None
    service = args.service
    if args.service:
        from agent.policy.remote import API_KEY_ENV

        args.api_key = args.api_key or os.environ.get(API_KEY_ENV)
    args.models = {}  # policy -> weights' checksum, for run.json
    learned = [p for p in dict.fromkeys(policies) if p in MODEL_POLICIES]
    if learned and args.service:
        service = _checked_service(args)
        args.models.update({p: args.service_info["model_checksum"] for p in learned})
    elif learned:
        try:
            rl = make_policy("rl", model or DEFAULT_SUMO_MODEL)
        except CheckpointError as exc:
            raise UsageError(str(exc)) from None
        args.models.update({p: policy_provenance(rl)["model_sha256"] for p in learned})
    mode = SumoMode(args.sumo_mode)
    if args.sumo_port is not None:
        mode = SumoMode.ATTACH
    if args.gui:
        if not display_available():
            raise UsageError("--gui needs a display (DISPLAY or WAYLAND_DISPLAY is not set)")
        if mode is SumoMode.LIBSUMO:
            mode = SumoMode.TRACI  # libsumo has no GUI
    if args.ray and (args.gui or mode is SumoMode.ATTACH):
        raise UsageError("--ray runs SUMO on the cluster's workers: not with --gui or --sumo-port")
    workers = args.workers or (0 if args.ray else args.local_workers)
    if args.gui or mode is SumoMode.ATTACH:
        workers = 1
    args.scheduler = scheduler(args.ray, workers)  # --ray: connected now, or exit 2
    args.workers = args.scheduler.workers
    shared = args.sumo_shared
    if shared is not None and mode is not SumoMode.ATTACH:
        raise UsageError("--sumo-shared is the folder shared with the SUMO of --sumo-port")
    if shared is not None and not (shared.is_dir() and os.access(shared, os.W_OK | os.X_OK)):
        raise UsageError(f"--sumo-shared {shared} is not a folder this process can write")
    shared = shared.resolve() if shared is not None else None
    runner = RunnerConfig(mode=mode, port=args.sumo_port, gui=args.gui, shared_dir=shared)
    cfg = BatchConfig(
        out=args.out,
        model=model,
        runner=runner,
        trajectories=args.trajectories,
        max_attempts=args.max_attempts,
        service_url=service,
        service_api_key=args.api_key,
        provenance={"commit": git_commit(), "command": command_line()},
        sumo=sumo_config(args),
    )
    road = {
        "net_file": net_path.resolve(),
        "route_edges": tuple(route.edges),
        "routes_file": routes_file.resolve() if routes_file else None,
    }
    return cfg, road


def _checked_service(args: argparse.Namespace) -> str:
    """``--service``: the service must serve the model the in-process run would use (``sumo``,
    or ``--model NAME``, or the weights of ``--model PATH``), else exit 2 naming both checksums.

    Sets ``args.service_info``; returns the URL the workers get, naming the model and its
    checksum (``?model=NAME&sha256=HEX``), so that each worker asks for that model and checks it.
    """
    from agent.policy.registry import SHIPPED_MODELS, SUMO_MODEL_NAME, model_path
    from agent.policy.remote import check_service, service_url
    from agent.policy.weights import export_path, load_weights

    asked = args.model or SUMO_MODEL_NAME
    name = asked if asked in SHIPPED_MODELS else None
    path = model_path(asked)
    checksum = None
    if name is None or path.is_file() or export_path(path).is_file():
        try:  # a shipped model that is not here (an install without models/) is asked by name
            checksum = str(load_weights(path).meta["checksum"])
        except CheckpointError as exc:
            raise UsageError(f"{exc} (--model, which the service's model must match)") from None
    info = check_service(args.service, args.api_key, name, checksum, source=str(path))
    args.service_info = info.as_dict()
    return service_url(args.service, info.name, info.checksum)


def _begin(args: argparse.Namespace, tasks: list[Task], cfg: BatchConfig) -> None:
    """Refuse an output folder that holds another run (:meth:`ResultsDir.begin`); the models'
    checksums are those :func:`batch_config` found when it checked them."""
    models = {t.policy: args.models.get(t.policy, "none") for t in tasks}
    conditions = list(dict.fromkeys(t.condition for t in tasks))
    run = run_description(models, args.seed, conditions, command_line(), cfg.stream)
    run["lane_changes_counted"] = cfg.sumo.lane_changes_counted
    ResultsDir(cfg.out).begin(run, resume=args.resume, overwrite=args.overwrite)


def _run(args: argparse.Namespace, tasks: list[Task], cfg: BatchConfig, desc: str) -> dict:
    _begin(args, tasks, cfg)
    done_before = 0
    done = ResultsDir(cfg.out).done_keys() if args.resume else set()
    resumed = sum(t.key() in done for t in tasks)  # a finished --resume shows a full bar
    with tqdm(total=len(tasks), initial=resumed, desc=desc, unit="ep") as bar:

        def tick(_record) -> None:
            bar.update(1)

        try:
            result = run_batch(
                tasks,
                cfg,
                workers=args.workers,
                resume=args.resume,
                on_episode=tick,
                scheduler=args.scheduler,
            )
        finally:
            args.scheduler.close()
        done_before = result.skipped
    extra = {
        "sumo_mode": cfg.runner.mode.value,
        "workers": args.workers,
        "scheduler": args.scheduler.describe(),
        "wall_s": round(result.wall_s, 2),
        "episodes_run": len(result.records),
        "episodes_resumed": done_before,
        "failures": result.failures,
        "service": args.service_info,
        "route": args.route_info,
        "lane_changes_counted": cfg.sumo.lane_changes_counted,
    }
    summary = write_summary(ResultsDir(cfg.out), tasks, args.seed, command_line(), extra)
    summary["finished"] = sum(r["episodes"] for r in summary["rows"])
    return summary


def _complete(summary: dict, tasks: list[Task], out: Path) -> int:
    """0 when every episode asked for is in ``out``; else say how many are, and 1."""
    if summary["finished"] == len(tasks):
        return 0
    failed = len({f["episode"] for f in summary["failures"] if not f.get("retried", True)})
    print(
        f"freeway: only {summary['finished']} of {len(tasks)} episodes finished ({failed} failed "
        f"every attempt: {out / 'failures.jsonl'}); rerun with --resume to finish them",
        file=sys.stderr,
    )
    return 1


def run_scenario(args: argparse.Namespace) -> int:
    cfg, road = batch_config(args, [args.policy])
    cond = SumoCondition.on(slow_speed_mps=args.slow_speed, sigma=args.sigma, **road)
    net = cond.net
    tasks = make_tasks([args.policy], [cond], args.episodes, args.seed)
    summary = _run(args, tasks, cfg, f"{args.policy} v{args.slow_speed:g} s{args.sigma:g}")
    table = markdown(
        summary["rows"], args.seed, summary["command"], cfg.sumo.lane_changes_counted
    ).replace("# Table 3 (SUMO)", f"# {net}", 1)
    (args.out / "table.md").write_text(table)
    print(table)  # as make demo prints its table; summary.json has every figure
    return _complete(summary, tasks, cfg.out)


def run_table3(args: argparse.Namespace) -> int:
    cfg, road = batch_config(args, args.policies)
    tasks = make_tasks(args.policies, conditions(**road), args.episodes, args.seed)
    summary = _run(args, tasks, cfg, "table3")
    table = markdown(summary["rows"], args.seed, summary["command"], cfg.sumo.lane_changes_counted)
    (args.out / "table.md").write_text(table)
    chart(summary["rows"], args.out / "table3.png")
    print(table)
    return _complete(summary, tasks, cfg.out)
