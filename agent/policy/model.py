"""The Q-network of the paper (hidden layers 256 and 128), for training; torch.

Inference does not need this module: the input encodings live in :mod:`agent.policy.encoding`
and the numpy forward pass (:class:`NumpyQ`) and value unrescaling in
:mod:`agent.policy.forward`, both torch-free; they are re-exported here for the trainer.
"""

import torch
from torch import nn

from agent.contract import ACTION_NAMES, GridSpec
from agent.policy.encoding import (
    CHANNELS,
    EGO_TILE,
    ENCODINGS,
    INPUT_SCALE,
    RELATIVE_CLIP,
    SPEED_CENTRE,
    SPEED_DETAIL,
    SPEED_TOP,
    Encoding,
    channels,
    encode,
    extends,
    n_features,
    relative_channel,
    speed_channel,
)
from agent.policy.forward import NumpyQ, value_unrescale

__all__ = [
    "CHANNELS",
    "EGO_TILE",
    "ENCODINGS",
    "HIDDEN",
    "INPUT_SCALE",
    "RELATIVE_CLIP",
    "SPEED_CENTRE",
    "SPEED_DETAIL",
    "SPEED_TOP",
    "Encoding",
    "NumpyQ",
    "QNetwork",
    "channels",
    "encode",
    "extend_first_layer",
    "extends",
    "n_features",
    "relative_channel",
    "speed_channel",
    "value_rescale",
    "value_unrescale",
]

HIDDEN = (256, 128)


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


def value_rescale(x: torch.Tensor, eps: float = 1e-3) -> torch.Tensor:
    """h(x) = sign(x)(sqrt(|x| + 1) - 1) + eps x (Pohlen et al., 2018).

    A crash costs thousands of times a second at the wrong speed; learning h(Q) instead of Q
    compresses that range so the small differences between good actions stay resolvable,
    without clipping rewards (which would let crashing pay). The inverse,
    :func:`value_unrescale`, is torch-free (the policies undo it in numpy).
    """
    return torch.sign(x) * (torch.sqrt(torch.abs(x) + 1.0) - 1.0) + eps * x
