"""What crosses the wire between a client and the service, defined once: the grid (its shape,
its values' range, float32 bytes), the road's context (:class:`agent.contract.road.
RoadContext`) as ``/v1/act`` query values or v2 ``parameters``, and the list sensor's scene
(:class:`agent.contract.sensing.SensedScene`, for the supervisor's plan of the lane ahead) as
one JSON object, a query value's text or a v2 parameter. The client
(:mod:`agent.policy.remote`) writes them, the service (:mod:`service.grids`,
:mod:`service.fastjson`, :mod:`service.shielding`) reads them.
"""

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from agent.contract.actions import ACTION_NAMES
from agent.contract.config import DrivingConfig, GridSpec
from agent.contract.road import RoadContext
from agent.contract.sensing import SensedScene

SPEC = GridSpec()
ROWS, TILES = SPEC.shape
#: Values per grid, flat.
SIZE = SPEC.size
#: The range every tile's value lies in: off the road ... the fastest speed.
LOW, HIGH = float(SPEC.off_road_value), float(SPEC.max_value)
#: A grid as little-endian float32, the binary body's unit.
BYTES_PER_GRID = SIZE * 4


class WireError(ValueError):
    """A context value on the wire out of its range, or of the wrong kind: the client's to fix."""


@dataclass(frozen=True)
class WireNumber:
    """One of the context's numbers on the wire: its range (a value outside it is refused,
    naming it) and what it says, for the service's documentation."""

    low: float
    high: float = math.inf  # exclusive, unless ``at_most``
    above: bool = False  # the value must exceed ``low``, not merely reach it
    whole: bool = False  # a lane change: -1, 0 or 1, written as an integer
    text: str = ""
    at_most: bool = False  # the value may reach ``high``
    json_only: bool = False  # a JSON number, not text (a scene's numbers)

    def check(self, raw: Any, key: str, where: str) -> float:
        """``raw`` (query text or a JSON number) as a float in range; a :class:`WireError`
        naming the field, the value as the client wrote it and the range, else."""
        try:
            if isinstance(raw, bool) or (self.json_only and isinstance(raw, str)):
                raise ValueError
            value = float(raw)
        except (TypeError, ValueError, OverflowError):
            value = math.nan
        if self.whole:
            if value not in (-1.0, 0.0, 1.0):
                raise WireError(f"{where} {key} is {_show(raw)}; it must be -1, 0 or 1")
            return value
        below = value <= self.high if self.at_most else value < self.high
        inside = (value > self.low if self.above else value >= self.low) and below
        if not (math.isfinite(value) and inside):
            bound = f"{'above' if self.above else 'at least'} {self.low:g}" + (
                f" and {'at most' if self.at_most else 'below'} {self.high:g}"
                if math.isfinite(self.high)
                else ""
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
#: The list sensor's scene on the wire (:func:`scene_to_wire`).
SCENE = "scene"
#: Every field of the wire format.
WIRE_FIELDS = (*WIRE, FEASIBLE, SCENE)
#: The most vehicles a scene on the wire may list, lanes its road may have, and metres a front
#: may lie from the ego's: bounds on what one request may ask the plan to search.
MAX_SCENE_VEHICLES, MAX_SCENE_LANES, MAX_SCENE_FRONT_M = 300, 8, 1000.0
_DRIVING = DrivingConfig()
#: A scene's numbers on the wire, each a JSON number: the ego's speed at most the contract's
#: top speed, a vehicle's speed at most the grid's, fronts and lengths within the bound above.
_SCENE_NUMBERS = {
    "ego_speed_mps": WireNumber(0.0, _DRIVING.max_speed_mps, at_most=True, json_only=True),
    "front_m": WireNumber(-MAX_SCENE_FRONT_M, MAX_SCENE_FRONT_M, at_most=True, json_only=True),
    "speed_mps": WireNumber(0.0, HIGH, at_most=True, json_only=True),
    "length_m": WireNumber(0.0, MAX_SCENE_FRONT_M, above=True, at_most=True, json_only=True),
}
#: A tracker's bounds of a front: wider than the fronts' bound, as a front shown near it may
#: lie up to shown / (1 - error) away, for any error bound the road allows (below 1).
MAX_SCENE_BOUND_M = 1000 * MAX_SCENE_FRONT_M
_SCENE_NUMBERS["front_lo_m"] = _SCENE_NUMBERS["front_hi_m"] = WireNumber(
    -MAX_SCENE_BOUND_M, MAX_SCENE_BOUND_M, at_most=True, json_only=True
)
#: A vehicle on the wire: these, or these and where its front truly lies (a tracker's bounds).
_VEHICLE = ("lane", "front_m", "speed_mps", "length_m")
_BOUNDED = (*_VEHICLE, "front_lo_m", "front_hi_m")
_N = len(ACTION_NAMES)
#: What :func:`to_wire` leaves out: the values of an open road.
_OPEN_ROAD = RoadContext.open_road(1)


def to_wire(road: RoadContext, i: int) -> dict[str, str]:
    """Scene ``i``'s context as query values: only those that differ from an open road (what
    :func:`from_wire` reads back as the same context)."""
    out = {}
    for key, spec in WIRE.items():
        value = float(getattr(road, key)[i])
        default = float(getattr(_OPEN_ROAD, key)[0])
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
    mask = _feasible(values.get(FEASIBLE), n, where)
    return replace(RoadContext.open_road(n), **fields, action_mask=mask)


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


def scene_to_wire(scene: SensedScene, i: int) -> str:
    """Scene ``i`` as the JSON text :func:`scene_from_wire` reads back exactly: the ego's lane,
    speed, the road's lanes and the decisions left, and each sensed vehicle as ``[lane, front_m,
    speed_mps, length_m]`` (SUMO's lane numbers; fronts relative to the ego's), followed by
    ``front_lo_m, front_hi_m`` where the scene bounds the fronts (a tracker's)."""
    known = scene.sensed[i]
    columns = [scene.lane[i], scene.front_m[i], scene.speed_mps[i], scene.length_m[i]]
    if scene.front_lo_m is not None and scene.front_hi_m is not None:
        columns += [scene.front_lo_m[i], scene.front_hi_m[i]]
    vehicles = np.stack([c[known] for c in columns], axis=1)
    document = {
        "ego_lane": int(scene.ego_lane[i]),
        "ego_speed_mps": float(scene.ego_speed_mps[i]),
        "n_lanes": int(scene.n_lanes[i]),
        "steps_left": int(scene.steps_left[i]),
        "vehicles": [[int(v[0]), *(float(x) for x in v[1:])] for v in vehicles],
    }
    return json.dumps(document, separators=(",", ":"))


def scene_from_wire(raw: Any, n: int, where: str) -> SensedScene:
    """The scene that ``raw`` (query text holding a JSON object, or a v2 parameter's object)
    gives the request's one grid (``n``: how many it has); a :class:`WireError` naming what is
    wrong. The decisions left are at most the contract's episode, the ego's speed at most its
    top speed, so that the plan's search stays the size the contract gives it."""
    key, number = f"{where} {SCENE}", _SCENE_NUMBERS
    if n != 1:
        raise WireError(f"{key} describes one grid; the request has {n}: send one per request")
    if isinstance(raw, str):
        try:
            raw = json.loads(raw)
        except ValueError:
            raise WireError(f"{key} is {_show(raw)}; it must be a JSON object") from None
    if not isinstance(raw, dict):
        raise WireError(f"{key} is {_show(raw)}; it must be a JSON object")
    fields = {"ego_lane", "ego_speed_mps", "n_lanes", "steps_left", "vehicles"}
    if set(raw) != fields:
        missing, extra = sorted(fields - set(raw)), sorted(set(raw) - fields)
        raise WireError(
            f"{key} must have exactly {sorted(fields)}; missing {missing}, extra {extra}"
        )
    n_lanes = _whole(raw["n_lanes"], f"{key}.n_lanes", 1, MAX_SCENE_LANES)
    ego_lane = _whole(raw["ego_lane"], f"{key}.ego_lane", 0, n_lanes - 1)
    steps_left = _whole(raw["steps_left"], f"{key}.steps_left", 1, _DRIVING.horizon_steps)
    ego_speed = number["ego_speed_mps"].check(raw["ego_speed_mps"], f"{SCENE}.ego_speed_mps", where)
    vehicles = raw["vehicles"]
    if not isinstance(vehicles, list) or len(vehicles) > MAX_SCENE_VEHICLES:
        raise WireError(
            f"{key}.vehicles is {_show(vehicles)}; it must be a list of at most "
            f"{MAX_SCENE_VEHICLES} vehicles"
        )
    rows = []
    first = vehicles[0] if vehicles else None
    form = _BOUNDED if isinstance(first, list) and len(first) == len(_BOUNDED) else _VEHICLE
    for j, v in enumerate(vehicles):
        at = f"{SCENE}.vehicles[{j}]"
        if not isinstance(v, list) or len(v) != len(form):
            raise WireError(
                f"{where} {at} is {_show(v)}; it must be [{', '.join(form)}]"
                + (" as the first vehicle is" if j else "")
            )
        lane = _whole(v[0], f"{where} {at} lane", 0, n_lanes - 1)
        values = zip(form[1:], v[1:], strict=True)
        rows.append((lane, *(number[f].check(x, f"{at} {f}", where) for f, x in values)))
        if form is _BOUNDED and rows[-1][4] > rows[-1][5]:
            raise WireError(f"{where} {at} has front_lo_m {v[4]} above front_hi_m {v[5]}")
    table = np.array(rows, dtype=np.float64).reshape(1, -1, len(form))  # one grid's
    bounded = form is _BOUNDED
    return SensedScene(
        ego_lane=np.array([ego_lane]),
        ego_speed_mps=np.array([ego_speed]),
        n_lanes=np.array([n_lanes]),
        steps_left=np.array([steps_left]),
        lane=table[:, :, 0].astype(np.int64),
        front_m=table[:, :, 1],
        speed_mps=table[:, :, 2],
        length_m=table[:, :, 3],
        sensed=np.ones(table.shape[:2], dtype=bool),
        front_lo_m=table[:, :, 4] if bounded else None,
        front_hi_m=table[:, :, 5] if bounded else None,
    )


def _whole(raw: Any, key: str, low: int, high: int) -> int:
    if isinstance(raw, bool) or not isinstance(raw, int) or not low <= raw <= high:
        raise WireError(f"{key} is {_show(raw)}; it must be a whole number {low} to {high}")
    return raw
