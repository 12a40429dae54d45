"""Policies by name, as the command line and the batch runners name them, and the shipped
models by name, as the service serves them (torch-free: the service reads this table)."""

import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from agent.contract.errors import UsageError
from agent.contract.policies import PolicyName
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


@dataclass(frozen=True)
class PolicyOptions:
    """What building a policy may need: its weights, its supervisor's settings, or the service
    that acts for it (``--service``: the model's actions come over HTTP, the supervisor's too)."""

    model: str | Path = DEFAULT_MODEL
    shield: ShieldConfig | None = None
    service_url: str | None = None
    service_api_key: str | None = None


@dataclass(frozen=True)
class PolicyKind:
    """One policy: where it runs, whether it acts with a trained model, how it is built."""

    name: PolicyName
    #: The simulators it runs on ("freeway": ours, "sumo").
    runs_on: frozenset[str]
    #: It acts with a trained model (``--model``, ``--service``).
    learned: bool
    build: Callable[[PolicyOptions], Policy]
    #: SUMO's own driver drives the ego (the bridge only measures; the actions are ignored).
    sumo_drives: bool = False


def _dp(_: PolicyOptions) -> Policy:
    from agent.sim.dp import DPPolicy  # numba compiles on first use; only load it when asked

    return DPPolicy()


def _mpc(_: PolicyOptions) -> Policy:
    from agent.sim.mpc import MPCPolicy  # numba, as the DP's

    return MPCPolicy()


def _learned(name: PolicyName) -> Callable[[PolicyOptions], Policy]:
    def build(opts: PolicyOptions) -> Policy:
        if opts.service_url is not None:
            from agent.policy.remote import ServicePolicy  # the client, only when asked

            return ServicePolicy(opts.service_url, api_key=opts.service_api_key, name=name)
        try:
            q = QPolicy.from_checkpoint(model_path(opts.model))
        except CheckpointError as exc:
            raise UsageError(str(exc)) from None
        return q if name is PolicyName.RL else ShieldedPolicy(q, opts.shield or ShieldConfig())

    return build


_BOTH, _OURS, _SUMO = frozenset({"freeway", "sumo"}), frozenset({"freeway"}), frozenset({"sumo"})
#: Every policy, by name: adding one means adding it here (and its name to
#: :class:`~agent.contract.policies.PolicyName`).
POLICIES: dict[str, PolicyKind] = {
    kind.name: kind
    for kind in (
        PolicyKind(PolicyName.RL, _BOTH, True, _learned(PolicyName.RL)),
        PolicyKind(PolicyName.RL_SHIELD, _BOTH, True, _learned(PolicyName.RL_SHIELD)),
        PolicyKind(PolicyName.DP, _OURS, False, _dp),
        PolicyKind(PolicyName.MPC, _OURS, False, _mpc),
        PolicyKind(PolicyName.KEEP, _OURS, False, lambda _: KeepPolicy()),
        *(
            PolicyKind(n, _SUMO, False, lambda _, n=n: KeepPolicy(name=n), sumo_drives=True)
            for n in (PolicyName.SUMO_DEFAULT, PolicyName.SUMO_MANUAL)
        ),
    )
}


def policy_names(runs_on: str | None = None, learned: bool | None = None) -> tuple[str, ...]:
    """The names of the policies that run on ``runs_on`` (and are, or are not, ``learned``), in
    :data:`POLICIES`' order: what a command offers as choices. Plain strings: a ``StrEnum``'s
    repr would show in ``--help`` and in errors."""
    return tuple(
        str(name)
        for name, kind in POLICIES.items()
        if (runs_on is None or runs_on in kind.runs_on)
        and (learned is None or kind.learned == learned)
    )


#: Policies that act with a trained model: the network alone, and under its supervisor.
MODEL_POLICIES = policy_names(learned=True)
#: Policies that run on our simulator, and on SUMO.
FREEWAY_POLICIES = policy_names("freeway")
SUMO_POLICIES = policy_names("sumo")


def policy_kind(name: str) -> PolicyKind:
    """A policy by name; an unknown name is a :class:`UsageError` listing the known ones."""
    try:
        return POLICIES[name]
    except KeyError:
        raise UsageError(f"unknown policy {name!r}; choose from {', '.join(POLICIES)}") from None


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
    name: str,
    model: str | Path = DEFAULT_MODEL,
    shield: ShieldConfig | None = None,
    service_url: str | None = None,
    service_api_key: str | None = None,
) -> Policy:
    """Build a policy by name; a bad checkpoint becomes a :class:`UsageError` (exit code 2).
    ``model`` may be a shipped model's name (:data:`SHIPPED_MODELS`); ``shield`` sets
    ``rl-shield``'s supervisor (:mod:`agent.policy.shield`); ``service_url``: a learned policy's
    actions come from the HTTP service (:class:`agent.policy.remote.ServicePolicy`)."""
    return policy_kind(name).build(PolicyOptions(model, shield, service_url, service_api_key))
