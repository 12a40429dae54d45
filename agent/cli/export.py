"""``freeway export``: a checkpoint's weights as ``.npz`` beside it, for torch-free serving."""

import argparse
from pathlib import Path

from agent.cli.common import add_command


def register(sub: argparse._SubParsersAction) -> None:
    p = add_command(
        sub,
        "export",
        description=(
            "Reads each checkpoint through torch and writes its weights (float32, the same "
            "keys), metadata and checksum as MODEL.npz beside it; loading the export checks the "
            "checksum against its arrays, so it provably holds the checkpoint's weights. "
            "`freeway train` exports every checkpoint it saves."
        ),
    )
    p.add_argument("models", nargs="+", type=Path, metavar="MODEL.pt", help="checkpoints")
    p.add_argument(
        "--check",
        action="store_true",
        help="write nothing; exit 1 unless every export is there and made from its checkpoint",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from agent.contract.errors import UsageError
    from agent.policy.checkpoint import export_checkpoint, read_checkpoint
    from agent.policy.weights import CheckpointError, export_path, fresh_export, read_npz

    stale = []
    for model in args.models:
        if model.suffix != ".pt":
            raise UsageError(f"{model} is not a .pt checkpoint")
        try:
            if args.check:
                checksum = read_checkpoint(model).meta["checksum"]
                export = fresh_export(model)
                if export is None or read_npz(export)[0].meta["checksum"] != checksum:
                    stale.append(model)
                    print(f"{export_path(model)}: missing or not made from {model}")
                else:
                    print(f"{export}: up to date (weights sha256 {checksum})")
                continue
            written = export_checkpoint(model)
            checksum = read_npz(written)[0].meta["checksum"]
        except CheckpointError as exc:
            raise UsageError(str(exc)) from None
        print(f"{written}: weights sha256 {checksum}")
    return 1 if stale else 0
