"""Policies: anything that maps a batch of tile grids (N, 525) to actions (N,).

Torch-free: :class:`QPolicy` runs the numpy forward pass, from a checkpoint's export (``.npz``)
or, where there is none, from the ``.pt`` through torch (:func:`agent.policy.weights.load_weights`).
"""

from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np

from agent.contract import ACTION_NAMES, Action, GridSpec
from agent.contract.feasible import feasible_actions
from agent.contract.policies import PolicyName
from agent.policy.forward import NumpyQ, value_unrescale
from agent.policy.weights import CheckpointError, Weights, load_weights


class Policy(Protocol):
    name: str

    def act(self, grids: np.ndarray) -> np.ndarray:
        """Actions (N,) for grids (N, 525)."""
        ...


@dataclass(frozen=True)
class Decision:
    """A choice for N grids, and why: the network's Q-values, what the grid allows, and under
    the supervisor (:func:`agent.policy.shield.decide`) which options it found safe."""

    actions: np.ndarray  # (N,) 0..6; under the supervisor 0..13 (7 on: brakes, BRAKES)
    proposed: np.ndarray  # (N,) the network's best feasible action
    q_values: np.ndarray  # (N, 7) in reward units
    feasible: np.ndarray  # (N, 7) what the grid allows (agent.contract.feasible)
    safe: np.ndarray | None = None  # (N, 8) under the supervisor: options with a clear plan
    emergency: np.ndarray | None = None  # (N,) under the supervisor: no high-level one was safe

    @property
    def intervened(self) -> np.ndarray:
        """(N,) the choice differs from the network's proposal."""
        return self.actions != self.proposed


class KeepPolicy:
    """Keeps speed and lane: the ego drives like a manual vehicle of our simulator. (SUMO's own
    drivers act through it too: their env ignores the actions.)"""

    def __init__(self, name: str = PolicyName.KEEP):
        self.name = name

    def act(self, grids: np.ndarray) -> np.ndarray:
        return np.full(len(grids), int(Action.KEEP), dtype=np.int64)


class QPolicy:
    """Greedy policy of a trained Q-network (numpy forward pass).

    :param net: a ``QNetwork`` (its weights are copied: a net being trained), or a
        :class:`NumpyQ` as it is.
    """

    name = PolicyName.RL

    def __init__(self, net: object, meta: dict | None = None, path: str | Path | None = None):
        self.meta = meta or {}
        #: Where the weights came from ("in-memory" for a net being trained).
        self.path = str(path) if path is not None else "in-memory"
        self.q = net if isinstance(net, NumpyQ) else NumpyQ(net)
        self.encoding = self.q.encoding
        learner = self.meta.get("train_config", {}).get("learner", {})
        self.rescaled = bool(learner.get("value_rescaling", False))
        self.reward_scale = float(learner.get("reward_scale", 1.0))

    @classmethod
    def from_checkpoint(cls, path: str | Path) -> "QPolicy":
        """A checkpoint (``.pt``) or its export (``.npz``); the path it reports is the one given."""
        return cls.from_weights(load_weights(path), Path(path).resolve())

    @classmethod
    def from_weights(cls, weights: Weights, path: str | Path | None = None) -> "QPolicy":
        """Checked weights (:func:`agent.policy.weights.load_weights`) as a policy; a net of
        another shape than the contract's 525 tiles -> 7 actions is a :class:`CheckpointError`."""
        where = path if path is not None else weights.read_from
        try:
            q = NumpyQ(weights.arrays, weights.encoding)
        except (ValueError, KeyError) as exc:
            raise CheckpointError(f"checkpoint {where} does not fit the Q-network: {exc}") from None
        shape = (q.n_inputs, q.n_actions)
        if shape != (GridSpec().size, len(ACTION_NAMES)):
            raise CheckpointError(
                f"checkpoint {where} does not fit the Q-network: it maps {shape[0]} tiles to "
                f"{shape[1]} actions, not {GridSpec().size} to {len(ACTION_NAMES)}"
            )
        return cls(q, weights.meta, where)

    def provenance(self) -> dict[str, str]:
        """The weights this policy acts with: their file and checksum."""
        return {"model": self.path, "model_sha256": str(self.meta.get("checksum", "none"))}

    def raw_q(self, grids: np.ndarray) -> np.ndarray:
        """The network's outputs; their argmax is the action."""
        return self.q(np.asarray(grids, dtype=np.float32).reshape(len(grids), -1))

    def q_values(self, grids: np.ndarray) -> np.ndarray:
        """Estimated returns in reward units (undoing the learner's scale and rescaling)."""
        return self._in_reward_units(self.raw_q(grids))

    def act(self, grids: np.ndarray) -> np.ndarray:
        """The best feasible action (the paper's actions take feasible values only)."""
        return self.decide(grids).actions

    def decide(self, grids: np.ndarray) -> Decision:
        """The network's own decision from one forward pass: the best feasible action (argmax
        of its raw outputs), the Q-values in reward units and the feasible mask. The supervisor
        and the service build on it (:func:`agent.policy.shield.decide`)."""
        raw = self.raw_q(grids)
        feasible = feasible_actions(grids)
        actions = masked_argmax(raw, feasible)
        return Decision(actions, actions, self._in_reward_units(raw), feasible)

    def _in_reward_units(self, raw: np.ndarray) -> np.ndarray:
        q = value_unrescale(raw) if self.rescaled else raw
        return q / self.reward_scale


def policy_provenance(policy: Policy) -> dict[str, str]:
    """Which weights a policy acts with, for every result it produces: "none" for policies
    without (keep, the DP, SUMO's own drivers)."""
    provenance = getattr(policy, "provenance", None)
    return provenance() if provenance is not None else {"model": "none", "model_sha256": "none"}


def masked_argmax(q: np.ndarray, feasible: np.ndarray) -> np.ndarray:
    """argmax over the feasible actions of each row (keep is always feasible)."""
    return np.where(feasible, q, -np.inf).argmax(axis=1)
