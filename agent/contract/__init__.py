"""The policy's contract: tile grid, actions, reward and the choices the paper leaves open.

Everything that talks to the policy -- our simulator, SUMO's bridge, the trainer, the HTTP
service -- imports these definitions from here, so there is exactly one of each. The grid
builder is compiled by numba, which the service does not load at import: it is imported on first
use (``agent.contract.build_grid``), or straight from :mod:`agent.contract.grid`.
"""

from typing import Any

from agent.contract.actions import ACCELERATION_MPS2, ACTION_NAMES, LANE_DELTA, Action
from agent.contract.config import DrivingConfig, GridSpec, RewardWeights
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


def __getattr__(name: str) -> Any:
    """``build_grid`` / ``build_grids``, imported when first asked for (they bring numba)."""
    if name in ("build_grid", "build_grids"):
        from agent.contract import grid

        return getattr(grid, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
