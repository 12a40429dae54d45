"""DP demonstrations for the replay, and DQfD's large-margin loss."""

import numpy as np
import pytest
import torch

from agent.contract.feasible import feasible_actions
from agent.ddqn import large_margin_loss
from agent.demos import DEMO_SEED, dp_demonstrations
from agent.dp import solve
from agent.sim.scenario import TrafficConfig, draw_scenario, episode_rng


def test_demonstrations_are_the_dp_optimum_step_by_step():
    buf = dp_demonstrations(((2.0, 0.0),), 2, seed=0, n_step=1, gamma=1.0, progress=False)
    assert buf.size == 2 * 60 and not buf.terminated[: buf.size].any()
    feasible = feasible_actions(buf.obs[: buf.size])
    assert feasible[np.arange(buf.size), buf.actions[: buf.size]].all()
    traffic = TrafficConfig(entry_interval_s=2.0)
    values = [
        solve(draw_scenario(episode_rng(DEMO_SEED, e), traffic, 60.0), traffic).value
        for e in (0, 1)
    ]
    # With 1-step transitions and gamma 1 the rewards of the demonstrations add up to the DP's
    # optimal values: the replayed episodes are exactly the optimum, scored by the same reward.
    assert buf.rewards[: buf.size].sum() == pytest.approx(sum(values), rel=1e-4)


def test_large_margin_loss_by_hand():
    q = torch.tensor([[1.0, 0.9, 0.0], [2.0, 0.0, 5.0]])
    expert = torch.tensor([0, 0])
    feasible = torch.tensor([[True, True, True], [True, True, False]])
    # Row 0: max(1, 0.9 + 0.5, 0 + 0.5) - 1 = 0.4. Row 1: action 2 is infeasible, so
    # max(2, 0 + 0.5) - 2 = 0.
    loss = large_margin_loss(q, expert, feasible, margin=0.5)
    assert loss.item() == pytest.approx(0.2)
