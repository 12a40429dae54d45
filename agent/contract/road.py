"""What a simulator knows of the road beyond the tile grid, for the supervisor (``rl-shield``).

The grid shows where the others are and how fast they go, not how they will move, how fast the
ego may drive, or which lanes lead along its route. Our simulator's traffic keeps its speed on a
road without a limit; SUMO's bridge knows its drivers' deceleration, the lane's speed limit and
the route's lanes. Envs hand this over in ``info["road"]`` (and the route's lanes in
``info["action_mask"]``); the service takes the same fields in a request, in the wire format
defined here once (:data:`WIRE`, :func:`to_wire`, :func:`from_wire`): the client writes it, the
service reads it.
"""

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from agent.contract.actions import ACTION_NAMES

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


class WireError(ValueError):
    """A context value on the wire out of its range, or of the wrong kind: the client's to fix."""


@dataclass(frozen=True)
class WireNumber:
    """One of the context's numbers on the wire: its range (a value outside it is refused,
    naming it) and what it says, for the service's documentation."""

    low: float
    high: float = math.inf  # exclusive
    above: bool = False  # the value must exceed ``low``, not merely reach it
    whole: bool = False  # a lane change: -1, 0 or 1, written as an integer
    text: str = ""

    def check(self, raw: Any, key: str, where: str) -> float:
        """``raw`` (query text or a JSON number) as a float in range; a :class:`WireError`
        naming the field, the value as the client wrote it and the range, else."""
        try:
            if isinstance(raw, bool):
                raise ValueError
            value = float(raw)
        except (TypeError, ValueError):
            value = math.nan
        if self.whole:
            if value not in (-1.0, 0.0, 1.0):
                raise WireError(f"{where} {key} is {_show(raw)}; it must be -1, 0 or 1")
            return value
        inside = (value > self.low if self.above else value >= self.low) and value < self.high
        if not (math.isfinite(value) and inside):
            bound = f"{'above' if self.above else 'at least'} {self.low:g}" + (
                f" and below {self.high:g}" if math.isfinite(self.high) else ""
            )
            raise WireError(f"{where} {key} is {_show(raw)}; it must be a number {bound}")
        return value


#: The context's fields on the wire (``/v1/act`` query values, v2 ``parameters``), in order.
WIRE: dict[str, WireNumber] = {
    "speed_limit_mps": WireNumber(
        0.0, above=True, text="the lowest speed limit within the ego's reach (m/s)"
    ),
    "others_decel_mps2": WireNumber(
        0.0, above=True, text="how hard the others may brake (default: they keep speed)"
    ),
    "leaders_decel_mps2": WireNumber(
        0.0, above=True, text="how hard a vehicle ahead may brake (default: as the others)"
    ),
    "others_accel_mps2": WireNumber(
        0.0, text="how hard a follower may accelerate as it reacts (default 0)"
    ),
    "recent_lane_change": WireNumber(
        -1.0, whole=True, text="the ego's last lane change: 1 (left), -1 (right) or 0"
    ),
    "lane_change_age_s": WireNumber(0.0, text="seconds since that lane change began"),
    "position_error": WireNumber(
        0.0, 1.0, text="the sensor's error bound, a fraction of distance (0 to 1)"
    ),
}
#: The env's feasible actions on the wire: seven flags in action order (query: ``1111111``).
FEASIBLE = "feasible"
#: Every field of the wire format.
WIRE_FIELDS = (*WIRE, FEASIBLE)
_N = len(ACTION_NAMES)


def to_wire(road: RoadContext, i: int) -> dict[str, str]:
    """Scene ``i``'s context as query values: only those that differ from an open road (what
    :func:`from_wire` reads back as the same context)."""
    open_road = RoadContext.open_road(1)
    out = {}
    for key, spec in WIRE.items():
        value = float(getattr(road, key)[i])
        default = float(getattr(open_road, key)[0])
        if value == default or (math.isnan(value) and math.isnan(default)):
            continue
        out[key] = str(int(value)) if spec.whole else repr(value)
    if road.action_mask is not None:
        out[FEASIBLE] = "".join("1" if f else "0" for f in road.action_mask[i][:_N])
    return out


def from_wire(values: Mapping[str, Any], n: int, where: str) -> RoadContext:
    """The context that ``values`` (query text, or v2 parameters as JSON) give each of ``n``
    scenes; a :class:`WireError` naming a value out of its range."""
    fields: dict[str, Any] = {}
    for key, spec in WIRE.items():
        if key in values:
            fields[key] = np.full(n, spec.check(values[key], key, where))
    road = RoadContext.open_road(n)
    return RoadContext(
        **{
            key: fields.get(key, getattr(road, key) if key in NUMBERS[:3] else None)
            for key in NUMBERS
        },
        action_mask=_feasible(values.get(FEASIBLE), n, where),
    )


def _feasible(raw: Any, n: int, where: str) -> np.ndarray | None:
    if raw is None:
        return None
    if isinstance(raw, str) and len(raw) == _N and set(raw) <= {"0", "1"}:
        bits = [c == "1" for c in raw]
    elif isinstance(raw, list) and len(raw) == _N and all(isinstance(b, bool) for b in raw):
        bits = list(raw)
    else:
        raise WireError(
            f"{where} {FEASIBLE} is {_show(raw)}; it must be {_N} flags, one per action in "
            f"the order {', '.join(ACTION_NAMES)} (v1: {_N} characters 0/1; v2: booleans)"
        )
    if not bits[ACTION_NAMES.index("keep")]:
        raise WireError(f"{where} {FEASIBLE} must allow keep: it always is")
    return np.tile(np.array(bits, dtype=bool), (n, 1))


def _show(raw: Any) -> str:
    """A value as the client wrote it: query text quoted, a v2 parameter as JSON (not Python's
    ``[True, False]``), at most 40 characters."""
    if isinstance(raw, str):
        return repr(raw[:40])
    try:
        text = json.dumps(raw)
    except (TypeError, ValueError):
        text = str(raw)
    return text if len(text) <= 40 else text[:37] + "..."
