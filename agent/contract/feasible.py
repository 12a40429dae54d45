"""Which of the 7 actions are feasible: one rule, readable from the grid or from a state.

The paper's actions take "feasible values only": the target lane must exist beside the ego and
the new speed must stay in [0, v_max]; keep is always feasible. :func:`feasible_mask` is that
rule. :func:`feasible_actions` reads its inputs from the tile grid (what the policy and the
service hold), our simulator passes its state, and SUMO's bridge passes what the route says of
the neighbouring lanes (stricter: a lane must also lead along the route). An infeasible action
acts as keep; policies choose the best *feasible* action, since the Q-values of infeasible ones
are learned from few samples.
"""

import numpy as np

from agent.contract.actions import ACCELERATION_MPS2, LANE_DELTA, Action, is_brake
from agent.contract.config import DrivingConfig

_DEFAULT = DrivingConfig()
KEEP = int(Action.KEEP)
#: Speeds in a grid are float32 and SUMO's are sums of set-points: a speed within this of a
#: limit counts as on it.
SPEED_SLACK_MPS = 1e-3


def speed_feasible(speed_mps, delta_mps, max_speed_mps):
    """THE speed half of the rule: whether a speed changed by ``delta_mps`` (an action's
    acceleration over a step) stays in [0, max_speed_mps], to within :data:`SPEED_SLACK_MPS`.
    Python numbers or numpy arrays alike; the supervisor's search compiles it from this source
    (:mod:`agent.policy.search`), so that its continuations keep the rule the first action does."""
    v_next = speed_mps + delta_mps
    return (v_next >= -SPEED_SLACK_MPS) & (v_next <= max_speed_mps + SPEED_SLACK_MPS)


def feasible_mask(
    speed_mps: np.ndarray,
    left_ok: np.ndarray,
    right_ok: np.ndarray,
    cfg: DrivingConfig = _DEFAULT,
) -> np.ndarray:
    """(N, 7) bool: the rule itself, for N egos' speeds and whether each may go left / right."""
    speed = np.asarray(speed_mps, dtype=np.float64).reshape(-1)
    delta = ACCELERATION_MPS2[None, :] * cfg.step_s
    feasible = speed_feasible(speed[:, None], delta, cfg.max_speed_mps)
    feasible[:, LANE_DELTA == 1] &= np.asarray(left_ok, dtype=bool).reshape(-1, 1)
    feasible[:, LANE_DELTA == -1] &= np.asarray(right_ok, dtype=bool).reshape(-1, 1)
    feasible[:, KEEP] = True  # always, even off the speed range: a grid may show any speed
    return feasible


def applied_actions(actions: np.ndarray, feasible: np.ndarray) -> np.ndarray:
    """The actions (N,) as carried out under ``feasible`` (N, 7): an infeasible one acts as
    keep; the supervisor's brakes always act. Both simulators apply this."""
    actions = np.asarray(actions, dtype=np.int64)
    brake = is_brake(actions)
    high_level = np.where(brake, KEEP, actions)
    ok = np.take_along_axis(np.asarray(feasible), high_level[:, None], axis=1)[:, 0]
    return np.where(brake | ok, actions, KEEP)


def front_tile(cfg: DrivingConfig = _DEFAULT) -> int:
    """Index of the first tile ahead of the ego's front (the ego covers the tiles before it);
    a tile's distance from the ego's front is (its index - this) tile lengths."""
    return int(round(cfg.grid.behind_m / cfg.grid.tile_m))


def ego_tile(cfg: DrivingConfig = _DEFAULT) -> int:
    """Flat index, in a (525,) grid, of the tile that carries the ego's speed: the one just
    behind its front in the middle row, which the ego is painted over."""
    return cfg.grid.tiles + front_tile(cfg) - 1


def ego_speed(grids: np.ndarray, cfg: DrivingConfig = _DEFAULT) -> np.ndarray:
    """The ego's speed (N,), read from its own tile (:func:`ego_tile`)."""
    return np.asarray(grids).reshape(-1, cfg.grid.size)[:, ego_tile(cfg)]


def feasible_actions(grids: np.ndarray, cfg: DrivingConfig = _DEFAULT) -> np.ndarray:
    """(N, 7) bool from the grids alone: a lane exists where no tile alongside the ego is -1.

    :param grids: (N, 525) or (N, 3, 175) tile grids of the contract.
    """
    spec = cfg.grid
    g = np.asarray(grids).reshape(-1, spec.rows, spec.tiles)
    front = front_tile(cfg)
    rear = max(front - int(np.ceil(cfg.vehicle_length_m / spec.tile_m)), 0)
    beside = g[:, :, rear:front]  # the tiles alongside the ego, each row
    road = ~np.any(beside == spec.off_road_value, axis=2)  # (N, 3): row 0 left, row 2 right
    return feasible_mask(g[:, 1, front - 1], road[:, 0], road[:, 2], cfg)
