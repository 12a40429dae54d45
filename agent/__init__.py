"""freeway-ddqn: the policy, its simulators, learning and evaluation.

Importing the package registers the gymnasium environments ``freeway/Freeway-v0`` and
``freeway/Sumo-v0`` by name, without importing gymnasium itself (0.4 s and 54 modules that the
service never uses): if gymnasium is loaded already they are registered now, else the moment it
is imported. Gymnasium 1.x reads no plugin entry points, so that moment is caught by a one-shot
finder on ``sys.meta_path``. Their modules (and SUMO) load only when an env is made. Where
gymnasium is not installed (a serving install) nothing is ever registered.
"""

import sys
from importlib.abc import Loader, MetaPathFinder
from importlib.machinery import ModuleSpec
from importlib.util import find_spec
from types import ModuleType

#: Environment id -> (entry point, vector entry point or None).
ENVIRONMENTS = {
    "freeway/Freeway-v0": ("agent.sim.env:FreewayEnv", "agent.sim.env:FreewayVectorEnv"),
    "freeway/Sumo-v0": ("agent.sumo.env:SumoEnv", None),
}


def register() -> None:
    """Register our environments with gymnasium (idempotent)."""
    import gymnasium as gym

    for env_id, (entry, vector_entry) in ENVIRONMENTS.items():
        if env_id not in gym.registry:
            gym.register(
                id=env_id,
                entry_point=entry,
                vector_entry_point=vector_entry,
                max_episode_steps=None,
            )


class _RegisterOnImport(MetaPathFinder, Loader):
    """Finds gymnasium as the other finders do, and registers our envs once it has run."""

    def find_spec(self, name: str, path: object = None, target: object = None) -> ModuleSpec | None:
        if name != "gymnasium":
            return None
        sys.meta_path.remove(self)  # one shot: the real import below, and every later one
        spec = find_spec(name)
        if spec is None or spec.loader is None:
            return None  # not installed: nothing to register with
        self._loader = spec.loader
        spec.loader = self
        return spec

    def create_module(self, spec: ModuleSpec) -> ModuleType | None:
        return self._loader.create_module(spec)

    def exec_module(self, module: ModuleType) -> None:
        module.__spec__.loader = module.__loader__ = self._loader  # resources read through it
        self._loader.exec_module(module)
        register()


if "gymnasium" in sys.modules:
    register()
elif not any(isinstance(f, _RegisterOnImport) for f in sys.meta_path):
    sys.meta_path.insert(0, _RegisterOnImport())
