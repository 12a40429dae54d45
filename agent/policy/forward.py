"""The Q-network's forward pass in numpy, and the inverse of the learner's value rescaling.

Torch-free: this is what the service and every in-process policy run. The weights come as the
torch state dict's arrays (``layers.0.weight`` (256, F), ``layers.0.bias``, ``layers.2.*``,
``layers.4.*``), from a ``.npz`` export (:mod:`agent.policy.weights`) or from a live
``QNetwork`` (duck-typed: anything with ``state_dict()`` and ``encoding``).
"""

import re
from collections.abc import Mapping
from typing import Any

import numpy as np

from agent.policy.encoding import CHANNEL_FNS, INPUT_SCALE, channels, namespace

_LINEAR = re.compile(r"layers\.(\d+)\.weight")


def as_arrays(state: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """A state dict as numpy arrays (tensors detached and moved to the CPU, arrays as they are)."""
    out = {}
    for key, value in state.items():
        if hasattr(value, "detach"):  # a torch tensor, without importing torch
            value = value.detach().cpu().numpy()
        out[key] = np.asarray(value)
    return out


class NumpyQ:
    """The QNetwork's forward pass in numpy, without torch's overhead per call (or torch).

    :param source: a ``QNetwork`` (or anything with ``state_dict()`` and ``encoding``), or the
        state dict itself as arrays, with ``encoding`` given.
    """

    def __init__(self, source: Any, encoding: str | None = None):
        if hasattr(source, "state_dict"):
            encoding = encoding or source.encoding
            source = source.state_dict()
        if encoding is None:
            raise ValueError("NumpyQ of a state dict needs its input encoding")
        self.encoding = encoding
        state = as_arrays(source)
        layers = sorted(int(m.group(1)) for k in state if (m := _LINEAR.fullmatch(k)))
        if not layers:
            raise ValueError(f"no layers.N.weight in the state dict (keys {sorted(state)[:4]})")
        self.weights = [state[f"layers.{i}.weight"].T.astype(np.float32).copy() for i in layers]
        self.biases = [state[f"layers.{i}.bias"].astype(np.float32).copy() for i in layers]
        for i, (w, b) in enumerate(zip(self.weights, self.biases, strict=True)):
            following = self.weights[i + 1].shape[0] if i + 1 < len(self.weights) else len(b)
            if w.ndim != 2 or b.shape != (w.shape[1],) or following != w.shape[1]:
                raise ValueError(f"layer {layers[i]} of shape {w.T.shape} does not chain")
        # the first layer's rows per channel: the scaled one folds its 1/30 into the weights
        names = channels(encoding)
        if self.weights[0].shape[0] % len(names):
            raise ValueError(
                f"the first layer reads {self.weights[0].shape[0]} values, which {encoding!r} "
                f"({len(names)} channels) cannot split"
            )
        first, *extra = np.split(self.weights[0], len(names))
        self.n_inputs = len(first)
        self.n_actions = len(self.biases[-1])
        self.weights[0] = np.ascontiguousarray(first / np.float32(INPUT_SCALE))
        self.extra = [
            (CHANNEL_FNS[c], np.ascontiguousarray(w)) for c, w in zip(names[1:], extra, strict=True)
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


def value_unrescale(y, eps: float = 1e-3):
    """The inverse of ``model.value_rescale`` (Pohlen et al., 2018), for tensors and numpy
    arrays alike: h^-1(y) = sign(y)(((sqrt(1 + 4 eps (|y| + 1 + eps)) - 1) / (2 eps))^2 - 1)."""
    xp = namespace(y)
    root = (xp.sqrt(1.0 + 4.0 * eps * (xp.abs(y) + 1.0 + eps)) - 1.0) / (2.0 * eps)
    return xp.sign(y) * (root**2 - 1.0)
