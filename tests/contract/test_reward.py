"""The reward of eq. (5), and that crashing never pays."""

import itertools

import numpy as np

from agent.contract import Action, DrivingConfig, crash_step_penalty, danger, step_reward
from agent.sim.freeway import FreewayBatch
from agent.sim.scenario import Scenario


def test_components_on_a_hand_computed_step():
    cfg = DrivingConfig()
    terms = step_reward(
        end_gap_m=np.array([[2.0, 3.0, 50.0]]),
        end_gap_valid=np.array([[True, True, False]]),
        collisions=np.array([0.0]),
        speed_mps=np.array([19.0]),
        prev_speed_mps=np.array([18.0]),
        lane_changed=np.array([True]),
        cfg=cfg,
    )
    assert np.isclose(terms.danger[0], -(1.0 + np.exp(-1.0)))  # f(2) = e^0, f(3) = e^-1
    assert np.isclose(terms.speed[0], -0.5 * 4.0)
    assert np.isclose(terms.acceleration[0], -0.01)
    assert np.isclose(terms.lane_change[0], -0.01)
    assert terms.collision[0] == 0 and terms.crash_terminal[0] == 0


def test_a_step_in_a_wreck_costs_more_than_any_driven_step():
    cfg = DrivingConfig()
    w = cfg.weights
    # The worst driven step: stopped (or at max speed), hardest braking, a lane change and an
    # obstacle just beyond delta0 both ahead and behind.
    worst_speed = max(cfg.desired_speed_mps, cfg.max_speed_mps - cfg.desired_speed_mps)
    worst_driven = (
        2 * w.danger * 1.0 + w.speed * worst_speed**2 + w.acceleration * 4 + w.lane_change
    )
    assert crash_step_penalty(cfg) > worst_driven
    assert danger(np.array([cfg.delta0_m]), cfg)[0] == 1.0


def test_crashing_never_pays_exhaustively():
    """From a tight spot, every action sequence that crashes returns less than every one that
    does not: 7^3 sequences over the last 3 steps of an episode."""
    cfg = DrivingConfig(horizon_steps=3)
    seqs = list(itertools.product(range(7), repeat=3))
    b = FreewayBatch(len(seqs), cfg=cfg)
    m = b.m
    lanes, speeds, entries = np.zeros(m, int), np.ones(m), np.full(m, 1e6)
    # A slow car 12 m ahead in the ego's lane, a fast one behind on the left, one on the right.
    lanes[:3], speeds[:3], entries[:3] = [1, 2, 0], [8.0, 20.0, 16.0], [-2.0, -1.0, -1.0]
    sc = Scenario(1, 16.0, lanes, speeds, entries)
    b.load(range(len(seqs)), [sc] * len(seqs))
    b.ego_x[:] = 8.0 * 2 - 5 - 12 + 0.0  # rear of the slow car at 11 m, ego front at -1 m... gap 12
    crashed = np.zeros(len(seqs), bool)
    ret = np.zeros(len(seqs))
    alive = np.ones(len(seqs), bool)
    for k in range(3):
        res = b.step(np.array([s[k] for s in seqs]))
        ret += np.where(alive, res.reward, 0.0)
        crashed |= alive & res.terminated
        alive &= ~(res.terminated | res.truncated)
    assert crashed.any() and (~crashed).any()
    assert ret[crashed].max() < ret[~crashed].min()
    best = int(np.argmax(ret))
    assert not crashed[best]
    assert seqs[best] != (Action.KEEP,) * 3
