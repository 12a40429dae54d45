"""The policy's contract: tile grid, actions, reward and the choices the paper leaves open.

Everything that talks to the policy -- our simulator, SUMO's bridge, the trainer, the HTTP
service -- imports these definitions from here, so there is exactly one of each.
"""

from agent.contract.actions import ACCELERATION_MPS2, ACTION_NAMES, LANE_DELTA, Action
from agent.contract.config import DrivingConfig, GridSpec, RewardWeights
from agent.contract.grid import build_grid, build_grids
from agent.contract.reward import (
    RewardTerms,
    crash_penalty,
    crash_step_penalty,
    danger,
    step_reward,
)

__all__ = [
    "ACCELERATION_MPS2",
    "ACTION_NAMES",
    "LANE_DELTA",
    "Action",
    "DrivingConfig",
    "GridSpec",
    "RewardTerms",
    "RewardWeights",
    "build_grid",
    "build_grids",
    "crash_penalty",
    "crash_step_penalty",
    "danger",
    "step_reward",
]
