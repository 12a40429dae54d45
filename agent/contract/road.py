"""What a simulator knows of the road beyond the tile grid, for the supervisor (``rl-shield``).

The grid shows where the others are and how fast they go, not how they will move, how fast the
ego may drive, or which lanes lead along its route. Our simulator's traffic keeps its speed on a
road without a limit; SUMO's bridge knows its drivers' deceleration, the lane's speed limit and
the route's lanes. Envs hand this over in ``info["road"]`` (and the route's lanes in
``info["action_mask"]``); the service takes the same fields in a request, in the wire format
of :mod:`agent.contract.wire`.
"""

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

#: The context's numbers, one per scene, as envs' ``info["road"]`` and the service name them.
NUMBERS = (
    "speed_limit_mps",
    "others_decel_mps2",
    "position_error",
    "leaders_decel_mps2",
    "others_accel_mps2",
    "recent_lane_change",
    "lane_change_age_s",
)
#: The optional numbers' values where nobody gave one.
_DEFAULTS = {
    "leaders_decel_mps2": np.nan,
    "others_accel_mps2": np.nan,
    "recent_lane_change": 0.0,
    "lane_change_age_s": np.inf,
}


@dataclass(frozen=True)
class RoadContext:
    """Per scene (N,): the speed limit ahead, how hard the others may brake, the env's mask.

    :param speed_limit_mps: the lowest limit on the ego's lane over the next second's reach;
        ``inf`` without one (our simulator).
    :param others_decel_mps2: how hard a sensed vehicle may brake (a leader at once, a follower
        after its reaction time); ``nan``: the others keep their speed (our simulator).
    :param position_error: the sensor's error bound, a fraction of each vehicle's distance (a
        front at distance d is shown at d (1 + e), |e| <= this; Table 2's noise).
    :param leaders_decel_mps2: how hard a vehicle ahead may brake (its emergency brake; SUMO's
        emergencyDecel); ``nan``: ``others_decel_mps2``.
    :param others_accel_mps2: how hard a follower may accelerate during its reaction time
        before it brakes (RSS's response; SUMO: its drivers' accel); ``nan``: 0.
    :param recent_lane_change: the supervisor's own state, which a client of the service sends:
        the ego's last lane change (+1 left, -1 right, 0 none), which a smooth supervisor does
        not reverse within ``ShieldConfig.reversal_s`` of it (of ``lane_change_age_s``; without
        an age: at all).
    :param lane_change_age_s: the same state: seconds since that lane change began (inf: none);
        within a follower's response time the ego's fallback counts a rear-end as its cut-in.
    :param action_mask: (N, 7) the env's feasible actions (in SUMO: lanes that lead along the
        route); ``None``: the grid's own rule.
    """

    speed_limit_mps: np.ndarray
    others_decel_mps2: np.ndarray
    position_error: np.ndarray
    action_mask: np.ndarray | None = None
    leaders_decel_mps2: np.ndarray | None = None
    others_accel_mps2: np.ndarray | None = None
    recent_lane_change: np.ndarray | None = None
    lane_change_age_s: np.ndarray | None = None

    def __post_init__(self) -> None:
        n = len(self.speed_limit_mps)
        for name, default in _DEFAULTS.items():
            if getattr(self, name) is None:
                object.__setattr__(self, name, np.full(n, default))

    @cached_property  # read per scene by the supervisor: once per context, not once per scene
    def others_keep_speed(self) -> np.ndarray:
        """(N,) bool: the others keep their speed (our simulator's traffic), which the
        supervisor may then predict exactly; else they may brake (``others_decel_mps2``)."""
        return np.isnan(self.others_decel_mps2)

    @classmethod
    def open_road(cls, n: int) -> "RoadContext":
        """No limit, others that keep their speed, an exact sensor, the grid's rule."""
        return cls(np.full(n, np.inf), np.full(n, np.nan), np.zeros(n))

    def rows(self, rows: np.ndarray) -> "RoadContext":
        """The context of some scenes only."""
        return RoadContext(
            *(getattr(self, name)[rows] for name in NUMBERS[:3]),
            None if self.action_mask is None else self.action_mask[rows],
            *(getattr(self, name)[rows] for name in NUMBERS[3:]),
        )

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
        for name in NUMBERS:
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
