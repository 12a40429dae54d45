"""``rl-shield``: the DDQN proposes, a supervisor disposes.

Each second the supervisor keeps the network's best action if it is *safe*, else takes the best
safe one by Q-value. An action is safe when, after it, some continuation of actions stays clear
of every sensed vehicle for ``horizon_s`` seconds under a model of the others read from the grid
(:mod:`agent.contract.road` says which):

- **they keep their speed** (our simulator): every sensed vehicle's future is known;
- **they may brake** (SUMO): a vehicle ahead of the ego brakes at once at the others'
  deceleration, one behind keeps its speed for its reaction time and then brakes as hard
  (responsibility-sensitive safety in spirit: the ego stays clear of the worst case).

Positions come from the 1 m tiles (widened by a tile, and by the sensor's error bound when noise
is on). Continuations may use the emergency brake (:data:`EMERGENCY_BRAKE`), which the
supervisor itself takes only when no high-level action is safe; then it takes the option whose
best continuation stays clear longest. It is also *lawful* (no acceleration past the speed limit,
no change into a lane that does not lead along the route) and *smooth* (a lane change must buy
``lane_change_margin`` of Q-value over the best safe action that keeps the lane). Why each
choice: docs/shield.md.
"""

from dataclasses import dataclass, replace

import numba
import numpy as np

from agent.contract import ACCELERATION_MPS2, LANE_DELTA, Action, DrivingConfig
from agent.contract.actions import (
    EMERGENCY_BRAKE,
    EMERGENCY_DECEL_MPS2,
    MAX_BRAKE_MPS2,
    step_lane_delta,
)
from agent.contract.blame import RSS
from agent.contract.collision import parabola_range
from agent.contract.feasible import SPEED_SLACK_MPS, ego_speed, feasible_actions, front_tile
from agent.contract.road import RoadContext
from agent.policy.policies import QPolicy, masked_argmax
from agent.policy.tracking import carry_forward, track

_DEFAULT = DrivingConfig()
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
_NO_LIMIT = 1e9


@dataclass(frozen=True)
class ShieldConfig:
    """The supervisor's settings (docs/shield.md explains each default and how it was chosen)."""

    #: How far ahead (s) a collision-free continuation must exist.
    horizon_s: int = 8
    #: Q-value (reward units) a lane change must gain over the best safe in-lane action.
    lane_change_margin: float = 5.0
    #: A follower's reaction time (s) before it brakes, in the braking model of the others.
    reaction_s: float = 1.0
    #: Clearance (m) beyond delta0 a plan keeps after the present instant: a tile, by which the
    #: next grid may show a vehicle nearer than this one did (docs/shield.md).
    plan_margin_m: float = 1.0
    #: Extra margin (m) on every sensed position. 0: a vehicle's run of tiles already spans
    #: every position its tiles allow (up to a tile more than its length).
    tile_slack_m: float = 0.0
    #: Smooth: a lane change is not reversed within this many seconds unless safety needs it.
    reversal_s: int = 5
    #: Smooth: a lane change needs a purpose, unless safety needs it: the ego's lane ends
    #: within sight; or at the desired speed the ego would come within ``headway_s`` of the
    #: vehicle ahead in its lane within this many seconds and the target lane's would take
    #: longer; or a faster vehicle behind it in its lane would reach it within this many
    #: seconds, and none in the target lane would. Never into a lane that ends within sight
    #: before its own. On an empty road the ego keeps its lane.
    purpose_s: float = 5.0
    #: The following distance (s at the desired speed) below which a slower leader holds the
    #: ego up: the two-second rule of driving schools.
    headway_s: float = 2.0

    def __post_init__(self) -> None:
        if not 1 <= self.horizon_s <= 120:  # the search's table holds depths as int8
            raise ValueError(f"horizon_s must be 1 to 120 s, got {self.horizon_s}")


@dataclass(frozen=True)
class Decision:
    """The supervisor's choice for N grids, and why."""

    actions: np.ndarray  # (N,) 0..7
    proposed: np.ndarray  # (N,) the network's best feasible action
    safe: np.ndarray  # (N, 8) which first options have a collision-free continuation
    emergency: np.ndarray  # (N,) no high-level action was safe

    @property
    def intervened(self) -> np.ndarray:
        """(N,) the choice differs from the proposal."""
        return self.actions != self.proposed


class SupervisorCounts:
    """Per slot of an env: how often the supervisor intervened, found no safe high-level
    action, and braked in emergency, this episode (the in-process supervisor's and the
    service's client's alike)."""

    KEYS = ("interventions", "emergencies", "emergency_brakes")

    def __init__(self) -> None:
        self._counts = np.zeros((0, len(self.KEYS)), dtype=np.int64)

    def add(self, actions: np.ndarray, proposed: np.ndarray, emergency: np.ndarray) -> None:
        """One decision of the first ``len(actions)`` slots."""
        n = len(actions)
        self._grow(n)
        self._counts[:n, 0] += actions != proposed
        self._counts[:n, 1] += emergency
        self._counts[:n, 2] += actions == EMERGENCY_BRAKE

    def start(self, slots: np.ndarray) -> None:
        """A new episode in each of ``slots`` (bool mask)."""
        slots = np.asarray(slots, dtype=bool)
        self._grow(len(slots))
        self._counts[: len(slots)][slots] = 0

    def finish(self, slot: int) -> dict[str, int]:
        """The counts of the episode that just ended in ``slot``."""
        self._grow(slot + 1)
        return {key: int(c) for key, c in zip(self.KEYS, self._counts[slot], strict=True)}

    def _grow(self, n: int) -> None:
        if len(self._counts) < n:
            more = np.zeros((n - len(self._counts), len(self.KEYS)), dtype=np.int64)
            self._counts = np.vstack([self._counts, more])


class ShieldedPolicy:
    """A :class:`QPolicy` under the supervisor. Counts, per slot of the env it drives, how
    often it intervened, found no safe high-level action and braked in emergency; the rollout
    adds them to each episode's record (:meth:`finish`)."""

    name = "rl-shield"
    #: The rollout hands :meth:`act` the env's :class:`RoadContext`.
    reads_road = True

    def __init__(
        self, base: QPolicy, cfg: ShieldConfig | None = None, driving: DrivingConfig = _DEFAULT
    ):
        self.base = base
        self.cfg = cfg or ShieldConfig()
        self.driving = driving
        self.path = base.path
        self.counts = SupervisorCounts()
        #: Per slot: its last vehicles (ghosts included), action and ego speed; None at a start.
        self._memory: list[tuple[np.ndarray, int, float] | None] = []
        self.lane_changes = LaneChangeMemory(self.cfg.reversal_s)
        #: The last :meth:`act`'s decision (why each action was taken).
        self.last_decision: Decision | None = None

    def provenance(self) -> dict[str, str]:
        return self.base.provenance()

    def act(self, grids: np.ndarray, context: RoadContext | None = None) -> np.ndarray:
        """The supervisor's actions for the grids of the env's slots, one step after another:
        it remembers each slot's vehicles to keep track of those the next grid hides."""
        grids = np.asarray(grids, dtype=np.float32).reshape(len(grids), -1)
        n = len(grids)
        ctx = context or RoadContext.open_road(n)
        self._grow(n)
        speeds = ego_speed(grids, self.driving)
        vehicles = [self._vehicles(i, grids[i], float(speeds[i]), ctx) for i in range(n)]
        ctx = self.lane_changes.context(ctx, n)
        decision = supervise(
            grids, self.base.q_values(grids), ctx, self.cfg, self.driving, vehicles
        )
        self.last_decision = decision
        self.lane_changes.add(decision.actions)
        for i in range(n):
            self._memory[i] = (vehicles[i], int(decision.actions[i]), float(speeds[i]))
        self.counts.add(decision.actions, decision.proposed, decision.emergency)
        return decision.actions

    def _vehicles(self, slot: int, grid: np.ndarray, now: float, ctx: RoadContext) -> np.ndarray:
        """The slot's sensed vehicles, and, where the others keep their speed, the ghosts of
        those its last grid showed and this one hides (:mod:`agent.policy.tracking`)."""
        sensed = sensed_vehicles(grid, self.driving, float(ctx.position_error[slot]))
        memory = self._memory[slot]
        if memory is None or not np.isnan(ctx.others_decel_mps2[slot]):
            return sensed
        before, action, speed_before = memory
        predicted = carry_forward(before, action, speed_before, now, self.driving.step_s)
        return track(sensed, predicted, grid, self.driving)

    def _grow(self, n: int) -> None:
        self._memory += [None] * (n - len(self._memory))

    def start(self, slots: np.ndarray, info: dict) -> None:
        """A new episode in each of ``slots`` (bool mask): its counts and memory start afresh."""
        slots = np.asarray(slots, dtype=bool)
        self._grow(len(slots))
        self.counts.start(slots)
        self.lane_changes.start(slots)
        for i in np.flatnonzero(slots):
            self._memory[i] = None

    def finish(self, slot: int) -> dict[str, int]:
        """The counts of the episode that just ended in ``slot``."""
        return self.counts.finish(slot)

    def decide(self, grids: np.ndarray, context: RoadContext | None = None) -> Decision:
        """The supervisor's choice for grids (N, 525), each on its own (no memory of earlier
        grids: what the service answers), and the network's proposal beside it."""
        grids = np.asarray(grids, dtype=np.float32).reshape(len(grids), -1)
        return supervise(grids, self.base.q_values(grids), context, self.cfg, self.driving)


def warm_up(driving: DrivingConfig = _DEFAULT) -> None:
    """Compile the search (or load it from numba's cache, a fraction of a second) now, so that
    the first decision does not wait seconds for it: a service's first shielded request."""
    grids = np.zeros((1, driving.grid.size), np.float32)  # free road at speed 0
    supervise(grids, np.zeros((1, len(Action))), RoadContext.open_road(1), driving=driving)


def supervise(
    grids: np.ndarray,
    q: np.ndarray,
    context: RoadContext | None = None,
    cfg: ShieldConfig | None = None,
    driving: DrivingConfig = _DEFAULT,
    vehicles: list[np.ndarray] | None = None,
) -> Decision:
    """The supervisor on its own: grids (N, 525) and their Q-values (N, 7) in reward units;
    ``vehicles``: each grid's vehicles, if not the ones it shows (a tracker's). A lane change of
    the last ``reversal_s`` seconds (``context.recent_lane_change``) it reverses only where
    safety needs it.

    It first asks for safety with ``plan_margin_m`` of extra clearance after the present
    instant; if no action has it, with none: the plan a step ago, seen a tile worse through the
    grid, then still passes. When nothing passes it chooses by blame first (:func:`_fallback`).
    A lane change safety does not need must be smooth: purposeful (:func:`_purposeful`), not a
    reversal, and worth ``lane_change_margin`` of Q-value over staying."""
    cfg = cfg or ShieldConfig()
    n = len(grids)
    ctx = context or RoadContext.open_road(n)
    feasible = feasible_actions(grids, driving)
    if ctx.action_mask is not None:
        feasible &= ctx.action_mask[:, : feasible.shape[1]]
    proposed = masked_argmax(q, feasible)
    if vehicles is None:  # read once for the passes below
        spec = driving.grid
        g = grids.reshape(n, spec.rows, spec.tiles)
        vehicles = [sensed_vehicles(g[i], driving, ctx.position_error[i]) for i in range(n)]
    strict, _ = safety(grids, ctx, cfg, driving, cfg.plan_margin_m, vehicles)
    relaxed, depth = safety(grids, ctx, cfg, driving, 0.0, vehicles)
    permitted = feasible & _lawful(grids, ctx, driving)
    allowed = permitted & strict[:, :EMERGENCY_BRAKE]
    loose = ~allowed.any(axis=1)
    allowed[loose] = permitted[loose] & relaxed[loose, :EMERGENCY_BRAKE]
    emergency = ~allowed.any(axis=1)
    hopeful = np.zeros_like(depth)
    blameless = np.zeros_like(depth)
    if emergency.any():
        rows = np.flatnonzero(emergency)
        subset = [vehicles[i] for i in rows]
        sub = ctx.rows(rows)
        # how long each option stays clear of everything the ego would be blamed for
        blameless[rows] = safety(grids[rows], sub, cfg, driving, 0.0, subset, blame=True)[1]
        # the grid's middle reading, to break the fallback's remaining ties
        middle = replace(cfg, tile_slack_m=-0.5 * driving.grid.tile_m)
        hopeful[rows] = safety(grids[rows], sub, middle, driving, 0.0, subset)[1]
    purpose = _purposeful(vehicles, grids, driving, cfg, ctx)
    reversal = -np.asarray(ctx.recent_lane_change, dtype=np.int64)  # the delta undoing it
    actions = np.empty(n, dtype=np.int64)
    changes = LANE_DELTA != 0
    for i in range(n):
        if emergency[i]:
            actions[i] = _fallback(depth[i], blameless[i], hopeful[i], q[i], permitted[i], cfg)
            continue
        in_lane = allowed[i] & ~changes
        smooth = allowed[i].copy()
        if in_lane.any():  # safety does not need a lane change: only a smooth one
            smooth &= ~changes | (purpose[i] & (LANE_DELTA != reversal[i]))
        best = int(masked_argmax(q[i : i + 1], smooth[None])[0])
        if changes[best] and in_lane.any():
            stay = int(masked_argmax(q[i : i + 1], in_lane[None])[0])
            if q[i, best] - q[i, stay] < cfg.lane_change_margin:
                best = stay
        actions[i] = best
    safe = strict | relaxed
    return Decision(actions, proposed, safe, emergency)


class LaneChangeMemory:
    """Per slot of an env: the ego's last lane change and how long ago, for the supervisor's
    smoothness (``recent_lane_change`` of :class:`RoadContext`): kept by the in-process
    supervisor and by the service's client alike, which sends it."""

    #: Seconds since a lane change for a slot that has made none.
    LONG_AGO = 1_000_000

    def __init__(self, window_s: int):
        self.window_s = window_s
        self._state = np.zeros((0, 2), dtype=np.int64)  # (direction, seconds since)

    def recent(self, n: int) -> np.ndarray:
        """(n,) the lane change within the window (+1 left, -1 right, 0 none)."""
        self._grow(n)
        s = self._state[:n]
        return np.where(s[:, 1] < self.window_s, s[:, 0], 0).astype(np.float64)

    def age_s(self, n: int) -> np.ndarray:
        """(n,) seconds since the last lane change began, at this decision (inf: none yet)."""
        self._grow(n)
        s = self._state[:n]
        return np.where(s[:, 0] != 0, self._age(s), np.inf)

    def context(self, ctx: RoadContext, n: int) -> RoadContext:
        """``ctx`` with this memory's state, as the supervisor reads it."""
        return replace(ctx, recent_lane_change=self.recent(n), lane_change_age_s=self.age_s(n))

    @staticmethod
    def _age(s: np.ndarray) -> np.ndarray:
        return (s[:, 1] + 1).astype(np.float64)  # counted from the decision that began it

    def add(self, actions: np.ndarray) -> None:
        """One decision of the first ``len(actions)`` slots."""
        n = len(actions)
        self._grow(n)
        delta = step_lane_delta(actions)
        self._state[:n, 1] += 1
        changed = np.flatnonzero(delta != 0)
        self._state[changed] = np.stack([delta[changed], np.zeros(len(changed), np.int64)], 1)

    def start(self, slots: np.ndarray) -> None:
        """A new episode in each of ``slots`` (bool mask)."""
        slots = np.asarray(slots, dtype=bool)
        self._grow(len(slots))
        self._state[: len(slots)][slots] = (0, self.LONG_AGO)

    def _grow(self, n: int) -> None:
        if len(self._state) < n:
            more = np.tile([0, self.LONG_AGO], (n - len(self._state), 1))
            self._state = np.vstack([self._state, more])


def _fallback(
    depth: np.ndarray,
    blameless: np.ndarray,
    hopeful: np.ndarray,
    q: np.ndarray,
    permitted: np.ndarray,
    cfg: ShieldConfig,
) -> int:
    """No high-level action is safe: choose by blame first. An option that stays clear of
    everything the ego would be blamed for through the horizon (whatever it meets is a
    rear-end in the lane it keeps) beats one that hits something ahead; then the longest
    clear time, then the longest blameless time, then the grid's middle reading (each vehicle
    half a tile smaller at both ends); Q-value only breaks what ties are left. The emergency
    brake where it alone is best."""
    never = blameless >= cfg.horizon_s
    keys = [(never[k], depth[k], blameless[k], hopeful[k]) for k in range(_OPTIONS)]
    ok = np.r_[permitted, True]  # the emergency brake is always permitted
    best = max(keys[k] for k in range(_OPTIONS) if ok[k])
    high = [k for k in range(EMERGENCY_BRAKE) if ok[k] and keys[k] == best]
    if not high:
        return EMERGENCY_BRAKE
    return int(max(high, key=lambda k: q[k]))


def _purposeful(
    vehicles: list[np.ndarray],
    grids: np.ndarray,
    driving: DrivingConfig,
    cfg: ShieldConfig,
    ctx: RoadContext,
) -> np.ndarray:
    """(N, 7): the lane changes that have a purpose (:attr:`ShieldConfig.purpose_s`); the
    other actions always have one. The ego's desired speed is capped by the speed limit: a car
    at the limit holds nobody up."""
    spec = driving.grid
    g = np.asarray(grids).reshape(-1, spec.rows, spec.tiles)
    out = np.ones((len(g), len(LANE_DELTA)), dtype=bool)
    v = ego_speed(grids, driving)
    inf = np.inf
    for i, seen in enumerate(vehicles):
        road_ends = lane_extent(g[i], driving)[:, 1]  # where each row's road ends ahead
        ends = road_ends[1] < np.inf  # the ego's lane ends within sight
        desired = min(driving.desired_speed_mps, float(ctx.speed_limit_mps[i]))
        ahead = [_held_up(seen, row, road_ends[row], desired, cfg) for row in range(spec.rows)]
        behind = [_caught_s(seen, row, float(v[i]), driving) for row in range(spec.rows)]
        for action in np.flatnonzero(LANE_DELTA != 0):
            target = 1 - int(LANE_DELTA[action])  # row 0 is the lane to the left
            if road_ends[target] < inf and road_ends[target] <= road_ends[1]:
                out[i, action] = False  # into a lane that ends first: only if safety needs it
                continue
            overtake = ahead[1] is not None and (
                ahead[target] is None or ahead[target] > ahead[1]  # a faster or farther leader
            )
            yield_ = behind[1] <= cfg.purpose_s and behind[target] > cfg.purpose_s
            out[i, action] = ends or overtake or yield_
    return out


def _held_up(
    vehicles: np.ndarray, row: int, road_end: float, desired: float, cfg: ShieldConfig
) -> tuple[float, float] | None:
    """(speed, distance) of what holds the ego up in a grid row: the nearest vehicle ahead of
    its front, or the row's end (a stopped obstacle), if at the desired speed the ego would
    come within ``headway_s`` of it within ``purpose_s``; None if nothing does."""
    ahead = vehicles[(vehicles[:, 0] == row) & (vehicles[:, 1] > 0.0)]
    obstacles = [(float(v), float(rear)) for rear, v in zip(ahead[:, 1], ahead[:, 3], strict=True)]
    if road_end < np.inf:
        obstacles.append((0.0, float(road_end)))
    if not obstacles:
        return None
    speed, gap = min(obstacles, key=lambda o: o[1])  # the nearest
    closing = desired - speed
    if closing <= SPEED_SLACK_MPS or gap - cfg.headway_s * desired > cfg.purpose_s * closing:
        return None
    return speed, gap


def _caught_s(vehicles: np.ndarray, row: int, speed: float, driving: DrivingConfig) -> float:
    """Seconds until the nearest vehicle behind the ego's rear in a grid row would reach it at
    today's speeds (inf: none, or not faster than the ego)."""
    rear = -driving.vehicle_length_m
    behind = vehicles[(vehicles[:, 0] == row) & (vehicles[:, 2] <= rear)]
    if not len(behind):
        return np.inf
    k = int(np.argmax(behind[:, 2]))
    closing = behind[k, 3] - speed
    gap = rear - behind[k, 2]
    return float(gap / closing) if closing > SPEED_SLACK_MPS else np.inf


def _lawful(grids: np.ndarray, ctx: RoadContext, driving: DrivingConfig) -> np.ndarray:
    """(N, 7): actions that do not take the ego past the speed limit (above it already: only
    the hardest high-level brake, and keep where that is not feasible, are left)."""
    v = ego_speed(grids, driving).astype(np.float64)
    v_next = v[:, None] + ACCELERATION_MPS2[None, :] * driving.step_s
    limit = ctx.speed_limit_mps[:, None]
    ok = v_next <= limit + SPEED_SLACK_MPS
    above = (v[:, None] > limit + SPEED_SLACK_MPS)[:, 0]
    hardest = MAX_BRAKE_MPS2 * driving.step_s
    ok[above] = v_next[above] <= (v[above] - hardest)[:, None] + SPEED_SLACK_MPS
    ok[above, int(Action.KEEP)] |= v[above] < hardest
    return ok


def safety(
    grids: np.ndarray,
    ctx: RoadContext,
    cfg: ShieldConfig,
    driving: DrivingConfig = _DEFAULT,
    margin_m: float = 0.0,
    vehicles: list[np.ndarray] | None = None,
    blame: bool = False,
) -> tuple[np.ndarray, np.ndarray]:
    """For each grid and first option (7 actions + emergency brake): whether a continuation
    stays clear for the horizon (N, 8), and for how many seconds the best one does (N, 8).
    ``margin_m``: clearance beyond delta0 asked of every instant after the present; ``blame``:
    clear only of what the ego would be blamed for (a vehicle from behind in the lane it keeps
    may hit it: :mod:`agent.contract.blame`)."""
    spec = driving.grid
    g = np.asarray(grids, dtype=np.float32).reshape(-1, spec.rows, spec.tiles)
    n = len(g)
    depth = np.zeros((n, _OPTIONS), dtype=np.int64)
    front = front_tile(driving)
    for i in range(n):
        if vehicles is None:
            seen = sensed_vehicles(g[i], driving, ctx.position_error[i])
        else:
            seen = vehicles[i]
        depth[i, _SEARCH_ORDER] = _first_options(
            seen,
            lane_extent(g[i], driving),
            float(g[i, 1, front - 1]),
            cfg,
            _others(ctx, i),
            driving,
            margin_m,
            float(min(ctx.speed_limit_mps[i], _NO_LIMIT)),
            blame,
            bool(ctx.lane_change_age_s[i] < _CUT_IN_S),
            float(ctx.position_error[i]),
        )
    return depth >= cfg.horizon_s, depth


def _others(ctx: RoadContext, i: int) -> np.ndarray:
    """The model of the others of scene ``i`` as the search takes it: (braking at all, a
    follower's braking, a leader's braking, a follower's acceleration before it brakes)."""
    decel = float(ctx.others_decel_mps2[i])
    if np.isnan(decel):  # they keep their speed (our simulator)
        return np.array([0.0, 1.0, 1.0, 0.0])
    leader = float(ctx.leaders_decel_mps2[i])
    accel = float(ctx.others_accel_mps2[i])
    return np.array(
        [1.0, decel, decel if np.isnan(leader) else leader, 0.0 if np.isnan(accel) else accel]
    )


def sensed_vehicles(
    grid: np.ndarray, driving: DrivingConfig = _DEFAULT, noise: float = 0.0
) -> np.ndarray:
    """The vehicles of one grid (3, 175) as rows of (grid row, rear, front, speed), positions
    in metres relative to the ego's front: runs of equal non-zero tiles, the ego's own excluded.

    A vehicle covering tiles j0..j1 has its rear in [j0, j0 + 1) and its front in (j1, j1 + 1]
    (tile metres from the grid's rear edge); the run spans both ends. A run shorter than a
    vehicle next to another's paint is partly hidden under it, and is stretched to a vehicle's
    length (and a tile) under that paint. With sensor ``noise`` (a front at distance d is
    shown at d (1 + e), |e| <= noise) the front may be anywhere in d / (1 +- noise), the rear a
    length behind it. A stopped vehicle paints the grid's ``stopped_value`` and is read as
    standing still.
    """
    spec = driving.grid
    front = front_tile(driving)
    ego_len = int(np.ceil(driving.vehicle_length_m / spec.tile_m))
    g = np.asarray(grid, dtype=np.float64).reshape(spec.rows, spec.tiles).copy()
    g[1, front - ego_len : front] = 0.0  # the ego
    out = []
    for row in range(spec.rows):
        values = g[row]
        occupied = values > 0
        starts = np.flatnonzero(
            occupied & ~np.r_[False, (values[1:] == values[:-1]) & occupied[:-1]]
        )
        for j0 in starts:
            j1 = j0
            while j1 + 1 < spec.tiles and values[j1 + 1] == values[j0]:
                j1 += 1
            rear = (j0 - front) * spec.tile_m
            end = (j1 + 1 - front) * spec.tile_m
            if end - rear <= driving.vehicle_length_m:  # maybe partly under a neighbour's paint
                hidden = driving.vehicle_length_m + spec.tile_m
                if j0 > 0 and occupied[j0 - 1]:
                    rear = min(rear, end - hidden)
                if j1 + 1 < spec.tiles and occupied[j1 + 1]:
                    end = max(end, rear + hidden)
            if noise > 0:  # the shown front lies in [rear + length, end]; the true one ...
                low = rear + driving.vehicle_length_m
                end = max(end / (1 + noise), end / (1 - noise))
                rear = min(low / (1 + noise), low / (1 - noise)) - driving.vehicle_length_m
            speed = 0.0 if values[j0] <= spec.stopped_value else values[j0]  # a stopped car
            out.append((row, rear, end, speed))
    return np.array(out, dtype=np.float64).reshape(-1, 4)


def lane_extent(grid: np.ndarray, driving: DrivingConfig = _DEFAULT) -> np.ndarray:
    """(3, 2) per grid row: where its road begins behind the ego and ends ahead (m from the
    ego's front), the contiguous non-off-road tiles around the ego; +-inf to the grid's edge
    (the road goes on beyond what is sensed) and an empty span for a row with no road beside
    the ego."""
    spec = driving.grid
    front = front_tile(driving)
    off = np.asarray(grid).reshape(spec.rows, spec.tiles) == spec.off_road_value
    out = np.empty((spec.rows, 2))
    for row in range(spec.rows):
        if off[row, front - 1]:
            out[row] = (np.inf, -np.inf)
            continue
        behind = np.flatnonzero(off[row, :front])
        ahead = np.flatnonzero(off[row, front:])
        out[row, 0] = (behind[-1] + 1 - front) * spec.tile_m if len(behind) else -np.inf
        out[row, 1] = ahead[0] * spec.tile_m if len(ahead) else np.inf
    return out


# Scalars of the search, packed so the compiled functions take one array: the ego's length,
# delta0, the plan margin, its speed cap, the speed limit, whether only conflicts the ego would
# be blamed for count (1.0) or all of them (0.0), and the model of the others (:func:`_others`:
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


@numba.njit(cache=True)
def _motion(v, leader, p, tau):
    """(displacement, speed, acceleration) at time ``tau`` of the horizon of a vehicle sensed
    at speed ``v``, under the model of the others (:func:`_others`, packed in ``p``): a leader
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
    if option == EMERGENCY_BRAKE:
        return True, row, -min(EMERGENCY_DECEL_MPS2, v)
    new_row = row - LANE_DELTA[option]  # grid row 0 is the lane to the left
    if new_row < 0 or new_row > 2:
        return False, row, 0.0
    a = ACCELERATION_MPS2[option]
    v1 = v + a
    slack = SPEED_SLACK_MPS
    if v1 < -slack or (a > 0 and (v1 > p[_VMAX] + slack or v1 > p[_LIMIT] + slack)):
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
def _first_options_core(vehicles, ends, v0, horizon, slack, p):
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
    out = np.zeros(_OPTIONS, dtype=np.int64)
    for n in range(_OPTIONS):
        option = _SEARCH_ORDER[n]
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


def _first_options(
    vehicles: np.ndarray,
    ends: np.ndarray,
    v0: float,
    cfg: ShieldConfig,
    others: np.ndarray,
    driving: DrivingConfig,
    margin_m: float,
    limit: float,
    blame: bool = False,
    came_in: bool = False,
    error: float = 0.0,
) -> np.ndarray:
    """Seconds each first option (in :data:`_SEARCH_ORDER`) stays clear, at most the horizon."""
    p = np.zeros(13)
    p[_EGO_LEN], p[_DELTA0], p[_MARGIN] = driving.vehicle_length_m, driving.delta0_m, margin_m
    p[_VMAX], p[_LIMIT], p[_BLAME] = driving.max_speed_mps, limit, float(blame)
    p[_BRAKING], p[_FOLLOWER_DECEL], p[_LEADER_DECEL], p[_ACCEL] = others
    p[_REACTION], p[_CAME_IN], p[_ERROR] = cfg.reaction_s, float(came_in), error
    return _first_options_core(
        np.ascontiguousarray(vehicles, dtype=np.float64),
        np.ascontiguousarray(ends, dtype=np.float64),
        float(v0),
        int(cfg.horizon_s),
        float(cfg.tile_slack_m),
        p,
    )
