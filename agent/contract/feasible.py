"""Which of the 7 actions are feasible, read from the tile grid alone.

The paper's actions take "feasible values only". Whoever holds a grid -- the trainer, the
in-process policy, the HTTP service -- can tell from it which actions are, because the grid shows
the ego's speed (its own tiles) and where there is no road (-1). Choosing the best *feasible*
action matters: an infeasible one acts as keep, but its Q-value is learned from few samples, so
an argmax over all seven would now and then pick a poorly estimated one and drive into trouble.
"""

import numpy as np

from agent.contract.actions import ACCELERATION_MPS2, LANE_DELTA, Action
from agent.contract.config import DrivingConfig

_DEFAULT = DrivingConfig()
KEEP = int(Action.KEEP)
#: Speeds in a grid are float32; a speed within this of a limit counts as on it.
_SPEED_SLACK = 1e-3


def _front_tile(cfg: DrivingConfig) -> int:
    """Index of the first tile ahead of the ego's front (the ego covers the tiles before it)."""
    return int(round(cfg.grid.behind_m / cfg.grid.tile_m))


def ego_tile(cfg: DrivingConfig = _DEFAULT) -> int:
    """Flat index, in a (525,) grid, of the tile that carries the ego's speed: the one just
    behind its front in the middle row, which the ego is painted over."""
    return cfg.grid.tiles + _front_tile(cfg) - 1


def ego_speed(grids: np.ndarray, cfg: DrivingConfig = _DEFAULT) -> np.ndarray:
    """The ego's speed (N,), read from its own tile (:func:`ego_tile`)."""
    return np.asarray(grids).reshape(-1, cfg.grid.size)[:, ego_tile(cfg)]


def feasible_actions(grids: np.ndarray, cfg: DrivingConfig = _DEFAULT) -> np.ndarray:
    """(N, 7) bool: the target lane has road alongside the ego, the new speed is in range.

    :param grids: (N, 525) or (N, 3, 175) tile grids of the contract.
    """
    spec = cfg.grid
    g = np.asarray(grids).reshape(-1, spec.rows, spec.tiles)
    front = _front_tile(cfg)
    rear = max(front - int(np.ceil(cfg.vehicle_length_m / spec.tile_m)), 0)
    beside = g[:, :, rear:front]  # the tiles alongside the ego, each row
    road = ~np.any(beside == spec.off_road_value, axis=2)  # (N, 3): row 0 left, row 2 right
    v_next = g[:, 1, front - 1, None] + ACCELERATION_MPS2[None, :] * cfg.step_s
    speed_ok = (v_next >= -_SPEED_SLACK) & (v_next <= cfg.max_speed_mps + _SPEED_SLACK)
    lane_ok = np.ones((len(g), len(LANE_DELTA)), dtype=bool)
    lane_ok[:, LANE_DELTA == 1] = road[:, [0]]
    lane_ok[:, LANE_DELTA == -1] = road[:, [2]]
    feasible = speed_ok & lane_ok
    feasible[:, KEEP] = True  # always, even off the speed range: a grid may show any speed
    return feasible
