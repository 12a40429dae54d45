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

import numpy as np

from agent.contract import ACCELERATION_MPS2, LANE_DELTA, Action, DrivingConfig
from agent.contract.actions import (
    BRAKE_DECELS_MPS2,
    BRAKES,
    EMERGENCY_BRAKE,
    MAX_BRAKE_MPS2,
    is_brake,
    step_lane_delta,
)
from agent.contract.feasible import SPEED_SLACK_MPS, ego_speed, feasible_actions, front_tile
from agent.contract.policies import PolicyName
from agent.contract.road import RoadContext
from agent.contract.sensing import SensedScene
from agent.policy.policies import Decision, QPolicy, masked_argmax
from agent.policy.tracking import SceneTracker, carry_forward, track

_DEFAULT = DrivingConfig()
#: The options of a decision: the 7 actions and the emergency brake (its index).
_OPTIONS = EMERGENCY_BRAKE + 1
#: An emergency's: those and the emergency brake's lighter steps.
_EMERGENCY_OPTIONS = len(BRAKES) + EMERGENCY_BRAKE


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
    #: Keep a way out: where the others keep their speed (our simulator's traffic), a faster
    #: car behind the ego in its lane that within this many seconds leaves less room between
    #: it and the slower one ahead than the ego needs there is a squeeze forming. A lane
    #: change out of it into a lane where none forms is then taken wherever it is safe,
    #: whatever its Q-value. 0: off.
    squeeze_s: float = 20.0
    #: Keep a way out: where the others keep their speed, a change from an edge lane into the
    #: middle one has a purpose (two ways out of it, not one) while a squeeze can form in the
    #: ego's lane, at whatever time (a faster car behind it than ahead of it).
    middle_way_out: bool = True
    #: Plan the lane ahead to the episode's end: where the others keep their speed and the list
    #: sensor is read (:class:`SensedScene`, our simulator), an action is safe only if some
    #: continuation of high-level actions after it stays clear of every vehicle the list
    #: shows, in every lane of the road, until the episode ends
    #: (:func:`agent.sim.dp.clear_actions`), wherever some action has one.
    plan_ahead: bool = True

    def __post_init__(self) -> None:
        if not 1 <= self.horizon_s <= 120:  # the search's table holds depths as int8
            raise ValueError(f"horizon_s must be 1 to 120 s, got {self.horizon_s}")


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
        self._counts[:n, 2] += is_brake(actions)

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

    name = PolicyName.RL_SHIELD
    #: The rollout hands :meth:`act` the env's :class:`RoadContext`, and its
    #: :class:`SensedScene` where the env has one (our simulator's) for ``plan_ahead``.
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
        self.lane_changes = LaneChangeMemory()
        self.scenes = SceneTracker(driving.step_s)
        #: The last :meth:`act`'s decision (why each action was taken).
        self.last_decision: Decision | None = None

    def provenance(self) -> dict[str, str]:
        return self.base.provenance()

    @property
    def reads_scene(self) -> bool:
        return bool(self.cfg.plan_ahead)

    def act(
        self,
        grids: np.ndarray,
        context: RoadContext | None = None,
        scene: SensedScene | None = None,
    ) -> np.ndarray:
        """The supervisor's actions for the grids of the env's slots, one step after another:
        it remembers each slot's vehicles to keep track of those the next grid hides."""
        grids = np.asarray(grids, dtype=np.float32).reshape(len(grids), -1)
        n = len(grids)
        ctx = context or RoadContext.open_road(n)
        self._grow(n)
        speeds = ego_speed(grids, self.driving)
        vehicles = [self._vehicles(i, grids[i], float(speeds[i]), ctx) for i in range(n)]
        ctx = self.lane_changes.context(ctx, n)
        if scene is not None and self.cfg.plan_ahead:
            scene = self.scenes.narrow(scene, ctx.position_error, ctx.others_keep_speed)
        decision = decide(self.base, grids, ctx, self.cfg, self.driving, vehicles, scene)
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
        if memory is None or not ctx.others_keep_speed[slot]:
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
        self.scenes.start(slots)
        for i in np.flatnonzero(slots):
            self._memory[i] = None

    def finish(self, slot: int) -> dict[str, int]:
        """The counts of the episode that just ended in ``slot``."""
        return self.counts.finish(slot)


def warm_up(driving: DrivingConfig = _DEFAULT) -> None:
    """Compile the search and the plan of the lane ahead (or load them from numba's cache, a
    fraction of a second) now, so that the first decision does not wait seconds for them: a
    service's first shielded request."""
    grids = np.zeros((1, driving.grid.size), np.float32)  # free road at speed 0
    one = np.ones((1, 1))
    scene = SensedScene(  # a car 30 m ahead in the ego's lane, two decisions left
        ego_lane=np.array([1]),
        ego_speed_mps=np.zeros(1),
        n_lanes=np.array([3]),
        steps_left=np.array([2]),
        lane=np.array([[1]]),
        front_m=30.0 * one,
        speed_mps=10.0 * one,
        length_m=driving.vehicle_length_m * one,
        sensed=np.ones((1, 1), dtype=bool),
    )
    q = np.zeros((1, len(Action)))
    supervise(grids, q, RoadContext.open_road(1), driving=driving, scene=scene)


def plan_kernels() -> list:
    """The compiled functions of the plan of the lane ahead (the DP's lattice searched for a
    clear path), for a cache check: the service's start-up makes one, as for the search."""
    from agent.sim.dp import clear_kernels  # numba

    return clear_kernels()


def decide(
    policy: QPolicy,
    grids: np.ndarray,
    road: RoadContext | None = None,
    cfg: ShieldConfig | None = None,
    driving: DrivingConfig = _DEFAULT,
    vehicles: list[np.ndarray] | None = None,
    scene: SensedScene | None = None,
) -> Decision:
    """THE decision of a served or in-process model: one forward pass of ``policy``, its best
    feasible action (``rl``), or with ``road`` the supervisor's choice over it (``rl-shield``).
    What it needs beyond the grids is explicit: ``road`` carries the supervisor's state (the
    ego's last lane change, which a client of the service sends), ``vehicles`` the in-process
    tracker's view of each grid (the service has none). ``/v1/act``, ``/v2`` and
    :class:`ShieldedPolicy` all decide here."""
    grids = np.asarray(grids, dtype=np.float32).reshape(len(grids), -1)
    network = policy.decide(grids)
    if road is None:
        return network
    return supervise(grids, network.q_values, road, cfg, driving, vehicles, network.feasible, scene)


def supervise(
    grids: np.ndarray,
    q: np.ndarray,
    context: RoadContext | None = None,
    cfg: ShieldConfig | None = None,
    driving: DrivingConfig = _DEFAULT,
    vehicles: list[np.ndarray] | None = None,
    by_grid: np.ndarray | None = None,
    scene: SensedScene | None = None,
) -> Decision:
    """The supervisor on its own: grids (N, 525) and their Q-values (N, 7) in reward units;
    ``vehicles``: each grid's vehicles, if not the ones it shows (a tracker's); ``by_grid``:
    the grids' feasible actions, if already read (the network's forward pass reads them, which
    :func:`decide` passes on). A lane change of
    the last ``reversal_s`` seconds (``context.recent_lane_change``, ``lane_change_age_s``) it
    reverses only where safety needs it.

    It first asks for safety with ``plan_margin_m`` of extra clearance after the present
    instant; if no action has it, with none: the plan a step ago, seen a tile worse through the
    grid, then still passes. When nothing passes it chooses by blame first (:func:`_fallback`).
    A lane change safety does not need must be smooth: purposeful (:func:`_purposeful`), not a
    reversal, and worth ``lane_change_margin`` of Q-value over staying."""
    cfg = cfg or ShieldConfig()
    n = len(grids)
    ctx = context or RoadContext.open_road(n)
    if by_grid is None:
        by_grid = feasible_actions(grids, driving)
    feasible = by_grid.copy()
    if ctx.action_mask is not None:
        feasible &= ctx.action_mask[:, : feasible.shape[1]]
    proposed = masked_argmax(q, feasible)
    if vehicles is None:  # read once for the passes below
        spec = driving.grid
        g = grids.reshape(n, spec.rows, spec.tiles)
        vehicles = [sensed_vehicles(g[i], driving, ctx.position_error[i]) for i in range(n)]
    strict, _ = safety(grids, ctx, cfg, driving, cfg.plan_margin_m, vehicles)
    relaxed, _ = safety(grids, ctx, cfg, driving, 0.0, vehicles)
    permitted = feasible & _lawful(grids, ctx, driving)
    tiers = [permitted & strict[:, :EMERGENCY_BRAKE], permitted & relaxed[:, :EMERGENCY_BRAKE]]
    allowed = tiers[0].copy()
    loose = ~allowed.any(axis=1)
    allowed[loose] = tiers[1][loose]
    allowed, planned = _clear_ahead(allowed, tiers, permitted, scene, ctx, cfg, driving)
    emergency = ~allowed.any(axis=1)
    # an emergency's keys, over its options (the lighter brakes too, where followers never
    # brake): how long each stays clear, and clear of everything the ego would be blamed for,
    # the grid's middle reading and the scene's (:func:`_fallback`)
    keys = np.zeros((4, n, _EMERGENCY_OPTIONS), dtype=np.int64)
    lighter = ctx.others_keep_speed  # the lighter brakes: only where followers never brake
    if emergency.any():
        rows = np.flatnonzero(emergency)
        subset = [vehicles[i] for i in rows]
        sub, e = ctx.rows(rows), grids[rows]
        middle = replace(cfg, tile_slack_m=-0.5 * driving.grid.tile_m)
        for k, (c, blame) in enumerate([(cfg, False), (cfg, True), (middle, False)]):
            d = safety(e, sub, c, driving, 0.0, subset, blame, lighter[rows])[1]
            keys[k, rows, : d.shape[1]] = d
        keys[3, rows, :_OPTIONS] = _likely(scene, rows, ctx, cfg, driving)
    squeeze = _squeezes(vehicles, ctx, driving)
    purpose = _purposeful(vehicles, grids, driving, cfg, ctx, squeeze)
    escape = _escapes(vehicles, squeeze, cfg, driving)
    # the delta that would undo a lane change of the last reversal_s seconds (no age: recent)
    age = np.asarray(ctx.lane_change_age_s)
    within = ~(np.isfinite(age) & (age > cfg.reversal_s))
    reversal = -np.where(within, ctx.recent_lane_change, 0).astype(np.int64)
    actions = np.empty(n, dtype=np.int64)
    changes = LANE_DELTA != 0
    for i in range(n):
        if emergency[i]:
            width = _EMERGENCY_OPTIONS if lighter[i] else _OPTIONS
            actions[i] = _fallback(*keys[:, i, :width], q[i], permitted[i], cfg)
            continue
        in_lane = allowed[i] & ~changes
        out = allowed[i] & escape[i]
        if out.any():  # a squeeze is forming: leave it while a safe way out is there
            actions[i] = int(masked_argmax(q[i : i + 1], out[None])[0])
            continue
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
    safe[planned, :EMERGENCY_BRAKE] = allowed[planned]  # clear to the episode's end, too
    return Decision(actions, proposed, q, by_grid, safe, emergency)


class LaneChangeMemory:
    """Per slot of an env: the ego's last lane change and how long ago, for the supervisor's
    smoothness (``recent_lane_change`` and ``lane_change_age_s`` of :class:`RoadContext`):
    kept by the in-process supervisor and by the service's client alike, which sends it. How
    long a change counts (``reversal_s``) is the supervisor's own setting, not the memory's."""

    #: Seconds since a lane change for a slot that has made none.
    LONG_AGO = 1_000_000

    def __init__(self) -> None:
        self._state = np.zeros((0, 2), dtype=np.int64)  # (direction, seconds since)

    def last(self, n: int) -> np.ndarray:
        """(n,) the last lane change (+1 left, -1 right, 0 none this episode)."""
        self._grow(n)
        return self._state[:n, 0].astype(np.float64)

    def age_s(self, n: int) -> np.ndarray:
        """(n,) seconds since the last lane change began, at this decision (inf: none yet)."""
        self._grow(n)
        s = self._state[:n]
        return np.where(s[:, 0] != 0, self._age(s), np.inf)

    def context(self, ctx: RoadContext, n: int) -> RoadContext:
        """``ctx`` with this memory's state, as the supervisor reads it."""
        return replace(ctx, recent_lane_change=self.last(n), lane_change_age_s=self.age_s(n))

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


def _clear_ahead(
    allowed: np.ndarray,
    tiers: list[np.ndarray],
    permitted: np.ndarray,
    scene: SensedScene | None,
    ctx: RoadContext,
    cfg: ShieldConfig,
    driving: DrivingConfig,
) -> tuple[np.ndarray, np.ndarray]:
    """(N, 7): the plan of the lane ahead over the search's choice (``plan_ahead``), and (N,)
    where it chose. Where the others keep their speed and a scene is read: the actions after
    which some continuation stays clear, until the episode ends, of every vehicle of the scene
    wherever its bounds let it be (the tracker's, :class:`SceneTracker`, which ``act``
    applies; else the sensor's error bound). Of the search's ``tiers`` (safe with the plan
    margin, then without), the first that has such actions; where none has, the ``permitted``
    ones (the search sees three lanes for ``horizon_s``, the plan every lane to the end). The
    search's ``allowed`` where no action is clear, elsewhere, and without a scene or the
    setting."""
    out, planned = allowed.copy(), np.zeros(len(allowed), dtype=bool)
    if scene is None or not cfg.plan_ahead:
        return out, planned
    from agent.sim.dp import clear_actions  # numba: loaded at the first decision

    for i in np.flatnonzero(ctx.others_keep_speed):
        traffic, ego = _planned(scene, i, ctx)
        clear = clear_actions(traffic, *ego, driving)
        for tier in [*tiers, permitted]:  # a millisecond or less each: no threads
            if (tier[i] & clear).any():
                out[i], planned[i] = tier[i] & clear, True
                break
    return out, planned


def _likely(
    scene: SensedScene | None,
    rows: np.ndarray,
    ctx: RoadContext,
    cfg: ShieldConfig,
    driving: DrivingConfig,
) -> np.ndarray:
    """(len(rows), 8): the options after which some continuation stays clear to the episode's
    end of every vehicle of the scene at the middle of its bounds (a central guess where the
    worst case leaves no option), for the fallback's last tie. None where the plan does not
    run (no scene, or others that brake); never the emergency brake, which the plan's lattice
    does not hold."""
    out = np.zeros((len(rows), _OPTIONS), dtype=bool)
    if scene is None or not cfg.plan_ahead:
        return out
    from agent.sim.dp import Traffic, clear_actions  # numba: loaded at the first decision

    for j, i in enumerate(rows):
        if not ctx.others_keep_speed[i]:
            continue
        bounded, ego = _planned(scene, i, ctx)
        middle = 0.5 * (bounded.front_lo_m + bounded.front_hi_m)
        at = Traffic(bounded.lanes, bounded.speeds_mps, middle, bounded.since_s)
        out[j, :EMERGENCY_BRAKE] = clear_actions(at, *ego, driving)
    return out


def _planned(scene: SensedScene, i: int, ctx: RoadContext):
    """Scene ``i`` as the plan of the lane ahead takes it: its vehicles within their bounds
    (:class:`agent.sim.dp.Traffic`), and the ego's lane, speed, the road's lanes and the
    decisions left (at least one)."""
    from agent.sim.dp import Traffic

    traffic = Traffic.sensed(scene, i, float(ctx.position_error[i]))
    ego = (int(scene.ego_lane[i]), float(scene.ego_speed_mps[i]), int(scene.n_lanes[i]))
    return traffic, (*ego, max(1, int(scene.steps_left[i])))


def _fallback(
    depth: np.ndarray,
    blameless: np.ndarray,
    hopeful: np.ndarray,
    likely: np.ndarray,
    q: np.ndarray,
    permitted: np.ndarray,
    cfg: ShieldConfig,
) -> int:
    """No high-level action is safe: choose by blame first. An option that stays clear of
    everything the ego would be blamed for through the horizon (whatever it meets is a
    rear-end in the lane it keeps) beats one that hits something ahead; then the longest
    clear time, then the longest blameless time, then the grid's middle reading (each vehicle
    half a tile smaller at both ends), then a path clear to the end with every vehicle of the
    scene at the middle of its bounds (``likely``, :func:`_likely`); Q-value only breaks what
    ties are left among the high-level actions. A brake where no high-level action is best:
    where the best stays out of the ego's fault through the horizon, the lightest of the best
    brakes, shedding no more speed than that needs (a car behind may run into what is shed:
    the lighter steps are searched only where followers never brake, our simulator's traffic);
    where it does not, the hardest, which hits the slowest if it cannot avoid. The emergency
    brake also where it ties the best when every option meets something the ego would be
    blamed for within the first second and none is likely clear: the collision is then this
    second whatever is chosen, and the option that sheds the most speed is the one that may
    still avoid it (the grid's reading was the worst) or hits the slowest. Each key has an
    entry per option: the 7, then the brakes (the emergency brake, or all of
    :data:`agent.contract.actions.BRAKES`)."""
    never = blameless >= cfg.horizon_s
    options = range(len(depth))
    keys = [(never[k], depth[k], blameless[k], hopeful[k], likely[k]) for k in options]
    ok = np.r_[permitted, np.ones(len(depth) - len(permitted), dtype=bool)]  # brakes: always
    best = max(keys[k] for k in options if ok[k])
    high = [k for k in range(EMERGENCY_BRAKE) if ok[k] and keys[k] == best]
    if best[2] == 0 and keys[EMERGENCY_BRAKE] == best:  # hopeless: shed the most
        return EMERGENCY_BRAKE
    if not high:
        brakes = [k for k in options if k >= EMERGENCY_BRAKE and keys[k] == best]
        decel = BRAKE_DECELS_MPS2[np.array(brakes) - EMERGENCY_BRAKE]
        return int(brakes[np.argmin(decel) if best[0] else np.argmax(decel)])
    return int(max(high, key=lambda k: q[k]))


def _purposeful(
    vehicles: list[np.ndarray],
    grids: np.ndarray,
    driving: DrivingConfig,
    cfg: ShieldConfig,
    ctx: RoadContext,
    squeeze: np.ndarray,
) -> np.ndarray:
    """(N, 7): the lane changes that have a purpose (:attr:`ShieldConfig.purpose_s`); the
    other actions always have one. The ego's desired speed is capped by the speed limit: a car
    at the limit holds nobody up. ``squeeze``: :func:`_squeezes`, for the way out."""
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
        # keep a way out (others at their speed): from an edge lane towards the other lanes
        # while a squeeze can form in the ego's lane
        edge = road_ends[[0, 2]] == -inf  # no road to the left / right (lane_extent)
        toward_middle = int(Action.LANE_RIGHT) if edge[0] else int(Action.LANE_LEFT)
        way_out = cfg.middle_way_out and edge.sum() == 1 and squeeze[i] < inf
        for action in np.flatnonzero(LANE_DELTA != 0):
            target = 1 - int(LANE_DELTA[action])  # row 0 is the lane to the left
            if road_ends[target] < inf and road_ends[target] <= road_ends[1]:
                out[i, action] = False  # into a lane that ends first: only if safety needs it
                continue
            overtake = ahead[1] is not None and (
                ahead[target] is None or ahead[target] > ahead[1]  # a faster or farther leader
            )
            yield_ = behind[1] <= cfg.purpose_s and behind[target] > cfg.purpose_s
            out[i, action] = ends or overtake or yield_ or (way_out and action == toward_middle)
    return out


def _squeezes(vehicles: list[np.ndarray], ctx: RoadContext, driving: DrivingConfig) -> np.ndarray:
    """(N,) seconds until a squeeze closes in the ego's lane (:func:`_squeeze_s`), read once
    for both ways out (:func:`_escapes`, ``middle_way_out``); inf where the others brake (SUMO:
    a follower there brakes for the ego, no squeeze forms)."""
    keep = ctx.others_keep_speed
    return np.array(
        [_squeeze_s(seen, 1, driving) if keep[i] else np.inf for i, seen in enumerate(vehicles)]
    )


def _escapes(
    vehicles: list[np.ndarray], squeeze: np.ndarray, cfg: ShieldConfig, driving: DrivingConfig
) -> np.ndarray:
    """(N, 7): the lane changes out of a squeeze that is forming in the ego's lane
    (``squeeze``: :func:`_squeezes`) into a lane where none is (:attr:`ShieldConfig.squeeze_s`);
    all False where the others brake or the setting is off."""
    out = np.zeros((len(vehicles), len(LANE_DELTA)), dtype=bool)
    if cfg.squeeze_s <= 0:
        return out
    for i, seen in enumerate(vehicles):
        if squeeze[i] > cfg.squeeze_s:
            continue  # no squeeze in the ego's lane (or the others brake): the lanes beside unread
        for action in np.flatnonzero(LANE_DELTA != 0):
            target = 1 - int(LANE_DELTA[action])  # row 0 is the lane to the left
            # whether the change is feasible and safe is `allowed`'s business
            out[i, action] = _squeeze_s(seen, target, driving) > cfg.squeeze_s
    return out


def _squeeze_s(vehicles: np.ndarray, row: int, driving: DrivingConfig) -> float:
    """Seconds until, at today's speeds, the room between the nearest vehicle behind the ego's
    rear in a grid row and the nearest one ahead of its front is less than the ego needs
    there: its length and delta0 at both ends, the contract's collision gap (inf: no such
    pair, or not closing; 0: too little already)."""
    follower = _nearest_behind(vehicles, row, driving)
    ahead = vehicles[(vehicles[:, 0] == row) & (vehicles[:, 1] >= 0.0)]
    if follower is None or not len(ahead):
        return np.inf
    leader = ahead[int(np.argmin(ahead[:, 1]))]
    closing = follower[3] - leader[3]
    if closing <= SPEED_SLACK_MPS:
        return np.inf
    spare = leader[1] - follower[2] - (driving.vehicle_length_m + 2 * driving.delta0_m)
    return max(0.0, float(spare / closing))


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
    follower = _nearest_behind(vehicles, row, driving)
    if follower is None:
        return np.inf
    closing = follower[3] - speed
    gap = -driving.vehicle_length_m - follower[2]
    return float(gap / closing) if closing > SPEED_SLACK_MPS else np.inf


def _nearest_behind(vehicles: np.ndarray, row: int, driving: DrivingConfig) -> np.ndarray | None:
    """The vehicle (row, rear, front, speed) whose front is nearest behind the ego's rear in a
    grid row; None if there is none."""
    behind = vehicles[(vehicles[:, 0] == row) & (vehicles[:, 2] <= -driving.vehicle_length_m)]
    return behind[int(np.argmax(behind[:, 2]))] if len(behind) else None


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
    lighter_brakes: bool | np.ndarray = False,
) -> tuple[np.ndarray, np.ndarray]:
    """For each grid and first option (7 actions + emergency brake, and its lighter steps where
    ``lighter_brakes``, for all grids or (N,) each): whether a continuation stays clear for the
    horizon (N, 8, or 14 with the lighter steps; 0 where a grid's are not searched), and for
    how many seconds the best one does. ``margin_m``: clearance beyond delta0 asked of
    every instant after the present; ``blame``: clear only of what the ego would be blamed
    for (a vehicle from behind in the lane it keeps may hit it: :mod:`agent.contract.blame`)."""
    from agent.policy.search import first_options  # numba: loaded at the first decision

    spec = driving.grid
    g = np.asarray(grids, dtype=np.float32).reshape(-1, spec.rows, spec.tiles)
    n = len(g)
    lighter = np.broadcast_to(np.asarray(lighter_brakes, dtype=bool), (n,))
    depth = np.zeros((n, _EMERGENCY_OPTIONS if lighter.any() else _OPTIONS), dtype=np.int64)
    front = front_tile(driving)
    for i in range(n):
        if vehicles is None:
            seen = sensed_vehicles(g[i], driving, ctx.position_error[i])
        else:
            seen = vehicles[i]
        options = first_options(
            seen,
            lane_extent(g[i], driving),
            float(g[i, 1, front - 1]),
            _others(ctx, i),
            horizon_s=cfg.horizon_s,
            reaction_s=cfg.reaction_s,
            tile_slack_m=cfg.tile_slack_m,
            margin_m=margin_m,
            limit_mps=float(ctx.speed_limit_mps[i]),
            blame=blame,
            lane_change_age_s=float(ctx.lane_change_age_s[i]),
            error=float(ctx.position_error[i]),
            driving=driving,
            lighter_brakes=bool(lighter[i]),
        )
        depth[i, : len(options)] = options
    return depth >= cfg.horizon_s, depth


def _others(ctx: RoadContext, i: int) -> np.ndarray:
    """The model of the others of scene ``i`` as the search takes it: (braking at all, a
    follower's braking, a leader's braking, a follower's acceleration before it brakes)."""
    if ctx.others_keep_speed[i]:  # our simulator
        return np.array([0.0, 1.0, 1.0, 0.0])
    decel = float(ctx.others_decel_mps2[i])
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
    vehicle next to another's paint, or at the window's edge, is partly hidden under it or
    beyond it, and is stretched to a vehicle's length (and a tile) that way, each end from the
    run as shown: a car entering the window from behind shows its front tiles only, and its
    rear, read as the first tile's, would be up to a vehicle nearer than it is (a tracker then
    keeps that bound). With sensor ``noise`` (a front at distance d is shown at d (1 + e),
    |e| <= noise) the front may be anywhere in d / (1 +- noise), the rear a length behind it.
    A stopped vehicle paints the grid's ``stopped_value`` and is read as standing still.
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
                seen_rear, seen_end = rear, end  # hidden at both ends: each from the run
                if j0 == 0 or occupied[j0 - 1]:
                    rear = min(seen_rear, seen_end - hidden)
                if j1 + 1 == spec.tiles or occupied[j1 + 1]:
                    end = max(seen_end, seen_rear + hidden)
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
