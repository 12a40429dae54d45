"""The tile grid of the paper, section 3.2, built from plain lists of vehicles.

One builder serves our batched simulator (:func:`build_grids`, many scenes at once) and SUMO's
bridge (:func:`build_grid`, one scene), so both hand the policy exactly the same picture.
"""

from collections.abc import Sequence
from typing import NamedTuple

import numba
import numpy as np

from agent.contract.config import GridSpec
from agent.jitcache import tie_to_imports

DEFAULT_SPEC = GridSpec()


class VehicleView(NamedTuple):
    """A vehicle as the ego senses it: positions in metres along the ego's route."""

    lane: int
    front_m: float
    length_m: float
    speed_mps: float


def build_grids(
    ego_lane: np.ndarray,
    ego_front_m: np.ndarray,
    ego_speed_mps: np.ndarray,
    ego_length_m: float,
    veh_lane: np.ndarray,
    veh_front_m: np.ndarray,
    veh_length_m: np.ndarray,
    veh_speed_mps: np.ndarray,
    veh_valid: np.ndarray,
    n_lanes: int | np.ndarray = 3,
    road_mask: np.ndarray | None = None,
    spec: GridSpec = DEFAULT_SPEC,
) -> np.ndarray:
    """Tile grids for N scenes with up to M other vehicles each, shape (N, 3, 175), float32.

    Lanes are SUMO's (0 = rightmost); row 0 of the grid is the lane left of the ego (ego + 1).
    A tile gets the speed of the vehicle covering part of it (where two overlap, the one later in
    the arrays; a stopped one ``spec.stopped_value``), 0 if it is free road and -1 if there is
    no road: rows beyond the outermost lanes,
    and wherever ``road_mask`` (N, 3, 175, True = road) says so, e.g. at a lane drop. The
    painting is one compiled loop (numba): the builder runs once per step of every environment.
    """
    n = ego_lane.shape[0]
    rows, tiles = spec.shape
    grids = np.zeros((n, rows, tiles), dtype=np.float32)
    lanes_of_rows = ego_lane[:, None] + 1 - np.arange(rows)[None, :]  # (N, rows)
    n_lanes_arr = np.broadcast_to(np.asarray(n_lanes), (n,))
    on_road_row = (lanes_of_rows >= 0) & (lanes_of_rows < n_lanes_arr[:, None])
    _rasterize(
        grids,
        np.ascontiguousarray(ego_lane, dtype=np.int64),
        np.ascontiguousarray(ego_front_m, dtype=np.float64),
        np.ascontiguousarray(ego_speed_mps, dtype=np.float64),
        float(ego_length_m),
        np.ascontiguousarray(veh_lane, dtype=np.int64),
        np.ascontiguousarray(veh_front_m, dtype=np.float64),
        np.ascontiguousarray(veh_length_m, dtype=np.float64),
        np.ascontiguousarray(veh_speed_mps, dtype=np.float64),
        np.ascontiguousarray(veh_valid, dtype=np.bool_),
        float(spec.behind_m),
        float(spec.tile_m),
        float(spec.stopped_value),
    )
    grids[~on_road_row] = spec.off_road_value
    if road_mask is not None:
        grids[~road_mask] = spec.off_road_value
    return grids


@numba.njit(cache=True, nogil=True)
def _paint(grids, n, row, front, length, speed, ego_front, behind, tile) -> None:
    """Give the tiles beneath one vehicle its speed: those its [rear, front] overlaps."""
    tiles = grids.shape[2]
    rel_front = (front - ego_front + behind) / tile
    first = int(np.floor(rel_front - length / tile))
    last = int(np.ceil(rel_front)) - 1
    for j in range(max(first, 0), min(last, tiles - 1) + 1):
        grids[n, row, j] = speed


@numba.njit(cache=True, nogil=True)
def _rasterize(
    grids,
    ego_lane,
    ego_front,
    ego_speed,
    ego_length,
    veh_lane,
    veh_front,
    veh_length,
    veh_speed,
    veh_valid,
    behind,
    tile,
    stopped,
) -> None:
    """All scenes in one compiled loop: others in array order (a stopped one paints
    ``stopped``, not free road's 0), then the ego on top."""
    rows = grids.shape[1]
    for n in range(grids.shape[0]):
        for m in range(veh_lane.shape[1]):
            row = ego_lane[n] + 1 - veh_lane[n, m]
            if veh_valid[n, m] and 0 <= row < rows:
                _paint(
                    grids,
                    n,
                    row,
                    veh_front[n, m],
                    veh_length[n, m],
                    max(veh_speed[n, m], stopped),
                    ego_front[n],
                    behind,
                    tile,
                )
        _paint(grids, n, 1, ego_front[n], ego_length, ego_speed[n], ego_front[n], behind, tile)


def build_grid(
    ego_lane: int,
    ego_front_m: float,
    ego_speed_mps: float,
    vehicles: Sequence[VehicleView],
    n_lanes: int = 3,
    ego_length_m: float = 5.0,
    road_mask: np.ndarray | None = None,
    spec: GridSpec = DEFAULT_SPEC,
) -> np.ndarray:
    """The tile grid (3, 175) of one scene; see :func:`build_grids`."""
    m = len(vehicles)
    arr = np.array([tuple(v) for v in vehicles], dtype=np.float64).reshape(m, 4)
    return build_grids(
        ego_lane=np.array([ego_lane]),
        ego_front_m=np.array([float(ego_front_m)]),
        ego_speed_mps=np.array([float(ego_speed_mps)]),
        ego_length_m=ego_length_m,
        veh_lane=arr[None, :, 0].astype(np.int64),
        veh_front_m=arr[None, :, 1],
        veh_length_m=arr[None, :, 2],
        veh_speed_mps=arr[None, :, 3],
        veh_valid=np.ones((1, m), dtype=bool),
        n_lanes=n_lanes,
        road_mask=None if road_mask is None else road_mask[None],
        spec=spec,
    )[0]


tie_to_imports(__name__)  # renew the cached code when what it imports changes
