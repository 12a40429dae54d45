"""rl-shield on hand-made situations: each scene is a grid from the contract's own builder (the
ego in lane 1 of 3, its front at x = 0; lanes numbered as SUMO numbers them, grid row 0 = the
lane left of the ego) and Q-values chosen to prefer the dangerous action, so that every test
shows the supervisor overriding the network, and, beside it, the same scene without the threat,
where the network's choice stands. A lane change safety does not need must also have a purpose
(smooth driving): the scenes where the network's change should stand, or be refused for safety
alone, put a slow car ahead in the ego's lane (``SLOW_AHEAD``)."""

import numpy as np
import pytest

from agent.contract import ACCELERATION_MPS2, LANE_DELTA, Action, DrivingConfig
from agent.contract.actions import BRAKE_DECELS_MPS2, EMERGENCY_BRAKE, SUPERVISOR_ACTION_NAMES
from agent.contract.feasible import feasible_actions
from agent.contract.grid import VehicleView, build_grid
from agent.contract.road import RoadContext
from agent.policy import shield
from agent.policy.policies import Decision, QPolicy, masked_argmax
from agent.policy.registry import SHIPPED_MODELS
from agent.policy.shield import (
    ShieldConfig,
    ShieldedPolicy,
    _fallback,
    lane_extent,
    safety,
    sensed_vehicles,
    supervise,
)
from agent.policy.tracking import carry_forward, track
from agent.sim.freeway import FreewayBatch
from agent.sim.scenario import TrafficConfig

DRIVING = DrivingConfig()
CFG = ShieldConfig()
#: SUMO's model of the others, as the bridge states it (``SumoEpisode.road``, from
#: ``SumoTraffic``): its passenger cars brake at 4.5 m/s^2, a leader may brake at its
#: emergencyDecel, 9 m/s^2 (as hard as the ego's emergency brake), and a follower accelerates at
#: 2.6 m/s^2 during its reaction time before it brakes.
SUMO_DECEL, SUMO_LEADER_DECEL, SUMO_ACCEL = 4.5, 9.0, 2.6
LEFT, RIGHT = int(Action.LANE_LEFT), int(Action.LANE_RIGHT)
ACC1, ACC2 = int(Action.ACCELERATE_1), int(Action.ACCELERATE_2)
DEC1, DEC2 = int(Action.DECELERATE_1), int(Action.DECELERATE_2)
KEEP = int(Action.KEEP)
IN_LANE = (ACC1, ACC2, DEC1, DEC2, KEEP)
#: A network that always wants to go faster: accelerate hard, then keep; never brake.
RECKLESS = np.array([0.0, 0.0, 5.0, 10.0, -5.0, -10.0, 1.0])
#: A reason to change lanes (a change safety does not need must have one): a car crawling at
#: 5 m/s, its rear 35 m ahead in the ego's lane (2.2 s away at the desired speed), and no one
#: ahead in the lanes beside. Keeping speed behind it stays safe even where it may brake at
#: 9 m/s^2 (SUMO): a second at 15 m/s, then the emergency brake, is 28.5 m; it stops in 1.4 m.
SLOW_AHEAD = VehicleView(1, 40.0, 5.0, 5.0)


def V(lane: int, front_m: float, speed_mps: float, length_m: float = 5.0) -> VehicleView:
    return VehicleView(lane, front_m, length_m, speed_mps)


def scene(ego_speed: float, vehicles=(), ego_lane: int = 1, n_lanes: int = 3, road_mask=None):
    """One grid (1, 525): the ego's front at 0 in ``ego_lane``."""
    grid = build_grid(ego_lane, 0.0, ego_speed, list(vehicles), n_lanes, road_mask=road_mask)
    return grid.reshape(1, -1)


def road(
    n: int = 1,
    limit: float = np.inf,
    decel: float = np.nan,
    noise: float = 0.0,
    mask: np.ndarray | None = None,
    leaders: float = np.nan,
    accel: float = np.nan,
) -> RoadContext:
    """A context for n scenes: our simulator's by default (no limit, others keep their speed)."""
    return RoadContext(
        np.full(n, limit),
        np.full(n, decel),
        np.full(n, noise),
        mask,
        leaders_decel_mps2=np.full(n, leaders),
        others_accel_mps2=np.full(n, accel),
    )


def sumo(n: int = 1, **kwargs) -> RoadContext:
    """SUMO's context for n scenes: the others brake as the bridge says they may."""
    return road(n, decel=SUMO_DECEL, leaders=SUMO_LEADER_DECEL, accel=SUMO_ACCEL, **kwargs)


def prefer(*order: int, low: float = -50.0) -> np.ndarray:
    """Q-values (1, 7) ranking ``order`` first (10 apart: beyond any lane-change margin)."""
    q = np.full((1, 7), low)
    for rank, action in enumerate(order):
        q[0, action] = 100.0 - 10.0 * rank
    return q


def safe_set(grid, ctx=None, margin_m: float = 0.0) -> set[int]:
    ok, _ = safety(grid, ctx or road(), CFG, DRIVING, margin_m)
    return set(np.flatnonzero(ok[0]).tolist())


def decide(grid, q, ctx=None, cfg: ShieldConfig = CFG):
    d = supervise(grid, q, ctx, cfg, DRIVING)
    return int(d.actions[0]), d


def lane_end_mask(rows, end_m: int) -> np.ndarray:
    """Road everywhere but in ``rows`` from ``end_m`` ahead of the ego's front on."""
    mask = np.ones(DRIVING.grid.shape, dtype=bool)
    front = DRIVING.grid.behind_m
    for row in rows:
        mask[row, front + end_m :] = False
    return mask


def truth(vehicles, ego_lane: int = 1) -> np.ndarray:
    """Exact (row, rear, front, speed) rows of hand-placed vehicles: what the grid bounds."""
    return np.array(
        [(ego_lane + 1 - v.lane, v.front_m - v.length_m, v.front_m, v.speed_mps) for v in vehicles],
        dtype=np.float64,
    ).reshape(-1, 4)


class FixedQ:
    """A stand-in for the network: the same Q-values (7,) for every grid, or per call."""

    path = "fixed"

    def __init__(self, *q):
        self.qs = [np.asarray(x, dtype=np.float64).reshape(7) for x in q]
        self.calls = 0

    def q_values(self, grids):
        q = self.qs[min(self.calls, len(self.qs) - 1)]
        self.calls += 1
        return np.tile(q, (len(grids), 1))

    def decide(self, grids):
        q, feasible = self.q_values(grids), feasible_actions(grids)
        best = masked_argmax(q, feasible)
        return Decision(best, best, q, feasible)

    def provenance(self):
        return {"model": self.path, "model_sha256": "none"}


# -- the supervisor keeps what is safe -----------------------------------------------------------


def test_open_road_everything_is_safe_and_an_in_lane_proposal_stands():
    """Every option is safe on an empty road and every in-lane proposal stands. A lane change
    no longer does (it used to): safety does not need it and it has no purpose, so the ego
    keeps its lane (smooth driving; test_empty_road_a_lane_change_is_refused)."""
    grid = scene(15.0)
    assert safe_set(grid, margin_m=CFG.plan_margin_m) == set(range(8))
    for action in IN_LANE:
        chosen, d = decide(grid, prefer(action))
        assert chosen == action and not d.intervened[0] and not d.emergency[0]
    for action in (LEFT, RIGHT):
        chosen, d = decide(grid, prefer(action, KEEP))
        assert chosen == KEEP and d.intervened[0] and not d.emergency[0]


# -- a cut-in at a short gap ---------------------------------------------------------------------


@pytest.mark.parametrize("ctx", [road(), sumo()], ids=["keeps-speed", "brakes"])
def test_cut_in_at_short_gap_is_refused(ctx):
    """A car in the left lane, its rear 1 m ahead of the ego's front, as fast as the ego:
    changing into it is a collision; everything else is fine. A slow car ahead
    (``SLOW_AHEAD``) gives the change a purpose: it is refused for safety alone."""
    grid = scene(15.0, [V(2, 6.0, 15.0), SLOW_AHEAD])
    assert LEFT not in safe_set(grid, ctx)
    assert {RIGHT, KEEP, DEC1, DEC2} <= safe_set(grid, ctx)
    chosen, d = decide(grid, prefer(LEFT, KEEP), ctx)
    assert d.proposed[0] == LEFT and chosen == KEEP and d.intervened[0]


def test_cut_in_with_room_is_taken():
    """The same car 15 m further on: the change is safe and, with a slow car ahead to pass
    (``SLOW_AHEAD``: a purpose), the network's choice stands."""
    grid = scene(15.0, [V(2, 21.0, 15.0), SLOW_AHEAD])
    assert LEFT in safe_set(grid, margin_m=CFG.plan_margin_m)
    chosen, d = decide(grid, prefer(LEFT, KEEP))
    assert chosen == LEFT and not d.intervened[0]


def test_lane_delta_and_rows_agree():
    """The supervisor's row arithmetic: a left change (+1 lane) moves the ego to grid row 0."""
    grid = scene(15.0, [V(2, 6.0, 15.0)])  # left lane = row 0, blocked
    assert LANE_DELTA[LEFT] == 1 and LEFT not in safe_set(grid)
    grid = scene(15.0, [V(0, 6.0, 15.0)])  # right lane = row 2, blocked
    assert RIGHT not in safe_set(grid) and LEFT in safe_set(grid)


# -- a leader braking hard (SUMO's model of the others) ------------------------------------------


def one_lane(ego_speed: float, vehicles=()):
    """The ego on a one-lane road (no lane beside it to escape to)."""
    return scene(ego_speed, vehicles, ego_lane=0, n_lanes=1)


def test_leader_braking_hard_keep_and_accelerate_unsafe_braking_allowed():
    """15 m behind a leader as fast as the ego (15 m/s), which may brake at 9 m/s^2 at once:
    its rear stops 27.5 m ahead. Keeping speed or accelerating cannot stop in time; braking
    hard now still can. The best plans end in the emergency brake (9 m/s^2; in its last second
    the speed that is left): keep, 15 + 10.5 + 3 = 28.5 m, ends 1 m into the leader;
    decelerate_1, 26.5 m, 1 m short (delta0 is 2); decelerate_2, 14 + 8.5 + 2 = 24.5 m, 3 m
    short: clear, if without the plan's margin."""
    grid = one_lane(15.0, [V(0, 20.0, 15.0)])
    braking = sumo()
    ok = safe_set(grid, braking)
    assert not ok & {KEEP, ACC1, ACC2, LEFT, RIGHT}
    assert DEC2 in ok
    chosen, d = decide(grid, prefer(ACC2, KEEP, DEC1, DEC2), braking)
    assert chosen == DEC2 and d.intervened[0] and not d.emergency[0]
    # The same scene where the leader keeps its speed (our simulator): keeping is safe.
    assert KEEP in safe_set(grid, road(), CFG.plan_margin_m)
    assert decide(grid, prefer(KEEP, DEC2))[0] == KEEP


def test_leader_braking_hard_at_a_short_gap_emergency_brake():
    """8 m behind it (its rear stops 20.5 m ahead), none of the 7 actions can stop in time
    (decelerate_2's best plan, 24.5 m, ends 4 m into it); the emergency brake (9 m/s^2, as
    hard as the leader's) can: 10.5 + 3 = 13.5 m, 7 m short. So could its lighter step of 6
    m/s^2 for the first second, then the full brake (12 + 4.5 = 16.5 m, 3 m short of the rear
    read a tile nearer, 19.5 m; 5 m/s^2, 18.1 m, would end within delta0). Where the others
    brake (SUMO) a follower brakes for the ego too, so the supervisor sheds all it can: the
    full brake, and says so."""
    grid = one_lane(15.0, [V(0, 13.0, 15.0)])
    braking = sumo()
    assert safe_set(grid, braking) == {EMERGENCY_BRAKE}
    _, depth = safety(grid, braking, CFG, DRIVING, 0.0, lighter_brakes=True)
    by_decel = dict(zip(BRAKE_DECELS_MPS2.tolist(), depth[0, EMERGENCY_BRAKE:], strict=True))
    assert by_decel == {9.0: 8, 3.0: 1, 4.0: 1, 5.0: 2, 6.0: 8, 7.0: 8, 8.0: 8}
    chosen, d = decide(grid, prefer(KEEP, DEC2), braking)
    assert chosen == EMERGENCY_BRAKE and d.emergency[0] and d.intervened[0]
    assert d.proposed[0] == KEEP  # the network never proposes a brake


def test_at_the_roads_start_the_lightest_brake_that_keeps_clear():
    """Our simulator (followers never brake), the road's start under ±15 %: the ego at 17 m/s
    in the right lane, a car at 12 m/s shown 11 m ahead (truly 9.6-12.9 m). No high-level
    option is clear of every place it may be (changing left, the ego is in both lanes for the
    second); the full brake is, and so are its steps from 5 m/s^2 up. The supervisor takes
    brake_5, 17 to 12 m/s, not the full brake's 8 m/s, into which the next car to enter the
    road would run (docs/shield.md, what it cannot see)."""
    grid = scene(17.0, [V(0, 11.0, 12.0)], ego_lane=0)
    noisy = road(noise=0.15)
    _, depth = safety(grid, noisy, CFG, DRIVING, 0.0, lighter_brakes=True)
    h = CFG.horizon_s
    assert (depth[0, :EMERGENCY_BRAKE] < h).all()
    by_decel = dict(zip(BRAKE_DECELS_MPS2.tolist(), depth[0, EMERGENCY_BRAKE:], strict=True))
    assert by_decel == {9.0: h, 3.0: 0, 4.0: 0, 5.0: h, 6.0: h, 7.0: h, 8.0: h}
    chosen, d = decide(grid, prefer(KEEP), noisy)
    assert SUPERVISOR_ACTION_NAMES[chosen] == "brake_5" and d.emergency[0]
    # without the error bound the car is where it is shown: a lighter brake still does
    assert SUPERVISOR_ACTION_NAMES[decide(grid, prefer(KEEP))[0]] == "brake_3"


def test_leader_braking_with_lanes_beside_changes_lane():
    """10 m behind the braking leader on three lanes: no in-lane action is safe (decelerate_2's
    best plan, 24.5 m, ends 2 m into it, its rear stopping 22.5 m ahead), both changes are
    (during the change the ego still occupies its lane: the leader's braking closes 4.5 m of
    the 10 in that second), so the supervisor changes lanes whatever the margin asks (no
    in-lane action to prefer)."""
    grid = scene(15.0, [V(1, 15.0, 15.0)])
    braking = sumo()
    ok = safe_set(grid, braking, CFG.plan_margin_m)
    assert not ok & set(IN_LANE) and {LEFT, RIGHT} <= ok
    chosen, d = decide(grid, prefer(KEEP, DEC2, RIGHT, LEFT), braking)
    assert chosen == RIGHT and not d.emergency[0]


def test_too_close_to_stop_the_longest_surviving_option():
    """4 m behind a braking leader 1 m/s slower (14 m/s) on one lane nothing stays clear for
    the horizon: braking as hard as the leader, the ego still loses 1 m in the first second
    and 1.6 m more as it stops (13.5 m against its 10.9), ending within delta0 of it. The
    emergency brake stays clear longest (a second; decelerate_2 not one), so it is the
    fallback."""
    grid = one_lane(15.0, [V(0, 9.0, 14.0)])
    braking = sumo()
    _, depth = safety(grid, braking, CFG)
    assert depth[0].max() < CFG.horizon_s
    assert depth[0, EMERGENCY_BRAKE] > depth[0, :EMERGENCY_BRAKE].max()
    chosen, d = decide(grid, prefer(KEEP), braking)
    assert chosen == EMERGENCY_BRAKE and d.emergency[0]


def fallback(depth, q, permitted, blameless=None, hopeful=None, likely=None) -> int:
    """:func:`_fallback` on options (8,) or, with the lighter brakes, (14,); blameless: as
    long as each stays clear, by default (every conflict one the ego would be blamed for);
    likely: none, by default."""
    depth = np.asarray(depth)
    blameless = depth if blameless is None else np.asarray(blameless)
    hopeful = np.zeros(len(depth), dtype=np.int64) if hopeful is None else np.asarray(hopeful)
    likely = np.zeros(len(depth), dtype=bool) if likely is None else np.asarray(likely)
    return _fallback(depth, blameless, hopeful, likely, q, permitted, CFG)


def test_fallback_brakes_no_harder_than_staying_out_of_fault_needs():
    """Where a brake is best and it stays out of the ego's fault through the horizon, the
    lightest brake that does as well; where the best brakes meet something ahead within it,
    the hardest of them (it hits slowest). The brakes' entries: 9 m/s^2, then 3 to 8."""
    permitted, q, h = np.ones(7, dtype=bool), prefer(KEEP)[0], CFG.horizon_s
    clear = np.array([0, 0, 0, 0, 0, 2, 2, h, 1, 2, h, h, h, h])
    assert SUPERVISOR_ACTION_NAMES[fallback(clear, q, permitted)] == "brake_5"
    # only rear-ends within the horizon (blameless through it): still the lightest of the best
    rear_ended = np.array([0, 0, 0, 0, 0, 2, 2, 4, 1, 2, 4, 4, 4, 4])
    never = np.where(rear_ended == 4, h, rear_ended)
    assert SUPERVISOR_ACTION_NAMES[fallback(rear_ended, q, permitted, never)] == "brake_5"
    # the best brakes hit something ahead at 4 s: the hardest of them, the full brake
    assert fallback(rear_ended, q, permitted) == EMERGENCY_BRAKE
    # and of the lighter steps alone (the full brake worse), the hardest of the best
    ahead = np.array([0, 0, 0, 0, 0, 2, 2, 3, 1, 2, 4, 4, 4, 3])
    assert SUPERVISOR_ACTION_NAMES[fallback(ahead, q, permitted)] == "brake_7"
    # a high-level option as good as the best brake is taken instead
    assert fallback(np.r_[clear[:6], h, clear[7:]], q, permitted) == KEEP


def test_fallback_takes_the_longest_surviving_option():
    """Where every option's conflicts are the ego's fault (no option blameless through the
    horizon), the longest clear time decides, then the grid's middle reading, Q last."""
    permitted = np.ones(7, dtype=bool)
    q = prefer(KEEP, DEC1)[0]
    # A high-level option outlasts the brake: it is taken, whatever Q prefers.
    depth = np.array([0, 0, 0, 0, 0, 5, 2, 3])
    assert fallback(depth, q, permitted) == DEC2
    # The brake alone lasts longest.
    assert fallback([0, 0, 0, 0, 0, 2, 2, 3], q, permitted) == EMERGENCY_BRAKE
    # A tie among high-level ones (the brake no longer): Q decides.
    assert fallback([0, 0, 0, 0, 3, 3, 3, 3], q, permitted) == KEEP
    # A tie broken by the grid's middle reading, before Q.
    hopeful = np.array([0, 0, 0, 0, 6, 0, 2, 0])
    assert fallback([0, 0, 0, 0, 3, 3, 3, 3], q, permitted, hopeful=hopeful) == DEC1
    # An option not permitted (unlawful or infeasible) is never the fallback.
    permitted[DEC2] = False
    assert fallback(depth, q, permitted) == EMERGENCY_BRAKE


def test_fallback_brakes_when_every_option_is_hit_within_the_second():
    """Every option, the brake included, meets something the ego would be blamed for within
    the first second, under the worst reading and the middle one alike (the grid network's
    at-fault collision, docs/results.md): the brake, not Q's choice, sheds the most speed. Where
    the middle reading tells one option apart, or the first second is blameless, Q still
    breaks the tie as before."""
    permitted = np.ones(7, dtype=bool)
    q = prefer(KEEP, DEC1)[0]
    assert fallback(np.zeros(8, np.int64), q, permitted) == EMERGENCY_BRAKE
    hopeful = np.array([0, 0, 0, 0, 0, 0, 1, 0])
    assert fallback(np.zeros(8, np.int64), q, permitted, hopeful=hopeful) == KEEP
    blameless = np.full(8, 2)
    assert fallback(np.zeros(8, np.int64), q, permitted, blameless) == KEEP


def test_fallback_chooses_by_blame_first():
    """An option blameless through the horizon (all it meets is a rear-end in the lane it
    keeps) beats any that hits something, however long that one stays clear; then clear time,
    then blameless time; Q never comes first."""
    permitted = np.ones(7, dtype=bool)
    q = prefer(ACC2, KEEP, DEC2)[0]
    h = CFG.horizon_s
    # accelerate_2 stays clear 3 s, then hits the car ahead; decelerate_2 is rear-ended at
    # once, but nothing it meets is the ego's fault: it is taken, though Q and clear time
    # prefer accelerate_2.
    depth = np.array([0, 0, 0, 3, 0, 0, 0, 0])
    blameless = np.array([0, 0, 0, 3, 0, h, 0, 0])
    assert fallback(depth, q, permitted, blameless) == DEC2
    # Two blameless options: the one that stays clear longer (keep), whatever Q says.
    depth = np.array([0, 0, 0, 3, 0, 0, 1, 0])
    blameless = np.array([0, 0, 0, 3, 0, h, h, 0])
    assert fallback(depth, q, permitted, blameless) == KEEP
    # None blameless through the horizon, the same clear time: the longer blameless one.
    depth = np.array([0, 0, 0, 1, 0, 1, 0, 1])
    blameless = np.array([0, 0, 0, 1, 0, 4, 0, 2])
    assert fallback(depth, q, permitted, blameless) == DEC2
    # The emergency brake alone blameless: it is taken.
    depth = np.array([0, 0, 0, 3, 0, 0, 0, 0])
    blameless = np.array([0, 0, 0, 3, 0, 0, 0, h])
    assert fallback(depth, q, permitted, blameless) == EMERGENCY_BRAKE
    # A blameless option that is not permitted is not taken.
    permitted[DEC2] = False
    depth = np.array([0, 0, 0, 3, 0, 0, 0, 0])
    blameless = np.array([0, 0, 0, 3, 0, h, 0, 0])
    assert fallback(depth, q, permitted, blameless) == ACC2


def sandwich_one_lane():
    """One lane, the ego at 15 m/s: a car at 10 m/s, its rear 8 m ahead, and one at 21 m/s
    whose front is 8 m behind the ego's rear (our simulator: both keep their speed)."""
    return one_lane(15.0, [V(0, 13.0, 10.0), V(0, -13.0, 21.0)])


def test_fallback_prefers_a_rear_end_in_its_lane_to_hitting_the_car_ahead():
    """The sandwich on one lane: nothing stays clear. Accelerate_1 stays clear longest (a
    second: both gaps 8 - 5.5 = 2.5 m at its end, the follower 6 m/s faster, the leader 6 m/s
    slower), but then nothing keeps it off the car ahead: even the emergency brake closes
    6^2 / 18 = 2 m more. Braking hard is rear-ended within the first second, and surely so
    (the follower a tile further back still hits), but stays clear of the car ahead: a
    rear-end in the lane the ego keeps is not its fault. Keeping speed is rear-ended only
    just (8 - 6 = 2 m at the second's end), which a tile's doubt may undo: then it goes on
    into the car ahead, as accelerating does. The fallback takes a hard brake, whatever Q
    prefers; it used to take the second's gain, and hit the car ahead (issue 28)."""
    grid = sandwich_one_lane()
    ctx = road()
    _, depth = safety(grid, ctx, CFG)
    _, blameless = safety(grid, ctx, CFG, blame=True)
    depth, blameless = depth[0], blameless[0]
    assert depth.max() == depth[ACC1] == 1 and blameless[ACC1] < CFG.horizon_s
    braking = [DEC2, EMERGENCY_BRAKE]
    assert (depth[braking] < depth[ACC1]).all() and (blameless[braking] >= CFG.horizon_s).all()
    assert blameless[KEEP] < CFG.horizon_s  # a rear-end that may not come excuses nothing
    chosen, d = decide(grid, prefer(ACC1, ACC2, KEEP), ctx)
    assert d.emergency[0] and d.proposed[0] == ACC1
    assert chosen in braking


# -- a lane change into a fast car closing from behind -------------------------------------------


def test_lane_change_into_a_fast_car_from_behind_is_refused():
    """A car 20 m behind in the left lane at 25 m/s against the ego's 15: changing in front of
    it is hit from behind; the same car at the ego's speed leaves room. A slow car ahead
    (``SLOW_AHEAD``) gives the change its purpose in both."""
    fast = scene(15.0, [V(2, -20.0, 25.0), SLOW_AHEAD])
    assert LEFT not in safe_set(fast) and RIGHT in safe_set(fast)
    chosen, d = decide(fast, prefer(LEFT, KEEP))
    assert chosen == KEEP and d.intervened[0]
    slow = scene(15.0, [V(2, -20.0, 15.0), SLOW_AHEAD])
    assert LEFT in safe_set(slow, margin_m=CFG.plan_margin_m)
    assert decide(slow, prefer(LEFT, KEEP))[0] == LEFT


# -- a sandwich forming ahead --------------------------------------------------------------------


def test_sandwich_forming_ahead():
    """A slower car (10 m/s) 40 m ahead, a faster one (21 m/s) 20 m behind, in the ego's lane:
    braking for the one ahead gets the ego rear-ended, keeping speed runs into it; the way out
    (go, then change lanes) is safe. The network wants to brake: the supervisor does not. The
    room between the two is less than the ego needs in (60 - 9) / 11 = 4.6 s, a squeeze
    forming: it leaves the lane at once (the best of the ways out by Q); without the squeeze
    rule, it goes."""
    ahead, behind = V(1, 45.0, 10.0), V(1, -20.0, 21.0)
    grid = scene(15.0, [ahead, behind])
    strict = safe_set(grid, margin_m=CFG.plan_margin_m)
    assert not strict & {KEEP, DEC1, DEC2}
    assert {LEFT, RIGHT, ACC1, ACC2} <= strict
    q = prefer(DEC2, DEC1, KEEP, ACC1, LEFT)
    chosen, d = decide(grid, q)
    assert chosen == LEFT and d.intervened[0] and not d.emergency[0]
    chosen, d = decide(grid, q, cfg=ShieldConfig(squeeze_s=0.0))
    assert chosen == ACC1 and d.intervened[0] and not d.emergency[0]
    # No one behind: braking for the car ahead is what it should do.
    alone = scene(15.0, [ahead])
    assert {KEEP, DEC1, DEC2} <= safe_set(alone, margin_m=CFG.plan_margin_m)
    assert decide(alone, prefer(DEC2, DEC1))[0] == DEC2


def test_sandwich_already_closed_is_an_emergency():
    """Closer in (15 m ahead, 5 m behind at 21 m/s), no option stays clear: an emergency."""
    grid = scene(15.0, [V(1, 20.0, 10.0), V(1, -10.0, 21.0)])
    assert safe_set(grid) == set()
    _, d = decide(grid, prefer(DEC2))
    assert d.emergency[0]


# -- 15 % position noise -------------------------------------------------------------------------


def test_position_noise_makes_a_marginal_gap_unsafe():
    """5 m behind a car 1 m/s slower: keeping speed a second (the gap 4 m), then braking to its
    speed (0.06 m more), clears it by the plan's margin when the positions are exact; with
    +-15 % noise its front (10 m) may be at 10 / 1.15, its rear 3.7 m ahead: keeping's gap
    falls to 2.6 m, inside the margin; decelerate_1's to 3.2 m."""
    grid = scene(15.0, [V(1, 10.0, 14.0)])
    assert KEEP in safe_set(grid, road(), CFG.plan_margin_m)
    assert KEEP not in safe_set(grid, road(noise=0.15), CFG.plan_margin_m)
    assert decide(grid, prefer(KEEP, DEC1), road())[0] == KEEP
    chosen, d = decide(grid, prefer(KEEP, DEC1), road(noise=0.15))
    assert chosen == DEC1 and d.intervened[0]


@pytest.mark.parametrize("front", [30.4, 62.0, -12.3, -40.7])
@pytest.mark.parametrize("error", [-0.15, -0.07, 0.0, 0.15])
def test_noisy_extent_contains_the_true_vehicle(front, error):
    """A front at d shown at d (1 + e), |e| <= 15 % (as our simulator draws it): the sensed
    extent still contains where the vehicle really is."""
    grid = build_grid(1, 0.0, 15.0, [V(2, front * (1 + error), 14.0)])
    seen = sensed_vehicles(grid, DRIVING, 0.15)
    assert len(seen) == 1
    _, rear, end, speed = seen[0]
    assert rear <= front - 5.0 and front <= end and speed == pytest.approx(14.0)
    # Without the error bound the shown position is all the supervisor believes.
    if abs(error) >= 0.07:
        _, rear0, end0, _ = sensed_vehicles(grid, DRIVING, 0.0)[0]
        assert not (rear0 <= front - 5.0 and front <= end0)


# -- a speed limit below 21 m/s ------------------------------------------------------------------


def test_speed_limit_no_acceleration_past_it():
    grid = scene(13.0)
    q = prefer(ACC2, ACC1, KEEP)
    assert decide(grid, q, road())[0] == ACC2  # no limit: the network's choice
    assert decide(grid, q, road(limit=15.0))[0] == ACC2  # exactly on the limit is lawful
    assert decide(grid, q, road(limit=14.5))[0] == ACC1
    chosen, d = decide(grid, q, road(limit=13.89))  # the grid network's 50 km/h
    assert chosen == KEEP and d.intervened[0]


def test_speed_limit_above_it_the_supervisor_brakes():
    """17.9 m/s on a 13.89 m/s road (what the plain policy drove on the grid network): only the
    hardest high-level brake is left, whatever the network prefers."""
    grid = scene(17.9)
    chosen, d = decide(grid, prefer(ACC2, KEEP, LEFT, DEC1), road(limit=13.89))
    assert chosen == DEC2 and d.intervened[0] and not d.emergency[0]
    assert decide(grid, prefer(KEEP), road(limit=20.0))[0] == KEEP


def test_speed_limit_holds_on_real_grids():
    """Many scenes of our simulator at 1 veh./s, a network that always wants to accelerate and
    a 15 m/s limit: no decision takes the ego past the limit from at or below it."""
    n = 64
    batch = FreewayBatch(n, TrafficConfig(entry_interval_s=1.0))
    batch.load_seeded(range(n), 3, range(n))
    grids = np.concatenate([batch.step(np.full(n, KEEP)).obs for _ in range(3)])
    speeds = grids[:, DRIVING.grid.tiles + DRIVING.grid.behind_m - 1].astype(np.float64)
    q = np.tile(RECKLESS, (len(grids), 1))
    plain = masked_argmax(q, feasible_actions(grids))
    limit = 15.0
    ctx = road(len(grids), limit=limit)
    actions = supervise(grids, q, ctx, CFG, DRIVING).actions
    accel = np.where(actions == EMERGENCY_BRAKE, -1.0, ACCELERATION_MPS2[actions % 7])
    below = speeds <= limit
    assert below.sum() > 100
    assert np.all(speeds[below] + accel[below] <= limit + 1e-3)
    assert np.any(speeds[below] + ACCELERATION_MPS2[plain[below]] > limit)  # it would


# -- a lane that ends ----------------------------------------------------------------------------


def test_lane_extent_reads_where_a_lane_ends():
    grid = scene(15.0, road_mask=lane_end_mask([1], 20))
    ext = lane_extent(grid[0])
    assert ext[1, 1] == 20.0 and ext[1, 0] == -np.inf
    assert np.all(np.isinf(ext[[0, 2]])) and ext[0, 1] == np.inf
    # A row without road beside the ego has an empty span.
    edge = lane_extent(scene(15.0, ego_lane=2)[0])
    assert edge[0, 0] > edge[0, 1]


def test_lane_that_ends_change_lanes():
    """The ego's lane ends 20 m ahead at 15 m/s: no in-lane action stops in time, changing
    lanes does; the network wants to keep going."""
    grid = scene(15.0, road_mask=lane_end_mask([1], 20))
    ok = safe_set(grid, margin_m=CFG.plan_margin_m)
    assert not ok & set(IN_LANE) and {LEFT, RIGHT} <= ok
    assert decide(grid, prefer(KEEP, LEFT, RIGHT))[0] == LEFT
    # The route does not continue on the left: the right it is.
    no_left = np.ones((1, 7), dtype=bool)
    no_left[0, LEFT] = False
    assert decide(grid, prefer(KEEP, LEFT, RIGHT), road(mask=no_left))[0] == RIGHT
    # 60 m ahead there is time to keep going a second and change later.
    far = scene(15.0, road_mask=lane_end_mask([1], 60))
    assert decide(far, prefer(KEEP, LEFT))[0] == KEEP


def test_road_that_ends_brake():
    """Every lane ends 27 m ahead: keeping speed a second, then the emergency brake, takes
    15 + 10.5 + 3 = 28.5 m and drives off the road; decelerate_1 first stops in 26.5 m,
    decelerate_2 in 24.5 m, before it."""
    grid = scene(15.0, road_mask=lane_end_mask([0, 1, 2], 27))
    ok = safe_set(grid, margin_m=CFG.plan_margin_m)
    assert not ok & {KEEP, ACC1, ACC2, LEFT, RIGHT} and {DEC1, DEC2} <= ok
    chosen, d = decide(grid, prefer(KEEP, ACC1, LEFT, DEC2))
    assert chosen == DEC2 and d.intervened[0]
    open_road = scene(15.0)
    assert decide(open_road, prefer(KEEP, DEC2))[0] == KEEP


# -- the lane-change margin ----------------------------------------------------------------------


def test_lane_change_margin():
    """A purposeful change (``SLOW_AHEAD``) must buy the margin over keeping."""
    grid = scene(15.0, [SLOW_AHEAD])
    q = np.zeros((1, 7))
    q[0, KEEP] = 10.0
    q[0, LEFT] = 10.0 + CFG.lane_change_margin - 0.1
    chosen, d = decide(grid, q)
    assert chosen == KEEP and d.proposed[0] == LEFT and d.intervened[0]
    assert decide(grid, q, cfg=ShieldConfig(lane_change_margin=0.0))[0] == LEFT
    q[0, LEFT] = 10.0 + CFG.lane_change_margin + 0.1
    assert decide(grid, q)[0] == LEFT


def test_lane_change_margin_is_over_the_best_safe_in_lane_action():
    """Keeping is unsafe (17 m behind a leader as fast, which may brake at 9 m/s^2: keep's best
    plan ends 1 m short of it, within delta0), braking hard (5 m short) and both changes are
    safe: the change must beat the hard brake's Q by the margin, not keep's."""
    grid = scene(15.0, [V(1, 22.0, 15.0)])
    braking = sumo()
    ok = safe_set(grid, braking, CFG.plan_margin_m)
    assert KEEP not in ok and {DEC2, LEFT} <= ok
    q = np.full((1, 7), -50.0)
    q[0, KEEP], q[0, LEFT], q[0, DEC2] = 20.0, 12.0, 8.0  # left gains 4 over the safe brake
    assert decide(grid, q, braking)[0] == DEC2
    q[0, DEC2] = 6.0  # now it gains 6
    assert decide(grid, q, braking)[0] == LEFT


# -- smooth: a lane change needs a purpose and is not reversed ----------------------------------


def test_empty_road_a_lane_change_is_refused():
    """On an empty road a change safety does not need has no purpose: the ego keeps its lane,
    however much the network wants the change; behind a car at the desired speed too (there
    is nothing to gain). A slow car ahead (``SLOW_AHEAD``) is a purpose: the change stands."""
    q = prefer(LEFT, KEEP)
    q[0, LEFT] = 1000.0  # far beyond the lane-change margin
    for vehicles in ([], [V(1, 40.0, DRIVING.desired_speed_mps)]):
        grid = scene(15.0, vehicles)
        assert LEFT in safe_set(grid, margin_m=CFG.plan_margin_m)
        chosen, d = decide(grid, q)
        assert chosen == KEEP and d.proposed[0] == LEFT and d.intervened[0]
    assert decide(scene(15.0, [SLOW_AHEAD]), q)[0] == LEFT
    # The two-lane grid network at 13.89 m/s, where a network that wanted to change every
    # second used to weave: ShieldedPolicy keeps its lane, step after step.
    grid = scene(13.89, ego_lane=0, n_lanes=2)
    policy = ShieldedPolicy(FixedQ(q[0]))
    policy.start(np.ones(1, dtype=bool), {})
    for _ in range(10):
        assert policy.act(grid, road(limit=13.89)).tolist() == [KEEP]
    assert policy.finish(0)["interventions"] == 10


def lane_two_ending(ahead_m: int):
    """The ego at 16 m/s in lane 2, the left of three, which ends ``ahead_m`` ahead (beyond
    sight at 100 m); a car as fast as the ego with its rear 20 m ahead in lane 1, its right."""
    mask = lane_end_mask([1], ahead_m)
    return scene(16.0, [V(1, 25.0, 16.0)], ego_lane=2, road_mask=mask)


def test_a_lane_change_is_not_reversed_within_reversal_s_unless_safety_needs_it():
    """The ego at 16 m/s in lane 1 behind a car as fast (its rear 20 m ahead: 4 s away at the
    desired speed), lane 2 on its left free as far as it sees: the network changes left. Lane
    2 ends 100 m ahead, which the ego sees once it is there (84 m). The network then wants to
    change back right: that has a purpose (the ego's lane ends within sight), it is safe, and
    the stateless supervisor takes it; ShieldedPolicy refuses it for the ``reversal_s`` seconds
    after the change while keeping its lane is safe. The end comes 16 m nearer every second:
    84, 68, 52, 36, 20 m. At 20 m no in-lane action stops before it (decelerate_2's best plan
    takes 15 + 9.5 + 2.5 = 27 m), so safety needs the change back, and it is taken, inside the
    window. With a window of 2 s it is taken as the window ends, 52 m before the lane's end."""
    start = scene(16.0, [V(1, 25.0, 16.0)])
    q_left, q_right = prefer(LEFT, KEEP)[0], prefer(RIGHT, KEEP)[0]
    assert decide(start, prefer(LEFT, KEEP))[0] == LEFT
    for k in range(1, 5):
        grid = lane_two_ending(100 - 16 * k)
        assert {RIGHT, KEEP} <= safe_set(grid, margin_m=CFG.plan_margin_m)
        assert decide(grid, prefer(RIGHT, KEEP))[0] == RIGHT
    last = lane_two_ending(20)
    assert not safe_set(last) & set(IN_LANE)
    assert RIGHT in safe_set(last, margin_m=CFG.plan_margin_m)
    for cfg, expected in [
        (CFG, [LEFT, KEEP, KEEP, KEEP, KEEP, RIGHT]),
        (ShieldConfig(reversal_s=2), [LEFT, KEEP, KEEP, RIGHT]),
    ]:
        policy = ShieldedPolicy(FixedQ(q_left, q_right), cfg)
        policy.start(np.ones(1, dtype=bool), {})
        actions = [int(policy.act(start)[0])]
        for k in range(1, len(expected)):
            actions.append(int(policy.act(lane_two_ending(100 - 16 * k))[0]))
            assert policy.last_decision.proposed.tolist() == [RIGHT]
        assert actions == expected, cfg.reversal_s
    # A new episode forgets the change: the first grid of it is taken on its own.
    policy.start(np.ones(1, dtype=bool), {})
    assert policy.act(lane_two_ending(84)).tolist() == [RIGHT]


# -- what the grid tells: sensed vehicles --------------------------------------------------------


@pytest.mark.parametrize(
    "vehicle",
    [V(1, 20.3, 14.5), V(1, 20.0, 14.5), V(2, 55.75, 12.25), V(0, -30.6, 16.5), V(2, -0.4, 15.5)],
    ids=lambda v: f"lane{v.lane}@{v.front_m}",
)
def test_sensed_vehicles_read_back_within_a_tile(vehicle):
    grid = build_grid(1, 0.0, 15.0, [vehicle])
    seen = sensed_vehicles(grid, DRIVING)
    assert seen.shape == (1, 4)
    row, rear, end, speed = seen[0]
    true_rear, true_front = vehicle.front_m - vehicle.length_m, vehicle.front_m
    assert row == 2 - vehicle.lane and speed == vehicle.speed_mps
    assert rear <= true_rear < rear + 1.0
    assert end - 1.0 < true_front <= end


def test_stopped_car_ahead_is_seen_and_the_supervisor_brakes():
    """The tail of a queue on a one-lane ramp in SUMO: a car standing still, its rear 28 m
    ahead of the ego at 15 m/s. It paints the grid's stopped value (the paper's grid painted 0,
    free road) and is read back as a vehicle at speed 0. Keeping speed a second, then the
    emergency brake, takes 28.5 m: into it; decelerate_2 first stops in 24.5 m, 3.5 m short.
    The network, which would keep its speed, is overruled. The same grid painted as the paper
    painted it shows free road, and keeping stands."""
    spec = DRIVING.grid
    grid = one_lane(15.0, [V(0, 33.0, 0.0)])
    tiles = grid.reshape(spec.shape)[1, spec.behind_m + 28 : spec.behind_m + 33]
    assert spec.stopped_value > 0 and np.all(tiles == np.float32(spec.stopped_value))
    seen = sensed_vehicles(grid[0], DRIVING)
    np.testing.assert_allclose(seen, [[1.0, 28.0, 33.0, 0.0]])
    ctx = sumo()
    ok = safe_set(grid, ctx, CFG.plan_margin_m)
    assert not ok & {KEEP, ACC1, ACC2, DEC1} and DEC2 in ok
    chosen, d = decide(grid, prefer(KEEP, ACC1), ctx)
    assert chosen == DEC2 and d.intervened[0] and not d.emergency[0]
    blind = np.where(grid == np.float32(spec.stopped_value), spec.free_value, grid)
    assert len(sensed_vehicles(blind[0], DRIVING)) == 0
    assert decide(blind, prefer(KEEP, ACC1), ctx)[0] == KEEP


def test_sensed_vehicles_exclude_the_ego():
    assert sensed_vehicles(scene(15.0)[0], DRIVING).shape == (0, 4)


def test_partly_hidden_vehicle_is_stretched_under_the_paint():
    """A car whose front 3 m lie under a faster one painted over it shows 2 tiles: its extent
    is stretched under the other's paint, so it still contains the car."""
    slow, fast = V(2, 20.3, 14.0), V(2, 22.6, 16.0)
    seen = sensed_vehicles(build_grid(1, 0.0, 15.0, [slow, fast]), DRIVING)
    hidden = seen[seen[:, 3] == 14.0][0]
    assert hidden[2] - hidden[1] > 5.0  # the run itself is 2 m
    assert hidden[1] <= 15.3 and 20.3 <= hidden[2]


@pytest.mark.parametrize("error", [0.0, 0.05])
@pytest.mark.parametrize(
    "front",
    [-71.05, -72.5, -74.6, 100.4, 103.2],
    ids=lambda f: f"front{f}",
)
def test_a_vehicle_at_the_windows_edge_is_contained(front, error):
    """A car across the window's rear edge (75 m behind) shows only its front tiles, one
    across its front edge (100 m ahead) only its rear tiles: the extent still contains the
    whole car, shown under the error bound too. Validate episode 813 at +-5 %: a car entered
    from behind with its rear 0.27 m beyond the edge, its rear was read as the first tile's,
    the tracker kept that bound for 30 s, and the supervisor changed lanes into a gap it
    thought 0.27 m longer than it was (at fault)."""
    grid = build_grid(1, 0.0, 15.0, [V(2, front, 16.0)])
    shown = sensed_vehicles(grid, DRIVING, error)
    assert len(shown) == 1
    _, rear, end, _ = shown[0]
    assert rear <= front - 5.0 and front <= end


def test_vehicle_hidden_at_both_ends_is_stretched_both_ways():
    """A slow car with a faster one over each end shows 2 tiles between their paints: it may
    lie under either, so its extent is stretched both ways, each from the run it shows (the
    rear stretched first used to leave the front where the run ends)."""
    behind, slow, ahead = V(2, 16.5, 16.0), V(2, 20.3, 14.0), V(2, 24.6, 17.0)
    seen = sensed_vehicles(build_grid(1, 0.0, 15.0, [slow, behind, ahead]), DRIVING)
    hidden = seen[seen[:, 3] == 14.0][0]
    assert hidden[1] <= 15.3 and 20.3 <= hidden[2]


def test_vehicle_with_one_tile_hidden_is_still_contained():
    slow, fast = V(2, 20.3, 14.0), V(2, 25.1, 16.0)  # the fast one's rear at 20.1 covers 20..21
    seen = sensed_vehicles(build_grid(1, 0.0, 15.0, [slow, fast]), DRIVING)
    hidden = seen[seen[:, 3] == 14.0][0]
    assert hidden[1] <= 15.3 and 20.3 <= hidden[2]


# -- what earlier grids tell: the tracker --------------------------------------------------------


def test_carry_forward_moves_each_vehicle_at_its_speed():
    vehicles = np.array([[0.0, 10.0, 15.0, 20.0], [1.0, -20.0, -15.0, 11.0]])
    # The ego kept 15 m/s: the left car gains 5 m, the one behind loses 4.
    out = carry_forward(vehicles, KEEP, 15.0, 15.0, 1.0)
    np.testing.assert_allclose(out, [[0, 15, 20, 20], [1, -24, -19, 11]])
    # The ego braked in emergency from 15 to 6 (10.5 m): rows unchanged.
    out = carry_forward(vehicles, EMERGENCY_BRAKE, 15.0, 6.0, 1.0)
    np.testing.assert_allclose(out, [[0, 19.5, 24.5, 20], [1, -19.5, -14.5, 11]])
    # The ego went left: the left car is now in its row, the one in its row on its right.
    out = carry_forward(vehicles, LEFT, 15.0, 15.0, 1.0)
    assert out[:, 0].tolist() == [1.0, 2.0]
    # ... and right: the left car is two rows away, out of the grid.
    assert carry_forward(vehicles, RIGHT, 15.0, 15.0, 1.0)[:, 0].tolist() == [0.0]


def ghost_scene(*others: VehicleView):
    """Two cars in the left lane, 17 m/s behind 12 m/s, the ego at 12 keeping its speed; one
    second on the fast one has caught up and lies exactly under the slow one's paint.
    ``others``: vehicles as fast as the ego, in both grids at the same place."""
    before = [V(2, -20.0, 17.0), V(2, -15.0, 12.0), *others]
    after = [V(2, -15.0, 17.0), V(2, -15.0, 12.0), *others]  # the fast one under the slow one
    return scene(12.0, before), scene(12.0, after)


def test_tracker_keeps_a_hidden_vehicle_as_a_ghost():
    g0, g1 = ghost_scene()
    s0, s1 = sensed_vehicles(g0[0], DRIVING), sensed_vehicles(g1[0], DRIVING)
    assert len(s0) == 2 and len(s1) == 1  # the fast one is not in the second grid
    tracked = track(s1, carry_forward(s0, KEEP, 12.0, 12.0, 1.0), g1[0], DRIVING)
    assert len(tracked) == 2
    ghost = tracked[tracked[:, 3] == 17.0][0]
    assert ghost[0] == 0 and ghost[1] <= -20.0 and ghost[2] >= -15.0
    # The ghost is what makes the change left unsafe (the grid alone says it is safe).
    assert LEFT in safe_set(g1)
    ok, _ = safety(g1, road(), CFG, DRIVING, 0.0, [tracked])
    assert not ok[0, LEFT]
    # Where the tiles they must cover are free, they have left: no ghosts.
    empty = scene(12.0)
    pred = carry_forward(s0, KEEP, 12.0, 12.0, 1.0)
    assert len(track(sensed_vehicles(empty[0], DRIVING), pred, empty[0], DRIVING)) == 0


def test_shielded_policy_remembers_the_hidden_vehicle():
    """The same two grids through ShieldedPolicy: after the first it knows the fast car is
    under the slow one's paint and refuses the change left the network wants; the stateless
    supervisor (what the service answers) on the second grid alone takes it. A car ahead in
    the ego's lane (25 m, at the ego's 12 m/s: 2.8 s away at the desired speed) gives the
    change its purpose."""
    g0, g1 = ghost_scene(V(1, 30.0, 12.0))
    base = FixedQ(prefer(KEEP)[0], prefer(LEFT, KEEP)[0], prefer(LEFT, KEEP)[0])
    policy = ShieldedPolicy(base)
    policy.start(np.ones(1, dtype=bool), {})
    assert policy.act(g0).tolist() == [KEEP]
    assert policy.act(g1).tolist() == [KEEP]
    assert policy.last_decision.proposed.tolist() == [LEFT]
    assert shield.decide(base, g1, RoadContext.open_road(1)).actions.tolist() == [LEFT]
    # A new episode forgets: the first grid of it is taken on its own.
    policy.start(np.ones(1, dtype=bool), {})
    assert policy.act(g1).tolist() == [LEFT]


def test_tracker_narrows_a_vehicle_over_two_steps():
    """A car 0.4 m/s faster than the ego, its front at 20.3: the grid bounds it to 6 m; the
    prediction from the last grid intersected with the new one narrows it, step by step, and
    it always contains the car."""
    fronts = [20.3, 20.7, 21.1]
    widths, vehicles = [], None
    for k, front in enumerate(fronts):
        grid = build_grid(1, 0.0, 15.0, [V(2, front, 15.4)])
        sensed = sensed_vehicles(grid, DRIVING)
        if k == 0:
            vehicles = sensed
        else:
            vehicles = track(sensed, carry_forward(vehicles, KEEP, 15.0, 15.0, 1.0), grid)
        assert len(vehicles) == 1
        _, rear, end, _ = vehicles[0]
        assert rear <= front - 5.0 + 1e-9 and front <= end + 1e-9
        widths.append(end - rear)
    assert widths[0] == pytest.approx(6.0)
    assert widths[0] > widths[1] > widths[2] >= 5.0
    np.testing.assert_allclose(widths, [6.0, 5.6, 5.4], atol=1e-9)


@pytest.mark.parametrize("noise", [0.0, 0.05])
def test_grid_tracker_extents_hold_every_vehicle_the_grid_shows(monkeypatch, noise):
    """The supervisor in closed loop on our simulator (the shipped network, 1 veh./s, 8 whole
    validate episodes): at every decision each vehicle the grid shows (a tile of its lane's
    row under its shown extent paints its speed) lies within a tracked extent of its row and
    speed, at its true position, which the grid never shows. The tracker intersects each
    reading with the last, so one wrong reading would be kept: a car entering the window from
    behind had its rear read as the window's edge."""
    from agent.evaluation.rollout import rollout
    from agent.sim.env import FreewayVectorEnv

    env = FreewayVectorEnv(num_envs=4, entry_interval_s=1.0, noise=noise, stream="validate")
    spec, checked, misses = DRIVING.grid, [0], []
    read = ShieldedPolicy._vehicles

    def vehicles(self, slot, grid, now, ctx):
        out = read(self, slot, grid, now, ctx)
        b = env.batch
        x, exists = b.positions()
        g = np.asarray(grid).reshape(spec.rows, spec.tiles)
        for k in np.flatnonzero(exists[slot]):
            row = int(b.ego_lane[slot]) + 1 - int(b.veh_lane[slot, k])
            shown = b.shown_front[slot, k] - b.ego_x[slot] + spec.behind_m
            j0 = max(int(np.floor((shown - b.veh_length[slot, k]) / spec.tile_m)), 0)
            j1 = min(int(np.ceil(shown / spec.tile_m)), spec.tiles)
            speed = np.float32(b.veh_speed[slot, k])
            if not (0 <= row < spec.rows and j1 > j0 and (g[row, j0:j1] == speed).any()):
                continue  # not on the grid, or hidden under others' paint from the start
            front = x[slot, k] - b.ego_x[slot]
            rear = front - b.veh_length[slot, k]
            held = (
                (out[:, 0] == row)
                & (np.abs(out[:, 3] - speed) < 1e-3)
                & (out[:, 1] <= rear + 1e-3)  # a mm: the grid's speeds are float32, so a
                & (front <= out[:, 2] + 1e-3)  # prediction drifts by micrometres a second
            )
            checked[0] += 1
            if not held.any():
                misses.append((int(b.t[slot]), row, round(float(rear), 2), round(float(front), 2)))
        return out

    monkeypatch.setattr(ShieldedPolicy, "_vehicles", vehicles)
    rollout(env, ShieldedPolicy(QPolicy.from_checkpoint(SHIPPED_MODELS["freeway"])), 8, 999983)
    assert checked[0] > 2000
    assert misses == []


def test_scene_tracker_bounds_hold_every_true_front_and_narrow():
    """Our simulator under Table 2's ±15 %, the ego changing lanes and speed: at every step the
    tracked bounds of every listed vehicle hold its true front (the simulator's, which the
    sensor never shows), lie within the sensor's own bound, and after 15 s are on average
    under 60 % as wide (the vehicles sensed just now included). A new episode in a slot
    starts its tracks afresh."""
    from agent.contract.sensing import front_span
    from agent.policy.tracking import SceneTracker
    from agent.sim.env import FreewayVectorEnv

    n, error = 4, 0.15
    env = FreewayVectorEnv(num_envs=n, entry_interval_s=1.0, noise=error, stream="validate")
    env.reset(seed=7)
    tracker, keep = SceneTracker(1.0), np.ones(n, dtype=bool)
    tracker.start(keep)
    actions = np.array([6, 2, 4, 0])  # keep, accelerate 1, decelerate 1, lane left
    raw, tracked = [], []
    for step in range(15):
        scene = env.scene()
        out = tracker.narrow(scene, np.full(n, error), keep)
        x, _ = env.batch.positions()
        truth = x - env.batch.ego_x[:, None]
        lo, hi = front_span(scene.front_m, error)
        known = scene.sensed
        assert (out.front_lo_m[known] <= truth[known] + 1e-9).all()
        assert (truth[known] <= out.front_hi_m[known] + 1e-9).all()
        assert (out.front_lo_m >= lo - 1e-9).all() and (out.front_hi_m <= hi + 1e-9).all()
        raw.append(np.mean((hi - lo)[known]))
        tracked.append(np.mean((out.front_hi_m - out.front_lo_m)[known]))
        env.step(actions if step == 0 else np.full(n, 6))
    assert tracked[0] == pytest.approx(raw[0])  # nothing to narrow with yet
    assert tracked[-1] < 0.6 * raw[-1]  # newly sensed vehicles included
    tracker.start(np.array([True, False, False, False]))
    again = tracker.narrow(env.scene(), np.full(n, error), keep)
    lo, hi = front_span(env.scene().front_m, error)
    assert np.array_equal(again.front_lo_m[0], lo[0])
    assert not np.array_equal(again.front_lo_m[1], lo[1])


# -- ShieldedPolicy's counts ---------------------------------------------------------------------


def test_counts_per_slot_start_and_finish():
    """Three slots: a cut-in the network wants (an intervention), a change it wants with room
    and a purpose (``SLOW_AHEAD``; none), a braking leader too close on one lane (an
    emergency, braked). The second decision of the second slot changes lanes again: the same
    way, no reversal."""
    grids = np.concatenate(
        [
            scene(15.0, [V(2, 6.0, 15.0), SLOW_AHEAD]),
            scene(15.0, [SLOW_AHEAD]),
            one_lane(15.0, [V(0, 13.0, 15.0)]),
        ]
    )
    nan = np.nan
    ctx = RoadContext(
        np.full(3, np.inf),
        np.array([nan, nan, SUMO_DECEL]),
        np.zeros(3),
        leaders_decel_mps2=np.array([nan, nan, SUMO_LEADER_DECEL]),
        others_accel_mps2=np.array([nan, nan, SUMO_ACCEL]),
    )
    policy = ShieldedPolicy(FixedQ(prefer(LEFT, KEEP)[0]))
    policy.start(np.ones(3, dtype=bool), {})
    for _ in range(2):
        actions = policy.act(grids, ctx)
        assert actions.tolist() == [KEEP, LEFT, EMERGENCY_BRAKE]
    assert policy.finish(0) == {"interventions": 2, "emergencies": 0, "emergency_brakes": 0}
    assert policy.finish(1) == {"interventions": 0, "emergencies": 0, "emergency_brakes": 0}
    assert policy.finish(2) == {"interventions": 2, "emergencies": 2, "emergency_brakes": 2}
    policy.start(np.array([False, False, True]), {})  # slot 2 starts a new episode
    assert policy.finish(2) == {"interventions": 0, "emergencies": 0, "emergency_brakes": 0}
    assert policy.finish(0)["interventions"] == 2  # the others keep counting
    assert policy.finish(7) == {"interventions": 0, "emergencies": 0, "emergency_brakes": 0}


# -- closed loop in our simulator ----------------------------------------------------------------


def drive(policy, interval: float, seed: int, episodes) -> np.ndarray:
    """Whole 60 s episodes of our simulator; which of them collided."""
    n = len(episodes)
    batch = FreewayBatch(n, TrafficConfig(entry_interval_s=interval))
    batch.load_seeded(range(n), seed, episodes)
    obs, alive = batch.observe(), np.ones(n, dtype=bool)
    if hasattr(policy, "start"):
        policy.start(np.ones(n, dtype=bool), {})
    for _ in range(DRIVING.horizon_steps):
        res = batch.step(policy.act(obs))
        obs, alive = res.obs, alive & ~res.terminated
    return ~alive


class Plain:
    def __init__(self, q):
        self.q = q

    def act(self, grids):
        return masked_argmax(np.tile(self.q, (len(grids), 1)), feasible_actions(grids))


def test_supervisor_keeps_a_reckless_network_collision_free():
    """16 scenarios at 1 veh./2 s: a network that only ever accelerates collides in every one;
    under the supervisor (tracker included) in none."""
    episodes = range(16)
    assert drive(Plain(RECKLESS), 2.0, 0, episodes).all()
    assert not drive(ShieldedPolicy(FixedQ(RECKLESS)), 2.0, 0, episodes).any()


def test_fallback_never_accelerates_into_a_leader():
    """2.21 m behind a car as fast as the ego (not a collision; the gap opens): keeping speed
    is fine, and accelerating is a crash. The network wants to accelerate."""
    grid = scene(13.0, [V(1, 7.21, 13.01)])
    chosen, _ = decide(grid, RECKLESS[None])
    assert ACCELERATION_MPS2[chosen % 7] <= 0 or chosen == EMERGENCY_BRAKE


@pytest.mark.xfail(
    strict=True,
    reason="safety asks for a continuation clear for horizon_s seconds only, so a first option "
    "judged safe may lead, one step on with the others exactly where predicted, to a state "
    "from which no option stays clear for the horizon (no recursive feasibility)",
)
def test_a_safe_option_leaves_a_safe_option_next_step():
    """Our simulator (known futures), exact positions: the ego at 14 m/s in the left lane, 2.5 m
    behind a car at 12.93, one at 12.96 alongside on its right, a faster one (14.99) coming
    from behind. Braking hard is judged safe; one second after braking hard, nothing is."""
    before = [V(2, 7.47, 12.93), V(1, -4.07, 12.96), V(2, -23.69, 14.99), V(1, 6.58, 16.33)]
    g0 = scene(14.0, before, ego_lane=2)
    ok, _ = safety(g0, road(), CFG, DRIVING, 0.0, [truth(before, 2)])
    assert ok[0, DEC2]
    moved = 14.0 - 1.0  # 1 s at -2 m/s^2 from 14 m/s
    after = [V(v.lane, v.front_m + v.speed_mps - moved, v.speed_mps) for v in before]
    g1 = scene(12.0, after, ego_lane=2)
    ok, depth = safety(g1, road(), CFG, DRIVING, 0.0, [truth(after, 2)])
    assert ok[0].any(), f"nothing safe one step later; best depth {depth[0].max()}"


def test_supervisor_collision_free_where_it_used_to_collide():
    """Seed 0 at 1 veh./s, episodes 5 and 8, and seed 1 at 1 veh./2 s, episode 11 (train
    stream), under the reckless network: each collided under an earlier supervisor (5 and 11
    before the 5-tile run was stretched and the fallback broke ties by the grid's middle
    reading; 8, a squeeze, until the ego left squeezes: ``squeeze_s``, which it still needs)."""
    collided = np.concatenate(
        [
            drive(ShieldedPolicy(FixedQ(RECKLESS)), 1.0, 0, [5, 8]),
            drive(ShieldedPolicy(FixedQ(RECKLESS)), 2.0, 1, [11]),
        ]
    )
    assert not collided.any(), f"collided: {collided.tolist()}"
    off = ShieldedPolicy(FixedQ(RECKLESS), ShieldConfig(squeeze_s=0.0))
    assert drive(off, 1.0, 0, [8]).all()


def squeeze_right_lane(beside=()):
    """The ego at 14 m/s in the right lane between a car at 12.9 m/s (its rear 23 m ahead)
    and a faster one at 15.8 m/s (its front 20 m behind the ego's rear): at today's speeds the
    room between them is less than the ego needs (its length and delta0 at both ends, 9 m) in
    (48 - 9) / 2.9 = 13.4 s, whatever the ego does in its lane. The case of docs/shield.md
    ("What it cannot see"), seen earlier."""
    return scene(14.0, [V(0, 28.0, 12.9), V(0, -25.0, 15.8), *beside], ego_lane=0)


def test_supervisor_leaves_a_squeeze_while_the_way_out_is_open():
    """With ``squeeze_s`` 20 s the ego changes left out of the forming squeeze, though the
    network prefers to keep its lane by more than the lane-change margin; off (0), or where the
    others brake (SUMO), or where the lane beside squeezes as well, it keeps its lane."""
    q = prefer(KEEP, LEFT)
    on = ShieldConfig(squeeze_s=20.0)
    grid = squeeze_right_lane()
    assert LEFT in safe_set(grid)
    chosen, d = decide(grid, q, cfg=on)
    assert chosen == LEFT and d.intervened[0]
    assert decide(grid, q, cfg=ShieldConfig(squeeze_s=0.0))[0] == KEEP
    assert decide(grid, q, sumo(), cfg=on)[0] == KEEP
    also_left = squeeze_right_lane([V(1, 40.0, 12.0), V(1, -30.0, 16.0)])
    assert LEFT in safe_set(also_left)
    assert decide(also_left, q, cfg=on)[0] == KEEP
    # A follower no faster than the leader forms no squeeze.
    calm = scene(14.0, [V(0, 28.0, 12.9), V(0, -25.0, 12.9)], ego_lane=0)
    assert decide(calm, q, cfg=on)[0] == KEEP


def test_a_squeeze_counts_the_room_the_ego_needs():
    """Boxed in the right lane at 16 m/s between a 15.7 m/s car (its rear 6 m ahead) and a
    16.2 m/s one (its front 6 m behind the ego's rear): the two are 17 m apart and close at
    0.5 m/s. The ego needs 9 m of it (its length and delta0 at both ends), so the squeeze comes
    in 16 s, not the 34 s in which the follower would reach the leader; in-lane plans still
    stay clear for the horizon. It leaves while the lane beside is open (validate stream,
    1 veh./s, episode 97: boxed at 2-6 m for 20 s, rear-ended)."""
    grid = scene(16.0, [V(0, 11.0, 15.7), V(0, -11.0, 16.2)], ego_lane=0)
    assert {KEEP, LEFT} <= safe_set(grid, margin_m=CFG.plan_margin_m)
    chosen, d = decide(grid, prefer(KEEP, LEFT))
    assert chosen == LEFT and d.intervened[0]


def test_an_edge_lane_where_a_squeeze_can_form_is_left_for_the_middle():
    """In the right lane, a slower car far ahead (15.5 m/s, 90 m: it holds nobody up yet) and
    a faster one far behind (16.5 m/s, 65 m: it reaches nobody soon) form a squeeze in 151 s:
    no purpose of the others, no way out forced, but a way out to keep. A change into the middle
    has a purpose then (``middle_way_out``); not where the others brake (SUMO), not from the
    middle lane (two ways out already), not off."""
    cars = [V(0, 95.0, 15.5), V(0, -70.0, 16.5)]
    q = prefer(LEFT, KEEP)
    grid = scene(16.0, cars, ego_lane=0)
    assert decide(grid, q)[0] == LEFT
    assert decide(grid, q, cfg=ShieldConfig(middle_way_out=False))[0] == KEEP
    assert decide(grid, q, sumo())[0] == KEEP
    middle = scene(16.0, [V(1, 95.0, 15.5), V(1, -70.0, 16.5)], ego_lane=1)
    assert decide(middle, q)[0] == KEEP
    calm = scene(16.0, [V(0, 95.0, 15.5), V(0, -70.0, 15.5)], ego_lane=0)  # nobody closing
    assert decide(calm, q)[0] == KEEP


def test_no_purposeful_change_into_a_lane_that_ends_first():
    """Behind a crawling car (``SLOW_AHEAD``) a change left has a purpose, unless the left lane
    ends within sight before the ego's own: then it would only have to come back. The ego's
    own lane ending first is a purpose to leave it."""
    q = prefer(LEFT, KEEP)
    assert decide(scene(15.0, [SLOW_AHEAD]), q)[0] == LEFT
    ends_left = scene(15.0, [SLOW_AHEAD], road_mask=lane_end_mask([0], 60))
    chosen, d = decide(ends_left, q)
    assert LEFT in np.flatnonzero(d.safe[0]) and chosen == KEEP and d.intervened[0]
    ends_own = scene(15.0, road_mask=lane_end_mask([1], 90))  # an empty road otherwise
    assert decide(ends_own, q)[0] == LEFT


def test_fallback_does_not_cut_in_to_be_rear_ended_there():
    """Squeezed in the right lane (a crawling car 30 m ahead, a 25 m/s car 30 m behind) with a
    20 m/s car 13 m behind in the lane to the left: nothing stays clear. Changing left is hit
    there from behind within that car's response time: the ego's cut-in, its fault (RSS), not
    a rear-end. Braking in lane is rear-ended only, and the fallback takes it; before the
    search knew its own lane changes, both looked blameless and the tie went to the change."""
    grid = scene(15.0, [V(0, 35.0, 1.0), V(0, -30.0, 25.0), V(1, -13.0, 20.0)], ego_lane=0)
    _, blameless = safety(grid, road(), CFG, blame=True)
    assert blameless[0, LEFT] < CFG.horizon_s and blameless[0, EMERGENCY_BRAKE] >= CFG.horizon_s
    chosen, d = decide(grid, prefer(LEFT, KEEP))
    assert d.emergency[0] and chosen != LEFT


def test_a_car_at_the_speed_limit_holds_nobody_up():
    """Behind a car at the lane's limit (14 m/s, 35 m ahead) a change has no purpose: the ego
    could not go faster in the next lane either."""
    grid = scene(14.0, [V(1, 40.0, 14.0)])
    q = prefer(LEFT, KEEP)
    assert decide(grid, q, road(limit=14.0))[0] == KEEP
    assert decide(grid, q)[0] == LEFT  # without the limit it is a slow car to pass


@pytest.mark.parametrize("episode", [36, 106])
def test_planning_the_lane_ahead_leaves_a_squeeze_the_search_cannot_see_out_of(episode):
    """Two validate scenarios at 1 veh./s where the shipped network, under the 8 s search over
    the grid's three rows alone, is rear-ended in a squeeze; planned to the episode's end over
    every lane of the list sensor (``plan_ahead``, our simulator's scene), the same network
    drives them without a collision (docs/shield.md, "Plan the lane ahead")."""
    from agent.evaluation.rollout import rollout
    from agent.learn.simulators import VALIDATION_SEED
    from agent.policy.registry import make_policy
    from agent.sim.env import FreewayVectorEnv

    base = make_policy("rl")
    collisions = {}
    for plan_ahead in (False, True):
        policy = ShieldedPolicy(base, ShieldConfig(plan_ahead=plan_ahead))
        env = FreewayVectorEnv(num_envs=1, entry_interval_s=1.0, stream="validate")
        (end,) = rollout(env, policy, 1, VALIDATION_SEED, episode)
        collisions[plan_ahead] = end.metrics["collisions"]
    assert collisions == {False: 1, True: 0}


def test_fallback_takes_an_option_likely_clear_before_braking_when_all_are_hopeless():
    """Every option meets something the ego would be blamed for within the first second under
    the worst reading (a car entered close behind): the brake sheds speed into it. An option
    whose path stays clear to the end with each vehicle at the middle of its bounds is taken
    instead; blame still comes first (an option blameless longer wins whatever ``likely``)."""
    permitted = np.ones(7, dtype=bool)
    q = prefer(KEEP, ACC2)[0]
    hopeless = np.zeros(8, np.int64)
    assert fallback(hopeless, q, permitted) == EMERGENCY_BRAKE
    likely = np.zeros(8, dtype=bool)
    likely[ACC2] = True
    assert fallback(hopeless, q, permitted, likely=likely) == ACC2
    blameless = np.zeros(8, np.int64)
    blameless[KEEP] = 2
    assert fallback(hopeless, q, permitted, blameless, likely=likely) == KEEP


@pytest.mark.parametrize("episode", [370, 950])
def test_a_car_entering_close_behind_at_the_roads_start_is_outrun_not_braked_for(
    episode, monkeypatch
):
    """Validate scenarios at 1 veh./s under ±15 %: a car enters the road 11-12 m behind the ego,
    3-4 m/s faster, and no option is clear of every place it may be. Braking (the fallback's
    choice when every option is hopeless) is rear-ended; with the scene's likely positions as
    the last tie the ego outruns it or changes lane, and the episode has no collision."""
    from agent.evaluation.rollout import rollout
    from agent.learn.simulators import VALIDATION_SEED
    from agent.policy.registry import make_policy
    from agent.sim.env import FreewayVectorEnv

    base = make_policy("rl")
    collisions = {}
    for likely in (False, True):
        if not likely:
            monkeypatch.setattr(
                shield, "_likely", lambda s, rows, *a: np.zeros((len(rows), 8), bool)
            )
        else:
            monkeypatch.undo()
        env = FreewayVectorEnv(num_envs=1, entry_interval_s=1.0, noise=0.15, stream="validate")
        (end,) = rollout(env, ShieldedPolicy(base), 1, VALIDATION_SEED, episode)
        collisions[likely] = end.metrics["collisions"]
    assert collisions == {False: 1, True: 0}


def test_scene_tracker_carries_on_when_the_road_was_or_is_empty():
    """A step with no vehicle sensed, then one with a car, then none again: the car's first
    bounds are the sensor's, and nothing fails for want of a vehicle to match."""
    from agent.contract.sensing import SensedScene, front_span
    from agent.policy.tracking import SceneTracker

    def one(front: float | None) -> SensedScene:
        seen = np.array([[front is not None]])
        return SensedScene(
            ego_lane=np.array([1]),
            ego_speed_mps=np.array([15.0]),
            n_lanes=np.array([3]),
            steps_left=np.array([30]),
            lane=np.array([[1]]),
            front_m=np.array([[front or 0.0]]),
            speed_mps=np.array([[14.0]]),
            length_m=np.array([[5.0]]),
            sensed=seen,
        )

    tracker, keep, error = SceneTracker(1.0), np.ones(1, dtype=bool), np.full(1, 0.1)
    tracker.start(keep)
    tracker.narrow(one(None), error, keep)
    first = tracker.narrow(one(30.0), error, keep)
    lo, hi = front_span(30.0, 0.1)
    assert first.front_lo_m[0, 0] == pytest.approx(lo) and first.front_hi_m[0, 0] == pytest.approx(
        hi
    )
    second = tracker.narrow(one(29.0), error, keep)  # 1 m/s slower than the ego: 1 m nearer
    assert lo - 1.0 <= second.front_lo_m[0, 0] and second.front_hi_m[0, 0] <= hi - 1.0 + 1e-9
    tracker.narrow(one(None), error, keep)


def test_scene_tracker_takes_a_car_entering_the_window_for_no_other():
    """B (95 m ahead) leaves the window as A (102 m, in the same lane, 0.5 mm/s faster) enters
    it: A is not last step's B, so its bounds are the sensor's and hold its true front (with a
    speed tolerance A took B's bounds, 76.5 to 95 m; a reviewer's case)."""
    from agent.contract.sensing import SensedScene
    from agent.policy.tracking import SceneTracker

    def two(fronts: list[float], sensed: list[bool]) -> SensedScene:
        return SensedScene(
            ego_lane=np.array([1]),
            ego_speed_mps=np.array([15.0]),
            n_lanes=np.array([3]),
            steps_left=np.array([30]),
            lane=np.array([[1, 1]]),
            front_m=np.array([fronts]),
            speed_mps=np.array([[15.0, 15.0005]]),
            length_m=np.full((1, 2), 5.0),
            sensed=np.array([sensed]),
        )

    tracker, keep, error = SceneTracker(1.0), np.ones(1, dtype=bool), np.full(1, 0.15)
    tracker.start(keep)
    tracker.narrow(two([95 * 0.85, 102 * 1.05], [True, False]), error, keep)
    after = tracker.narrow(two([95 * 1.11, 102 * 0.863], [False, True]), error, keep)
    truth = 102.0 + 0.0005
    assert after.front_lo_m[0, 1] <= truth <= after.front_hi_m[0, 1]
