"""Feasible actions read from the grid: the same as the simulator's, on any road."""

import numpy as np
import torch

from agent.contract import Action, build_grid
from agent.contract.feasible import ego_speed, feasible_actions
from agent.contract.grid import VehicleView
from agent.learn.ddqn import double_dqn_targets
from agent.policy.policies import masked_argmax
from agent.sim.freeway import FreewayBatch
from agent.sim.scenario import TrafficConfig


def test_grid_masks_equal_the_simulators_on_random_driving():
    b = FreewayBatch(300, TrafficConfig(entry_interval_s=1.0))
    b.load_seeded(np.arange(300), 7, range(300))
    rng = np.random.default_rng(0)
    for _ in range(40):
        grids = b.observe()
        assert np.array_equal(feasible_actions(grids), b.action_masks())
        assert np.allclose(ego_speed(grids), b.ego_v)
        b.step(rng.integers(0, 7, 300))


def test_edges_of_the_road_and_of_the_speed_range():
    right_lane_at_top_speed = build_grid(0, 100.0, 21.0, [VehicleView(1, 104.0, 5.0, 30.0)])
    slow_left_lane = build_grid(2, 100.0, 1.0, [])
    masks = feasible_actions(np.stack([right_lane_at_top_speed, slow_left_lane]))
    expected = {
        Action.LANE_LEFT: [True, False],
        Action.LANE_RIGHT: [False, True],
        Action.ACCELERATE_1: [False, True],
        Action.ACCELERATE_2: [False, True],
        Action.DECELERATE_1: [True, True],
        Action.DECELERATE_2: [True, False],
        Action.KEEP: [True, True],
    }
    for action, column in expected.items():
        assert masks[:, action].tolist() == column, action.name
    # A vehicle beside the ego does not make its lane off-road: colliding is the policy's call.


def test_a_lane_that_ends_beside_the_ego_is_not_a_target():
    road = np.ones((3, 175), dtype=bool)
    road[0, :73] = False  # the left lane ends 2 m behind the ego's front
    grid = build_grid(1, 100.0, 15.0, [], road_mask=road)
    assert not feasible_actions(grid[None])[0, Action.LANE_LEFT]
    road[0, :] = True
    road[0, :70] = False  # the left lane begins right at the ego's rear: it is beside the ego
    grid = build_grid(1, 100.0, 15.0, [], road_mask=road)
    assert feasible_actions(grid[None])[0, Action.LANE_LEFT]


def test_masked_argmax_and_the_double_dqn_target_skip_infeasible_actions():
    q = np.array([[9.0, 1.0, 2.0, 3.0, 0.0, 0.0, 0.0]])
    feasible = np.array([[False, True, True, True, True, True, True]])
    assert masked_argmax(q, feasible).tolist() == [3]

    class Table(torch.nn.Module):
        def forward(self, x):
            return torch.tensor(q, dtype=torch.float32).expand(len(x), -1)

    y = double_dqn_targets(
        Table(),
        Table(),
        torch.tensor([0.0]),
        torch.zeros((1, 1)),
        torch.tensor([0.0]),
        1.0,
        next_feasible=torch.from_numpy(feasible),
    )
    assert y.item() == 3.0  # not 9: lane_left is infeasible in s'


def test_keep_is_feasible_whatever_speed_a_grid_shows():
    too_fast = build_grid(1, 100.0, 30.0, [])  # the service accepts speeds up to 60
    masks = feasible_actions(too_fast[None])
    assert masks[0, Action.KEEP] and not masks[0, Action.ACCELERATE_1]
    assert masked_argmax(np.zeros((1, 7)), masks).tolist() == [Action.KEEP]
