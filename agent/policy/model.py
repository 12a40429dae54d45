"""The Q-network of the paper (hidden layers 256 and 128) and a numpy twin for fast inference.

The net takes the contract's raw grid in m/s and encodes it itself, so every caller passes the
same grids and the checkpoint records how its net reads them. Each encoding (:data:`ENCODINGS`)
starts with the channels of the one before: ``"scaled"`` (grid / :data:`INPUT_SCALE`),
``"speed-detail"`` (plus each occupied tile's speed, at 0.25 per m/s rather than 0.033) and
``"speed-relative"`` (plus its speed relative to the ego's), so a net extends to a wider one with
zero weights for the new inputs (:func:`extend_first_layer`). Why each: docs/training.md.
"""

from typing import Literal, get_args

import numpy as np
import torch
from torch import nn

from agent.contract import ACTION_NAMES, GridSpec
from agent.contract.feasible import ego_tile

HIDDEN = (256, 128)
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


def channels(encoding: str) -> tuple[str, ...]:
    """The channels of ``encoding``; a clear error for an unknown one."""
    if encoding not in CHANNELS:
        raise ValueError(f"input encoding must be one of {', '.join(ENCODINGS)}, got {encoding!r}")
    return CHANNELS[encoding]


def n_features(n_inputs: int, encoding: str) -> int:
    """How many values the first layer sees for a grid of ``n_inputs`` tiles."""
    return n_inputs * len(channels(encoding))


def _on_occupied(grids, values):
    """``values`` on occupied tiles (speed > 0), 0 on free road and off it; float32."""
    if isinstance(grids, torch.Tensor):
        return torch.where(grids > 0, values, 0.0)
    return np.where(grids > 0, values, 0.0).astype(np.float32, copy=False)


def speed_channel(grids):
    """The ``"speed-detail"`` channel: each occupied tile's speed about the centre, capped at
    ``SPEED_TOP``; 0 on free road and off it."""
    if isinstance(grids, torch.Tensor):
        detail = (grids.clamp(max=SPEED_TOP) - SPEED_CENTRE) / SPEED_DETAIL
    else:
        detail = (np.minimum(grids, SPEED_TOP) - SPEED_CENTRE) / SPEED_DETAIL
    return _on_occupied(grids, detail)


def relative_channel(grids):
    """The ``"speed-relative"`` channel: each occupied tile's speed minus the ego's (read from
    its own front tile), per ``SPEED_DETAIL`` and clipped; 0 on free road and off it."""
    rel = (grids - grids[..., EGO_TILE : EGO_TILE + 1]) / SPEED_DETAIL
    if isinstance(grids, torch.Tensor):
        rel = rel.clamp(-RELATIVE_CLIP, RELATIVE_CLIP)
    else:
        rel = np.clip(rel, -RELATIVE_CLIP, RELATIVE_CLIP)
    return _on_occupied(grids, rel)


_CHANNEL_FNS = {"speed": speed_channel, "relative": relative_channel}


def encode(grids, encoding: str):
    """What the first layer reads for raw grids (torch or numpy, (N, 525)): see the module."""
    parts = [grids / INPUT_SCALE] + [_CHANNEL_FNS[c](grids) for c in channels(encoding)[1:]]
    if len(parts) == 1:
        return parts[0]
    if isinstance(grids, torch.Tensor):
        return torch.cat(parts, dim=-1)
    return np.concatenate(parts, axis=-1)


class QNetwork(nn.Module):
    """Maps a flat tile grid (525 values) to one Q-value per action."""

    def __init__(
        self,
        n_inputs: int = GridSpec().size,
        n_actions: int = len(ACTION_NAMES),
        encoding: Encoding = "speed-detail",
    ):
        super().__init__()
        self.n_inputs, self.n_actions, self.encoding = n_inputs, n_actions, encoding
        self.layers = nn.Sequential(
            nn.Linear(n_features(n_inputs, encoding), HIDDEN[0]),
            nn.ReLU(),
            nn.Linear(HIDDEN[0], HIDDEN[1]),
            nn.ReLU(),
            nn.Linear(HIDDEN[1], n_actions),
        )

    def forward(self, grids: torch.Tensor) -> torch.Tensor:
        return self.layers(encode(grids, self.encoding))


def extends(wider: str, narrower: str) -> bool:
    """Whether encoding ``wider`` reads ``narrower``'s channels first, then more."""
    a, b = channels(wider), channels(narrower)
    return len(a) > len(b) and a[: len(b)] == b


@torch.no_grad()
def extend_first_layer(net: QNetwork, encoding: Encoding) -> QNetwork:
    """``net`` as a net of the wider ``encoding``: the same weights, and zero for the new
    channels' inputs, so it computes the same Q-values; fine-tuning then learns to use them."""
    if not extends(encoding, net.encoding):
        raise ValueError(f"a {net.encoding!r} net does not extend to {encoding!r}")
    wide = QNetwork(net.n_inputs, net.n_actions, encoding)
    state = net.state_dict()
    first = state["layers.0.weight"]
    new_inputs = n_features(net.n_inputs, encoding) - first.shape[1]
    state["layers.0.weight"] = torch.cat([first, first.new_zeros(len(first), new_inputs)], 1)
    wide.load_state_dict(state)
    return wide


class NumpyQ:
    """The same forward pass in numpy, without torch's overhead per call."""

    def __init__(self, net: QNetwork):
        lin = [m for m in net.layers if isinstance(m, nn.Linear)]
        self.weights = [m.weight.detach().numpy().T.astype(np.float32).copy() for m in lin]
        self.biases = [m.bias.detach().numpy().astype(np.float32).copy() for m in lin]
        # the first layer's rows per channel: the scaled one folds its 1/30 into the weights
        names = channels(net.encoding)
        first, *extra = np.split(self.weights[0], len(names))
        self.weights[0] = np.ascontiguousarray(first / np.float32(INPUT_SCALE))
        self.extra = [
            (_CHANNEL_FNS[c], np.ascontiguousarray(w))
            for c, w in zip(names[1:], extra, strict=True)
        ]

    def __call__(self, grids: np.ndarray) -> np.ndarray:
        g = np.asarray(grids, dtype=np.float32)
        h = g @ self.weights[0] + self.biases[0]
        for channel, w in self.extra:
            h += channel(g) @ w
        np.maximum(h, 0.0, out=h)
        last = len(self.weights) - 1
        for i in range(1, len(self.weights)):
            h = h @ self.weights[i] + self.biases[i]
            if i < last:
                np.maximum(h, 0.0, out=h)
        return h


def value_rescale(x: torch.Tensor, eps: float = 1e-3) -> torch.Tensor:
    """h(x) = sign(x)(sqrt(|x| + 1) - 1) + eps x (Pohlen et al., 2018).

    A crash costs thousands of times a second at the wrong speed; learning h(Q) instead of Q
    compresses that range so the small differences between good actions stay resolvable,
    without clipping rewards (which would let crashing pay).
    """
    return torch.sign(x) * (torch.sqrt(torch.abs(x) + 1.0) - 1.0) + eps * x


def value_unrescale(y, eps: float = 1e-3):
    """The inverse of :func:`value_rescale`, for tensors and numpy arrays alike."""
    xp = torch if isinstance(y, torch.Tensor) else np
    root = (xp.sqrt(1.0 + 4.0 * eps * (xp.abs(y) + 1.0 + eps)) - 1.0) / (2.0 * eps)
    return xp.sign(y) * (root**2 - 1.0)
