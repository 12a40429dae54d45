"""``freeway serve``: the policy over HTTP (``service/``), one uvicorn process."""

import argparse

from agent.cli.common import int_at_least
from agent.contract.errors import UsageError
from service.settings import Settings

DEFAULTS = Settings.model_fields


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "serve",
        help="serve the policy over HTTP (POST /v1/act, OpenAPI at /openapi.json)",
        description=(
            "Loads the checkpoint once and serves it with uvicorn. Options override the "
            "FREEWAY_* environment (FREEWAY_API_KEY guards /v1/act*; FREEWAY_MAX_BATCH_GRIDS, "
            "FREEWAY_MAX_BODY_BYTES, ...); a host other than loopback needs an API key."
        ),
    )
    p.add_argument(
        "--model", default=None, help=f"checkpoint (default {DEFAULTS['model_path'].default})"
    )
    p.add_argument("--host", default=None, help=f"default {DEFAULTS['host'].default}")
    p.add_argument(
        "--port", type=int_at_least(0), default=None, help=f"default {DEFAULTS['port'].default}"
    )
    p.add_argument(
        "--access-log",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="log every request (default off: it adds a log write to every request)",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    # Imported here so that `freeway --help` does not pay for FastAPI and uvicorn.
    import uvicorn
    from pydantic import ValidationError

    from agent.policy.checkpoint import CheckpointError
    from agent.policy.policies import QPolicy
    from service.app import create_app

    given = {"model_path": args.model, "host": args.host, "port": args.port}
    given["access_log"] = args.access_log
    try:
        settings = Settings(**{k: v for k, v in given.items() if v is not None})
    except ValidationError as exc:
        raise UsageError(f"bad settings: {_problems(exc)}") from None
    try:  # before uvicorn starts, so that a bad model is a message, not a startup traceback
        policy = QPolicy.from_checkpoint(settings.model_path)
    except CheckpointError as exc:
        raise UsageError(f"{exc}; train one with `freeway train` or pass --model PATH") from None
    app = create_app(settings, policy=policy)
    uvicorn.run(app, host=settings.host, port=settings.port, access_log=settings.access_log)
    return 0


def _problems(exc: "ValidationError") -> str:  # noqa: F821 (imported lazily in run)
    parts = []
    for e in exc.errors():
        where = ".".join(map(str, e["loc"]))
        text = e["msg"].removeprefix("Value error, ")
        parts.append(f"{where}: {text}" if where else text)
    return "; ".join(parts)
