"""The tile grid of the paper, section 3.2, built from plain lists of vehicles.

One builder serves our batched simulator (:func:`build_grids`, many scenes at once) and SUMO's
bridge (:func:`build_grid`, one scene), so both hand the policy exactly the same picture.
"""

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from agent.contract.config import GridSpec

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
    the arrays), 0 if it is free road and -1 if there is no road: rows beyond the outermost lanes,
    and wherever ``road_mask`` (N, 3, 175, True = road) says so, e.g. at a lane drop.
    """
    n = ego_lane.shape[0]
    rows, tiles = spec.shape
    grids = np.zeros((n, rows, tiles), dtype=np.float32)
    lanes_of_rows = ego_lane[:, None] + 1 - np.arange(rows)[None, :]  # (N, rows)
    n_lanes_arr = np.broadcast_to(np.asarray(n_lanes), (n,))
    on_road_row = (lanes_of_rows >= 0) & (lanes_of_rows < n_lanes_arr[:, None])

    # Other vehicles first, then the ego, so the ego's own tiles always show the ego.
    all_lane = np.concatenate([veh_lane, ego_lane[:, None]], axis=1)
    all_front = np.concatenate([veh_front_m, ego_front_m[:, None]], axis=1)
    all_len = np.concatenate([veh_length_m, np.full((n, 1), ego_length_m)], axis=1)
    all_speed = np.concatenate([veh_speed_mps, ego_speed_mps[:, None]], axis=1)
    all_valid = np.concatenate([veh_valid, np.ones((n, 1), dtype=bool)], axis=1)

    row = ego_lane[:, None] + 1 - all_lane
    rel_front = (all_front - ego_front_m[:, None] + spec.behind_m) / spec.tile_m
    rel_rear = rel_front - all_len / spec.tile_m
    first = np.floor(rel_rear).astype(np.int64)
    last = np.ceil(rel_front).astype(np.int64) - 1
    keep = all_valid & (row >= 0) & (row < rows) & (last >= 0) & (first < tiles)
    if keep.any():
        idx_n, idx_m = np.nonzero(keep)
        first, last = first[idx_n, idx_m], last[idx_n, idx_m]
        row_k, speed_k = row[idx_n, idx_m], all_speed[idx_n, idx_m].astype(np.float32)
        width = int((last - first).max()) + 1
        base = (idx_n * rows + row_k) * tiles
        flat = grids.reshape(-1)
        for k in range(width):
            j = first + k
            ok = (j <= last) & (j >= 0) & (j < tiles)
            flat[base[ok] + j[ok]] = speed_k[ok]

    grids[~on_road_row] = spec.off_road_value
    if road_mask is not None:
        grids[~road_mask] = spec.off_road_value
    return grids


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
