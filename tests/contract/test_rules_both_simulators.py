"""The rules of the road are the contract's: one hand-placed scene, driven through our simulator
and through the real SUMO, gives the same grid, reward, collision and blame every second."""

import numpy as np
import pytest

from agent.contract import Action
from agent.contract.stats import kind_code
from agent.sim.freeway import FreewayBatch
from agent.sim.scenario import Scenario, TrafficConfig

#: Where the scene sits in SUMO (the ego's front on our freeway's one edge, metres).
SUMO_EGO_FRONT = 300.0
#: Our simulator's ego enters at x = 0; the scene is shifted there.
NEVER = 1e9


def ours(ego_lane: int, ego_speed: float, others: list[tuple[str, int, float, float]]):
    """Our simulator holding the scene: each other (id, lane, front relative to the ego's,
    speed) placed by its entry time, the rest of the batch's vehicles never entering."""
    batch = FreewayBatch(1, TrafficConfig(entry_interval_s=2.0))
    lanes, speeds, t0 = np.zeros(batch.m, np.int64), np.ones(batch.m), np.full(batch.m, NEVER)
    offset = 100.0  # our ego enters at 0: the scene sits 100 m up the road
    for k, (_, lane, rel, speed) in enumerate(others):
        lanes[k], speeds[k], t0[k] = lane, speed, -(offset + rel) / speed
    batch.load([0], [Scenario(ego_lane, ego_speed, lanes, speeds, t0)])
    batch.ego_x[:] = offset
    return batch


def drive_both(scene, ego_lane, ego_speed, others, actions):
    """Each second of ``actions`` in both simulators: (grid, reward, collided) pairs, and each
    one's blame at the end (our class code, SUMO's)."""
    for vid, lane, rel, speed in others:
        scene.place(vid, lane, SUMO_EGO_FRONT + rel, speed)
    obs = scene.start(lane=ego_lane, front_m=SUMO_EGO_FRONT, speed_mps=ego_speed)
    batch = ours(ego_lane, ego_speed, others)
    np.testing.assert_array_equal(batch.observe()[0].reshape(3, 175), obs.grid)
    for action in actions:
        res = batch.step(np.array([int(action)]))
        out = scene.episode.step(int(action))
        assert bool(res.terminated[0]) == out.terminated
        assert float(res.reward[0]) == pytest.approx(out.reward, abs=1e-6)
        if out.terminated:
            break
        np.testing.assert_array_equal(res.obs[0].reshape(3, 175), scene.episode.last.grid)
    ep = scene.episode
    sumo_code = kind_code(ep.end.blame.kind if ep.end.blame else None)
    assert int(batch.stats.collision_kind[0]) == sumo_code
    assert int(batch.stats.collisions_at_fault[0]) == int(ep.stats.collisions_at_fault)
    return ep.end.blame


def test_a_slow_car_ahead_the_ego_hits_it_at_fault_in_both(scene):
    """65.3 m ahead, 10 m/s slower (far enough for SUMO to insert the ego): the gap reaches
    delta0 after 6.33 s, in the seventh second."""
    others = [("slow", 1, 70.3, 10.0), ("left", 2, 40.3, 18.0), ("right", 0, -40.7, 15.0)]
    blame = drive_both(scene, 1, 20.0, others, [Action.KEEP] * 8)
    assert blame.kind == "ahead" and blame.at_fault
    assert scene.episode.stats.steps == 7


def test_an_unsafe_lane_change_is_the_egos_fault_in_both(scene):
    """Into a car right beside it in the left lane, at its speed (overlapping it, far below
    RSS's safe distance): they meet within the second, the ego between lanes."""
    blame = drive_both(scene, 1, 15.0, [("beside", 2, 1.3, 15.0)], [Action.LANE_LEFT])
    assert blame.kind == "ego_changing" and blame.at_fault and blame.entered == "ego"


def test_a_clean_second_scores_alike_in_both(scene):
    """No collision: the same grids and rewards second by second while the ego accelerates and
    brakes (a faster car 25.3 m ahead in its lane, a slower one behind in the left lane)."""
    others = [("ahead", 1, 25.3, 19.0), ("left", 2, -20.7, 16.0)]
    actions = [Action.KEEP, Action.ACCELERATE_1, Action.DECELERATE_2, Action.KEEP]
    assert drive_both(scene, 1, 17.0, others, actions) is None


def test_cutting_in_before_a_faster_car_is_the_egos_fault_after_the_change_too(scene):
    """The ego changes left 8 m ahead of a car 5 m/s faster (far inside RSS's safe distance):
    it hits the ego 1.2 s after the change began, once the ego is in its lane. Within that
    car's response time (2 s) this is the ego's cut-in, at fault, in both simulators."""
    others = [("faster", 2, -13.0, 20.0)]
    blame = drive_both(scene, 1, 15.0, others, [Action.LANE_LEFT, Action.KEEP, Action.KEEP])
    assert blame.kind == "ego_changing" and blame.at_fault and blame.entered == "ego"
    assert scene.episode.stats.steps == 2


def test_two_changing_into_one_lane_the_other_cut_in(scene):
    """The ego changes left from lane 0 while a car two lanes over, beside it, changes right:
    both into lane 1. The gap the ego changed into held nobody: it is the other's cut-in (the
    other between lanes), not the ego's fault (SUMO only: our traffic keeps its lanes)."""
    scene.place("other", 2, SUMO_EGO_FRONT + 1.0, 15.0)
    scene.start(lane=0, front_m=SUMO_EGO_FRONT, speed_mps=15.0)
    scene.runner.change_lane("other", 1, 1.0)
    out = scene.episode.step(int(Action.LANE_LEFT))
    assert out.terminated and out.collided_with == ("other",)
    blame = scene.episode.end.blame
    assert blame.kind == "cut_in" and not blame.at_fault and blame.entered == "other"
