"""What crosses the wire between a client and the service, defined once: the grid (its shape,
its values' range, float32 bytes) and the road's context (:class:`agent.contract.road.
RoadContext`) as ``/v1/act`` query values or v2 ``parameters``. The client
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
from agent.contract.config import GridSpec
from agent.contract.road import RoadContext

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
