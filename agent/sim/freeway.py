"""Our simulator, natively batched: N scenarios advance in one set of numpy array operations.

Manual vehicles drive at constant speed in their entry lane (x = v (t - t_entry)) and never
interact; only the ego's collisions count. The ego holds the chosen acceleration for the whole
step, so its path within a step is a parabola and collisions are found in continuous time: an
obstacle cannot pass through the ego between two samples.
"""

from dataclasses import dataclass, field

import numba
import numpy as np

from agent.contract import (
    DrivingConfig,
    RewardTerms,
    build_grids,
    step_reward,
)
from agent.contract.actions import step_acceleration, step_lane_delta
from agent.contract.blame import RSS, CollisionClass, safe_distance
from agent.contract.collision import meets, step_range
from agent.contract.feasible import applied_actions, feasible_mask
from agent.contract.sensing import SensedScene, in_window
from agent.contract.stats import EpisodeStats
from agent.contract.streams import Stream
from agent.jitcache import tie_to_imports
from agent.sim.scenario import Scenario, TrafficConfig, draw_scenario, episode_rng, n_manual

#: RSS's parameters as the compiled collision count takes them.
_RSS_ARRAY = np.array(
    [
        RSS.ego_response_s,
        RSS.other_response_s,
        RSS.max_accel_mps2,
        RSS.min_brake_mps2,
        RSS.max_brake_mps2,
    ]
)


@dataclass
class StepResult:
    obs: np.ndarray  # (N, 525) float32 grids of the new state
    reward: np.ndarray  # (N,)
    terminated: np.ndarray  # (N,) a collision ended the episode
    truncated: np.ndarray  # (N,) the horizon ended it
    terms: RewardTerms
    applied: np.ndarray  # (N,) the action actually carried out (infeasible ones become keep)


@dataclass
class FreewayBatch:
    """N scenarios of our simulator. Call :meth:`load` with scenarios, then :meth:`step`."""

    n: int
    traffic: TrafficConfig = field(default_factory=TrafficConfig)
    cfg: DrivingConfig = field(default_factory=DrivingConfig)
    #: The scenario stream :meth:`load_seeded` draws from (:mod:`agent.contract.streams`).
    stream: Stream = Stream.TRAIN

    def __post_init__(self) -> None:
        self.m = n_manual(self.traffic, self.cfg.horizon_steps * self.cfg.step_s)
        self.veh_lane = np.zeros((self.n, self.m), dtype=np.int64)
        self.veh_speed = np.zeros((self.n, self.m))
        self.veh_t0 = np.zeros((self.n, self.m))
        self.veh_length = np.full((self.n, self.m), self.cfg.vehicle_length_m)
        self.ego_lane = np.zeros(self.n, dtype=np.int64)
        self.ego_x = np.zeros(self.n)
        self.ego_v = np.zeros(self.n)
        self.t = np.zeros(self.n)  # seconds since the ego entered
        #: When the ego's last lane change began, and its front and speed then (blame).
        self.change_t = np.full(self.n, -np.inf)
        self.change_x = np.zeros(self.n)
        self.change_v = np.zeros(self.n)
        self.stats = EpisodeStats.zeros(self.n)
        self.noise_rngs: list[np.random.Generator | None] = [None] * self.n
        #: The fronts the last grid of each scene showed (the sensor's error applied): the
        #: list sensor (:meth:`scene`) reports the same.
        self.shown_front = np.zeros((self.n, self.m))

    # -- scenarios -------------------------------------------------------------------------
    def load(self, idx: np.ndarray | list[int], scenarios: list[Scenario], noise_rngs=None) -> None:
        """Start the scenarios in slots ``idx`` at their t = 0."""
        idx = np.asarray(idx, dtype=np.int64)
        for k, (i, sc) in enumerate(zip(idx, scenarios, strict=True)):
            self.veh_lane[i] = sc.lanes
            self.veh_speed[i] = sc.speeds_mps
            self.veh_t0[i] = sc.entry_times_s
            self.ego_lane[i] = sc.ego_lane
            self.ego_v[i] = sc.ego_speed_mps
            self.noise_rngs[i] = None if noise_rngs is None else noise_rngs[k]
        self.ego_x[idx] = 0.0
        self.t[idx] = 0.0
        self.shown_front[idx] = np.nan  # until their first grid (observe)
        self.change_t[idx] = -np.inf
        mask = np.zeros(self.n, dtype=bool)
        mask[idx] = True
        self.stats.reset(mask)

    def load_seeded(self, idx, seed: int, episodes) -> list[Scenario]:
        """Load episode ``episodes[k]`` of ``seed`` (this batch's stream) into slot ``idx[k]``."""
        horizon = self.cfg.horizon_steps * self.cfg.step_s
        rngs = [episode_rng(seed, e, 0, self.stream) for e in episodes]
        scenarios = [draw_scenario(rng, self.traffic, horizon) for rng in rngs]
        noise = None
        if self.traffic.noise > 0:
            noise = [episode_rng(seed, e, 1, self.stream) for e in episodes]
        self.load(idx, scenarios, noise)
        return scenarios

    # -- state -----------------------------------------------------------------------------
    def positions(self, t: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Front positions (N, M) of the manual vehicles at time ``t`` and which exist yet."""
        t = self.t if t is None else t
        age = t[:, None] - self.veh_t0
        return self.veh_speed * age, age >= 0

    def observe(
        self,
        positions: tuple[np.ndarray, np.ndarray] | None = None,
        slots: np.ndarray | None = None,
    ) -> np.ndarray:
        """The tile grids (N, 525), or of ``slots`` only, noise applied when it is on.

        :param positions: :meth:`positions` at the current time, if the caller has them already.
        :param slots: just these scenes (e.g. the ones an autoreset just reloaded).
        """
        x, exists = self.positions() if positions is None else positions
        sel = slice(None) if slots is None else np.asarray(slots)
        x, exists = x[sel], exists[sel]
        ego_x = self.ego_x[sel]
        if self.traffic.noise > 0:
            rngs = np.asarray(self.noise_rngs, dtype=object)[sel]
            err = np.zeros_like(x)
            for i, rng in enumerate(rngs):
                if rng is not None:
                    err[i] = rng.uniform(-self.traffic.noise, self.traffic.noise, size=self.m)
            x = x + err * (x - ego_x[:, None])
        self.shown_front[sel] = x
        grids = build_grids(
            ego_lane=self.ego_lane[sel],
            ego_front_m=ego_x,
            ego_speed_mps=self.ego_v[sel],
            ego_length_m=self.cfg.vehicle_length_m,
            veh_lane=self.veh_lane[sel],
            veh_front_m=x,
            veh_length_m=self.veh_length[sel],
            veh_speed_mps=self.veh_speed[sel],
            veh_valid=exists,
            n_lanes=self.traffic.n_lanes,
            spec=self.cfg.grid,
        )
        return grids.reshape(len(ego_x), -1)

    def steps_left(self) -> np.ndarray:
        """(N,) decisions left in each scene's episode."""
        return self.cfg.horizon_steps - np.rint(self.t / self.cfg.step_s).astype(np.int64)

    def scene(self) -> SensedScene:
        """The list sensor now (:class:`~agent.contract.sensing.SensedScene`): the vehicles the
        last grids' window holds in every lane, where those grids showed them."""
        cfg = self.cfg
        if np.isnan(self.shown_front).any():
            raise RuntimeError("scene() of a scenario no grid has shown yet: observe() first")
        _, exists = self.positions()
        rel = self.shown_front - self.ego_x[:, None]
        sensed = exists & in_window(rel, self.veh_length, cfg.grid.ahead_m, cfg.grid.behind_m)
        return SensedScene(
            ego_lane=self.ego_lane.copy(),
            ego_speed_mps=self.ego_v.copy(),
            n_lanes=np.full(self.n, self.traffic.n_lanes),
            steps_left=self.steps_left(),
            lane=self.veh_lane.copy(),
            front_m=rel,
            speed_mps=self.veh_speed.copy(),
            length_m=self.veh_length.copy(),
            sensed=sensed,
        )

    def action_masks(self) -> np.ndarray:
        """(N, 7) feasibility of every action now: the contract's rule on the ego's state."""
        left_ok = self.ego_lane + 1 < self.traffic.n_lanes
        right_ok = self.ego_lane > 0
        return feasible_mask(self.ego_v, left_ok, right_ok, self.cfg)

    def applied_actions(self, actions: np.ndarray) -> np.ndarray:
        """The actions as carried out (:func:`agent.contract.feasible.applied_actions`)."""
        return applied_actions(actions, self.action_masks())

    # -- dynamics --------------------------------------------------------------------------
    def _collisions(self, x0: np.ndarray, v_e: np.ndarray, a: np.ndarray, new_lane: np.ndarray):
        """Obstacles whose gap falls to delta0 or below at some instant of the step (N,), the
        first one's class (index into :class:`CollisionClass` + 1; 0: none) and whether the ego
        caused it (N,), by :mod:`agent.contract.blame`."""
        return _count_collisions(
            self.t,
            self.veh_t0,
            self.veh_speed,
            self.veh_lane,
            self.ego_lane,
            new_lane,
            x0,
            v_e,
            a,
            self.cfg.step_s,
            self.cfg.vehicle_length_m + self.cfg.delta0_m,
            self.cfg.vehicle_length_m,
            _RSS_ARRAY,
            self.change_t,
            self.change_x,
            self.change_v,
        )

    def step(self, actions: np.ndarray) -> StepResult:
        """Advance every scenario by one decision; the caller reloads finished slots."""
        cfg, dt = self.cfg, self.cfg.step_s
        actions = np.asarray(actions, dtype=np.int64)
        applied = self.applied_actions(actions)
        x0, v0 = self.ego_x.copy(), self.ego_v.copy()
        a = step_acceleration(applied, v0, dt)
        new_lane = self.ego_lane + step_lane_delta(applied)
        changing = new_lane != self.ego_lane
        self.change_t[changing] = self.t[changing]
        self.change_x[changing], self.change_v[changing] = x0[changing], v0[changing]

        collisions, kind, at_fault = self._collisions(x0, v0, a, new_lane)

        self.ego_x = x0 + v0 * dt + 0.5 * a * dt**2
        self.ego_v = v0 + a * dt
        lane_changed = new_lane != self.ego_lane
        self.ego_lane = new_lane
        self.t = self.t + dt

        x_m, exists = now = self.positions()
        rel = x_m - self.ego_x[:, None]
        gap = np.abs(rel) - cfg.vehicle_length_m
        sensed = in_window(rel, cfg.vehicle_length_m, cfg.grid.ahead_m, cfg.grid.behind_m)
        valid = exists & sensed & (self.veh_lane == self.ego_lane[:, None])
        steps_left = self.steps_left()
        terms = step_reward(
            end_gap_m=gap,
            end_gap_valid=valid,
            collisions=collisions.astype(np.float64),
            speed_mps=self.ego_v,
            prev_speed_mps=v0,
            lane_changed=lane_changed,
            cfg=cfg,
        )
        reward = terms.total
        terminated = collisions > 0
        truncated = ~terminated & (steps_left <= 0)

        self.stats.add_step(reward, collisions > 0, lane_changed, self.ego_v, cfg, at_fault, kind)
        return StepResult(self.observe(now), reward, terminated, truncated, terms, applied)


@numba.njit(cache=True, nogil=True)
def _count_collisions(
    t,
    veh_t0,
    veh_speed,
    veh_lane,
    ego_lane,
    new_lane,
    x0,
    v_e,
    a,
    dt,
    reach,
    length,
    rss,
    change_t,
    change_x,
    change_v,
):
    """Continuous-time collisions of every scene (compiled: it runs every step): how many
    obstacles the ego meets (:mod:`agent.contract.collision`), and their class and blame
    (:mod:`agent.contract.blame`; class index + 1, 0 = none): with several in a second, at
    fault if any is (the class then that one's), whatever their order.

    An obstacle's front is at v_m (t + tau - t_entry) from its entry on. During a lane change
    the ego occupies both lanes for the whole step. Our traffic never changes lanes, so the
    classes are: the ego changing (during its change, or in the lane it came into within the
    other's response time after: at fault if the gap was unsafe by RSS when the change began),
    appeared (entered the road within the step), rear-ended (came from behind in the lane the
    ego kept), ahead (at fault).
    """
    n, m = veh_lane.shape
    out = np.zeros(n, dtype=np.int64)
    kind = np.zeros(n, dtype=np.int64)
    fault = np.zeros(n, dtype=np.bool_)
    for i in range(n):
        changing = new_lane[i] != ego_lane[i]
        for k in range(m):
            lane = veh_lane[i, k]
            age = t[i] - veh_t0[i, k]  # at the start of the step; < 0 before entry
            if age <= -dt or (lane != ego_lane[i] and lane != new_lane[i]):
                continue
            tau_s = min(max(-age, 0.0), dt)  # newcomers exist from their entry instant on
            v_m = veh_speed[i, k]
            lo, hi = step_range(v_m * age, v_m, v_e[i], a[i], tau_s, dt)
            if not meets(x0[i], lo, hi, reach):
                continue
            out[i] += 1
            rel = v_m * age - x0[i]  # its front relative to the ego's, at the step's start
            ahead = rel > 0.0
            # the ego came into this vehicle's lane within its response time, and it was there
            came_in = t[i] - change_t[i] < rss[1] and change_t[i] - veh_t0[i, k] >= 0.0
            k_fault = False
            if changing and lane != new_lane[i]:  # in the lane it was leaving
                k_kind = _EGO_CHANGING
                k_fault = ahead
            elif came_in and lane == new_lane[i]:  # its fault if the gap was unsafe then
                k_kind = _EGO_CHANGING
                rel0 = v_m * (change_t[i] - veh_t0[i, k]) - change_x[i]
                ahead0 = rel0 > 0.0
                gap = rel0 - length if ahead0 else -rel0 - length
                if ahead0:
                    need = safe_distance(change_v[i], v_m, rss[0], rss[2], rss[3], rss[4])
                else:
                    need = safe_distance(v_m, change_v[i], rss[1], rss[2], rss[3], rss[4])
                k_fault = gap < need
            elif age < 0.0:
                k_kind = _APPEARED
            elif not ahead:
                k_kind = _REAR_ENDED
            else:
                k_kind = _AHEAD
                k_fault = True
            # several in one second: the ego's fault if any is, and then that one's class
            if kind[i] == 0 or (k_fault and not fault[i]):
                kind[i], fault[i] = k_kind, k_fault
    return out, kind, fault


_CLASSES = tuple(CollisionClass)
_EGO_CHANGING, _APPEARED, _REAR_ENDED, _AHEAD = (
    _CLASSES.index(c) + 1
    for c in (
        CollisionClass.EGO_CHANGING,
        CollisionClass.APPEARED,
        CollisionClass.REAR_ENDED,
        CollisionClass.AHEAD,
    )
)


tie_to_imports(__name__)  # renew the cached code when what it imports changes
