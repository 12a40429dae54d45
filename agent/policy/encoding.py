"""How the Q-network reads a grid: the input encodings, for numpy arrays and torch tensors alike.

Torch-free: the service runs the numpy forward pass (:mod:`agent.policy.forward`) without
importing torch, and the trainer's :class:`agent.policy.model.QNetwork` calls the same functions
on tensors (torch is then already imported: a tensor's functions come from ``sys.modules``).

The net takes the contract's raw grid in m/s and encodes it itself, so every caller passes the
same grids and the checkpoint records how its net reads them. Each encoding (:data:`ENCODINGS`)
starts with the channels of the one before: ``"scaled"`` (grid / :data:`INPUT_SCALE`),
``"speed-detail"`` (plus each occupied tile's speed, at 0.25 per m/s rather than 0.033) and
``"speed-relative"`` (plus its speed relative to the ego's), so a net extends to a wider one with
zero weights for the new inputs (``model.extend_first_layer``). Why each: docs/training.md.
"""

import sys
from types import ModuleType
from typing import Any, Literal, get_args

import numpy as np

from agent.contract.feasible import ego_tile

#: Grids carry speeds in m/s; dividing by this inside the net keeps the contract raw m/s.
INPUT_SCALE = 30.0
#: The speed channel of ``"speed-detail"``: the middle of the traffic's speeds and the m/s per
#: unit of input.
SPEED_CENTRE = 16.0
SPEED_DETAIL = 4.0
SPEED_TOP = 21.0
#: The relative-speed channel is clipped to this many units (16 m/s either way).
RELATIVE_CLIP = 4.0
Encoding = Literal["scaled", "speed-detail", "speed-relative"]
ENCODINGS: tuple[str, ...] = get_args(Encoding)
#: The channels of each encoding, in the order the first layer reads them; each encoding
#: starts with the channels of the one before it.
CHANNELS: dict[str, tuple[str, ...]] = {
    "scaled": ("scaled",),
    "speed-detail": ("scaled", "speed"),
    "speed-relative": ("scaled", "speed", "relative"),
}
#: The flat index of the tile that carries the ego's speed, where the grid's contract puts it.
EGO_TILE = ego_tile()


def namespace(x: Any) -> ModuleType:
    """``numpy`` for arrays and numbers, ``torch`` for a tensor, without importing torch."""
    if isinstance(x, np.ndarray | np.generic | float | int):
        return np
    torch = sys.modules.get("torch")
    if torch is not None and isinstance(x, torch.Tensor):
        return torch
    return np


def channels(encoding: str) -> tuple[str, ...]:
    """The channels of ``encoding``; a clear error for an unknown one."""
    if encoding not in CHANNELS:
        raise ValueError(f"input encoding must be one of {', '.join(ENCODINGS)}, got {encoding!r}")
    return CHANNELS[encoding]


def n_features(n_inputs: int, encoding: str) -> int:
    """How many values the first layer sees for a grid of ``n_inputs`` tiles."""
    return n_inputs * len(channels(encoding))


def extends(wider: str, narrower: str) -> bool:
    """Whether encoding ``wider`` reads ``narrower``'s channels first, then more."""
    a, b = channels(wider), channels(narrower)
    return len(a) > len(b) and a[: len(b)] == b


def _on_occupied(grids, values):
    """``values`` on occupied tiles (speed > 0), 0 on free road and off it; float32."""
    if namespace(grids) is not np:
        return namespace(grids).where(grids > 0, values, 0.0)
    return np.where(grids > 0, values, 0.0).astype(np.float32, copy=False)


def speed_channel(grids):
    """The ``"speed-detail"`` channel: each occupied tile's speed about the centre, capped at
    ``SPEED_TOP``; 0 on free road and off it."""
    if namespace(grids) is not np:
        detail = (grids.clamp(max=SPEED_TOP) - SPEED_CENTRE) / SPEED_DETAIL
    else:
        detail = (np.minimum(grids, SPEED_TOP) - SPEED_CENTRE) / SPEED_DETAIL
    return _on_occupied(grids, detail)


def relative_channel(grids):
    """The ``"speed-relative"`` channel: each occupied tile's speed minus the ego's (read from
    its own front tile), per ``SPEED_DETAIL`` and clipped; 0 on free road and off it."""
    rel = (grids - grids[..., EGO_TILE : EGO_TILE + 1]) / SPEED_DETAIL
    if namespace(grids) is not np:
        rel = rel.clamp(-RELATIVE_CLIP, RELATIVE_CLIP)
    else:
        rel = np.clip(rel, -RELATIVE_CLIP, RELATIVE_CLIP)
    return _on_occupied(grids, rel)


CHANNEL_FNS = {"speed": speed_channel, "relative": relative_channel}


def encode(grids, encoding: str):
    """What the first layer reads for raw grids (torch or numpy, (N, 525)): see the module."""
    parts = [grids / INPUT_SCALE] + [CHANNEL_FNS[c](grids) for c in channels(encoding)[1:]]
    if len(parts) == 1:
        return parts[0]
    xp = namespace(grids)
    if xp is not np:
        return xp.cat(parts, dim=-1)
    return np.concatenate(parts, axis=-1)
