"""The reward of the paper, eq. (1)-(5), as named components."""

from typing import NamedTuple

import numpy as np

from agent.contract.config import DrivingConfig


class RewardTerms(NamedTuple):
    """Each penalty of eq. (5), weighted and negated, and their sum; arrays of shape (N,)."""

    danger: np.ndarray
    speed: np.ndarray
    collision: np.ndarray
    acceleration: np.ndarray
    lane_change: np.ndarray
    crash_terminal: np.ndarray

    @property
    def total(self) -> np.ndarray:
        return (
            self.danger
            + self.speed
            + self.collision
            + self.acceleration
            + self.lane_change
            + self.crash_terminal
        )


def danger(gap_m: np.ndarray, cfg: DrivingConfig) -> np.ndarray:
    """f(delta) of eq. (1) for gaps to obstacles in the ego's lane; overlaps count as gap 0."""
    return np.exp(-(np.maximum(gap_m, 0.0) - cfg.delta0_m))


def crash_step_penalty(cfg: DrivingConfig) -> float:
    """Penalty of one second spent in a wreck: standing still, touching the obstacle.

    It exceeds the worst driven step: w2 * max(v_d, v_max - v_d)^2 + w4 * 2^2 + w5 + w1 * (one
    f < 1 per obstacle nearby), since the wreck's w3 + w1 * e^delta0 + w2 * v_d^2 is larger
    whenever fewer than about 27 obstacles sit right next to the ego, which two lanes' worth of
    5 m cars cannot do (``tests/agent/test_reward.py``).
    """
    w = cfg.weights
    worst_speed_dev = max(cfg.desired_speed_mps, cfg.max_speed_mps - cfg.desired_speed_mps)
    return w.collision + w.danger * float(np.exp(cfg.delta0_m)) + w.speed * worst_speed_dev**2


def crash_penalty(cfg: DrivingConfig) -> float:
    """What a collision costs on top of eq. (5): a whole scenario spent in a wreck.

    A collision ends the episode. Every reward term is a penalty, so an episode that merely ended
    would make crashing pay; charged this, a crash costs more than any crash-free rest of the
    episode could (at most one wreck-second per step left), so crashing never pays, not even in
    the last step. It is the same whenever the crash happens, so the learner, which does not see
    the clock, faces one crash value rather than one per remaining time.
    """
    return crash_step_penalty(cfg) * cfg.horizon_steps


def step_reward(
    end_gap_m: np.ndarray,
    end_gap_valid: np.ndarray,
    collisions: np.ndarray,
    speed_mps: np.ndarray,
    prev_speed_mps: np.ndarray,
    lane_changed: np.ndarray,
    cfg: DrivingConfig,
) -> RewardTerms:
    """Reward of one step for N scenes.

    :param end_gap_m: (N, K) gaps to obstacles at the end of the step, in the ego's lane.
    :param end_gap_valid: (N, K) which of those are real, sensed obstacles.
    :param collisions: (N,) obstacles whose gap fell to delta0 or below at any instant of the
        step (continuous time), i.e. the count of f >= 1 of eq. (5) without sampling gaps.
    Where a collision ends the episode, :func:`crash_penalty` is charged on top.
    """
    w = cfg.weights
    f = np.zeros(np.shape(end_gap_m))
    f[end_gap_valid] = danger(np.asarray(end_gap_m)[end_gap_valid], cfg)  # only sensed ones
    crashed = collisions > 0
    return RewardTerms(
        danger=-w.danger * f.sum(axis=-1),
        speed=-w.speed * (speed_mps - cfg.desired_speed_mps) ** 2,
        collision=-w.collision * collisions,
        acceleration=-w.acceleration * (speed_mps - prev_speed_mps) ** 2,
        lane_change=-w.lane_change * lane_changed.astype(np.float64),
        crash_terminal=np.where(crashed, -crash_penalty(cfg), 0.0),
    )
