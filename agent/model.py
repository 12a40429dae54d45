"""The Q-network of the paper (hidden layers 256 and 128) and a numpy twin for fast inference.

The net takes the contract's raw grid and encodes it itself, so every caller passes grids in
m/s. Two encodings (:data:`ENCODINGS`):

- ``"scaled"``: the grid divided by :data:`INPUT_SCALE`, 525 inputs. A car that moves by a tile
  changes two inputs by about 0.5, but a speed that changes by 1 m/s changes each of the five
  tiles under the car by only 0.033, so the net barely tells 20 from 21 m/s, nor a car that
  closes in at 1 m/s from one that keeps its gap.
- ``"speed-detail"``: those 525 inputs plus 525 more that resolve the speed on every occupied
  tile: ``(min(v, SPEED_TOP) - SPEED_CENTRE) / SPEED_DETAIL`` there, 0 on free road and off
  it. 1 m/s now moves each tile by 0.25, as much as half a tile of position does. Above
  ``SPEED_TOP``, the fastest speed our simulator shows (the ego's cap), the channel saturates
  rather than extrapolate at that gain (SUMO's fast drivers go 25 m/s); the first channel
  still carries the speed.
"""

from typing import Literal, get_args

import numpy as np
import torch
from torch import nn

from agent.contract import ACTION_NAMES, GridSpec

HIDDEN = (256, 128)
#: Grids carry speeds in m/s; dividing by this inside the net keeps the contract raw m/s.
INPUT_SCALE = 30.0
#: The speed channel of ``"speed-detail"``: the middle of the traffic's speeds and the m/s per
#: unit of input.
SPEED_CENTRE = 16.0
SPEED_DETAIL = 4.0
SPEED_TOP = 21.0
Encoding = Literal["scaled", "speed-detail"]
ENCODINGS: tuple[str, ...] = get_args(Encoding)


def n_features(n_inputs: int, encoding: str) -> int:
    """How many values the first layer sees for a grid of ``n_inputs`` tiles."""
    if encoding not in ENCODINGS:
        raise ValueError(f"input encoding must be one of {', '.join(ENCODINGS)}, got {encoding!r}")
    return n_inputs * (2 if encoding == "speed-detail" else 1)


def speed_channel(grids):
    """The ``"speed-detail"`` channel: each occupied tile's speed about the centre, capped at
    ``SPEED_TOP``; 0 on free road and off it."""
    if isinstance(grids, torch.Tensor):
        detail = (grids.clamp(max=SPEED_TOP) - SPEED_CENTRE) / SPEED_DETAIL
        return torch.where(grids > 0, detail, 0.0)
    detail = (np.minimum(grids, SPEED_TOP) - SPEED_CENTRE) / SPEED_DETAIL
    return np.where(grids > 0, detail, 0.0).astype(np.float32, copy=False)


def encode(grids, encoding: str):
    """What the first layer reads for raw grids (torch or numpy, (N, 525)): see the module."""
    x = grids / INPUT_SCALE
    if encoding != "speed-detail":
        return x
    if isinstance(grids, torch.Tensor):
        return torch.cat([x, speed_channel(grids)], dim=-1)
    return np.concatenate([x, speed_channel(grids)], axis=-1)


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


class NumpyQ:
    """The same forward pass in numpy: ~10 us for one grid, no torch overhead per call."""

    def __init__(self, net: QNetwork):
        lin = [m for m in net.layers if isinstance(m, nn.Linear)]
        self.weights = [m.weight.detach().numpy().T.astype(np.float32).copy() for m in lin]
        self.biases = [m.bias.detach().numpy().astype(np.float32).copy() for m in lin]
        self.detail = None
        if net.encoding == "speed-detail":  # the speed channel's rows of the first layer
            self.weights[0], self.detail = np.split(self.weights[0], 2)
            self.detail = np.ascontiguousarray(self.detail)
        self.weights[0] = np.ascontiguousarray(self.weights[0] / np.float32(INPUT_SCALE))

    def __call__(self, grids: np.ndarray) -> np.ndarray:
        g = np.asarray(grids, dtype=np.float32)
        h = g @ self.weights[0] + self.biases[0]
        if self.detail is not None:
            h += speed_channel(g) @ self.detail
        np.maximum(h, 0.0, out=h)
        last = len(self.weights) - 1
        for i in range(1, len(self.weights)):
            h = h @ self.weights[i] + self.biases[i]
            if i < last:
                np.maximum(h, 0.0, out=h)
        return h
