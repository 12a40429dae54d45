"""Checkpoints that carry their own metadata and are loaded safely (``weights_only``); torch.

:func:`save_checkpoint` writes ``X.pt`` and its torch-free export ``X.npz`` beside it (the same
arrays, metadata and checksum: :mod:`agent.policy.weights`); :func:`export_checkpoint` makes the
export of an existing ``.pt`` (``freeway export``).
"""

import json
import subprocess
from pathlib import Path
from typing import Any

import torch

from agent.contract import ACTION_NAMES, GridSpec
from agent.policy.forward import as_arrays
from agent.policy.model import QNetwork
from agent.policy.weights import (
    FORMAT,
    CheckpointError,
    export_path,
    load_weights,
    read_checkpoint,
    write_npz,
)
from agent.policy.weights import weights_checksum as arrays_checksum

__all__ = [
    "FORMAT",
    "CheckpointError",
    "export_checkpoint",
    "git_commit",
    "load_checkpoint",
    "read_checkpoint",
    "save_checkpoint",
    "weights_checksum",
]


def weights_checksum(state_dict: dict[str, torch.Tensor]) -> str:
    """sha256 over the weights in key order: identifies a model independently of its metadata
    (:func:`agent.policy.weights.weights_checksum` of the same arrays)."""
    return arrays_checksum(as_arrays({k: v.contiguous() for k, v in state_dict.items()}))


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
    """Write weights plus provenance, and the export beside them; returns the weights' checksum."""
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
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    torch.save({"state_dict": state, "meta": full_meta}, path)
    write_npz(export_path(path), as_arrays(state), full_meta, source=path)
    return checksum


def load_checkpoint(path: str | Path) -> tuple[QNetwork, dict[str, Any]]:
    """A checkpoint (``.pt``, or its ``.npz`` export) as a QNetwork, checked as
    :func:`agent.policy.weights.load_weights` checks it."""
    weights = load_weights(path)
    net = QNetwork(encoding=weights.encoding)
    state = {k: torch.from_numpy(v.copy()) for k, v in weights.arrays.items()}
    try:
        net.load_state_dict(state)
    except RuntimeError as exc:
        raise CheckpointError(f"checkpoint {path} does not fit the Q-network: {exc}") from None
    net.eval()
    return net, weights.meta


def export_checkpoint(path: str | Path) -> Path:
    """Write ``X.npz`` beside the checkpoint ``X.pt`` (read through torch, checked); its path."""
    path = Path(path)
    weights = read_checkpoint(path)
    return write_npz(export_path(path), weights.arrays, weights.meta, source=path)
