"""``freeway scenario`` and ``freeway table3``: batches of SUMO episodes (paper, Table 3).

Part of the ``freeway`` command line (``python -m agent.cli`` runs it too). SUMO, the batch
runner and the models load when a batch runs, after its options are checked.
"""

import argparse
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

from agent.cli.common import (
    add_command,
    add_ray,
    add_resume_overwrite,
    add_sumo_options,
    choice_list,
    command_line,
    float_in,
    int_at_least,
    resume_or_overwrite,
    sumo_config,
    tcp_port,
    writable_dir,
)
from agent.cli.warmup import compile_cold
from agent.contract.errors import IncompleteRun, UsageError
from agent.policy.registry import SUMO_POLICIES
from agent.sumo.config import DEFAULT_NET, SumoMode

if TYPE_CHECKING:
    from agent.evaluation.batch import BatchConfig
    from agent.evaluation.conditions import SumoCondition
    from agent.evaluation.schedulers import Scheduler
    from agent.evaluation.tables import TableSpec
    from agent.sumo.config import RunnerConfig


def _max_attempts() -> int:
    from agent.evaluation.batch import MAX_ATTEMPTS

    return MAX_ATTEMPTS


def _common(p: argparse.ArgumentParser, episodes: int, workers: int) -> None:
    p.add_argument(
        "--net",
        type=Path,
        default=DEFAULT_NET,
        help="SUMO network (.net.xml)",
    )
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
    add_resume_overwrite(p)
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
        default=None,
        help=lambda: f"tries per episode when SUMO dies (default: {_max_attempts()})",
    )
    add_sumo_options(p)


def register(sub: argparse._SubParsersAction) -> None:
    p = add_command(sub, "scenario")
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
        type=Path,
        default=None,
        metavar="FILE.rou.xml",
        help="your own traffic (SUMO routes file); default: flows along the ego's route",
    )
    p.add_argument("--out", type=writable_dir, default="runs/scenario")
    _common(p, episodes=100, workers=1)
    p.set_defaults(func=run_scenario)

    t = add_command(sub, "table3")
    t.add_argument("--policies", type=choice_list(SUMO_POLICIES), default=list(SUMO_POLICIES))
    t.add_argument("--out", type=writable_dir, default="runs/table3")
    _common(t, episodes=100, workers=2)
    t.set_defaults(func=run_table3)


@dataclass
class Batch:
    """A checked batch: its config, where it runs, and what its records and summary report."""

    cfg: "BatchConfig"
    #: The road its conditions run on: :meth:`SumoCondition.on`'s keywords.
    road: dict
    scheduler: "Scheduler"
    #: policy -> its weights' checksum ("none" for SUMO's drivers), for run.json.
    models: dict[str, str] = field(default_factory=dict)
    #: The ego's route, and the routes file, for summary.json.
    route: dict = field(default_factory=dict)
    #: What the service said of itself (``--service``), for summary.json.
    service: dict | None = None


def prepare(args: argparse.Namespace, policies: Sequence[str]) -> Batch:
    """Check the network, the route, the models and where SUMO runs; a problem is a
    UsageError (exit 2), found before anything compiles or starts."""
    resume_or_overwrite(args)
    road, route = _road(args.net, getattr(args, "route", None), getattr(args, "routes", None))
    acting = _acting(args, policies)
    runner, workers = _runner(args)
    from agent.evaluation.batch import BatchConfig
    from agent.evaluation.schedulers import scheduler

    cfg = BatchConfig(
        out=args.out,
        model=acting.model,
        runner=runner,
        trajectories=args.trajectories,
        max_attempts=args.max_attempts or _max_attempts(),
        service_url=acting.service_url,
        service_api_key=acting.api_key,
        sumo=sumo_config(args),
    )
    # --ray: connected now, or exit 2
    return Batch(cfg, road, scheduler(args.ray, workers), acting.checksums, route, acting.service)


def _road(net_path: Path, route: str | None, routes: Path | None) -> tuple[dict, dict]:
    """The road the conditions run on (:meth:`SumoCondition.on`'s keywords: the network, the
    ego's route on it, the user's routes file, checked against it) and its account for
    summary.json."""
    from agent.sumo.network import NetworkError, choose_route, load_network, parse_route_option
    from agent.sumo.scenario import check_user_routes

    try:
        net = load_network(net_path)
        chosen = choose_route(net, parse_route_option(route))
        if routes is not None:
            check_user_routes(net, routes)
    except NetworkError as exc:
        raise UsageError(str(exc)) from None
    road = {
        "net_file": net_path.resolve(),
        "route_edges": tuple(chosen.edges),
        "routes_file": routes.resolve() if routes else None,
    }
    return road, {**chosen.describe(), "routes_file": str(routes) if routes else None}


class Acting(NamedTuple):
    """Who acts for the learned policies: a model here, or the service."""

    #: The rl policy's checkpoint; None: the shipped SUMO model.
    model: Path | None
    #: The URL the workers ask (``--service``, naming the model it must serve), and its key.
    service_url: str | None
    api_key: str | None
    #: policy -> its weights' checksum, for run.json.
    checksums: dict[str, str]
    #: What the service said of itself, for summary.json.
    service: dict | None


def _acting(args: argparse.Namespace, policies: Sequence[str]) -> Acting:
    """Load the model, or check that the service serves the model the run would load."""
    from agent.policy.policies import policy_provenance
    from agent.policy.registry import DEFAULT_SUMO_MODEL, MODEL_POLICIES, make_policy, model_path
    from agent.policy.weights import CheckpointError

    model = model_path(args.model) if args.model else None
    api_key = args.api_key
    if args.service:
        from agent.policy.remote import API_KEY_ENV

        api_key = api_key or os.environ.get(API_KEY_ENV)
    learned = [p for p in dict.fromkeys(policies) if p in MODEL_POLICIES]
    if learned and args.service:
        url, service = _checked_service(args.service, api_key, args.model)
        return Acting(
            model, url, api_key, dict.fromkeys(learned, service["model_checksum"]), service
        )
    if learned:
        try:
            rl = make_policy("rl", model or DEFAULT_SUMO_MODEL)
        except CheckpointError as exc:
            raise UsageError(str(exc)) from None
        checksum = policy_provenance(rl)["model_sha256"]
        return Acting(model, args.service, api_key, dict.fromkeys(learned, checksum), None)
    return Acting(model, args.service, api_key, {}, None)


def _runner(args: argparse.Namespace) -> tuple["RunnerConfig", int]:
    """How SUMO runs (in-process, its own process, attached, with a GUI) and how many workers."""
    from agent.sumo.config import RunnerConfig
    from agent.sumo.runner import display_available

    mode = SumoMode.ATTACH if args.sumo_port is not None else SumoMode(args.sumo_mode)
    if args.gui:
        if not display_available():
            raise UsageError("--gui needs a display (DISPLAY or WAYLAND_DISPLAY is not set)")
        if mode is SumoMode.LIBSUMO:
            mode = SumoMode.TRACI  # libsumo has no GUI
    one_sumo = args.gui or mode is SumoMode.ATTACH
    if args.ray and one_sumo:
        raise UsageError("--ray runs SUMO on the cluster's workers: not with --gui or --sumo-port")
    shared = args.sumo_shared
    if shared is not None and mode is not SumoMode.ATTACH:
        raise UsageError("--sumo-shared is the folder shared with the SUMO of --sumo-port")
    if shared is not None and not (shared.is_dir() and os.access(shared, os.W_OK | os.X_OK)):
        raise UsageError(f"--sumo-shared {shared} is not a folder this process can write")
    shared = shared.resolve() if shared is not None else None
    runner = RunnerConfig(mode=mode, port=args.sumo_port, gui=args.gui, shared_dir=shared)
    workers = 1 if one_sumo else args.workers or (0 if args.ray else args.local_workers)
    return runner, workers


def _checked_service(url: str, api_key: str | None, asked: str | None) -> tuple[str, dict]:
    """``--service``: the service must serve the model the in-process run would use (``sumo``,
    or ``--model NAME``, or the weights of ``--model PATH``), else exit 2 naming both checksums.

    Returns the URL the workers get, naming the model and its checksum
    (``?model=NAME&sha256=HEX``), so that each worker asks for that model and checks it, and
    what the service said of itself.
    """
    from agent.policy.registry import SHIPPED_MODELS, SUMO_MODEL_NAME, model_path
    from agent.policy.remote import check_service, service_url
    from agent.policy.weights import CheckpointError, export_path, load_weights

    asked = asked or SUMO_MODEL_NAME
    name = asked if asked in SHIPPED_MODELS else None
    path = model_path(asked)
    checksum = None
    if name is None or path.is_file() or export_path(path).is_file():
        try:  # a shipped model that is not here (an install without models/) is asked by name
            checksum = str(load_weights(path).meta["checksum"])
        except CheckpointError as exc:
            raise UsageError(f"{exc} (--model, which the service's model must match)") from None
    info = check_service(url, api_key, name, checksum, source=str(path))
    return service_url(url, info.name, info.checksum), info.as_dict()


def _run_table(
    args: argparse.Namespace,
    policies: Sequence[str],
    table: "Callable[[dict], tuple[TableSpec, list[SumoCondition]]]",
) -> int:
    """A checked batch as a table (:func:`agent.evaluation.tables.run_table`): ``table`` gives
    the spec and its conditions on the road :func:`prepare` checked. Printed as ``make demo``
    prints it (``summary.json`` has every figure); a batch that finished less than asked still
    prints what finished, then exits 1 (:class:`IncompleteRun`)."""
    batch = prepare(args, policies)  # checked before the batch runner and its tables load
    spec, conditions = table(batch.road)
    from agent.evaluation.tables import run_table

    extra = {
        "sumo_mode": batch.cfg.runner.mode.value,
        "workers": batch.scheduler.workers,
        "service": batch.service,
        "route": batch.route,
    }
    try:
        compile_cold()
        run_table(
            spec,
            list(policies),
            args.episodes,
            args.seed,
            batch.cfg,
            command_line(),
            conditions=conditions,
            scheduler=batch.scheduler,
            resume=args.resume,
            overwrite=args.overwrite,
            models=batch.models,
            extra=extra,
        )
    except IncompleteRun:
        print((args.out / "table.md").read_text())
        raise
    finally:
        batch.scheduler.close()
    print((args.out / "table.md").read_text())
    return 0


def run_scenario(args: argparse.Namespace) -> int:
    def table(road: dict) -> "tuple[TableSpec, list[SumoCondition]]":
        from agent.evaluation.conditions import SumoCondition
        from agent.evaluation.table3 import scenario_spec

        cond = SumoCondition.on(slow_speed_mps=args.slow_speed, sigma=args.sigma, **road)
        return scenario_spec(cond), [cond]

    return _run_table(args, [args.policy], table)


def run_table3(args: argparse.Namespace) -> int:
    def table(road: dict) -> "tuple[TableSpec, list[SumoCondition]]":
        from agent.evaluation.table3 import TABLE3_SPEC, conditions

        return TABLE3_SPEC, conditions(**road)

    return _run_table(args, args.policies, table)
