"""freeway-ddqn: the policy, its simulators, learning and evaluation.

Importing the package registers the gymnasium environments ``freeway/Freeway-v0`` (and, once
SUMO is set up, ``freeway/Sumo-v0``).
"""

from agent.envs import register as _register

_register()
