"""Our simulator and the supervisor's additions: the emergency brake carried out, and each
collision classified as the ego's fault or not."""

import numpy as np
import pytest

from agent.contract import Action
from agent.contract.actions import EMERGENCY_BRAKE, EMERGENCY_DECEL_MPS2
from agent.sim.freeway import FreewayBatch
from agent.sim.scenario import Scenario, TrafficConfig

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
    # A car's emergency brake, far harder than any of the 7 actions (2 m/s^2 at most).
    assert EMERGENCY_DECEL_MPS2 == 9.0


def test_emergency_brake_acts_in_every_lane_and_speed_of_a_batch():
    """A batch of slots, each braking from its own speed in its own lane, the others keeping:
    only the braking slots slow down, none changes lane."""
    batch = loaded(scenario(0, 21.0), scenario(2, 2.0), scenario(1, 15.0))
    batch.step(np.array([EMERGENCY_BRAKE, EMERGENCY_BRAKE, KEEP]))
    assert batch.ego_v.tolist() == [12.0, 0.0, 15.0]
    assert batch.ego_lane.tolist() == [0, 2, 1]
    batch.step(np.array([EMERGENCY_BRAKE, EMERGENCY_BRAKE, KEEP]))
    assert batch.ego_v.tolist() == [3.0, 0.0, 15.0]


def test_emergency_brake_avoids_what_decelerate_2_cannot():
    """21 m behind a car crawling at 1 m/s, at 12 m/s: braking at 2 m/s^2 (11 + 9 + 7 m against
    its 3) runs into it in the third second; the emergency brake (7.5 + 1.5 m) stops in two,
    14 m short of it."""

    def run(action: int) -> bool:
        batch = loaded(scenario(1, 12.0, (1, 1.0, -26.0)))  # its front at 26 m, gap 21 m
        crashed = False
        for _ in range(4):
            crashed |= bool(batch.step(np.array([action])).terminated[0])
        return crashed

    assert run(int(Action.DECELERATE_2))
    assert not run(EMERGENCY_BRAKE)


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
