"""Checkpoints that carry their own metadata and are loaded safely (``weights_only``)."""

import hashlib
import json
import subprocess
from pathlib import Path
from typing import Any

import torch

from agent.contract import ACTION_NAMES, GridSpec
from agent.policy.model import ENCODINGS, QNetwork

FORMAT = "freeway-ddqn/1"


class CheckpointError(ValueError):
    """A checkpoint that is missing, corrupt or made for another grid or action set."""


def weights_checksum(state_dict: dict[str, torch.Tensor]) -> str:
    """sha256 over the weights in key order: identifies a model independently of its metadata."""
    h = hashlib.sha256()
    for key in sorted(state_dict):
        h.update(key.encode())
        h.update(state_dict[key].detach().cpu().contiguous().numpy().tobytes())
    return h.hexdigest()


def git_commit() -> str:
    """The commit of the code that runs, ``-dirty`` when the tree has uncommitted changes to
    tracked files (results from such a tree are not reproducible from the commit alone)."""

    def git(*args: str) -> str:
        out = subprocess.run(
            ["git", *args], capture_output=True, text=True, cwd=Path(__file__).parent, timeout=5
        )
        return out.stdout.strip()

    try:
        head = git("rev-parse", "HEAD")
        if not head:
            return "unknown"
        return head + ("-dirty" if git("status", "--porcelain", "--untracked-files=no") else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def save_checkpoint(path: Path, net: QNetwork, meta: dict[str, Any]) -> str:
    """Write weights plus provenance; returns the weights' checksum."""
    state = {k: v.detach().cpu().clone() for k, v in net.state_dict().items()}
    checksum = weights_checksum(state)
    if "git_commit" not in meta:  # training passes the commit it started at
        meta = {"git_commit": git_commit(), **meta}
    # Plain JSON types only, so that torch.load(weights_only=True) can read the metadata back.
    full_meta = json.loads(
        json.dumps(
            {
                "format": FORMAT,
                "grid": GridSpec().as_dict(),
                "actions": list(ACTION_NAMES),
                "checksum": checksum,
                "input_encoding": net.encoding,
                **meta,
            },
            default=float,
        )
    )
    path.parent.mkdir(parents=True, exist_ok=True)
    torch.save({"state_dict": state, "meta": full_meta}, path)
    return checksum


def load_checkpoint(path: str | Path) -> tuple[QNetwork, dict[str, Any]]:
    """Load a checkpoint, refusing any whose grid, actions or checksum do not match."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"checkpoint {path} does not exist")
    try:
        blob = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # torch raises many types for a corrupt or foreign file
        raise CheckpointError(f"checkpoint {path} is not a readable torch file: {exc}") from None
    if not isinstance(blob, dict) or "state_dict" not in blob or "meta" not in blob:
        raise CheckpointError(f"checkpoint {path} is not a freeway-ddqn checkpoint")
    meta, state = blob["meta"], blob["state_dict"]
    if meta.get("format") != FORMAT:
        raise CheckpointError(f"checkpoint {path} has format {meta.get('format')!r}, not {FORMAT}")
    if meta.get("grid") != GridSpec().as_dict():
        raise CheckpointError(
            f"checkpoint {path} was trained on grid {meta.get('grid')}, not {GridSpec().as_dict()}"
        )
    if list(meta.get("actions", [])) != list(ACTION_NAMES):
        raise CheckpointError(
            f"checkpoint {path} has actions {meta.get('actions')}, not {list(ACTION_NAMES)}"
        )
    if weights_checksum(state) != meta.get("checksum"):
        raise CheckpointError(
            f"checkpoint {path} is corrupt: its weights do not match its checksum"
        )
    encoding = meta.get("input_encoding", "scaled")  # older checkpoints are all "scaled"
    if encoding not in ENCODINGS:
        raise CheckpointError(f"checkpoint {path} has an unknown input encoding {encoding!r}")
    net = QNetwork(encoding=encoding)
    try:
        net.load_state_dict(state)
    except RuntimeError as exc:
        raise CheckpointError(f"checkpoint {path} does not fit the Q-network: {exc}") from None
    net.eval()
    return net, meta
