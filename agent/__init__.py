"""freeway-ddqn: the policy, its simulators, learning and evaluation.

Importing the package registers the gymnasium environments ``freeway/Freeway-v0`` and
``freeway/Sumo-v0`` (SUMO itself is only started when a Sumo-v0 env is made).
"""

from agent.sim.env import register as _register
from agent.sumo.env import register as _register_sumo

_register()
_register_sumo()
