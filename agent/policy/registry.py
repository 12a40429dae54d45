"""Policies by name, as the command line and the batch runners name them."""

from pathlib import Path

from agent.contract.errors import UsageError
from agent.policy.checkpoint import CheckpointError
from agent.policy.policies import KeepPolicy, Policy, QPolicy

_MODELS = Path(__file__).resolve().parents[2] / "models"
#: The model shipped for our simulator (both stages of ``make train``).
DEFAULT_MODEL = _MODELS / "freeway" / "tuned" / "model.pt"
#: The model shipped for SUMO (fine-tuned on SUMO scenarios by ``make train-sumo``).
DEFAULT_SUMO_MODEL = _MODELS / "sumo" / "model.pt"

#: Policies that run on our simulator.
FREEWAY_POLICIES = ("rl", "dp", "keep")


def make_policy(name: str, model: str | Path = DEFAULT_MODEL) -> Policy:
    """Build a policy; a bad checkpoint becomes a :class:`UsageError` (exit code 2)."""
    if name == "keep":
        return KeepPolicy()
    if name == "dp":
        from agent.sim.dp import DPPolicy  # numba compiles on first use; only load it when asked

        return DPPolicy()
    if name == "rl":
        try:
            return QPolicy.from_checkpoint(model)
        except CheckpointError as exc:
            raise UsageError(str(exc)) from None
    raise UsageError(f"unknown policy {name!r}; choose from {', '.join(FREEWAY_POLICIES)}")
