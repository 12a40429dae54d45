"""The ``shield`` switch: rl-shield's supervisor (:mod:`agent.policy.shield`) over a served model.

The supervisor needs what a simulator knows beyond the grid (:class:`agent.contract.road.
RoadContext`); a request sends it, for all its grids, as ``/v1/act`` query values or v2
``parameters`` of the same names, in the contract's wire format (:data:`agent.contract.wire.
WIRE`, which :class:`agent.policy.remote.ServicePolicy` writes):

- ``speed_limit_mps``: the lowest limit ahead within the ego's reach (default: none);
- ``others_decel_mps2``: how hard the others may brake (default: they keep their speed, as in
  our simulator; SUMO's bridge sends its drivers' 4.5);
- ``leaders_decel_mps2``: how hard a vehicle ahead may brake (default: ``others_decel_mps2``;
  SUMO's bridge sends its drivers' emergency brake, 9);
- ``others_accel_mps2``: how hard a follower may accelerate during its reaction time (default
  0; SUMO's bridge sends its drivers' 2.6);
- ``position_error``: the sensor's error bound, a fraction of distance (default 0);
- ``recent_lane_change``: the supervisor's state, which the client keeps: the ego's last lane
  change, 1 (left), -1 (right) or 0 (none; default), which a smooth supervisor does not reverse
  within its ``reversal_s`` (the service's setting) unless safety needs it;
- ``lane_change_age_s``: the same state: seconds since that change began (default: none; a
  change without an age counts as recent);
- ``feasible``: the env's 7 feasible actions (in SUMO: lanes that lead along the route), as
  seven 0/1 (v1: ``1111111``; v2: a list of booleans); default: the grid's own rule.
- ``scene``: the list sensor's scene of the grid (:class:`agent.contract.sensing.SensedScene`,
  :func:`agent.contract.wire.scene_to_wire`), one JSON object (v1: its text): ``ego_lane``,
  ``ego_speed_mps``, ``n_lanes``, ``steps_left`` and ``vehicles``, each ``[lane, front_m,
  speed_mps, length_m]``, or with ``front_lo_m, front_hi_m`` after them, where a tracker
  bounds the front (``ServicePolicy`` sends its :class:`agent.policy.tracking.SceneTracker`'s;
  without them the sensor's error bound about ``front_m``). Where the others keep their
  speed, the supervisor plans the lane ahead over it to the episode's end (``plan_ahead``),
  as in-process in our simulator; without it, it plans over the grid alone. It describes one
  grid: its request holds one.

The supervisor's settings are the service's (``Settings.shield``). The service keeps no state
between requests: the client tracks the scene for it, but it has no tracker of the grid's
vehicles, so a vehicle our simulator hides under another's paint is seen only by the in-process
supervisor (docs/shield.md).
"""

from collections.abc import Mapping
from typing import Any

from agent.contract.road import RoadContext
from agent.contract.sensing import SensedScene
from agent.contract.wire import (
    FEASIBLE,
    SCENE,
    WIRE,
    WIRE_FIELDS,
    WireError,
    from_wire,
    scene_from_wire,
)
from service.grids import InputError


def road_from(values: Mapping[str, Any], n: int, where: str) -> RoadContext:
    """The context that ``values`` (query values as text, or v2 parameters) give ``n`` grids;
    a value out of its range is a 400 that names it."""
    try:
        return from_wire(values, n, where)
    except WireError as exc:
        raise InputError(str(exc), 400) from None


def scene_from(values: Mapping[str, Any], n: int, where: str) -> SensedScene | None:
    """The scene ``values`` send for ``n`` grids (None: none); a malformed one is a 400 that
    names what is wrong."""
    if SCENE not in values:
        return None
    try:
        return scene_from_wire(values[SCENE], n, where)
    except WireError as exc:
        raise InputError(str(exc), 400) from None


def asks_for_road(values: Mapping[str, Any]) -> list[str]:
    """The road fields a request carries (they need ``shield``)."""
    return [key for key in WIRE_FIELDS if key in values]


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
            "schema": {"type": "number"},
            "description": f"with shield=true: {spec.text}",
        }
        for key, spec in WIRE.items()
    ),
    {
        "name": FEASIBLE,
        "in": "query",
        "required": False,
        "schema": {"type": "string"},
        "description": "with shield=true: the env's feasible actions, 7 characters 0/1 in "
        "action order",
    },
    {
        "name": SCENE,
        "in": "query",
        "required": False,
        "schema": {"type": "string"},
        "description": "with shield=true: the list sensor's scene, a JSON object (ego_lane, "
        "ego_speed_mps, n_lanes, steps_left, vehicles: [lane, front_m, speed_mps, length_m], "
        "or with front_lo_m, front_hi_m after them, a tracker's bounds of the front) for the "
        "supervisor's plan of the lane ahead (docs/shield.md)",
    },
]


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
