"""The bridge on hand-placed scenes in the real SUMO: grid, actions, collisions."""

from dataclasses import replace

import numpy as np
import pytest

from agent.contract import Action, DrivingConfig, crash_penalty
from agent.contract.actions import EMERGENCY_BRAKE, SUPERVISOR_ACTION_NAMES


def test_grid_of_a_hand_placed_scene(scene):
    # Ego in the middle lane, front at 300 m, 20 m/s; the window is [225, 400) m.
    scene.place("left", 2, 320.0, 15.0)  # occupies [315, 320): tiles 90..94 of row 0
    scene.place("ahead", 1, 340.0, 19.0)  # [335, 340): tiles 110..114 of row 1
    scene.place("behind", 1, 230.5, 12.0)  # [225.5, 230.5): tiles 0..5 (partly covered)
    scene.place("right", 0, 260.0, 18.0)  # [255, 260): tiles 30..34 of row 2
    scene.place("far", 0, 410.0, 16.0)  # [405, 410): beyond the 100 m ahead
    obs = scene.start(lane=1, front_m=300.0, speed_mps=20.0)
    expected = np.zeros((3, 175), dtype=np.float32)
    expected[0, 90:95] = 15.0
    expected[1, 110:115] = 19.0
    expected[1, 0:6] = 12.0
    expected[1, 70:75] = 20.0  # the ego itself
    expected[2, 30:35] = 18.0
    np.testing.assert_array_equal(obs.grid, expected)


def test_grid_marks_off_road_rows(scene):
    obs = scene.start(lane=2, front_m=300.0, speed_mps=20.0)
    assert (obs.grid[0] == -1).all() and (obs.grid[2] == 0).all()


def test_accelerate_2_gives_plus_2_after_one_second(scene):
    scene.start(lane=1, front_m=100.0, speed_mps=15.0)
    x0 = scene.episode.last.x_m
    out = scene.episode.step(int(Action.ACCELERATE_2))
    ego = scene.episode.last
    assert out.applied == Action.ACCELERATE_2
    assert ego.ego.speed_mps == pytest.approx(17.0, abs=1e-9)
    assert ego.x_m - x0 == pytest.approx(15.0 + 1.0, abs=1e-6)  # x0 + v0 t + a t^2 / 2
    scene.episode.step(int(Action.KEEP))
    assert scene.episode.last.ego.speed_mps == pytest.approx(17.0, abs=1e-9)
    scene.episode.step(int(Action.DECELERATE_1))
    assert scene.episode.last.ego.speed_mps == pytest.approx(16.0, abs=1e-9)


def test_the_supervisors_brakes_hold_their_deceleration_in_sumo(scene):
    """The emergency brake and a lighter step, carried out by the bridge in SUMO: 9 and 5 m/s^2
    for the second, in the ego's lane, even where SUMO's own driver would brake less hard."""
    scene.start(lane=1, front_m=100.0, speed_mps=20.0)
    brake_5 = SUPERVISOR_ACTION_NAMES.index("brake_5")
    x0 = scene.episode.last.x_m
    out = scene.episode.step(brake_5)
    ego = scene.episode.last
    assert out.applied == brake_5 and ego.ego.lane == 1
    assert ego.ego.speed_mps == pytest.approx(15.0, abs=1e-9)
    assert ego.x_m - x0 == pytest.approx(20.0 - 2.5, abs=1e-6)
    out = scene.episode.step(EMERGENCY_BRAKE)
    assert out.applied == EMERGENCY_BRAKE
    assert scene.episode.last.ego.speed_mps == pytest.approx(6.0, abs=1e-9)


def test_lane_changes_and_infeasible_actions(scene):
    scene.start(lane=1, front_m=100.0, speed_mps=DrivingConfig().max_speed_mps)
    out = scene.episode.step(int(Action.LANE_LEFT))
    assert out.applied == Action.LANE_LEFT and scene.episode.last.ego.lane == 2
    assert scene.episode.stats.lane_changes == 1
    out = scene.episode.step(int(Action.LANE_LEFT))  # no lane left of lane 2: keep
    assert out.applied == Action.KEEP and scene.episode.last.ego.lane == 2
    out = scene.episode.step(int(Action.ACCELERATE_1))  # above the maximum speed: keep
    assert out.applied == Action.KEEP
    out = scene.episode.step(int(Action.LANE_RIGHT))
    assert scene.episode.last.ego.lane == 1 and scene.episode.stats.lane_changes == 2


def test_sumo_collision_ends_the_episode_and_crashing_never_pays(scene):
    scene.place("obstacle", 1, 200.0, 0.0)  # stopped, a 95 m gap ahead of the ego
    scene.start(lane=1, front_m=100.0, speed_mps=20.0)
    cfg = DrivingConfig()
    outs = [scene.episode.step(int(Action.KEEP))]
    while not (outs[-1].terminated or outs[-1].truncated):
        outs.append(scene.episode.step(int(Action.KEEP)))
    out = outs[-1]
    assert out.terminated and not out.truncated and len(outs) == 5  # (95 - 2) m at 20 m/s: 4.65 s
    assert out.collided_with == ("obstacle",)
    assert scene.episode.stats.collisions == 1
    assert out.terms["crash_terminal"] == pytest.approx(-crash_penalty(cfg))
    # Crashing costs more than the worst collision-free episode (worst speed term every step).
    worst_driven = -cfg.weights.speed * cfg.desired_speed_mps**2 * cfg.horizon_steps
    assert scene.episode.stats.ret < worst_driven


def test_unsafe_lane_change_collides(scene):
    scene.place("beside", 2, 101.0, 20.0)  # right next to the ego in the left lane
    scene.start(lane=1, front_m=100.0, speed_mps=20.0)
    out = scene.episode.step(int(Action.LANE_LEFT))  # safety is off: SUMO lets it happen
    assert out.terminated and out.collided_with == ("beside",)


@pytest.mark.parametrize(("delta0", "steps"), [(2.0, 5), (3.0, 4)])
def test_a_training_margin_is_the_egos_collision_gap(scene_on, delta0, steps):
    """``freeway train --crash-margin 1`` in SUMO: the ego's minGap, SUMO's collision gap when
    the ego follows, is delta0 + 1. A stopped car 82.5 m ahead of the ego at 20 m/s: the gap
    falls below 3 m after 3.975 s (in the fourth step), below 2 m after 4.025 s (the fifth)."""
    contract = replace(DrivingConfig(), delta0_m=delta0)
    scene = scene_on(None, driving=contract)
    scene.place("obstacle", 1, 187.5, 0.0)
    scene.start(lane=1, front_m=100.0, speed_mps=20.0)
    outs = [scene.episode.step(int(Action.KEEP))]
    while not outs[-1].terminated:
        outs.append(scene.episode.step(int(Action.KEEP)))
    assert len(outs) == steps and outs[-1].collided_with == ("obstacle",)
    assert outs[-1].terms["crash_terminal"] == pytest.approx(-crash_penalty(contract))


@pytest.mark.parametrize(
    ("behind_front_m", "instant", "crash"),
    [(88.0, False, True), (40.0, False, False), (88.0, True, False)],
)
def test_a_car_closing_in_the_lane_the_ego_left_hits_it_there(
    scene_on, behind_front_m, instant, crash
):
    """SUMO's continuous lane change: for the second of its change the ego is in both lanes,
    so a faster car closing in behind it in the lane it left hits it there (7 m behind at
    10 m/s more, the gap is below 2 m after 0.5 s), and SUMO itself detects it. It came from
    behind in the lane the ego was leaving: not the ego's fault. With the paper's instantaneous
    change (``--instant-lane-changes``) the ego is gone from that lane at once."""
    scene = scene_on(None, instant_lane_changes=instant)
    scene.place("closer", 1, 5.0, 25.0)  # far enough behind for SUMO to insert the ego
    scene.start(lane=1, front_m=100.0, speed_mps=15.0)
    scene.runner.move_to("closer", "road_1", behind_front_m)
    scene.runner.set_speed("closer", 25.0)
    scene.episode.observe()
    out = scene.episode.step(int(Action.LANE_LEFT))
    assert out.applied == Action.LANE_LEFT
    assert out.terminated is crash
    assert out.collided_with == (("closer",) if crash else ())
    if crash:
        blame = scene.episode.end.blame
        assert blame.kind == "ego_changing" and not blame.at_fault
        assert scene.episode.stats.collisions_at_fault == 0
    else:
        assert scene.episode.last.ego.lane == 2
