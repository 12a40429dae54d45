"""The models a service serves, by name (``Settings.models``), loaded at start-up.

Every model is a :class:`QPolicy` read with numpy from its ``.npz`` export
(:func:`agent.policy.weights.load_weights`; torch only for a ``.pt`` without an up-to-date
export). A request names its model (``?model=NAME``, ``/v2/models/NAME``) or gets the default.
"""

import logging
from collections.abc import Iterator
from dataclasses import dataclass

from agent.policy.policies import QPolicy
from agent.policy.registry import SHIPPED_MODELS
from agent.policy.weights import CheckpointError
from service.grids import InputError
from service.settings import Settings, checkpoint_exists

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


def load_models(settings: Settings, policy: QPolicy | None = None) -> ServedModels:
    """``settings.models``, each read from its checkpoint; ``policy``, already loaded, stands for
    the default's. A missing shipped model is skipped (a service outside the repository has
    none) unless it is the default; a corrupt one is an error."""
    models: dict[str, ServedModel] = {}
    for name, path in settings.models.items():
        shipped = SHIPPED_MODELS.get(name)
        if policy is not None and name == settings.default_model:
            models[name] = ServedModel(name, policy)
        elif path == shipped and not checkpoint_exists(path) and name != settings.default_model:
            log.warning("model %s: %s does not exist; not served", name, path)
        else:
            if shipped is not None and path != shipped:
                log.warning("model %s: serving %s, not the shipped %s", name, path, shipped)
            models[name] = ServedModel(name, QPolicy.from_checkpoint(path))
    return ServedModels(models, settings.default_model)
