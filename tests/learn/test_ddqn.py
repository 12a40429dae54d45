"""Double DQN: the target on a hand-computed batch, and the replay buffer."""

import numpy as np
import torch

from agent.learn.ddqn import (
    MIRRORED_ACTION,
    Batch,
    DoubleDQN,
    LearnerConfig,
    NStepTransitions,
    PrioritizedReplayBuffer,
    ReplayBuffer,
    action_gaps,
    double_dqn_targets,
    mirror_batch,
)
from agent.policy.model import value_rescale, value_unrescale


class FixedQ(torch.nn.Module):
    """A 'network' that returns a fixed table of Q-values per input row."""

    def __init__(self, table):
        super().__init__()
        self.table = torch.tensor(table, dtype=torch.float32)

    def forward(self, x):
        return self.table[x[:, 0].long()]


def test_online_net_selects_and_target_net_evaluates():
    online = FixedQ([[1.0, 5.0, 2.0], [3.0, 0.0, 4.0]])
    target = FixedQ([[10.0, 20.0, 30.0], [7.0, 8.0, 9.0]])
    next_obs = torch.tensor([[0.0], [1.0], [0.0]])
    rewards = torch.tensor([1.0, -2.0, 0.5])
    terminated = torch.tensor([0.0, 0.0, 1.0])
    y = double_dqn_targets(online, target, rewards, next_obs, terminated, gamma=0.9)
    # Row 0: online argmax = action 1 -> target 20 -> 1 + 0.9 * 20 = 19 (plain DQN: 1 + 27).
    # Row 1: online argmax = action 2 -> target 9 -> -2 + 8.1. Row 2: terminal -> reward only.
    assert torch.allclose(y, torch.tensor([19.0, 6.1, 0.5]))


def test_replay_buffer_wraps_around():
    buf = ReplayBuffer(capacity=5, obs_size=2, seed=0)
    for k in range(3):
        obs = np.full((3, 2), k, dtype=np.float32)
        buf.add(obs, np.full(3, k), np.full(3, float(k)), obs + 1, np.zeros(3), np.full(3, 0.9))
    assert buf.size == 5 and buf.pos == 4
    assert set(buf.actions.tolist()) == {1, 2}  # the first batch was overwritten but one slot
    batch = buf.sample(64)
    assert torch.equal(batch.next_obs, batch.obs + 1)


def test_value_rescaling_round_trips_and_wraps_the_target():
    x = torch.tensor([-15000.0, -3.0, -0.01, 0.0, 2.0])
    assert torch.allclose(value_unrescale(value_rescale(x)), x, rtol=1e-4, atol=1e-4)
    online = FixedQ([[1.0, 5.0]])
    target = FixedQ([[10.0, value_rescale(torch.tensor(20.0)).item()]])
    y = double_dqn_targets(
        online,
        target,
        torch.tensor([1.0]),
        torch.tensor([[0.0]]),
        torch.tensor([0.0]),
        0.9,
        rescaled=True,
    )
    assert torch.allclose(y, value_rescale(torch.tensor([19.0])), atol=1e-5)


def test_n_step_transitions_by_hand():
    ns = NStepTransitions(n=3, gamma=0.5, num_envs=1)
    obs = [np.array([[float(t)]]) for t in range(6)]
    no, done = np.array([False]), np.array([True])
    out = [ns.push(obs[t], np.array([t]), np.array([1.0]), obs[t + 1], no, no) for t in range(3)]
    assert out[0] == () and out[1] == ()
    o, a, ret, nxt, term, disc = out[2]
    assert o[0, 0] == 0 and a[0] == 0 and ret[0] == 1 + 0.5 + 0.25 and nxt[0, 0] == 3
    assert term[0] == 0 and disc[0] == 0.125
    # A crash at the next step flushes the queue: three transitions, no bootstrap.
    o, a, ret, nxt, term, disc = ns.push(
        obs[3], np.array([3]), np.array([-8.0]), obs[4], np.array([True]), done
    )
    assert a.tolist() == [1, 2, 3]
    assert ret.tolist() == [1 + 0.5 - 8 * 0.25, 1 - 8 * 0.5, -8.0]
    assert term.tolist() == [1, 1, 1] and disc.tolist() == [0.125, 0.25, 0.5]
    assert ns.queues[0] == type(ns.queues[0])()


def test_prioritized_replay_samples_in_proportion_and_weights_undo_it():
    buf = PrioritizedReplayBuffer(capacity=8, obs_size=1, seed=0, alpha=1.0)
    obs = np.arange(4, dtype=np.float32)[:, None]
    buf.add(obs, np.arange(4), np.zeros(4), obs, np.zeros(4), np.ones(4))
    batch = buf.sample(4)
    assert sorted(batch.indices.tolist()) == [0, 1, 2, 3]  # new transitions: equal priority
    # |TD| + 1e-3 with alpha 1: slot 3 ten times as likely as each of the others' ~1.
    buf.update_priorities(np.arange(4), np.array([1.0, 1.0, 1.0, 10.0]) - 1e-3)
    buf.beta = 1.0
    batch = buf.sample(13_000)
    share = np.bincount(batch.indices, minlength=4) / 13_000
    assert np.allclose(share, [1 / 13, 1 / 13, 1 / 13, 10 / 13], atol=0.01)
    w = batch.weights.numpy()
    # beta 1: w ~ 1 / P, normalised by the largest, so the frequent slot weighs a tenth.
    assert np.allclose(w[batch.indices == 3], 0.1, rtol=1e-5)
    assert np.allclose(w[batch.indices != 3], 1.0, rtol=1e-5)
    # The sum of weights times frequency is the same for every slot: the bias is undone.
    per_slot = np.bincount(batch.indices, weights=w, minlength=4)
    assert np.allclose(per_slot / per_slot.mean(), 1.0, atol=0.1)


def test_uniform_buffer_ignores_priorities():
    """update_priorities is a no-op on uniform replay, so the trainer needs no branch: a
    buffer told that one slot's error is huge samples exactly as its untold twin."""
    told, untold = ReplayBuffer(capacity=4, obs_size=1, seed=0), ReplayBuffer(4, 1, seed=0)
    obs = np.zeros((4, 1), dtype=np.float32)
    for buf in (told, untold):
        buf.add(obs, np.arange(4), np.zeros(4), obs, np.zeros(4), np.ones(4))
    batch = told.sample(8)
    assert batch.weights is None
    np.testing.assert_array_equal(batch.indices, untold.sample(8).indices)
    told.update_priorities(np.array([3]), np.array([1e6]))
    np.testing.assert_array_equal(told.sample(256).indices, untold.sample(256).indices)


def test_mirrored_transitions_are_ones_the_simulator_makes():
    """Mirror augmentation is only sound if the freeway is symmetric: a scene with every lane
    reflected, driven with lane_left and lane_right swapped, must give the reflected grids and
    the same rewards, step after step."""
    from dataclasses import replace

    from agent.sim.freeway import FreewayBatch
    from agent.sim.scenario import TrafficConfig, draw_scenario, episode_rng

    traffic = TrafficConfig(entry_interval_s=1.0)
    scenes = [draw_scenario(episode_rng(5, e), traffic, 60.0) for e in range(32)]
    top = traffic.n_lanes - 1
    mirrored = [replace(s, ego_lane=top - s.ego_lane, lanes=top - s.lanes) for s in scenes]
    sim, twin = FreewayBatch(32, traffic), FreewayBatch(32, traffic)
    sim.load(range(32), scenes)
    twin.load(range(32), mirrored)
    rng = np.random.default_rng(0)
    for _ in range(20):
        actions = rng.integers(0, 7, size=32)
        a = sim.step(actions)
        b = twin.step(MIRRORED_ACTION[actions].numpy())
        np.testing.assert_array_equal(b.obs.reshape(32, 3, -1), a.obs.reshape(32, 3, -1)[:, ::-1])
        np.testing.assert_allclose(b.reward, a.reward)
        np.testing.assert_array_equal(b.terminated, a.terminated)


def test_mirror_batch_reflects_a_random_half():
    obs = torch.arange(64 * 525, dtype=torch.float32).view(64, 525)
    actions = torch.arange(64) % 7
    batch = Batch(obs, actions, torch.zeros(64), obs + 1, torch.zeros(64), torch.ones(64))
    out = mirror_batch(batch, torch.Generator().manual_seed(0))
    flipped = (out.obs != obs).any(dim=1)
    assert 16 < int(flipped.sum()) < 48
    rows = obs.view(64, 3, 175)
    assert torch.equal(out.obs.view(64, 3, 175)[flipped], rows[flipped].flip(1))
    assert torch.equal(out.next_obs.view(64, 3, 175)[flipped], (rows + 1)[flipped].flip(1))
    assert torch.equal(out.obs[~flipped], obs[~flipped])
    assert torch.equal(out.actions[~flipped], actions[~flipped])
    swap = {0: 1, 1: 0}
    assert [int(a) for a in out.actions[flipped]] == [
        swap.get(int(a), int(a)) for a in actions[flipped]
    ]


def test_action_gaps_by_hand_over_feasible_actions_only():
    target = FixedQ([[1.0, 5.0, 2.0], [3.0, 0.0, 4.0]])
    obs = torch.tensor([[0.0], [0.0], [1.0]])
    feasible = torch.tensor([[True, False, True], [True, False, True], [True, True, True]])
    gaps = action_gaps(target, obs, torch.tensor([0, 2, 1]), feasible)
    # Row 0: best feasible is 2 (action 1's 5 is infeasible), action 0 has 1 -> gap 1.
    # Row 1: action 2 is the best -> 0. Row 2: best 4, action 1 has 0 -> 4.
    assert torch.equal(gaps, torch.tensor([1.0, 0.0, 4.0]))


def test_an_update_weighs_each_sample_by_its_importance_weight():
    """Prioritised replay's weights reach the loss: with every weight 0 an update moves no
    weight, with none (uniform replay) it does."""
    rng = np.random.default_rng(0)
    buf = ReplayBuffer(64, 525, seed=0)
    grids = rng.uniform(0, 20, (64, 525)).astype(np.float32)
    buf.add(grids, rng.integers(0, 7, 64), rng.normal(size=64), grids, np.zeros(64), np.ones(64))
    batch = buf.sample(32)
    for weights, moves in ((torch.zeros(32), False), (None, True)):
        learner = DoubleDQN(LearnerConfig(), seed=0, total_updates=10)
        before = learner.online.layers[0].weight.detach().clone()
        stats = learner.update(batch._replace(weights=weights))
        assert stats["td_abs"].shape == (32,) and learner.updates == 1
        assert (not torch.equal(learner.online.layers[0].weight, before)) is moves
