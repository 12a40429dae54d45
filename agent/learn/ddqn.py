"""Double DQN (van Hasselt et al., 2016): replay, the double target, and one learner update."""

from collections import deque
from typing import NamedTuple

import numpy as np
import torch
import torch.nn.functional as F

from agent.contract import Action, GridSpec
from agent.contract.feasible import feasible_actions
from agent.learn.config import LearnerConfig
from agent.policy.model import (
    QNetwork,
    extend_first_layer,
    extends,
    value_rescale,
    value_unrescale,
)

#: The action that mirrors each action when left and right are swapped.
MIRRORED_ACTION = torch.tensor(
    [Action.LANE_RIGHT, Action.LANE_LEFT, *range(Action.ACCELERATE_1, len(Action))]
)


class Batch(NamedTuple):
    obs: torch.Tensor
    actions: torch.Tensor
    rewards: torch.Tensor
    next_obs: torch.Tensor
    terminated: torch.Tensor
    discounts: torch.Tensor  # gamma^n of each n-step transition
    #: Importance-sampling weights of a prioritised sample (None: uniform, all 1).
    weights: torch.Tensor | None = None
    #: Buffer slots of the sample, to update their priorities after the update.
    indices: np.ndarray | None = None


class _Queued(NamedTuple):
    """One env's step waiting in :class:`NStepTransitions`' queue."""

    obs: np.ndarray
    action: int
    reward: float


class NStepTransitions:
    """Turns the one-step transitions of N parallel envs into n-step ones.

    Each emitted transition carries R = sum_k gamma^k r_k over up to n steps, the state n steps
    later and the discount gamma^n to bootstrap with; at an episode's end the queue is flushed
    with shorter horizons (terminated: no bootstrap; truncated: bootstrap from the last state).
    Fewer bootstraps per unit of time also means less compounding of the max operator's bias.
    """

    def __init__(self, n: int, gamma: float, num_envs: int):
        self.n, self.gamma = n, gamma
        self.queues: list[deque] = [deque() for _ in range(num_envs)]

    def push(self, obs, actions, rewards, next_obs, terminated, done) -> tuple[np.ndarray, ...]:
        """Feed one vector step; returns (obs, actions, returns, next_obs, terminated, disc)."""
        out: list[tuple] = []
        for i, queue in enumerate(self.queues):
            queue.append(_Queued(obs[i], actions[i], rewards[i]))
            if done[i]:
                while queue:
                    out.append(self._emit(queue, next_obs[i], float(terminated[i])))
                    queue.popleft()
            elif len(queue) == self.n:
                out.append(self._emit(queue, next_obs[i], 0.0))
                queue.popleft()
        if not out:
            return ()
        cols = list(zip(*out, strict=True))
        return tuple(np.asarray(c) for c in cols)

    def _emit(self, queue: deque, last_obs: np.ndarray, terminated: float) -> tuple:
        ret = sum(self.gamma**k * step.reward for k, step in enumerate(queue))
        first = queue[0]
        return first.obs, first.action, ret, last_obs, terminated, self.gamma ** len(queue)


class ReplayBuffer:
    """A ring buffer of transitions in preallocated numpy arrays."""

    def __init__(self, capacity: int, obs_size: int, seed: int = 0):
        self.capacity = capacity
        self.obs = np.zeros((capacity, obs_size), dtype=np.float32)
        self.next_obs = np.zeros((capacity, obs_size), dtype=np.float32)
        self.actions = np.zeros(capacity, dtype=np.int64)
        self.rewards = np.zeros(capacity, dtype=np.float32)
        self.terminated = np.zeros(capacity, dtype=np.float32)
        self.discounts = np.zeros(capacity, dtype=np.float32)
        self.pos, self.size = 0, 0
        self.rng = np.random.default_rng(seed)

    def next_slots(self, n: int) -> np.ndarray:
        """The slots the next ``n`` added transitions will fill."""
        return (self.pos + np.arange(n)) % self.capacity

    def add(self, obs, actions, rewards, next_obs, terminated, discounts) -> None:
        """Add a batch of transitions; ``terminated`` only, truncation still bootstraps."""
        n = len(actions)
        idx = self.next_slots(n)
        self.obs[idx], self.next_obs[idx] = obs, next_obs
        self.actions[idx], self.rewards[idx], self.terminated[idx] = actions, rewards, terminated
        self.discounts[idx] = discounts
        self.pos = (self.pos + n) % self.capacity
        self.size = min(self.size + n, self.capacity)

    def sample(self, batch_size: int) -> Batch:
        return self._batch(self.rng.integers(0, self.size, size=batch_size))

    def update_priorities(self, indices: np.ndarray, td_errors: np.ndarray) -> None:
        """Uniform replay ignores the errors; see :class:`PrioritizedReplayBuffer`."""

    def set_progress(self, fraction: float) -> None:
        """How far training is (0..1); uniform replay has nothing to anneal."""

    def _batch(self, idx: np.ndarray, weights: torch.Tensor | None = None) -> Batch:
        return Batch(
            torch.from_numpy(self.obs[idx]),
            torch.from_numpy(self.actions[idx]),
            torch.from_numpy(self.rewards[idx]),
            torch.from_numpy(self.next_obs[idx]),
            torch.from_numpy(self.terminated[idx]),
            torch.from_numpy(self.discounts[idx]),
            weights,
            idx,
        )


class PrioritizedReplayBuffer(ReplayBuffer):
    """Proportional prioritised replay (Schaul et al., 2016): P(i) ~ (|TD_i| + eps)^alpha.

    Crashes are rare once the policy is decent, yet they are what the policy gets wrong: a
    uniform sample holds almost none of the transitions whose targets are furthest off.
    Importance weights (N P(i))^-beta, normalised by their maximum, undo the bias; beta rises
    from ``beta_start`` to 1 as the trainer reports progress (:meth:`set_progress`). Sampling
    is a cumulative sum and a binary search over the filled part of the buffer: O(capacity) per
    batch, far less than the update itself, and no sum tree to get wrong.
    """

    def __init__(
        self,
        capacity: int,
        obs_size: int,
        seed: int = 0,
        alpha: float = 0.6,
        beta_start: float = 0.4,
    ):
        super().__init__(capacity, obs_size, seed)
        self.alpha = alpha
        self.priorities = np.zeros(capacity, dtype=np.float64)  # already raised to alpha
        self.max_priority = 1.0
        self.beta_start = self.beta = beta_start

    def add(self, obs, actions, rewards, next_obs, terminated, discounts) -> None:
        idx = self.next_slots(len(actions))
        super().add(obs, actions, rewards, next_obs, terminated, discounts)
        self.priorities[idx] = self.max_priority  # new transitions are replayed at least once

    def sample(self, batch_size: int) -> Batch:
        cum = np.cumsum(self.priorities[: self.size])
        u = (np.arange(batch_size) + self.rng.random(batch_size)) * (cum[-1] / batch_size)
        idx = np.minimum(np.searchsorted(cum, u, side="right"), self.size - 1)
        prob = self.priorities[idx] / cum[-1]
        w = (self.size * prob) ** -self.beta
        return self._batch(idx, torch.from_numpy((w / w.max()).astype(np.float32)))

    def set_progress(self, fraction: float) -> None:
        self.beta = self.beta_start + fraction * (1.0 - self.beta_start)

    def update_priorities(self, indices: np.ndarray, td_errors: np.ndarray) -> None:
        p = (np.abs(td_errors) + 1e-3) ** self.alpha
        self.priorities[indices] = p
        self.max_priority = max(self.max_priority, float(p.max()))


def mirror_batch(batch: Batch, generator: torch.Generator | None = None) -> Batch:
    """The batch with a random half of its transitions mirrored: left and right lanes swapped.

    The freeway is symmetric: vehicles enter every lane alike, keep their lane, and the reward
    does not know left from right. A transition seen with its grid rows reversed and
    lane_left and lane_right exchanged is therefore one the simulator could have produced, so
    every sample teaches both sides, and a lane change right into a car is learned from the
    lane changes left into one.
    """
    flip = torch.rand(len(batch.actions), generator=generator) < 0.5

    def grids(obs: torch.Tensor) -> torch.Tensor:
        rows = obs.view(len(obs), *GridSpec().shape)
        return torch.where(flip[:, None], rows.flip(1).reshape(len(obs), -1), obs)

    return batch._replace(
        obs=grids(batch.obs),
        next_obs=grids(batch.next_obs),
        actions=torch.where(flip, MIRRORED_ACTION[batch.actions], batch.actions),
    )


@torch.no_grad()
def double_dqn_targets(
    online: QNetwork,
    target: QNetwork,
    rewards: torch.Tensor,
    next_obs: torch.Tensor,
    terminated: torch.Tensor,
    gamma: float | torch.Tensor,
    rescaled: bool = False,
    next_feasible: torch.Tensor | None = None,
) -> torch.Tensor:
    """y = r + gamma (1 - done) Q_target(s', argmax_a Q_online(s', a)).

    ``gamma`` may be one discount per transition (gamma^n of n-step transitions).
    ``next_feasible`` (B, 7) restricts the argmax to the actions feasible in s', as the policy's.

    The online net picks the next action and the target net values it; plain DQN would take
    max_a Q_target(s', a), which overestimates. With ``rescaled`` the nets output h(Q) and the
    target is h(r + gamma (1 - done) h^-1(...)).
    """
    next_q = online(next_obs)
    if next_feasible is not None:
        next_q = next_q.masked_fill(~next_feasible, -torch.inf)
    next_actions = next_q.argmax(dim=1, keepdim=True)
    next_values = target(next_obs).gather(1, next_actions).squeeze(1)
    if rescaled:
        next_values = value_unrescale(next_values)
    y = rewards + gamma * (1.0 - terminated) * next_values
    return value_rescale(y) if rescaled else y


@torch.no_grad()
def action_gaps(
    target: QNetwork, obs: torch.Tensor, actions: torch.Tensor, feasible: torch.Tensor
) -> torch.Tensor:
    """max_b Q_target(s, b) - Q_target(s, a) over the feasible b: how far a is from the best.

    Advantage learning (Bellemare et al., 2016) subtracts alpha times this from the target. The
    greedy policy is unchanged, but every worse action is pushed further below the best: a
    lane change worth 0.01 less than keeping the lane is otherwise lost in the network's
    approximation error, and the policy weaves from lane to lane by chance.
    """
    q = target(obs)
    best = q.masked_fill(~feasible, -torch.inf).max(dim=1).values
    return best - q.gather(1, actions.unsqueeze(1)).squeeze(1)


class DoubleDQN:
    """Online and target Q-networks and the Huber-loss update between them."""

    def __init__(self, cfg: LearnerConfig, seed: int = 0, total_updates: int = 0):
        torch.manual_seed(seed)
        self.cfg = cfg
        self.online = QNetwork(encoding=cfg.input_encoding)
        self.target = QNetwork(encoding=cfg.input_encoding)
        self.target.load_state_dict(self.online.state_dict())
        self.target.eval()
        self.optimizer = torch.optim.Adam(self.online.parameters(), lr=cfg.learning_rate)
        end = cfg.lr_final_fraction
        self.scheduler = torch.optim.lr_scheduler.LambdaLR(
            self.optimizer,
            lambda k: 1.0 - (1.0 - end) * min(1.0, k / total_updates) if total_updates else 1.0,
        )
        self.updates = 0
        self.generator = torch.Generator().manual_seed(seed)

    def load_weights(self, net: QNetwork) -> None:
        """Start both nets from ``net``'s weights; a net of a narrower encoding is extended to
        the learner's (:func:`extend_first_layer`)."""
        if extends(self.online.encoding, net.encoding):
            net = extend_first_layer(net, self.online.encoding)
        if net.encoding != self.online.encoding:
            raise ValueError(
                f"the initial weights encode grids as {net.encoding!r}, the learner as "
                f"{self.online.encoding!r}"
            )
        self.online.load_state_dict(net.state_dict())
        self.target.load_state_dict(net.state_dict())

    @torch.no_grad()
    def greedy(self, obs: np.ndarray, feasible: np.ndarray | None = None) -> np.ndarray:
        """The best feasible action of each grid (``feasible`` from the grids if not given)."""
        feasible = feasible_actions(obs) if feasible is None else feasible
        q = self.online(torch.from_numpy(obs)).masked_fill(~torch.from_numpy(feasible), -torch.inf)
        return q.argmax(dim=1).numpy()

    def update(self, batch: Batch) -> dict[str, float]:
        scale, rescaled = self.cfg.reward_scale, self.cfg.value_rescaling
        if self.cfg.mirror:
            batch = mirror_batch(batch, self.generator)
        y = double_dqn_targets(
            self.online,
            self.target,
            batch.rewards * scale,
            batch.next_obs,
            batch.terminated,
            batch.discounts,
            rescaled,
            torch.from_numpy(feasible_actions(batch.next_obs.numpy())),
        )
        if self.cfg.action_gap > 0:
            feasible = torch.from_numpy(feasible_actions(batch.obs.numpy()))
            y = y - self.cfg.action_gap * action_gaps(
                self.target, batch.obs, batch.actions, feasible
            )
        q = self.online(batch.obs).gather(1, batch.actions.unsqueeze(1)).squeeze(1)
        per_sample = F.smooth_l1_loss(q, y, reduction="none")
        if batch.weights is not None:  # prioritised replay's importance weights
            per_sample = per_sample * batch.weights
        loss = per_sample.mean()
        self.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(self.online.parameters(), self.cfg.max_grad_norm)
        self.optimizer.step()
        self.scheduler.step()
        self.updates += 1
        if self.updates % self.cfg.target_sync_updates == 0:
            self.target.load_state_dict(self.online.state_dict())
        q_real = value_unrescale(q.detach()) if rescaled else q.detach()
        return {
            "loss": float(loss.detach()),
            "q_mean": float(q_real.mean()) / scale,
            "td_abs": (q.detach() - y).abs().numpy(),
        }
