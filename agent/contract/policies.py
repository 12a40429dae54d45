"""Every policy's name, written once: what the command line, the tables, the batches, the
records and SUMO's ego types call it.

The names are the contract's, so that SUMO's wing (which picks the ego's vehicle type) and the
policy registry (:mod:`agent.policy.registry`, which says what each one is and builds it) read
the same list; a ``StrEnum`` compares equal to its string, so records and options stay strings.
"""

from enum import StrEnum


class PolicyName(StrEnum):
    """A policy of the tables and batches, by the name its records carry."""

    #: The trained network, greedy.
    RL = "rl"
    #: The trained network under its supervisor (:mod:`agent.policy.shield`).
    RL_SHIELD = "rl-shield"
    #: The exact dynamic-programming optimum of our simulator.
    DP = "dp"
    #: The DP's recursion, receding, over only what is sensed now (:mod:`agent.sim.mpc`).
    MPC = "mpc"
    #: Keeps speed and lane.
    KEEP = "keep"
    #: SUMO's own driver models at the ego's wheel (Table 3's baselines).
    SUMO_DEFAULT = "sumo-default"
    SUMO_MANUAL = "sumo-manual"
