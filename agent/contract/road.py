"""What a simulator knows of the road beyond the tile grid, for the supervisor (``rl-shield``).

The grid shows where the others are and how fast they go, not how they will move, how fast the
ego may drive, or which lanes lead along its route. Our simulator's traffic keeps its speed on a
road without a limit; SUMO's bridge knows its drivers' deceleration, the lane's speed limit and
the route's lanes. Envs hand this over in ``info["road"]`` (and the route's lanes in
``info["action_mask"]``); the service takes the same fields in a request.
"""

from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class RoadContext:
    """Per scene (N,): the speed limit ahead, how hard the others may brake, the env's mask.

    :param speed_limit_mps: the lowest limit on the ego's lane over the next second's reach;
        ``inf`` without one (our simulator).
    :param others_decel_mps2: how hard a sensed vehicle may brake (a leader at once, a follower
        after its reaction time); ``nan``: the others keep their speed (our simulator).
    :param position_error: the sensor's error bound, a fraction of each vehicle's distance (a
        front at distance d is shown at d (1 + e), |e| <= this; Table 2's noise).
    :param action_mask: (N, 7) the env's feasible actions (in SUMO: lanes that lead along the
        route); ``None``: the grid's own rule.
    """

    speed_limit_mps: np.ndarray
    others_decel_mps2: np.ndarray
    position_error: np.ndarray
    action_mask: np.ndarray | None = None

    @classmethod
    def open_road(cls, n: int) -> "RoadContext":
        """No limit, others that keep their speed, an exact sensor, the grid's rule."""
        return cls(np.full(n, np.inf), np.full(n, np.nan), np.zeros(n))

    @classmethod
    def from_info(cls, info: dict[str, Any], n: int) -> "RoadContext":
        """The context of a vector env's ``info`` (its ``road`` and ``action_mask`` entries)."""
        return cls.open_road(n).updated(info)

    def updated(self, info: dict[str, Any]) -> "RoadContext":
        """This context with what a vector env's ``info`` says of the slots it covers (after a
        partial reset, only the slots reset; gymnasium's ``_key`` masks say which)."""
        n = len(self.speed_limit_mps)
        road = info.get("road") or {}
        covered = np.asarray(info.get("_road", np.ones(n, bool)), dtype=bool).reshape(n)
        fields = {}
        for name in ("speed_limit_mps", "others_decel_mps2", "position_error"):
            value = getattr(self, name).copy()
            if name in road:
                value[covered] = np.broadcast_to(road[name], (n,))[covered]
            fields[name] = value
        mask = self.action_mask
        if "action_mask" in info:
            new = np.asarray(info["action_mask"], dtype=bool).reshape(n, -1)
            seen = np.asarray(info.get("_action_mask", np.ones(n, bool)), dtype=bool).reshape(n)
            mask = new.copy() if mask is None else np.where(seen[:, None], new, mask)
        return RoadContext(**fields, action_mask=mask)
