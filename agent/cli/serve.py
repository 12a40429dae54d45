"""``freeway serve``: the policy over HTTP (``service/``), one uvicorn process."""

import argparse

from agent.cli.common import add_command, int_at_least
from agent.contract.errors import UsageError
from agent.policy.registry import DEFAULT_MODEL_NAME, SHIPPED_MODELS
from service.settings import Settings

DEFAULTS = Settings.model_fields


def register(sub: argparse._SubParsersAction) -> None:
    p = add_command(
        sub,
        "serve",
        description=(
            f"Loads every shipped model ({', '.join(SHIPPED_MODELS)}) from its .npz export, "
            "plus --model, and serves each under its name with uvicorn: /v1/act?model=NAME and "
            "the Open Inference Protocol's /v2/models/NAME/infer; OpenAPI at /openapi.json. "
            "Options override the FREEWAY_* environment (FREEWAY_API_KEY guards the action "
            "routes; FREEWAY_MAX_BATCH_GRIDS, FREEWAY_MAX_BODY_BYTES, ...); a host other than "
            "loopback needs an API key."
        ),
    )
    p.add_argument(
        "--model",
        default=None,
        metavar="PATH|NAME",
        help="a checkpoint (.pt, or its .npz) to serve under its own name and as the default, "
        f"or a shipped model's name ({', '.join(SHIPPED_MODELS)}) to make that the default "
        f"(default: the shipped models, {DEFAULT_MODEL_NAME} the default)",
    )
    p.add_argument(
        "--model-name",
        default=None,
        metavar="NAME",
        help="the name --model PATH is served under (default: its folder's name for model.pt, "
        "else the file's stem)",
    )
    p.add_argument(
        "--default-model",
        default=None,
        metavar="NAME",
        help="the model requests without ?model= get (default: --model's, else "
        f"{DEFAULT_MODEL_NAME})",
    )
    p.add_argument(
        "--shipped-models",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="serve the shipped models too (default on; --no-shipped-models: --model alone)",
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

    from agent.policy.weights import CheckpointError
    from service.app import create_app
    from service.models import load_models

    given = {
        "model_path": args.model,
        "model_name": args.model_name,
        "default_model": args.default_model,
        "shipped_models": args.shipped_models,
        "host": args.host,
        "port": args.port,
        "access_log": args.access_log,
    }
    try:
        settings = Settings(**{k: v for k, v in given.items() if v is not None})
    except ValidationError as exc:
        raise UsageError(f"bad settings: {_problems(exc)}") from None
    try:  # before uvicorn starts, so that a bad model is a message, not a startup traceback
        models = load_models(settings)
    except CheckpointError as exc:
        raise UsageError(f"{exc}; train one with `freeway train` or pass --model PATH") from None
    app = create_app(settings, models=models)
    uvicorn.run(app, host=settings.host, port=settings.port, access_log=settings.access_log)
    return 0


def _problems(exc: "ValidationError") -> str:  # noqa: F821 (imported lazily in run)
    parts = []
    for e in exc.errors():
        where = ".".join(map(str, e["loc"]))
        text = e["msg"].removeprefix("Value error, ")
        parts.append(f"{where}: {text}" if where else text)
    return "; ".join(parts)
