"""The supervisor's search (numba, cached to disk): how long each first option stays clear.

:func:`agent.policy.shield.safety` asks it once per grid and option. It lives apart from the
supervisor's rules so that importing those (the service, the registry) does not load numba
(0.6 s, 240 modules); the first decision does, or the service's start-up (``warm_up``). The
search and its model of the others: docs/shield.md.
"""

import numba
import numpy as np

from agent.contract import ACCELERATION_MPS2, LANE_DELTA, Action, DrivingConfig
from agent.contract.actions import BRAKE_DECELS_MPS2, BRAKES, EMERGENCY_BRAKE
from agent.contract.blame import RSS
from agent.contract.collision import parabola_range
from agent.contract.feasible import SPEED_SLACK_MPS, speed_feasible
from agent.jitcache import tie_to_imports

_DEFAULT = DrivingConfig()
_NO_LIMIT = 1e9
#: Options the search tries, most often safe first (the result does not depend on the order).
_SEARCH_ORDER = np.array(
    [
        int(Action.KEEP),
        int(Action.DECELERATE_1),
        int(Action.ACCELERATE_1),
        int(Action.DECELERATE_2),
        int(Action.ACCELERATE_2),
        int(Action.LANE_LEFT),
        int(Action.LANE_RIGHT),
        EMERGENCY_BRAKE,
    ],
    dtype=np.int64,
)
_OPTIONS = len(_SEARCH_ORDER)
#: The first options of an emergency's search: those, then the emergency brake's lighter steps
#: (continuations use the full brake only, so the search's cost grows by these first steps).
_EMERGENCY_ORDER = np.concatenate([_SEARCH_ORDER, np.array(BRAKES[1:], dtype=np.int64)])
#: Each brake's deceleration, indexed by option - EMERGENCY_BRAKE (compiled as a constant).
_BRAKE_DECELS = np.asarray(BRAKE_DECELS_MPS2, dtype=np.float64)

# Scalars of the search, packed so the compiled functions take one array: the ego's length,
# delta0, the plan margin, its speed cap, the speed limit, whether only conflicts the ego would
# be blamed for count (1.0) or all of them (0.0), and the model of the others (as ``others``:
# whether they brake, a follower's and a leader's braking, a follower's acceleration as it
# reacts, its reaction time), whether the ego came into its lane lately (a rear-end in the
# plan's first seconds would then be its cut-in: :mod:`agent.contract.blame`), and the
# sensor's error bound (a fraction of distance).
(
    _EGO_LEN,
    _DELTA0,
    _MARGIN,
    _VMAX,
    _LIMIT,
    _BLAME,
    _BRAKING,
    _FOLLOWER_DECEL,
    _LEADER_DECEL,
    _ACCEL,
    _REACTION,
    _CAME_IN,
    _ERROR,
) = range(13)
#: The present instant of a plan (s): only delta0 is asked of it, the plan margin after it.
_PRESENT_S = 0.1
#: How long after the ego came into a lane a rear-end there is its cut-in (RSS's rho_other).
_CUT_IN_S = RSS.other_response_s
#: A tile (m): a run of tiles places a vehicle to within one.
_TILE_M = DrivingConfig().grid.tile_m
#: The contract's speed rule, compiled from its source and inlined into :func:`_move`.
_speed_feasible = numba.njit(inline="always")(speed_feasible)


@numba.njit(cache=True)
def _motion(v, leader, p, tau):
    """(displacement, speed, acceleration) at time ``tau`` of the horizon of a vehicle sensed
    at speed ``v``, under the model of the others (packed in ``p``): a leader
    brakes at once, as hard as it may, until it stops; a follower accelerates for its reaction
    time, then brakes until it stops. The acceleration is the one that holds from ``tau`` on."""
    if p[_BRAKING] == 0.0:
        return v * tau, v, 0.0
    if leader:
        decel = p[_LEADER_DECEL]
        if tau >= v / decel:
            return v * v / (2.0 * decel), 0.0, 0.0
        return v * tau - 0.5 * decel * tau * tau, v - decel * tau, -decel
    accel, reaction, decel = p[_ACCEL], p[_REACTION], p[_FOLLOWER_DECEL]
    if tau < reaction:
        return v * tau + 0.5 * accel * tau * tau, v + accel * tau, accel
    v_r = v + accel * reaction
    base = v * reaction + 0.5 * accel * reaction * reaction
    s = tau - reaction
    if s >= v_r / decel:
        return base + v_r * v_r / (2.0 * decel), 0.0, 0.0
    return base + v_r * s - 0.5 * decel * s * s, v_r - decel * s, -decel


@numba.njit(cache=True)
def _breaks(v, leader, p, t0, t1, out):
    """The times in (t0, t1) at which the vehicle's acceleration changes, into ``out``
    (sorted); returns how many."""
    n = 0
    if p[_BRAKING] == 0.0:
        return 0
    if leader:
        cands = (v / p[_LEADER_DECEL], np.inf)
    else:
        v_r = v + p[_ACCEL] * p[_REACTION]
        cands = (p[_REACTION], p[_REACTION] + v_r / p[_FOLLOWER_DECEL])
    for c in cands:
        if t0 < c < t1:
            out[n] = c
            n += 1
    return n


@numba.njit(cache=True)
def _meets(k, t0, t1, t_step, x, v, a, extent, motion, reach, p, cuts, back=0.0):
    """Whether the ego (front x, speed v at the step's start ``t_step``, acceleration a) comes
    within ``reach`` of vehicle k at some instant of [t0, t1]: the contract's collision test
    (:mod:`agent.contract.collision`) on each piece of the step where both accelerations hold;
    ``back``: with the vehicle that many metres further back than its extent says."""
    speed, leader = motion[k, 0], motion[k, 1] > 0.0
    n = _breaks(speed, leader, p, t0, t1, cuts)
    start = t0
    for i in range(n + 1):
        end = cuts[i] if i < n else t1
        o, v_k, a_k = _motion(speed, leader, p, start)
        u = start - t_step
        xe, ve = x + v * u + 0.5 * a * u * u, v + a * u
        # the vehicle's displacement relative to the ego's front over [start, end]
        lo, hi = parabola_range(o - xe, v_k - ve, 0.5 * (a - a_k), 0.0, end - start)
        # they meet where its rear is within reach ahead of the ego's front and its front
        # within reach behind the ego's rear
        rear, front = extent[k, 0] - back, extent[k, 1] - back
        if lo <= reach - rear and hi >= -p[_EGO_LEN] - reach - front:
            return True
        start = end
    return False


#: What one second of a plan meets (:func:`_step_clear`).
_CLEAR, _BLAMED, _NOT_BLAMED = 1, 0, 2


@numba.njit(cache=True)
def _step_clear(t, row, new_row, x, v, a, rows, extent, motion, ends, p, came=0):
    """What one second from (x, v) at acceleration a meets, the ego occupying ``row`` and
    ``new_row`` throughout (a lane change): :data:`_CLEAR` (every vehicle, and the road's
    ends), or :data:`_BLAMED`, or, where only blame counts (``p[_BLAME]``) and every vehicle
    it meets came from behind in the lane it keeps or is leaving (a rear-end:
    :mod:`agent.contract.blame`), :data:`_NOT_BLAMED`. Exact in time: the plan's first
    tenth of a second asks for delta0, every later instant for delta0 + the plan margin.
    ``came``: the ego came into ``row`` in the second before, so a follower there is still
    within its response time (RSS's cut-in: a rear-end would be the ego's fault)."""
    ego_len = p[_EGO_LEN]
    x1 = x + v + 0.5 * a  # the ego never reverses: its front moves forward over the step
    for r in (row, new_row):
        if x1 > ends[r, 1] or x - ego_len < ends[r, 0]:
            return _BLAMED
    cuts = np.empty(2)
    met = _CLEAR
    for k in range(rows.shape[0]):
        if rows[k] != row and rows[k] != new_row:
            continue
        hit = False
        if t == 0:  # the present instant: delta0 alone
            hit = _meets(k, 0.0, _PRESENT_S, 0.0, x, v, a, extent, motion, p[_DELTA0], p, cuts)
            start = _PRESENT_S
        else:
            start = float(t)
        reach = p[_DELTA0] + p[_MARGIN]
        hit = hit or _meets(k, start, t + 1.0, float(t), x, v, a, extent, motion, reach, p, cuts)
        if not hit:
            continue
        behind = extent[k, 1] + _motion(motion[k, 0], motion[k, 1] > 0.0, p, float(t))[0] < x
        # within its response time after the ego came into its lane: the ego's cut-in
        if p[_BLAME] and behind and rows[k] == row and not came:
            # a rear-end ends a plan well only if it is sure: still there with the follower as
            # far back as a tile and the sensor's error bound allow (else it may not come)
            back = _TILE_M + 2.0 * p[_ERROR] * abs(extent[k, 1]) / (1.0 - p[_ERROR])
            start = _PRESENT_S if t == 0 else float(t)
            reach = p[_DELTA0] + p[_MARGIN]
            if not _meets(
                k, start, t + 1.0, float(t), x, v, a, extent, motion, reach, p, cuts, back
            ):
                return _BLAMED  # not sure to come: the plan goes on into what it meets next
            met = _NOT_BLAMED
        else:
            return _BLAMED
    return met


@numba.njit(cache=True)
def _move(option, row, v, p):
    """(feasible, new row, acceleration) of an option from speed v; infeasible or unlawful
    options are not tried (an infeasible action would act as keep, which is tried anyway)."""
    if option >= EMERGENCY_BRAKE:  # a brake: its deceleration until the ego stops
        return True, row, -min(_BRAKE_DECELS[option - EMERGENCY_BRAKE], v)
    new_row = row - LANE_DELTA[option]  # grid row 0 is the lane to the left
    if new_row < 0 or new_row > 2:
        return False, row, 0.0
    a = ACCELERATION_MPS2[option]  # over the search's 1 s step
    if not _speed_feasible(v, a, p[_VMAX]):  # the contract's rule, as for the first action
        return False, row, 0.0
    if a > 0 and v + a > p[_LIMIT] + SPEED_SLACK_MPS:  # lawful: never accelerate past the limit
        return False, row, 0.0
    return True, new_row, a


@numba.njit(cache=True)
def _slot(x, v, memo):
    """A state's (speed, position) indices in the memo, to 0.5 m/s and 0.5 m; (-1, -1) outside
    its table. In our simulator every state the search reaches lies on that lattice exactly; in
    SUMO, neighbours within it share an answer."""
    ki, pi = int(round(2 * v)), int(round(2 * x))
    if 0 <= ki < memo.shape[3] and 0 <= pi < memo.shape[4]:
        return ki, pi
    return -1, -1


@numba.njit(cache=True)
def _known(t, row, came, x, v, horizon, memo):
    """A state's answer without searching: 0 at the horizon, else the memo's (-1: not known).
    ``came``: the ego came into its lane in the second before (1) or not (0)."""
    if t >= horizon:
        return 0
    ki, pi = _slot(x, v, memo)
    return int(memo[t, row, came, ki, pi]) if ki >= 0 else -1


@numba.njit(cache=True)
def _credit(i, depth, left, bests, nexts):
    """Frame ``i`` has a continuation ``depth`` s long: keep the best, and once it reaches the
    horizon (``left`` s away) search no further option there."""
    if depth > bests[i]:
        bests[i] = depth
        if depth >= left:
            nexts[i] = _OPTIONS


@numba.njit(cache=True)
def _came(row, new_row, p):
    """The flag of the state a step leads to: the ego came into its lane in that step (only
    blame looks at it; 0 otherwise, so that the other passes share their memo's states).
    A follower's response time (2 s) then still runs in the next step, not after it."""
    return 1 if p[_BLAME] and new_row != row else 0


@numba.njit(cache=True)
def _survive(t, row, came, x, v, horizon, rows, extent, motion, ends, p, memo):
    """Seconds (up to ``horizon - t``) the best continuation from this state stays clear.

    A depth-first search over :data:`_SEARCH_ORDER`, memoised (:func:`_known`), that stops at
    the first continuation reaching the horizon. It keeps its own stack, frame ``i`` the state
    at ``t + i``, instead of recursing, so that numba caches it to disk (its cache does not take
    recursion) and a new process does not compile it again."""
    found = _known(t, row, came, x, v, horizon, memo)
    if found >= 0:
        return found
    size = horizon - t  # frames at t .. horizon - 1: a state at the horizon is known (0)
    rs, cs = np.empty(size, np.int64), np.empty(size, np.int64)
    xs, vs = np.empty(size), np.empty(size)
    nexts, bests = np.zeros(size, np.int64), np.zeros(size, np.int64)
    rs[0], cs[0], xs[0], vs[0] = row, came, x, v
    top = 0
    while True:
        i = top
        while nexts[i] < _OPTIONS and top == i:
            option = _SEARCH_ORDER[nexts[i]]
            nexts[i] += 1
            ok, new_row, a = _move(option, rs[i], vs[i], p)
            if not ok:
                continue
            met = _step_clear(
                t + i, rs[i], new_row, xs[i], vs[i], a, rows, extent, motion, ends, p, cs[i]
            )
            if met == _NOT_BLAMED:  # its first collision is not the ego's fault: it ends there
                _credit(i, horizon - t - i, horizon - t - i, bests, nexts)
                continue
            if met == _BLAMED:
                continue
            x1, v1 = xs[i] + vs[i] + 0.5 * a, vs[i] + a
            c1 = _came(rs[i], new_row, p)
            found = _known(t + i + 1, new_row, c1, x1, v1, horizon, memo)
            if found >= 0:
                _credit(i, 1 + found, horizon - t - i, bests, nexts)
            else:  # search it: a frame above this one
                top = i + 1
                rs[top], cs[top], xs[top], vs[top] = new_row, c1, x1, v1
                nexts[top], bests[top] = 0, 0
        if top > i:
            continue
        # frame i is done: remember it, hand its answer to the frame below
        ki, pi = _slot(xs[i], vs[i], memo)
        if ki >= 0:
            memo[t + i, rs[i], cs[i], ki, pi] = bests[i]
        if i == 0:
            return bests[0]
        top = i - 1
        _credit(top, 1 + bests[i], horizon - t - top, bests, nexts)


@numba.njit(cache=True)
def _first_options_core(vehicles, ends, v0, horizon, slack, p, first):
    rows = vehicles[:, 0].astype(np.int64)
    extent = vehicles[:, 1:3].copy()
    extent[:, 0] -= slack
    extent[:, 1] += slack
    motion = np.empty((vehicles.shape[0], 2))  # (speed, 1.0 for a leader)
    motion[:, 0] = vehicles[:, 3]
    motion[:, 1] = vehicles[:, 2] > 0.0
    vmax = p[_VMAX]
    # int8: a depth is at most the horizon; a smaller table to clear on every decision
    memo = np.full(
        (horizon, 3, 2, int(2 * (vmax + 3)) + 1, int(2 * vmax * horizon) + 3), -1, np.int8
    )
    came = 1 if p[_BLAME] and p[_CAME_IN] else 0  # the ego came into its lane a second ago
    out = np.zeros(len(first), dtype=np.int64)
    for n in range(len(first)):
        option = first[n]
        ok, new_row, a = _move(option, 1, v0, p)
        met = (
            _step_clear(0, 1, new_row, 0.0, v0, a, rows, extent, motion, ends, p, came) if ok else 0
        )
        if met == _NOT_BLAMED:
            out[n] = horizon
        elif met == _CLEAR:
            x1, v1 = v0 + 0.5 * a, v0 + a
            c1 = _came(1, new_row, p)
            d = _survive(1, new_row, c1, x1, v1, horizon, rows, extent, motion, ends, p, memo)
            out[n] = 1 + d
    return out


def first_options(
    vehicles: np.ndarray,
    ends: np.ndarray,
    v0: float,
    others: np.ndarray,
    *,
    horizon_s: int,
    reaction_s: float,
    tile_slack_m: float,
    margin_m: float,
    limit_mps: float,
    blame: bool,
    lane_change_age_s: float,
    error: float,
    driving: DrivingConfig = _DEFAULT,
    lighter_brakes: bool = False,
) -> np.ndarray:
    """(8,) seconds each first option (the 7 actions and the emergency brake, in action order)
    stays clear, at most ``horizon_s``; (14,) with the emergency brake's ``lighter_brakes``
    too (an emergency's). ``vehicles`` as :func:`agent.policy.shield.sensed_vehicles` reads
    them, ``ends`` as ``lane_extent``, ``others`` as the supervisor's model of the others; the
    rest of :class:`agent.policy.shield.ShieldConfig` and the road."""
    p = np.zeros(13)
    p[_EGO_LEN], p[_DELTA0], p[_MARGIN] = driving.vehicle_length_m, driving.delta0_m, margin_m
    p[_VMAX], p[_LIMIT], p[_BLAME] = driving.max_speed_mps, min(limit_mps, _NO_LIMIT), blame
    p[_BRAKING], p[_FOLLOWER_DECEL], p[_LEADER_DECEL], p[_ACCEL] = others
    p[_REACTION], p[_CAME_IN], p[_ERROR] = reaction_s, lane_change_age_s < _CUT_IN_S, error
    first = _EMERGENCY_ORDER if lighter_brakes else _SEARCH_ORDER
    depth = np.zeros(len(first), dtype=np.int64)
    depth[first] = _first_options_core(
        np.ascontiguousarray(vehicles, dtype=np.float64),
        np.ascontiguousarray(ends, dtype=np.float64),
        float(v0),
        int(horizon_s),
        float(tile_slack_m),
        p,
        first,
    )
    return depth


tie_to_imports(__name__)  # renew the cached code when what it imports changes
