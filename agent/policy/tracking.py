"""The supervisor's tracker: what earlier grids tell of the vehicles in this one.

Our simulator's traffic keeps its speed, so each vehicle of the last grid is exactly where it
was predicted to be one step on. That helps twice:

- **precision**: a 1 m tile leaves a front anywhere in a metre; intersecting that with the
  prediction from the grids before narrows it (to nothing, usually, after a few steps), so the
  next grid does not show a vehicle a tile nearer than the plan assumed;
- **hidden vehicles**: the grid paints one speed per tile, so where two vehicles of a lane
  overlap (the manual vehicles never interact and drive through one another) the one painted
  last hides the other; a predicted vehicle that did not reappear although the tiles where it
  must be are occupied is kept, as a *ghost*.

Vehicles are rows of (grid row, rear, front, speed), positions in metres relative to the ego's
front, extents that contain the vehicle (:func:`agent.policy.shield.sensed_vehicles`).
"""

from dataclasses import replace

import numpy as np

from agent.contract import DrivingConfig
from agent.contract.actions import step_lane_delta
from agent.contract.feasible import front_tile
from agent.contract.sensing import SensedScene, front_span

_DEFAULT = DrivingConfig()
#: A predicted and a sensed vehicle are the same if their speeds agree to this (m/s; a grid
#: carries speeds exactly, as float32) and their extents overlap by a vehicle length, less this.
SPEED_MATCH_MPS = 1e-3
OVERLAP_SLACK_M = 1e-6


def ego_moved_m(speed_before: float, speed_now: float, dt: float) -> float:
    """How far the ego went in a step of ``dt`` from one speed to the other: both simulators
    hold its acceleration for the step (our simulator's ``step``), so the mean of the two."""
    return 0.5 * (speed_before + speed_now) * dt


def carry_forward(
    vehicles: np.ndarray, action: int, ego_speed_before: float, ego_speed_now: float, dt: float
) -> np.ndarray:
    """Where last step's vehicles are now, seen from the ego after its ``action``: each at its
    own speed, the ego at its constant acceleration, rows shifted by the ego's lane change."""
    out = np.array(vehicles, dtype=np.float64).reshape(-1, 4)
    delta = int(step_lane_delta([action])[0])
    ego_moved = ego_moved_m(ego_speed_before, ego_speed_now, dt)
    out[:, 0] += delta  # the ego went left (+1): what was on its left is now in its row
    out[:, 1:3] += out[:, 3:4] * dt - ego_moved
    return out[(out[:, 0] >= 0) & (out[:, 0] <= 2)]


def track(
    sensed: np.ndarray,
    predicted: np.ndarray,
    grid: np.ndarray,
    driving: DrivingConfig = _DEFAULT,
) -> np.ndarray:
    """The sensed vehicles, each narrowed to its prediction where one matches it, plus the
    predicted ones that are hidden: unmatched, inside the window, on another's paint."""
    spec = driving.grid
    length = driving.vehicle_length_m
    g = np.asarray(grid).reshape(spec.rows, spec.tiles)
    front = front_tile(driving)
    out = sensed.copy()
    matched = np.zeros(len(sensed), dtype=bool)
    ghosts = []
    for row, rear, fr, speed in predicted:
        rears, fronts = np.maximum(out[:, 1], rear), np.minimum(out[:, 2], fr)
        same = (
            (out[:, 0] == row)
            & (np.abs(out[:, 3] - speed) < SPEED_MATCH_MPS)
            & (fronts - rears >= length - OVERLAP_SLACK_M)
            & ~matched
        )
        if same.any():
            k = int(np.argmax(np.where(same, fronts - rears, -np.inf)))
            out[k, 1], out[k, 2] = rears[k], fronts[k]
            matched[k] = True
            continue
        if rear < -spec.behind_m + spec.tile_m or fr > spec.ahead_m - spec.tile_m:
            continue  # at or beyond the window's edge: it may simply have left it
        # Wherever in [rear, fr] it lies, it covers [fr - length, rear + length]: hidden if
        # another's paint covers all of that.
        j0 = int(np.floor((fr - length) / spec.tile_m)) + front
        j1 = int(np.ceil((rear + length) / spec.tile_m)) + front
        if j1 > j0 and np.all(g[int(row), max(j0, 0) : min(j1, spec.tiles)] > 0):
            ghosts.append((row, rear, fr, speed))
    if not ghosts:
        return out
    return np.vstack([out, np.array(ghosts, dtype=np.float64)])


class SceneTracker:
    """The list sensor's vehicles, tracked: where each front truly lies, narrowed scene by
    scene. A sensor of error bound e places a front anywhere in shown / (1 +- e)
    (:func:`~agent.contract.sensing.front_span`), afresh each second (Table 2's noise is drawn
    anew every step). Where the others keep their speed, last step's span of a vehicle, carried
    forward at its speed and seen from the ego after its own move, holds it too, so the two
    intersect: after a few seconds a front is known to a fraction of the bound. The plan of the
    lane ahead (:func:`agent.sim.dp.clear_actions`) then needs a path clear of that, not of
    every place one noisy reading allows.

    A vehicle is last step's if it is in the same lane, at exactly the same speed (the list
    carries speeds exactly: a tolerance let a car entering the window pass for one of nearly
    its speed leaving it, and take its bounds) and the spans overlap, and no other is. The
    state is per slot of the env (:meth:`start` clears it); a client of the service tracks for
    it (:class:`agent.policy.remote.ServicePolicy`), since the service keeps no state between
    requests."""

    def __init__(self, step_s: float) -> None:
        self.step_s = step_s
        #: Per slot: last step's (lanes, speeds, nearest, farthest) and the ego's speed.
        self._last: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float] | None] = []

    def start(self, slots: np.ndarray) -> None:
        """A new episode in each of ``slots`` (bool mask): nothing is known of its vehicles."""
        slots = np.asarray(slots, dtype=bool)
        self._grow(len(slots))
        for i in np.flatnonzero(slots):
            self._last[i] = None

    def narrow(self, scene: SensedScene, error: np.ndarray, keep_speed: np.ndarray) -> SensedScene:
        """``scene`` with each front's bounds (``front_lo_m``, ``front_hi_m``): the sensor's
        (``error``, per slot), intersected with the last step's where the slot's others keep
        their speed (``keep_speed``); where they do not, the sensor's alone."""
        n = len(scene.ego_lane)
        self._grow(n)
        lo, hi = np.zeros_like(scene.front_m, float), np.zeros_like(scene.front_m, float)
        for i in range(n):
            lo[i], hi[i] = front_span(scene.front_m[i], float(error[i]))
            known = np.flatnonzero(scene.sensed[i])
            last = self._last[i]
            if last is not None and keep_speed[i]:
                self._intersect(scene, i, known, lo[i], hi[i], last)
            ego = float(scene.ego_speed_mps[i])
            self._last[i] = (
                scene.lane[i][known],
                scene.speed_mps[i][known],
                lo[i][known],
                hi[i][known],
                ego,
            )
        return replace(scene, front_lo_m=lo, front_hi_m=hi)

    def _intersect(
        self,
        scene: SensedScene,
        i: int,
        known: np.ndarray,
        lo: np.ndarray,
        hi: np.ndarray,
        last: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float],
    ) -> None:
        """Narrow slot ``i``'s bounds ``lo``/``hi`` (in place) by last step's, carried on."""
        lanes, speeds, lo0, hi0, ego_before = last
        if not len(lanes) or not len(known):
            return  # nothing to carry forward, or nothing sensed now
        ego_moved = ego_moved_m(ego_before, float(scene.ego_speed_mps[i]), self.step_s)
        carried_lo = lo0 + speeds * self.step_s - ego_moved
        carried_hi = hi0 + speeds * self.step_s - ego_moved
        now_lo, now_hi = lo[known], hi[known]
        same = (
            (scene.lane[i, known][:, None] == lanes[None])
            & (scene.speed_mps[i, known][:, None] == speeds[None])  # the list's, exact
            & (
                np.maximum(carried_lo[None], now_lo[:, None])
                <= np.minimum(carried_hi[None], now_hi[:, None])
            )
        )
        k = np.argmax(same, axis=1)
        # one match each way: where two are alike at once, which is which is not known
        one = (same.sum(axis=1) == 1) & (same.sum(axis=0)[k] == 1)
        lo[known[one]] = np.maximum(now_lo[one], carried_lo[k[one]])
        hi[known[one]] = np.minimum(now_hi[one], carried_hi[k[one]])

    def _grow(self, n: int) -> None:
        self._last += [None] * (n - len(self._last))
