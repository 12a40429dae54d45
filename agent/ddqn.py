"""Double DQN (van Hasselt et al., 2016): replay, the double target, and one learner update."""

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import torch
import torch.nn.functional as F

from agent.model import QNetwork


class Batch(NamedTuple):
    obs: torch.Tensor
    actions: torch.Tensor
    rewards: torch.Tensor
    next_obs: torch.Tensor
    terminated: torch.Tensor


class ReplayBuffer:
    """A ring buffer of transitions in preallocated numpy arrays."""

    def __init__(self, capacity: int, obs_size: int, seed: int = 0):
        self.capacity = capacity
        self.obs = np.zeros((capacity, obs_size), dtype=np.float32)
        self.next_obs = np.zeros((capacity, obs_size), dtype=np.float32)
        self.actions = np.zeros(capacity, dtype=np.int64)
        self.rewards = np.zeros(capacity, dtype=np.float32)
        self.terminated = np.zeros(capacity, dtype=np.float32)
        self.pos, self.size = 0, 0
        self.rng = np.random.default_rng(seed)

    def add(self, obs, actions, rewards, next_obs, terminated) -> None:
        """Add a batch of transitions; ``terminated`` only, truncation still bootstraps."""
        n = len(actions)
        idx = (self.pos + np.arange(n)) % self.capacity
        self.obs[idx], self.next_obs[idx] = obs, next_obs
        self.actions[idx], self.rewards[idx], self.terminated[idx] = actions, rewards, terminated
        self.pos = (self.pos + n) % self.capacity
        self.size = min(self.size + n, self.capacity)

    def sample(self, batch_size: int) -> Batch:
        idx = self.rng.integers(0, self.size, size=batch_size)
        return Batch(
            torch.from_numpy(self.obs[idx]),
            torch.from_numpy(self.actions[idx]),
            torch.from_numpy(self.rewards[idx]),
            torch.from_numpy(self.next_obs[idx]),
            torch.from_numpy(self.terminated[idx]),
        )


@torch.no_grad()
def double_dqn_targets(
    online: QNetwork,
    target: QNetwork,
    rewards: torch.Tensor,
    next_obs: torch.Tensor,
    terminated: torch.Tensor,
    gamma: float,
) -> torch.Tensor:
    """y = r + gamma (1 - done) Q_target(s', argmax_a Q_online(s', a)).

    The online net picks the next action and the target net values it; plain DQN would take
    max_a Q_target(s', a), which overestimates.
    """
    next_actions = online(next_obs).argmax(dim=1, keepdim=True)
    next_values = target(next_obs).gather(1, next_actions).squeeze(1)
    return rewards + gamma * (1.0 - terminated) * next_values


@dataclass(frozen=True)
class LearnerConfig:
    learning_rate: float = 3e-4
    gamma: float = 0.98
    #: The paper synchronises the target net every 1000 updates.
    target_sync_updates: int = 1000
    max_grad_norm: float = 10.0
    #: Rewards are multiplied by this before learning; a crash costs thousands of units.
    reward_scale: float = 0.01


class DoubleDQN:
    """Online and target Q-networks and the Huber-loss update between them."""

    def __init__(self, cfg: LearnerConfig, seed: int = 0):
        torch.manual_seed(seed)
        self.cfg = cfg
        self.online = QNetwork()
        self.target = QNetwork()
        self.target.load_state_dict(self.online.state_dict())
        self.target.eval()
        self.optimizer = torch.optim.Adam(self.online.parameters(), lr=cfg.learning_rate)
        self.updates = 0

    @torch.no_grad()
    def greedy(self, obs: np.ndarray) -> np.ndarray:
        return self.online(torch.from_numpy(obs)).argmax(dim=1).numpy()

    def update(self, batch: Batch) -> dict[str, float]:
        scale = self.cfg.reward_scale
        y = double_dqn_targets(
            self.online,
            self.target,
            batch.rewards * scale,
            batch.next_obs,
            batch.terminated,
            self.cfg.gamma,
        )
        q = self.online(batch.obs).gather(1, batch.actions.unsqueeze(1)).squeeze(1)
        loss = F.smooth_l1_loss(q, y)
        self.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(self.online.parameters(), self.cfg.max_grad_norm)
        self.optimizer.step()
        self.updates += 1
        if self.updates % self.cfg.target_sync_updates == 0:
            self.target.load_state_dict(self.online.state_dict())
        return {"loss": float(loss.detach()), "q_mean": float(q.detach().mean()) / scale}
