"""THE sensing window, once: which vehicles the ego senses (paper: 75 m behind and 100 m ahead
of it, in its own and both adjacent lanes; :class:`~agent.contract.config.GridSpec`), and the
list sensor over the same window in every lane (:class:`SensedScene`).

The grid paints exactly these vehicles (:func:`agent.contract.grid.build_grids` clips each to
the window), and the reward's danger term (our simulator), the DP's danger table and SUMO's
bridge count exactly these: one rule, so that the supervisor, the DP and both simulators plan
against the road the policy sees.
"""

from dataclasses import dataclass

import numpy as np


def in_window(rel_front_m, length_m, ahead_m, behind_m):
    """Whether a vehicle ``length_m`` long, its front ``rel_front_m`` ahead of the ego's front
    (negative: behind), lies partly inside the window: its rear short of the window's front
    edge and its front beyond the back edge. Python numbers or numpy arrays alike."""
    return (rel_front_m - length_m < ahead_m) & (rel_front_m > -behind_m)


def front_span(shown_m, error: float):
    """Where a front shown ``shown_m`` ahead of the ego's front (negative: behind) truly lies,
    (nearest, farthest), for a sensor of error bound ``error``: it shows a front at distance d
    at d (1 + e), |e| <= error (Table 2's noise; our simulator's ``observe``), so the truth is
    in shown / (1 +- error). Numbers or numpy arrays."""
    if not 0.0 <= error < 1.0:
        raise ValueError(f"a sensor's error bound is a fraction in [0, 1), got {error}")
    a, b = np.divide(shown_m, 1.0 + error), np.divide(shown_m, 1.0 - error)
    return np.minimum(a, b), np.maximum(a, b)


@dataclass(frozen=True)
class SensedScene:
    """THE list sensor, once: the vehicles within the grid's window in every lane of the road
    (the lane two over too, which the grid does not show), each as the grid would place it
    (the same sensor error), with the ego's own state and the episode's clock. What a planner
    over the sensed traffic needs (``mpc``); our simulator's vector env gives it on request
    (``FreewayVectorEnv.scene()``), not every step.

    Per scene (N,): ``ego_lane`` (SUMO's numbering, 0 = rightmost), ``ego_speed_mps``,
    ``n_lanes``, ``steps_left`` (decisions left in the episode). Per scene and vehicle (N, M):
    ``lane``, ``front_m`` (ahead of the ego's front; negative behind), ``speed_mps``,
    ``length_m``, and ``sensed`` (in the window now; the other entries are then meaningless).
    (The DP's recursion takes every vehicle as the contract's length, as our simulator's are.)

    ``front_lo_m`` / ``front_hi_m`` (N, M), if given: where each front truly lies, where that
    is known more tightly than the sensor's error bound (:func:`front_span`) says: a tracker's
    (:class:`agent.policy.tracking.SceneTracker`), which intersects the spans of the scenes
    before, each carried forward at the vehicle's speed.
    """

    ego_lane: np.ndarray
    ego_speed_mps: np.ndarray
    n_lanes: np.ndarray
    steps_left: np.ndarray
    lane: np.ndarray
    front_m: np.ndarray
    speed_mps: np.ndarray
    length_m: np.ndarray
    sensed: np.ndarray
    front_lo_m: np.ndarray | None = None
    front_hi_m: np.ndarray | None = None

    def __post_init__(self) -> None:
        if (self.front_lo_m is None) != (self.front_hi_m is None):
            given = "front_lo_m" if self.front_hi_m is None else "front_hi_m"
            raise ValueError(
                f"a SensedScene's front bounds come together: {given} was given without the other"
            )

    def spans(self, i: int, error: float) -> tuple[np.ndarray, np.ndarray]:
        """(M,) twice: where each front of scene ``i`` truly lies, the tracker's bounds if the
        scene has them (both: one alone is refused), else the sensor's error bound ``error``
        about the shown front."""
        if self.front_lo_m is not None:  # and front_hi_m: they come together
            return self.front_lo_m[i], self.front_hi_m[i]
        return front_span(self.front_m[i], error)
