"""Our simulator: kinematics, continuous-time collisions, feasibility, reproducibility."""

import numpy as np

from agent.contract import Action, DrivingConfig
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
