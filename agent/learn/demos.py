"""Demonstrations from the DP optimum, for learning from demonstrations (DQfD).

Our simulator has an exact optimum (:mod:`agent.sim.dp`) that drives faster than the learner and
never crashes. DQfD (Hester et al., 2018) replays an expert's transitions beside the agent's
and adds a large-margin loss that keeps the expert's action at least a margin above every
other: the TD loss still learns values, the margin tells it which action is best where a
crash or a 0.5 (v - vd)^2 at stake is too rare or too small for TD alone to find out.

The DP knows the traffic's future and the learner sees only the grid; on our freeway that
matters little, as every vehicle in sight keeps its speed and lane. A demonstration step
takes a random feasible action with probability ``perturb``: the DP's table then labels the
state it leads to (every state the ego can reach lies on its lattice), so the demonstrations
also show how to recover from states the optimum itself never visits.

Off by default: in the runs measured so far (README, "Learning from the DP's demonstrations"),
a copy of the DP drove as fast as the DP but crashed in about a third of the scenarios, and no
run beat the model trained without demonstrations.
"""

from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace

import numpy as np
import torch

from agent.contract import Action, DrivingConfig
from agent.contract.feasible import feasible_actions
from agent.learn.ddqn import Batch, NStepTransitions, ReplayBuffer
from agent.policy.policies import Policy, masked_argmax
from agent.sim.dp import solve
from agent.sim.freeway import FreewayBatch
from agent.sim.scenario import TrafficConfig

#: Demonstration scenarios come from this seed (offset by the training seed): no table and no
#: validation uses it.
DEMO_SEED = 271_829


@dataclass(frozen=True)
class DemoConfig:
    #: DP-driven scenarios per trained condition; 0 = no demonstrations.
    episodes_per_condition: int = 0
    #: Probability that a demonstration step takes a random feasible action instead.
    perturb: float = 0.05
    #: Share of every training batch drawn from the demonstrations, at the start and (linearly)
    #: at the end of the run: imitation first, then the learner's own values.
    batch_fraction: float = 0.25
    batch_fraction_end: float = 0.25
    #: The demonstrator plans as if the minimum safe gap delta0 were this much larger (m); the
    #: rewards stay the true ones. The exact optimum drives within centimetres of a crash; the
    #: slack is meant for a copy that is off by a little (2 m did not cut its crashes so far).
    safety_margin_m: float = 0.0
    #: Updates on demonstrations alone before the agent acts (DQfD's pre-training).
    pretrain_updates: int = 0
    #: DAgger rounds after pre-training: the learner drives this many scenarios per condition,
    #: the DP labels them, and pre-training goes on over all demonstrations.
    dagger_rounds: int = 0
    dagger_episodes_per_condition: int = 0

    def __post_init__(self) -> None:
        counts = (
            "episodes_per_condition",
            "pretrain_updates",
            "dagger_rounds",
            "dagger_episodes_per_condition",
        )
        for name in counts:
            if getattr(self, name) < 0:
                raise ValueError(f"{name} must be >= 0, got {getattr(self, name)}")
        if not 0 <= self.perturb < 1:
            raise ValueError(f"perturb must be in [0, 1), got {self.perturb}")
        for name in ("batch_fraction", "batch_fraction_end"):
            if not 0 <= getattr(self, name) < 1:
                raise ValueError(f"{name} must be in [0, 1), got {getattr(self, name)}")
        if self.safety_margin_m < 0:
            raise ValueError(f"safety_margin_m must be >= 0, got {self.safety_margin_m}")


class DemoBuffer(ReplayBuffer):
    """Demonstrated transitions and, for each, the expert's action in its first state."""

    def __init__(self, capacity: int, obs_size: int, seed: int = 0):
        super().__init__(capacity, obs_size, seed)
        self.expert = np.zeros(capacity, dtype=np.int64)

    def add_demos(self, obs, actions, rewards, next_obs, terminated, discounts, expert) -> None:
        self.expert[self.next_slots(len(actions))] = expert
        self.add(obs, actions, rewards, next_obs, terminated, discounts)

    def _batch(self, idx: np.ndarray, weights: torch.Tensor | None = None) -> Batch:
        batch = super()._batch(idx, weights)
        return batch._replace(expert=torch.from_numpy(self.expert[idx]), indices=None)


def dp_demonstrations(
    traffic: TrafficConfig,
    episodes: range,
    seed: int,
    perturb: float,
    n_step: int,
    gamma: float,
    cfg: DrivingConfig | None = None,
    workers: int = 2,
    safety_margin_m: float = 0.0,
    driver: Policy | None = None,
) -> tuple[np.ndarray, ...]:
    """n-step transitions of the (perturbed) DP policy on scenarios ``episodes`` of ``seed``.

    The DP plans with delta0 raised by ``safety_margin_m``; the simulator and rewards use ``cfg``.
    With a ``driver`` (DAgger, Ross et al., 2011), the driver chooses the actions and the DP
    only labels the states: the states a learner reaches by its own mistakes, braking a second
    too late, are the ones the DP's own path never shows it.

    Returns (obs, actions, returns, next_obs, terminated, discounts, expert), the columns of
    :meth:`DemoBuffer.add_demos`.
    """
    cfg = cfg or DrivingConfig()
    n = len(episodes)
    batch = FreewayBatch(n, traffic, cfg)
    scenarios = batch.load_seeded(range(n), seed, list(episodes))
    plan_cfg = replace(cfg, delta0_m=cfg.delta0_m + safety_margin_m)
    with ThreadPoolExecutor(workers) as pool:
        plans = list(pool.map(lambda sc: solve(sc, traffic, plan_cfg, keep_table=True), scenarios))
    rng = np.random.default_rng([seed, episodes.start, 7])
    queues = [NStepTransitions(n_step, gamma, 1) for _ in range(n)]
    out: list[tuple[np.ndarray, ...]] = []
    active = np.ones(n, dtype=bool)
    obs = batch.observe()
    for t in range(cfg.horizon_steps):
        expert = np.array(
            [
                plans[i].action_at(t, batch.ego_lane[i], batch.ego_v[i], batch.ego_x[i])
                if active[i]
                else int(Action.KEEP)
                for i in range(n)
            ]
        )
        explore = masked_argmax(rng.random((n, len(Action))), feasible_actions(obs))
        chosen = expert if driver is None else driver.act(obs)
        actions = np.where(rng.random(n) < perturb, explore, chosen)
        res = batch.step(actions)
        done = res.terminated | res.truncated
        for i in np.nonzero(active)[0]:
            # The action column carries (taken, expert), so each n-step transition keeps both.
            pair = np.array([[actions[i], expert[i]]])
            emitted = queues[i].push(
                obs[i : i + 1],
                pair,
                res.reward[i : i + 1],
                res.obs[i : i + 1],
                res.terminated[i : i + 1],
                done[i : i + 1],
            )
            if emitted:
                out.append(emitted)
        active &= ~done
        obs = res.obs
        if not active.any():
            break
    cols = [np.concatenate(c) for c in zip(*out, strict=True)]
    o, pairs, ret, nxt, term, disc = cols
    return o, pairs[:, 0], ret, nxt, term, disc, pairs[:, 1]


def new_demo_buffer(n_conditions: int, demo: DemoConfig, obs_size: int, seed: int) -> DemoBuffer:
    """A buffer with room for the demonstrations and every DAgger round's."""
    per = demo.episodes_per_condition + demo.dagger_rounds * demo.dagger_episodes_per_condition
    return DemoBuffer(n_conditions * per * DrivingConfig().horizon_steps, obs_size, seed)


def add_demonstrations(
    buffer: DemoBuffer,
    conditions: tuple[tuple[float, float], ...],
    demo: DemoConfig,
    n_step: int,
    gamma: float,
    seed: int,
    episodes_per_condition: int,
    first_episode: int = 0,
    driver: Policy | None = None,
    on_episodes: Callable[[int], None] | None = None,
    chunk: int = 32,
) -> None:
    """Demonstrations on ``episodes_per_condition`` scenarios of each trained condition.

    Each entry of ``conditions`` (repeats included, as they weigh the training mix) gets its own
    scenarios, from ``first_episode`` on; chunks bound the memory of the DP tables (about 10 MB
    a scenario).
    """
    for k, (interval, noise) in enumerate(conditions):
        traffic = TrafficConfig(entry_interval_s=interval, noise=noise)
        first = k * 1_000_000 + first_episode
        for start in range(first, first + episodes_per_condition, chunk):
            episodes = range(start, min(start + chunk, first + episodes_per_condition))
            cols = dp_demonstrations(
                traffic,
                episodes,
                DEMO_SEED + seed,
                demo.perturb,
                n_step,
                gamma,
                safety_margin_m=demo.safety_margin_m,
                driver=driver,
            )
            buffer.add_demos(*cols)
            if on_episodes is not None:
                on_episodes(len(episodes))
