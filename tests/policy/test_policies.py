"""``QPolicy.decide``: the network's own decision from one forward pass, on a network whose
outputs are set by hand (zero weights, chosen biases), so the expected action is read off."""

import numpy as np

from agent.contract import ACTION_NAMES, GridSpec
from agent.policy.forward import NumpyQ
from agent.policy.policies import QPolicy

SPEC = GridSpec()
LEFT, RIGHT, KEEP = (ACTION_NAMES.index(n) for n in ("lane_left", "lane_right", "keep"))


def constant_net(q: list[float], hidden: int = 4) -> NumpyQ:
    """Outputs ``q`` for every grid: no weight reads the grid, the last bias is ``q``."""
    state = {
        "layers.0.weight": np.zeros((hidden, SPEC.size)),
        "layers.0.bias": np.ones(hidden),
        "layers.2.weight": np.zeros((len(q), hidden)),
        "layers.2.bias": np.array(q),
    }
    return NumpyQ(state, "scaled")


def grid(left_lane: bool) -> np.ndarray:
    """An empty road; without a lane to the left its row is off the road."""
    g = np.zeros(SPEC.shape, dtype=np.float32)
    if not left_lane:
        g[0] = SPEC.off_road_value
    return g.reshape(1, -1)


def test_the_best_feasible_action_and_the_values_in_reward_units():
    q = [9.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]  # lane_left is best, keep next
    scale = {"train_config": {"learner": {"reward_scale": 0.5}}}
    policy = QPolicy(constant_net(q), scale)
    grids = np.concatenate([grid(left_lane=True), grid(left_lane=False)])
    d = policy.decide(grids)
    assert d.actions.tolist() == [LEFT, KEEP]  # no lane to the left: the next best
    assert d.proposed.tolist() == d.actions.tolist() and not d.intervened.any()
    np.testing.assert_allclose(d.q_values, np.tile(np.array(q) / 0.5, (2, 1)), rtol=1e-6)
    assert d.feasible[:, LEFT].tolist() == [True, False] and d.feasible[:, KEEP].all()
    assert d.safe is None and d.emergency is None  # no supervisor: nothing of its
    assert policy.act(grids).tolist() == [LEFT, KEEP]
