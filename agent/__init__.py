"""freeway-ddqn: the policy, its simulators, learning and evaluation.

Importing the package registers the gymnasium environments ``freeway/Freeway-v0`` and
``freeway/Sumo-v0`` by name only: their modules (and SUMO) load when an env is made. Where
gymnasium is not installed (a serving install, ``pip install --no-deps . && pip install
.[serve]``'s list) there is nothing to register with, and the package imports all the same.
"""

try:
    import gymnasium as gym
except ImportError:  # the service needs no env
    gym = None

#: Environment id -> (entry point, vector entry point or None).
ENVIRONMENTS = {
    "freeway/Freeway-v0": ("agent.sim.env:FreewayEnv", "agent.sim.env:FreewayVectorEnv"),
    "freeway/Sumo-v0": ("agent.sumo.env:SumoEnv", None),
}


def register() -> None:
    """Register our environments with gymnasium (idempotent)."""
    if gym is None:
        return
    for env_id, (entry, vector_entry) in ENVIRONMENTS.items():
        if env_id not in gym.registry:
            gym.register(
                id=env_id,
                entry_point=entry,
                vector_entry_point=vector_entry,
                max_episode_steps=None,
            )


register()
