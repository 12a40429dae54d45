"""The models a service serves, by name: the shipped ones and ``model_path``, loaded at start-up.

Every model is a :class:`QPolicy` read with numpy from its ``.npz`` export
(:func:`agent.policy.weights.load_weights`; torch only for a ``.pt`` without an up-to-date
export). A request names its model (``?model=NAME``, ``/v2/models/NAME``) or gets the default.
"""

import logging
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from agent.policy.policies import QPolicy
from agent.policy.registry import DEFAULT_MODEL_NAME, SHIPPED_MODELS, model_name
from agent.policy.weights import CheckpointError, export_path
from service.grids import InputError
from service.settings import Settings

log = logging.getLogger("service")
#: Hex digits of the weights' checksum that make a model's version (``/v2/models/NAME``).
VERSION_DIGITS = 12


class UnknownModel(InputError):
    """A request named a model the service does not serve: 404."""

    def __init__(self, message: str):
        super().__init__(message, 404)


@dataclass(frozen=True)
class ServedModel:
    name: str
    policy: QPolicy

    @property
    def checksum(self) -> str:
        return str(self.policy.meta.get("checksum", ""))

    @property
    def version(self) -> str:
        """The first digits of the checksum: the same weights, the same version."""
        return self.checksum[:VERSION_DIGITS] or "1"

    @property
    def source(self) -> str:
        return self.policy.path


class ServedModels:
    """Name -> model, and the default; ``get`` raises :class:`UnknownModel` for other names."""

    def __init__(self, models: dict[str, ServedModel], default: str):
        if default not in models:
            raise CheckpointError(
                f"the default model {default!r} is not among the served ones ({_names(models)})"
            )
        self._models, self.default_name = dict(models), default
        self.default = models[default]

    def get(self, name: str | None) -> ServedModel:
        if name is None:
            return self.default
        model = self._models.get(name)
        if model is None:
            raise UnknownModel(f"no model {name[:80]!r}; this service has {_names(self._models)}")
        return model

    def names(self) -> list[str]:
        return list(self._models)

    def __iter__(self) -> Iterator[ServedModel]:
        return iter(self._models.values())

    def __len__(self) -> int:
        return len(self._models)


def _names(models: dict[str, ServedModel]) -> str:
    return ", ".join(models) or "none"


def _exists(checkpoint: Path) -> bool:
    return checkpoint.is_file() or export_path(checkpoint).is_file()


def load_models(settings: Settings, policy: QPolicy | None = None) -> ServedModels:
    """The models ``settings`` ask for; ``policy``, already loaded, stands for ``model_path``'s
    (or, without one, for the default). A missing shipped model is skipped (a service outside
    the repository has none) unless it is the default; a corrupt one is an error."""
    models: dict[str, ServedModel] = {}
    own: str | None = None  # the name model_path (or the handed-over policy) is served under
    path = settings.model_path
    if path is not None and str(path) in SHIPPED_MODELS and not _exists(path):
        own = str(path)  # a shipped model's name: that one, as the default
        path = SHIPPED_MODELS[own]
    elif path is not None:
        own = settings.model_name or model_name(path)
    if policy is not None:
        own = own or settings.default_model or DEFAULT_MODEL_NAME
        models[own] = ServedModel(own, policy)
    elif path is not None and own is not None:
        models[own] = ServedModel(own, QPolicy.from_checkpoint(path))
    default = settings.default_model or own or DEFAULT_MODEL_NAME
    if settings.shipped_models:
        for name, shipped in SHIPPED_MODELS.items():
            if name in models:
                if models[name].source != str(shipped.resolve()):
                    log.warning("model %s: serving %s, not the shipped %s", name, path, shipped)
                continue
            if not _exists(shipped) and name != default:
                log.warning("model %s: %s does not exist; not served", name, shipped)
                continue
            models[name] = ServedModel(name, QPolicy.from_checkpoint(shipped))
    return ServedModels(models, default)
