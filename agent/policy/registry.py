"""Policies by name, as the command line and the batch runners name them, and the shipped
models by name, as the service serves them (torch-free: the service reads this table)."""

import re
from pathlib import Path

from agent.contract.errors import UsageError
from agent.policy.policies import KeepPolicy, Policy, QPolicy
from agent.policy.shield import ShieldConfig, ShieldedPolicy
from agent.policy.weights import CheckpointError

_MODELS = Path(__file__).resolve().parents[2] / "models"
#: The models shipped with the repository, by the name the service serves each under.
SHIPPED_MODELS: dict[str, Path] = {
    #: our simulator's (both stages of ``make train``): the service's default
    "freeway": _MODELS / "freeway" / "tuned" / "model.pt",
    #: SUMO's (fine-tuned on SUMO scenarios by ``make train-sumo``): every SUMO command's
    "sumo": _MODELS / "sumo" / "model.pt",
}
#: The model a request that names none gets (``/v1/act``), and the one our simulator's commands use.
DEFAULT_MODEL_NAME = "freeway"
#: The model every SUMO command uses.
SUMO_MODEL_NAME = "sumo"
DEFAULT_MODEL = SHIPPED_MODELS[DEFAULT_MODEL_NAME]
DEFAULT_SUMO_MODEL = SHIPPED_MODELS[SUMO_MODEL_NAME]
#: What a model's name may be: it is a URL path segment (``/v2/models/NAME``) and a query value.
MODEL_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]{0,63}")

#: Policies that act with a trained model: the network alone, and under its supervisor.
MODEL_POLICIES = ("rl", "rl-shield")
#: Policies that run on our simulator.
FREEWAY_POLICIES = (*MODEL_POLICIES, "dp", "keep")


def model_path(model: str | Path) -> Path:
    """A shipped model's name as its checkpoint, any other value as a path."""
    if isinstance(model, str) and model in SHIPPED_MODELS:
        return SHIPPED_MODELS[model]
    return Path(model)


def model_name(path: str | Path) -> str:
    """The name a checkpoint given by path is served under: its file's stem, or its folder's
    name for the usual ``model.pt`` (``runs/train/model.pt`` -> ``train``), made URL-safe."""
    path = Path(path)
    name = path.parent.name if path.stem == "model" and path.parent.name else path.stem
    name = re.sub(r"[^A-Za-z0-9._-]", "-", name).lstrip("._-")[:64]
    return name or "model"


def make_policy(
    name: str, model: str | Path = DEFAULT_MODEL, shield: ShieldConfig | None = None
) -> Policy:
    """Build a policy; a bad checkpoint becomes a :class:`UsageError` (exit code 2). ``model``
    may be a shipped model's name (:data:`SHIPPED_MODELS`); ``shield`` sets ``rl-shield``'s
    supervisor (:mod:`agent.policy.shield`)."""
    if name == "keep":
        return KeepPolicy()
    if name == "dp":
        from agent.sim.dp import DPPolicy  # numba compiles on first use; only load it when asked

        return DPPolicy()
    if name in MODEL_POLICIES:
        try:
            q = QPolicy.from_checkpoint(model_path(model))
        except CheckpointError as exc:
            raise UsageError(str(exc)) from None
        return q if name == "rl" else ShieldedPolicy(q, shield or ShieldConfig())
    raise UsageError(f"unknown policy {name!r}; choose from {', '.join(FREEWAY_POLICIES)}")
