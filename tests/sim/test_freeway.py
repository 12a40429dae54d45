"""Our simulator: kinematics, continuous-time collisions, feasibility, reproducibility, the
supervisor's emergency brake carried out, and each collision classified as the ego's fault or
not."""

import numpy as np
import pytest

from agent.contract import Action, DrivingConfig
from agent.contract.actions import EMERGENCY_BRAKE, EMERGENCY_DECEL_MPS2, SUPERVISOR_ACTION_NAMES
from agent.sim.freeway import FreewayBatch
from agent.sim.scenario import Scenario, TrafficConfig


def one_vehicle(lane: int, speed: float, entry: float, ego_lane=1, ego_speed=15.0) -> Scenario:
    """A scenario with a single manual vehicle (the others far away in the past)."""
    traffic = TrafficConfig()
    m = FreewayBatch(1, traffic).m
    lanes = np.full(m, 0)
    speeds = np.full(m, 1.0)
    entries = np.full(m, 1e6)  # never enter
    lanes[0], speeds[0], entries[0] = lane, speed, entry
    return Scenario(ego_lane, ego_speed, lanes, speeds, entries)


def test_kinematics_of_accelerate_and_lane_change():
    b = FreewayBatch(1)
    b.load([0], [one_vehicle(0, 10.0, 1e6)])
    b.step(np.array([Action.ACCELERATE_2]))
    assert b.ego_v[0] == 17.0 and np.isclose(b.ego_x[0], 15.0 + 1.0)
    b.step(np.array([Action.LANE_LEFT]))
    assert b.ego_lane[0] == 2 and b.ego_v[0] == 17.0
    res = b.step(np.array([Action.LANE_LEFT]))  # no lane 3: acts as keep
    assert b.ego_lane[0] == 2 and res.applied[0] == Action.KEEP
    assert b.stats.lane_changes[0] == 1


def test_collision_found_between_samples():
    """A stopped car 10 m ahead of the ego, which drives 30 m/s: sampled gaps at t=0 and t=1
    are +10 m and -20 m (passed through): only a continuous check sees the crash."""
    b = FreewayBatch(1, cfg=DrivingConfig(max_speed_mps=40.0))
    sc = one_vehicle(1, 0.001, -1e4, ego_speed=30.0)
    b.load([0], [sc])
    b.veh_speed[0, 0] = 0.0
    b.veh_t0[0, 0] = -1.0
    b.ego_x[0] = -15.0  # manual front at 0, rear at -5: gap 10 m
    res = b.step(np.array([Action.KEEP]))
    assert res.terminated[0]
    assert res.terms.collision[0] == -20.0


def test_no_collision_when_braking_in_time():
    b = FreewayBatch(1)
    b.load([0], [one_vehicle(1, 10.0, -3.0, ego_speed=15.0)])  # 30 m ahead, 5 m/s slower
    b.ego_x[0] = 0.0
    for _ in range(5):
        res = b.step(np.array([Action.DECELERATE_2]))
        assert not res.terminated[0]


def test_lane_change_checks_both_lanes():
    b = FreewayBatch(1)
    # A car alongside in the left lane: changing into it collides.
    b.load([0], [one_vehicle(2, 15.0, -1.0, ego_speed=15.0)])
    b.ego_x[0] = 15.0
    res = b.step(np.array([Action.LANE_LEFT]))
    assert res.terminated[0]


def test_same_seed_same_scenarios_and_results():
    def run(seed):
        b = FreewayBatch(16, TrafficConfig(noise=0.1))
        b.load_seeded(range(16), seed, range(16))
        rng = np.random.default_rng(3)
        total = np.zeros(16)
        obs = [b.observe()]
        for _ in range(60):
            total += b.step(rng.integers(0, 7, 16)).reward
            obs.append(b.observe())
        return total, np.stack(obs)

    r1, o1 = run(7)
    r2, o2 = run(7)
    r3, _ = run(8)
    assert np.array_equal(r1, r2) and np.array_equal(o1, o2)
    assert not np.array_equal(r1, r3)


def test_vehicles_enter_at_the_configured_interval():
    b = FreewayBatch(1, TrafficConfig(entry_interval_s=4.0))
    (sc,) = b.load_seeded([0], 0, [0])
    assert np.allclose(np.diff(np.sort(np.append(sc.entry_times_s, 0.0))), 4.0)
    assert (sc.entry_times_s < 0).sum() == 9  # the ego is the 10th to enter
    assert 12 <= sc.ego_speed_mps <= 17


# -- the emergency brake ---------------------------------------------------------------------
KEEP = int(Action.KEEP)
NEVER = 1e6  # an entry time no episode reaches


def scenario(ego_lane: int, ego_speed: float, *vehicles: tuple[int, float, float]) -> Scenario:
    """The ego and the given (lane, speed, entry time) vehicles; the rest never enter."""
    m = FreewayBatch(1, TrafficConfig()).m
    lanes, speeds, entries = np.zeros(m, np.int64), np.full(m, 1.0), np.full(m, NEVER)
    for k, (lane, speed, entry) in enumerate(vehicles):
        lanes[k], speeds[k], entries[k] = lane, speed, entry
    return Scenario(ego_lane, ego_speed, lanes, speeds, entries)


def loaded(*scenarios: Scenario) -> FreewayBatch:
    batch = FreewayBatch(len(scenarios))
    batch.load(range(len(scenarios)), list(scenarios))
    return batch


@pytest.mark.parametrize(
    "speed, after, moved",
    [(15.0, 6.0, 10.5), (9.0, 0.0, 4.5), (4.0, 0.0, 2.0), (3.0, 0.0, 1.5), (0.0, 0.0, 0.0)],
)
def test_emergency_brake_drops_speed_by_9_to_zero_not_below(speed, after, moved):
    """A second at 9 m/s^2 (SUMO's emergencyDecel of a passenger car), or at what it takes to
    stop at the second's end where that is less."""
    batch = loaded(scenario(1, speed))
    res = batch.step(np.array([EMERGENCY_BRAKE]))
    assert res.applied[0] == EMERGENCY_BRAKE
    assert batch.ego_v[0] == after and batch.ego_lane[0] == 1
    assert batch.ego_x[0] == pytest.approx(moved)
    assert not res.terminated[0] and batch.stats.lane_changes[0] == 0


def test_a_lighter_brake_holds_its_deceleration_for_the_second():
    """brake_5 from 17 m/s: 12 m/s a second later, 14.5 m on, in its lane; from 3 m/s it stops
    (1.5 m on), never reversing."""
    brake_5 = SUPERVISOR_ACTION_NAMES.index("brake_5")
    batch = loaded(scenario(1, 17.0), scenario(0, 3.0))
    res = batch.step(np.array([brake_5, brake_5]))
    assert res.applied.tolist() == [brake_5, brake_5]
    assert batch.ego_v.tolist() == [12.0, 0.0] and batch.ego_lane.tolist() == [1, 0]
    assert batch.ego_x.tolist() == [pytest.approx(14.5), pytest.approx(1.5)]


def test_emergency_brake_acts_in_every_lane_and_speed_of_a_batch():
    """A batch of slots, each braking from its own speed in its own lane, the others keeping:
    only the braking slots slow down, none changes lane."""
    batch = loaded(scenario(0, 21.0), scenario(2, 2.0), scenario(1, 15.0))
    batch.step(np.array([EMERGENCY_BRAKE, EMERGENCY_BRAKE, KEEP]))
    assert batch.ego_v.tolist() == [12.0, 0.0, 15.0]
    assert batch.ego_lane.tolist() == [0, 2, 1]
    batch.step(np.array([EMERGENCY_BRAKE, EMERGENCY_BRAKE, KEEP]))
    assert batch.ego_v.tolist() == [3.0, 0.0, 15.0]


def test_boxed_in_behind_a_crawling_car_only_the_emergency_brake_avoids_it():
    """21 m behind a car crawling at 1 m/s, at 12 m/s, a car alongside in each neighbouring
    lane: each of the 7 actions ends in a collision within 4 s (braking at 2 m/s^2 covers
    11 + 9 + 7 m against the car's 3: it hits in the third second). The emergency brake takes
    9 m/s off in the first second (12 -> 3 m/s, 12 - 4.5 = 7.5 m) and stops in the second
    (3 m/s^2 is what stopping takes: 1.5 m), 14 m short of the car (front 28 m, rear 23 m),
    in its lane, and stays there."""
    crawler, left, right = (1, 1.0, -26.0), (2, 12.0, -0.25), (0, 12.0, -0.25)

    def boxed_in() -> FreewayBatch:
        return loaded(scenario(1, 12.0, crawler, left, right))

    for action in Action:
        batch = boxed_in()
        crashed = [bool(batch.step(np.array([int(action)])).terminated[0]) for _ in range(4)]
        assert any(crashed), action.label

    batch = boxed_in()
    states = []
    for _ in range(4):
        res = batch.step(np.array([EMERGENCY_BRAKE]))
        assert res.applied[0] == EMERGENCY_BRAKE and not res.terminated[0]
        states.append((float(batch.ego_v[0]), float(batch.ego_x[0]), int(batch.ego_lane[0])))
    assert states[0][0] == 12.0 - EMERGENCY_DECEL_MPS2  # the emergency rate, a whole second
    assert states == [(3.0, pytest.approx(7.5), 1), *[(0.0, pytest.approx(9.0), 1)] * 3]
    assert batch.stats.collisions[0] == 0 and batch.stats.lane_changes[0] == 0


# -- at fault or not ---------------------------------------------------------------------------


def test_rear_ended_in_the_lane_it_kept_is_not_at_fault():
    """A car 17 m/s from behind, 2.5 m gap, the ego at 12 keeping its lane: hit from behind."""
    batch = loaded(scenario(1, 12.0, (1, 17.0, -1.0)))  # its front at 17 m
    batch.ego_x[0] = 17.0 + 5.0 + 2.5
    res = batch.step(np.array([KEEP]))
    assert res.terminated[0]
    assert batch.stats.collisions[0] == 1 and batch.stats.collisions_at_fault[0] == 0


def test_rear_ended_while_braking_is_not_at_fault():
    batch = loaded(scenario(1, 15.0, (1, 16.0, -1.0)))  # its front at 16 m
    batch.ego_x[0] = 16.0 + 5.0 + 3.0
    res = batch.step(np.array([EMERGENCY_BRAKE]))
    assert res.terminated[0]
    assert batch.stats.collisions[0] == 1 and batch.stats.collisions_at_fault[0] == 0


def test_hitting_a_leader_is_at_fault():
    """A car 12 m/s ahead, 2.5 m gap, the ego at 17: the ego runs into it."""
    batch = loaded(scenario(1, 17.0, (1, 12.0, -2.0)))  # its front at 24 m, rear at 19
    batch.ego_x[0] = 19.0 - 2.5
    res = batch.step(np.array([KEEP]))
    assert res.terminated[0]
    assert batch.stats.collisions[0] == 1 and batch.stats.collisions_at_fault[0] == 1


def test_changing_lanes_into_a_car_is_at_fault():
    """A car alongside in the left lane; the ego changes into it."""
    batch = loaded(scenario(1, 15.0, (2, 15.0, -1.0)))  # its front at 15 m
    batch.ego_x[0] = 15.0
    res = batch.step(np.array([Action.LANE_LEFT]))
    assert res.terminated[0]
    assert batch.stats.collisions[0] == 1 and batch.stats.collisions_at_fault[0] == 1


def test_changing_lanes_in_front_of_a_closing_car_is_at_fault():
    """A car 21 m/s, 3 m behind the ego in the lane it moves to: hit from behind, but the ego
    cut in front of it."""
    batch = loaded(scenario(1, 12.0, (2, 21.0, -1.0)))  # its front at 21 m
    batch.ego_x[0] = 21.0 + 5.0 + 3.0
    res = batch.step(np.array([Action.LANE_LEFT]))
    assert res.terminated[0]
    assert batch.stats.collisions[0] == 1 and batch.stats.collisions_at_fault[0] == 1


def test_no_collision_no_fault():
    """The same closing car, 40 m back: no collision, nothing counted."""
    batch = loaded(scenario(1, 12.0, (1, 17.0, -1.0)))
    batch.ego_x[0] = 17.0 + 5.0 + 40.0
    res = batch.step(np.array([KEEP]))
    assert not res.terminated[0]
    assert batch.stats.collisions[0] == 0 and batch.stats.collisions_at_fault[0] == 0


def test_fault_per_slot_in_one_batch():
    """The three cases side by side: the counts stay with their slots."""
    batch = loaded(
        scenario(1, 12.0, (1, 17.0, -1.0)),
        scenario(1, 17.0, (1, 12.0, -2.0)),
        scenario(1, 15.0, (2, 15.0, -1.0)),
    )
    batch.ego_x[:] = [24.5, 16.5, 15.0]
    res = batch.step(np.array([KEEP, KEEP, int(Action.LANE_LEFT)]))
    assert res.terminated.tolist() == [True, True, True]
    assert batch.stats.collisions.tolist() == [1, 1, 1]
    assert batch.stats.collisions_at_fault.tolist() == [0, 1, 1]
