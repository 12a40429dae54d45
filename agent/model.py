"""The Q-network of the paper (hidden layers 256 and 128) and a numpy twin for fast inference."""

import numpy as np
import torch
from torch import nn

from agent.contract import ACTION_NAMES, GridSpec

HIDDEN = (256, 128)
#: Grids carry speeds in m/s; dividing by this inside the net keeps the contract raw m/s.
INPUT_SCALE = 30.0


class QNetwork(nn.Module):
    """Maps a flat tile grid (525 values) to one Q-value per action."""

    def __init__(self, n_inputs: int = GridSpec().size, n_actions: int = len(ACTION_NAMES)):
        super().__init__()
        self.n_inputs, self.n_actions = n_inputs, n_actions
        self.layers = nn.Sequential(
            nn.Linear(n_inputs, HIDDEN[0]),
            nn.ReLU(),
            nn.Linear(HIDDEN[0], HIDDEN[1]),
            nn.ReLU(),
            nn.Linear(HIDDEN[1], n_actions),
        )

    def forward(self, grids: torch.Tensor) -> torch.Tensor:
        return self.layers(grids / INPUT_SCALE)


class NumpyQ:
    """The same forward pass in numpy: ~10 us for one grid, no torch overhead per call."""

    def __init__(self, net: QNetwork):
        lin = [m for m in net.layers if isinstance(m, nn.Linear)]
        self.weights = [m.weight.detach().numpy().T.astype(np.float32).copy() for m in lin]
        self.biases = [m.bias.detach().numpy().astype(np.float32).copy() for m in lin]
        self.weights[0] = self.weights[0] / np.float32(INPUT_SCALE)

    def __call__(self, grids: np.ndarray) -> np.ndarray:
        h = np.asarray(grids, dtype=np.float32)
        last = len(self.weights) - 1
        for i, (w, b) in enumerate(zip(self.weights, self.biases, strict=True)):
            h = h @ w + b
            if i < last:
                np.maximum(h, 0.0, out=h)
        return h
