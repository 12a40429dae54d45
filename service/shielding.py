"""The ``shield`` switch: rl-shield's supervisor (:mod:`agent.policy.shield`) over a served model.

The supervisor needs what a simulator knows beyond the grid (:class:`agent.contract.road.
RoadContext`); a request sends it, for all its grids, as ``/v1/act`` query values or v2
``parameters`` of the same names:

- ``speed_limit_mps``: the lowest limit ahead within the ego's reach (default: none);
- ``others_decel_mps2``: how hard the others may brake (default: they keep their speed, as in
  our simulator; SUMO's bridge sends its drivers' 4.5);
- ``leaders_decel_mps2``: how hard a vehicle ahead may brake (default: ``others_decel_mps2``;
  SUMO's bridge sends its drivers' emergency brake, 9);
- ``others_accel_mps2``: how hard a follower may accelerate during its reaction time (default
  0; SUMO's bridge sends its drivers' 2.6);
- ``position_error``: the sensor's error bound, a fraction of distance (default 0);
- ``recent_lane_change``: the supervisor's state, which the client keeps: the lane change the
  ego made within the last ``reversal_s`` seconds, 1 (left), -1 (right) or 0 (none; default),
  which a smooth supervisor does not reverse unless safety needs it;
- ``lane_change_age_s``: the same state: seconds since that change began (default: none);
- ``feasible``: the env's 7 feasible actions (in SUMO: lanes that lead along the route), as
  seven 0/1 (v1: ``1111111``; v2: a list of booleans); default: the grid's own rule.

The service keeps no state between requests, so it has no tracker: a vehicle our simulator
hides under another's paint is seen only by the in-process supervisor (docs/shield.md).
"""

import json
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from agent.contract.actions import ACTION_NAMES
from agent.contract.road import NUMBERS, RoadContext
from agent.policy.policies import QPolicy
from agent.policy.shield import Decision, ShieldConfig, supervise
from service.grids import InputError

#: The request fields the supervisor reads, besides ``shield`` itself.
ROAD_FIELDS = (*NUMBERS, "feasible")
_N = len(ACTION_NAMES)


def road_from(values: Mapping[str, Any], n: int, where: str) -> RoadContext:
    """The context that ``values`` (query values as text, or v2 parameters) give ``n`` grids;
    a value out of its range is a 400 that names it."""
    road = RoadContext.open_road(n)
    limit = _number(values, "speed_limit_mps", where, low=0.0, inclusive=False)
    decel = _number(values, "others_decel_mps2", where, low=0.0, inclusive=False)
    error = _number(values, "position_error", where, low=0.0, high=1.0)
    leaders = _number(values, "leaders_decel_mps2", where, low=0.0, inclusive=False)
    accel = _number(values, "others_accel_mps2", where, low=0.0)
    recent = _number(values, "recent_lane_change", where, low=-1.0, high=1.0 + 1e-9)
    if recent is not None and recent not in (-1.0, 0.0, 1.0):
        raise InputError(f"{where} recent_lane_change is {recent:g}; it must be -1, 0 or 1", 400)
    age = _number(values, "lane_change_age_s", where, low=0.0)
    return RoadContext(
        road.speed_limit_mps if limit is None else np.full(n, limit),
        road.others_decel_mps2 if decel is None else np.full(n, decel),
        road.position_error if error is None else np.full(n, error),
        _feasible(values.get("feasible"), n, where),
        None if leaders is None else np.full(n, leaders),
        None if accel is None else np.full(n, accel),
        None if recent is None else np.full(n, recent),
        None if age is None else np.full(n, age),
    )


def asks_for_road(values: Mapping[str, Any]) -> list[str]:
    """The road fields a request carries (they need ``shield``)."""
    return [key for key in ROAD_FIELDS if key in values]


def shielded(policy: QPolicy, grids: np.ndarray, road: RoadContext) -> tuple[Decision, np.ndarray]:
    """The supervisor's decision for the grids and the Q-values (reward units) it weighed,
    from one forward pass of the model."""
    q = policy.q_values(grids)
    return supervise(grids, q, road, ShieldConfig()), q


#: The OpenAPI document's query parameters of the shield (``/v1/act``, ``/v1/act/batch``).
QUERY_PARAMETERS: list[dict[str, Any]] = [
    {
        "name": "shield",
        "in": "query",
        "required": False,
        "schema": {"type": "boolean", "default": False},
        "description": "put rl-shield's supervisor over the model (docs/shield.md)",
    },
    *(
        {
            "name": key,
            "in": "query",
            "required": False,
            "schema": {"type": "string" if key == "feasible" else "number"},
            "description": f"with shield=true: {text}",
        }
        for key, text in (
            ("speed_limit_mps", "the lowest speed limit within the ego's reach (m/s)"),
            ("others_decel_mps2", "how hard the others may brake (default: they keep speed)"),
            ("leaders_decel_mps2", "how hard a vehicle ahead may brake (default: as the others)"),
            ("others_accel_mps2", "how hard a follower may accelerate as it reacts (default 0)"),
            ("recent_lane_change", "the ego's lane change of the last seconds: 1, -1 or 0"),
            ("lane_change_age_s", "seconds since that lane change began"),
            ("position_error", "the sensor's error bound, a fraction of distance (0 to 1)"),
            ("feasible", "the env's feasible actions, 7 characters 0/1 in action order"),
        )
    ),
]


def _number(
    values: Mapping[str, Any],
    key: str,
    where: str,
    low: float,
    high: float = math.inf,
    inclusive: bool = True,
) -> float | None:
    if key not in values:
        return None
    raw = values[key]
    try:
        if isinstance(raw, bool):
            raise ValueError
        value = float(raw)
    except (TypeError, ValueError):
        value = math.nan
    above = value >= low if inclusive else value > low
    if not (math.isfinite(value) and above and value < high):
        bound = f"{'at least' if inclusive else 'above'} {low:g}" + (
            f" and below {high:g}" if math.isfinite(high) else ""
        )
        raise InputError(f"{where} {key} is {_show(raw)}; it must be a number {bound}", 400)
    return value


def _feasible(raw: Any, n: int, where: str) -> np.ndarray | None:
    if raw is None:
        return None
    if isinstance(raw, str) and len(raw) == _N and set(raw) <= {"0", "1"}:
        bits = [c == "1" for c in raw]
    elif isinstance(raw, list) and len(raw) == _N and all(isinstance(b, bool) for b in raw):
        bits = list(raw)
    else:
        raise InputError(
            f"{where} feasible is {_show(raw)}; it must be {_N} flags, one per action in "
            f"the order {', '.join(ACTION_NAMES)} (v1: {_N} characters 0/1; v2: booleans)",
            400,
        )
    if not bits[ACTION_NAMES.index("keep")]:
        raise InputError(f"{where} feasible must allow keep: it always is", 400)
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


def query_road(query: Mapping[str, str], n: int) -> RoadContext | None:
    """``/v1/act``'s ``?shield=true&...``: the context for ``n`` grids, or None unshielded."""
    flag = query.get("shield", "false").lower()
    if flag not in ("true", "false", "1", "0"):
        raise InputError(f"query shield is {flag[:20]!r}; it must be true or false", 400)
    if flag in ("false", "0"):
        extra = asks_for_road(query)
        if extra:
            raise InputError(f"query {', '.join(extra)} needs shield=true", 400)
        return None
    return road_from(query, n, "query")
