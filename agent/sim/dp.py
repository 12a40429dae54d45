"""The exact dynamic-programming optimum on our simulator (the paper's DP benchmark).

The traffic's future is known and the ego's accelerations are whole m/s^2 held for 1 s, so its
states lie on a lattice and a backward recursion over it (numba) is the exact optimum of the
same reward (docs/decisions.md; ``tests/sim/test_dp.py`` checks it against exhaustive search).
State at decision t: (lane, speed index k, position index p) with v = v0 - k0 + k and
x = p / 2 + phase(t), phase(t) = t v0 - floor(2 t v0) / 2. Lanes are SUMO's (0 = rightmost).
:func:`plan` runs the recursion from any ego state among any traffic known to keep its speed:
:func:`solve` from a scenario's start, its whole future known (``dp``); :mod:`agent.sim.mpc`
each second from what is sensed then (``mpc``).
"""

import os
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import TypeVar

import numba
import numpy as np

from agent.contract import ACCELERATION_MPS2, LANE_DELTA, DrivingConfig, crash_penalty
from agent.contract.collision import step_range
from agent.contract.policies import PolicyName
from agent.contract.sensing import SensedScene, in_window
from agent.jitcache import tie_to_imports
from agent.sim.scenario import Scenario, TrafficConfig

#: The contract's :func:`~agent.contract.sensing.in_window`, compiled from the same source and
#: inlined into the danger table (not cached itself: the table's cached code holds it).
in_window_compiled = numba.njit(inline="always", nogil=True)(in_window)

T = TypeVar("T")
R = TypeVar("R")


@dataclass(frozen=True)
class DPSolution:
    value: float  # optimal return of the scenario
    actions: np.ndarray  # (H,) the optimal action at each decision (infeasible ones never chosen)
    #: (H, lanes, speeds, positions) the optimal action from every lattice state, kept only when
    #: asked for (about 10 MB a scenario): it labels states off the optimal path too.
    table: np.ndarray | None = None
    lattice: "_Lattice | None" = None

    def action_at(self, t: int, lane: int, speed_mps: float, x_m: float) -> int:
        """The optimal action from the ego's state at decision ``t`` (needs ``table``).

        Every state the simulator can reach from the scenario's start lies on the lattice, so
        the lookup is exact; a state off it raises rather than answering for a neighbour.
        """
        if self.table is None or self.lattice is None:
            raise ValueError("solve(..., keep_table=True) keeps the table this lookup needs")
        lat = self.lattice
        k = speed_mps - lat.v0 - lat.k_min
        p = 2.0 * (x_m - lat.phase[t])
        ki, pi = int(round(k)), int(round(p))
        if abs(k - ki) > 1e-6 or abs(p - pi) > 1e-6 or not 0 <= pi < lat.n_pos:
            raise ValueError(f"state (t={t}, v={speed_mps}, x={x_m}) is not on the lattice")
        return int(self.table[t, lane, ki, pi])


@dataclass(frozen=True)
class _Lattice:
    v0: float
    k_min: int  # speed index 0 is v0 + k_min >= 0
    n_speeds: int
    n_pos: int
    base: np.ndarray  # (H + 1,) floor(2 t v0)
    phase: np.ndarray  # (H + 1,) t v0 - base[t] / 2 in [0, 0.5): index p means x = p / 2 + phase


def _lattice(v0: float, cfg: DrivingConfig, h: int) -> _Lattice:
    k_min = -int(np.floor(v0))
    k_max = int(np.floor(cfg.max_speed_mps - v0))
    t = np.arange(h + 1)
    base = np.floor(2 * t * v0).astype(np.int64)
    phase = t * v0 - base / 2.0
    n_pos = int(2 * cfg.max_speed_mps * h) + 3
    return _Lattice(v0, k_min, k_max - k_min + 1, n_pos, base, phase)


def solve(
    scenario: Scenario,
    traffic: TrafficConfig,
    cfg: DrivingConfig | None = None,
    keep_table: bool = False,
) -> DPSolution:
    """Optimal action sequence and value for one scenario (the ego enters at x = 0, t = 0).

    ``keep_table`` also returns the optimal action of every lattice state (:meth:`DPSolution.
    action_at`), for demonstrations that leave the optimal path.
    """
    traffic_now = Traffic(
        scenario.lanes,
        scenario.speeds_mps,
        np.zeros(len(scenario.lanes)),
        scenario.entry_times_s,
    )
    return plan(
        traffic_now, scenario.ego_lane, scenario.ego_speed_mps, traffic.n_lanes, cfg, keep_table
    )


@dataclass(frozen=True)
class Traffic:
    """The vehicles a plan knows of, relative to the ego's front at the plan's start: each one's
    lane (SUMO's numbering), speed, and front ``front_m`` at time ``since_s`` (it exists from
    then on, at that speed: our simulator's traffic). The DP's are a scenario's every vehicle,
    each from its entry on (front 0 at its entry time); the MPC's the ones sensed now (time 0).
    ``front_lo_m`` / ``front_hi_m``, if given: where each front truly lies (a sensor's bounds),
    for :func:`clear_actions`; the DP and the MPC plan with ``front_m``."""

    lanes: np.ndarray
    speeds_mps: np.ndarray
    front_m: np.ndarray
    since_s: np.ndarray
    front_lo_m: np.ndarray | None = None
    front_hi_m: np.ndarray | None = None

    @classmethod
    def sensed(cls, scene: SensedScene, i: int, error: float = 0.0) -> "Traffic":
        """The vehicles scene ``i`` lists now (the list sensor: MPC's and the supervisor's),
        with the bounds the scene gives their fronts (:meth:`SensedScene.spans`; ``error``:
        the sensor's error bound)."""
        known = scene.sensed[i]
        lo, hi = scene.spans(i, error)
        return cls(
            scene.lane[i][known],
            scene.speed_mps[i][known],
            scene.front_m[i][known],
            np.zeros(int(known.sum())),
            lo[known],
            hi[known],
        )


def plan(
    traffic: Traffic,
    ego_lane: int,
    ego_speed_mps: float,
    n_lanes: int,
    cfg: DrivingConfig | None = None,
    keep_table: bool = False,
    steps: int | None = None,
) -> DPSolution:
    """The optimal actions over ``steps`` decisions (default: the whole episode,
    ``cfg.horizon_steps``) from the ego's state (its front at x = 0, t = 0) among ``traffic``,
    which keeps its speed and lane: the backward recursion. The reward is the episode's, its
    crash penalty too, however few steps are left."""
    cfg = cfg or DrivingConfig()
    steps = cfg.horizon_steps if steps is None else steps
    lat, speeds, k0 = _start(ego_speed_mps, cfg, steps)
    p_lo, p_hi = _position_bounds(speeds, k0, lat, steps)
    value, actions, table = _solve(
        np.asarray(traffic.lanes, dtype=np.int64),
        np.asarray(traffic.speeds_mps, dtype=np.float64),
        np.asarray(traffic.since_s, dtype=np.float64),
        np.asarray(traffic.front_m, dtype=np.float64),
        speeds,
        lat.base,
        lat.phase,
        lat.n_pos,
        p_lo,
        p_hi,
        n_lanes,
        int(ego_lane),
        k0,
        steps,
        cfg.vehicle_length_m,
        cfg.delta0_m,
        float(cfg.grid.ahead_m),
        float(cfg.grid.behind_m),
        cfg.desired_speed_mps,
        np.array(cfg.weights.as_list()),
        crash_penalty(cfg),
        ACCELERATION_MPS2.astype(np.int64),
        LANE_DELTA.astype(np.int64),
    )
    if keep_table:
        return DPSolution(float(value), actions, table, lat)
    return DPSolution(float(value), actions)


def _start(ego_speed_mps: float, cfg: DrivingConfig, steps: int):
    """The lattice of ``steps`` decisions from the ego's speed, its speeds and the start's
    speed index: where :func:`plan` and :func:`clear_actions` begin."""
    if cfg.step_s != 1.0:
        raise ValueError("the lattice DP assumes 1 s decisions")
    if steps < 1:
        raise ValueError(f"a plan needs at least one step, got {steps}")
    lat = _lattice(ego_speed_mps, cfg, steps)
    return lat, ego_speed_mps + lat.k_min + np.arange(lat.n_speeds), -lat.k_min


def _position_bounds(speeds: np.ndarray, k0: int, lat: _Lattice, horizon: int):
    """Smallest and largest position index reachable at each t: brake hardest, or accelerate."""
    lo, hi = np.zeros(horizon + 1, np.int64), np.zeros(horizon + 1, np.int64)
    for bound, sign in ((lo, -1), (hi, 1)):
        k, p = k0, 0
        for t in range(horizon):
            step = next(a for a in (2, 1, 0) if 0 <= k + sign * a < len(speeds))
            a = sign * step
            p += lat.base[t + 1] - lat.base[t] + 2 * (k - k0) + a
            k += a
            bound[t + 1] = p
    return lo, hi


@numba.njit(cache=True, nogil=True)
def _danger_table(
    t1, lanes, vspeed, t0, x0, n_lanes, base, phase, n_pos, length, delta0, ahead, behind
):
    """Sum of f(delta) at time t1 for the ego in each lane at each lattice position."""
    out = np.zeros((n_lanes, n_pos))
    for m in range(lanes.shape[0]):
        age = t1 - t0[m]
        if age < 0:
            continue
        xm = x0[m] + vspeed[m] * age
        lane = lanes[m]
        for p in range(n_pos):
            x = p / 2.0 + phase[t1]
            rel = xm - x
            if in_window_compiled(rel, length, ahead, behind):
                gap = abs(rel) - length
                if gap < 0.0:
                    gap = 0.0
                out[lane, p] += np.exp(-(gap - delta0))
    return out


@numba.njit(cache=True, nogil=True)
def _meeting(t, front, vm, t0m, v, a, reach, phase):
    """The lattice positions [p_lo, p_hi] from which an ego of speed v and acceleration a meets,
    during step t, an obstacle at speed vm whose front is ``front`` at its time ``t0m`` (it
    exists from then on): :func:`agent.contract.collision.meets`, the ego's start x within
    reach of the range of g(tau) = x_m(t + tau) - (v tau + a tau^2 / 2) over the part of the
    step the obstacle exists. Empty (p_lo > p_hi) where it does not exist in the step."""
    age = t - t0m
    if age <= -1.0:
        return 1, 0
    tau_s = -age if age < 0 else 0.0
    lo, hi = step_range(front + vm * age, vm, v, a, tau_s, 1.0)  # the contract's test
    # x = p / 2 + phase  =>  p = 2 (x - phase)
    return int(np.ceil(2.0 * (lo - reach - phase[t]))), int(np.floor(2.0 * (hi + reach - phase[t])))


@numba.njit(cache=True, nogil=True)
def _collision_table(t, lanes, vspeed, t0, x0, n_lanes, speeds, base, phase, n_pos, reach, accels):
    """Obstacles hit during step t for the ego in lane l with speed index k, acceleration a and
    position p: :func:`agent.contract.collision.meets`, the ego's start x within reach of the
    range of g(tau) = x_m(t + tau) - (v tau + a tau^2 / 2) over the part of the step the
    obstacle exists, here as the lattice positions that lie in it."""
    n_speeds = speeds.shape[0]
    n_acc = accels.shape[0]
    diff = np.zeros((n_lanes, n_speeds, n_acc, n_pos + 1), dtype=np.int32)
    for m in range(lanes.shape[0]):
        if t - t0[m] <= -1.0:
            continue  # it does not exist in this step
        for k in range(n_speeds):
            for ia in range(n_acc):
                v, a = speeds[k], accels[ia]
                p_lo, p_hi = _meeting(t, x0[m], vspeed[m], t0[m], v, a, reach, phase)
                if p_hi < 0 or p_lo >= n_pos:
                    continue
                p_lo = max(p_lo, 0)
                p_hi = min(p_hi, n_pos - 1)
                diff[lanes[m], k, ia, p_lo] += 1
                diff[lanes[m], k, ia, p_hi + 1] -= 1
    out = np.empty((n_lanes, n_speeds, n_acc, n_pos), dtype=np.int32)
    for lane in range(n_lanes):
        for k in range(n_speeds):
            for ia in range(n_acc):
                run = 0
                for p in range(n_pos):
                    run += diff[lane, k, ia, p]
                    out[lane, k, ia, p] = run
    return out


@numba.njit(cache=True, nogil=True)
def _child(lane, k, p, act, acc_of, dl_of, n_lanes, n_speeds, n_pos, shift, k0):
    """Where action ``act`` takes the ego from lattice state (lane, k, p) in a step (``shift``:
    base[t + 1] - base[t]); lane -1: infeasible (the simulator turns it into keep, so no plan
    chooses it) or off the lattice."""
    a = acc_of[act]
    nl = lane + dl_of[act]
    nk = k + a
    np_ = p + shift + 2 * (k - k0) + a
    if nl < 0 or nl >= n_lanes or nk < 0 or nk >= n_speeds or np_ >= n_pos:
        return -1, 0, 0
    return nl, nk, np_


@numba.njit(cache=True, nogil=True)
def _successor(lane, k, p, act, coll, acc_of, dl_of, n_lanes, n_speeds, n_pos, shift, k0):
    """:func:`_child`, and how many obstacles of the step's collision table the ego meets on
    the way (in the lane it leaves too)."""
    nl, nk, np_ = _child(lane, k, p, act, acc_of, dl_of, n_lanes, n_speeds, n_pos, shift, k0)
    if nl < 0:
        return -1, 0, 0, 0
    a = acc_of[act]
    hits = coll[lane, k, a + 2, p]
    if nl != lane:
        hits += coll[nl, k, 2, p]
    return nl, nk, np_, hits


@numba.njit(cache=True, nogil=True)
def _solve(
    lanes,
    vspeed,
    t0,
    x0,
    speeds,
    base,
    phase,
    n_pos,
    p_lo,
    p_hi,
    n_lanes,
    lane0,
    k0,
    horizon,
    length,
    delta0,
    ahead,
    behind,
    v_des,
    w,
    crash_pen,
    acc_of,
    dl_of,
):
    n_speeds = speeds.shape[0]
    n_act = acc_of.shape[0]
    accels = np.array([-2, -1, 0, 1, 2], dtype=np.int64)
    keep = n_act - 1
    value_next = np.zeros((n_lanes, n_speeds, n_pos))
    policy = np.zeros((horizon, n_lanes, n_speeds, n_pos), dtype=np.int8)
    reach = length + delta0
    for t in range(horizon - 1, -1, -1):
        danger = _danger_table(
            t + 1, lanes, vspeed, t0, x0, n_lanes, base, phase, n_pos, length, delta0, ahead, behind
        )
        coll = _collision_table(
            t, lanes, vspeed, t0, x0, n_lanes, speeds, base, phase, n_pos, reach, accels
        )
        shift = base[t + 1] - base[t]
        value = np.full((n_lanes, n_speeds, n_pos), -np.inf)
        k_lo = max(0, k0 - 2 * t)
        k_hi = min(n_speeds - 1, k0 + 2 * t)  # speeds reachable by t
        for lane in range(n_lanes):
            for k in range(k_lo, k_hi + 1):
                v = speeds[k]
                for p in range(p_lo[t], p_hi[t] + 1):  # positions reachable by t
                    best = -np.inf
                    best_a = keep
                    for act in range(n_act):
                        nl, nk, np_, hits = _successor(
                            lane,
                            k,
                            p,
                            act,
                            coll,
                            acc_of,
                            dl_of,
                            n_lanes,
                            n_speeds,
                            n_pos,
                            shift,
                            k0,
                        )
                        if nl < 0:
                            continue
                        v1 = speeds[nk]
                        r = (
                            -w[0] * danger[nl, np_]
                            - w[1] * (v1 - v_des) ** 2
                            - w[2] * hits
                            - w[3] * (v1 - v) ** 2
                            - w[4] * (1.0 if nl != lane else 0.0)
                        )
                        if hits > 0:
                            r -= crash_pen
                        else:
                            r += value_next[nl, nk, np_]
                        if r > best:
                            best = r
                            best_a = act
                    value[lane, k, p] = best
                    policy[t, lane, k, p] = best_a
        value_next = value
    # Forward pass: follow the optimal actions from the entry state.
    actions = np.empty(horizon, dtype=np.int64)
    lane, k, p = lane0, k0, 0
    total = value_next[lane0, k0, 0]
    for t in range(horizon):
        act = policy[t, lane, k, p]
        actions[t] = act
        a = acc_of[act]
        p = p + (base[t + 1] - base[t]) + 2 * (k - k0) + a
        k = k + a
        lane = lane + dl_of[act]
    return total, actions, policy


def clear_actions(
    traffic: Traffic,
    ego_lane: int,
    ego_speed_mps: float,
    n_lanes: int,
    steps: int,
    cfg: DrivingConfig | None = None,
) -> np.ndarray:
    """(7,) for each first action: whether some continuation of high-level actions stays clear
    of every vehicle of ``traffic`` (which keeps its speed and lane) for ``steps`` decisions,
    the contract's collision test at every step, wherever each vehicle may be: anywhere in its
    bounds (``front_lo_m`` to ``front_hi_m``: :meth:`Traffic.sensed`), else at ``front_m``.
    The lattice of :func:`plan`, searched depth first for one clear path (keep first: on an
    open road the first path tried is clear) rather than swept whole: the supervisor asks it
    every second. An infeasible action is never clear."""
    cfg = cfg or DrivingConfig()
    lat, speeds, k0 = _start(ego_speed_mps, cfg, steps)
    lo, hi = traffic.front_lo_m, traffic.front_hi_m
    if lo is None or hi is None:
        lo = hi = traffic.front_m
    return _clear(
        np.asarray(traffic.lanes, dtype=np.int64),
        np.asarray(traffic.speeds_mps, dtype=np.float64),
        np.asarray(traffic.since_s, dtype=np.float64),
        np.asarray(lo, dtype=np.float64),
        np.asarray(hi, dtype=np.float64),
        speeds,
        lat.base,
        lat.phase,
        lat.n_pos,
        n_lanes,
        int(ego_lane),
        k0,
        steps,
        cfg.vehicle_length_m + cfg.delta0_m,
        ACCELERATION_MPS2.astype(np.int64),
        LANE_DELTA.astype(np.int64),
    )


#: The order the search tries actions in: keep, then the gentle ones, the lane changes last.
_SEARCH_ORDER = np.array([6, 4, 2, 5, 3, 0, 1], dtype=np.int64)


@numba.njit(cache=True, nogil=True)
def _moves_clear(
    t, lane, k, p, act, lanes, vspeed, t0, x_lo, x_hi, speeds, phase, reach, acc_of, dl_of
):
    """Whether action ``act`` from lattice state (lane, k, p) at decision t meets nothing during
    the step, in the lane it keeps or in both lanes of a change: :func:`_meeting`, obstacle by
    obstacle, as :func:`_collision_table` asks it for every state at once, each obstacle's
    front anywhere in [x_lo, x_hi] at its time t0."""
    a = acc_of[act]
    nl = lane + dl_of[act]
    v = speeds[k]
    for m in range(lanes.shape[0]):
        if lanes[m] != lane and lanes[m] != nl:
            continue
        # the nearest its front may be, for where the span begins, the farthest, for its end
        p_lo = _meeting(t, x_lo[m], vspeed[m], t0[m], v, a, reach, phase)[0]
        p_hi = _meeting(t, x_hi[m], vspeed[m], t0[m], v, a, reach, phase)[1]
        if p_lo <= p <= p_hi:
            return False
    return True


@numba.njit(cache=True, nogil=True)
def _clear(
    lanes,
    vspeed,
    t0,
    x_lo,
    x_hi,
    speeds,
    base,
    phase,
    n_pos,
    n_lanes,
    lane0,
    k0,
    horizon,
    reach,
    acc_of,
    dl_of,
):
    n_speeds = speeds.shape[0]
    n_act = acc_of.shape[0]
    #: states from which no clear path to the horizon exists (found so, shared by all paths)
    dead = np.zeros((horizon + 1, n_lanes, n_speeds, n_pos), dtype=np.bool_)
    # the path being tried: the state at each decision d and how many actions it has tried
    at = np.empty((horizon + 1, 3), dtype=np.int64)
    tried = np.zeros(horizon + 1, dtype=np.int64)
    first = np.zeros(n_act, dtype=np.bool_)
    for a0 in range(n_act):
        at[0, 0], at[0, 1], at[0, 2] = lane0, k0, 0
        d, act = 0, a0
        while True:
            if d > 0:
                if tried[d] == n_act:  # every action from here meets something: dead
                    dead[d, at[d, 0], at[d, 1], at[d, 2]] = True
                    d -= 1
                    if d == 0:
                        break  # so is the first action's state
                    continue
                act = _SEARCH_ORDER[tried[d]]
                tried[d] += 1
            lane, k, p = at[d, 0], at[d, 1], at[d, 2]
            shift = base[d + 1] - base[d]
            nl, nk, np_ = _child(
                lane, k, p, act, acc_of, dl_of, n_lanes, n_speeds, n_pos, shift, k0
            )
            clear = (
                nl >= 0
                and not dead[d + 1, nl, nk, np_]
                and _moves_clear(
                    d,
                    lane,
                    k,
                    p,
                    act,
                    lanes,
                    vspeed,
                    t0,
                    x_lo,
                    x_hi,
                    speeds,
                    phase,
                    reach,
                    acc_of,
                    dl_of,
                )
            )
            if clear and d + 1 == horizon:
                first[a0] = True
                break
            if clear:
                d += 1
                at[d, 0], at[d, 1], at[d, 2] = nl, nk, np_
                tried[d] = 0
            elif d == 0:
                break  # the first action itself meets something
    return first


def clear_kernels() -> list:
    """The compiled functions :func:`clear_actions` runs: the service checks their cache at
    start-up, as it does the supervisor's search."""
    return [_clear, _moves_clear, _child, _meeting]


def in_threads(fn: Callable[[T], R], items: Sequence[T], workers: int) -> list[R]:
    """``fn`` of every item, in ``workers`` threads: the compiled recursion releases the GIL
    (no pool for no item: a rollout tells a planner of slots that start nothing, too)."""
    if len(items) == 0:
        return []
    with ThreadPoolExecutor(workers) as pool:
        return list(pool.map(fn, items))


def default_workers() -> int:
    """Threads a planner uses: two (the machines this runs on), or fewer CPUs."""
    return min(2, os.cpu_count() or 1)


class DPPolicy:
    """Replays the DP optimum of each scenario: it knows the traffic's future, the learner does not.

    The rollout hands it each slot's scenario when an episode starts there (:meth:`start`, from
    the env's ``info["scenario"]``); scenarios are solved in threads (the compiled recursion
    releases the GIL).
    """

    name = PolicyName.DP

    def __init__(
        self,
        workers: int | None = None,
        traffic: TrafficConfig | None = None,
        cfg: DrivingConfig | None = None,
    ):
        self.workers = workers or default_workers()
        self.traffic = traffic or TrafficConfig()
        self.cfg = cfg or DrivingConfig()
        self.plans = np.zeros((0, self.cfg.horizon_steps), dtype=np.int64)
        self.values = np.zeros(0)
        self.t = np.zeros(0, dtype=np.int64)

    def start(self, slots: np.ndarray, info: dict) -> None:
        """Plan the episodes that start in ``slots`` (a mask) from their ``info["scenario"]``."""
        n = len(slots)
        if len(self.t) != n:
            self.plans = np.zeros((n, self.cfg.horizon_steps), dtype=np.int64)
            self.values, self.t = np.zeros(n), np.zeros(n, dtype=np.int64)
        idx = np.nonzero(slots)[0]
        scenarios = [info["scenario"][i] for i in idx]
        sols = in_threads(lambda sc: solve(sc, self.traffic, self.cfg), scenarios, self.workers)
        for i, sol in zip(idx, sols, strict=True):
            self.plans[i], self.values[i], self.t[i] = sol.actions, sol.value, 0

    def act(self, grids: np.ndarray) -> np.ndarray:
        step = np.minimum(self.t, self.plans.shape[1] - 1)
        self.t += 1
        return self.plans[np.arange(len(step)), step]


tie_to_imports(__name__)  # renew the cached code when what it imports changes
