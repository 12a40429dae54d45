"""The training loop: batched environments, epsilon-greedy exploration, Double-DQN updates.

Every artefact of a run lands in ``out``: ``model.pt`` (the best checkpoint on held-out
validation scenarios), ``train_log.csv`` and ``learning_curve.png``.
"""

import csv
import time
from collections.abc import Callable
from dataclasses import asdict, replace
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch
from tqdm import tqdm

from agent.contract import DrivingConfig, crash_penalty
from agent.contract.feasible import feasible_actions
from agent.contract.streams import Stream
from agent.evaluation.evaluate import run_condition
from agent.evaluation.results import summarize
from agent.learn.config import LearnerConfig, TrainConfig
from agent.learn.ddqn import (
    DoubleDQN,
    NStepTransitions,
    PrioritizedReplayBuffer,
    ReplayBuffer,
)
from agent.learn.simulators import SIMULATORS
from agent.policy.checkpoint import git_commit, load_checkpoint, save_checkpoint
from agent.policy.policies import QPolicy, masked_argmax


def learners_contract(learner: LearnerConfig) -> DrivingConfig:
    """The contract as the learner's traffic applies it: delta0 widened by its crash margin."""
    base = DrivingConfig()
    return replace(base, delta0_m=base.delta0_m + learner.crash_margin_m)


def charged_rewards(
    rewards: np.ndarray,
    terminated: np.ndarray,
    crash_weight: float,
    contract: DrivingConfig | None = None,
) -> np.ndarray:
    """The rewards the learner sees: a crash, the only way an episode terminates, charged
    ``crash_weight`` times the penalty of ``contract`` (the learner's, which charged it once
    already; default the contract's own) instead of once."""
    if crash_weight == 1.0:
        return rewards
    penalty = crash_penalty(contract or DrivingConfig())
    return rewards - (crash_weight - 1.0) * penalty * terminated


LOG_FIELDS = [
    "env_steps",
    "updates",
    "episodes",
    "epsilon",
    "train_return",
    "loss",
    "q_mean",
    "eval_return",
    "eval_collisions",
    "eval_desired_speed_pct",
    "eval_lane_changes",
    "steps_per_s",
    "wall_s",
]


def epsilon_at(step: int, cfg: TrainConfig) -> float:
    frac = min(1.0, step / max(1, cfg.eps_fraction * cfg.total_env_steps))
    return cfg.eps_start + frac * (cfg.eps_end - cfg.eps_start)


def make_buffer(cfg: TrainConfig, obs_size: int) -> ReplayBuffer:
    if cfg.per_alpha > 0:
        return PrioritizedReplayBuffer(
            cfg.buffer_size, obs_size, cfg.seed, alpha=cfg.per_alpha, beta_start=cfg.per_beta_start
        )
    return ReplayBuffer(cfg.buffer_size, obs_size, seed=cfg.seed)


def make_envs(cfg: TrainConfig) -> list[gym.vector.VectorEnv]:
    """The simulator's training envs, with the learner's delta0 (its crash margin)."""
    return SIMULATORS[cfg.sim].make_envs(cfg, learners_contract(cfg.learner).delta0_m)


def validate(learner: DoubleDQN, cfg: TrainConfig) -> dict[str, float]:
    """The greedy policy on the simulator's held-out validation cells (one rollout loop)."""
    policy = QPolicy(learner.online)
    rows = [
        summarize(run_condition(policy, v.condition, v.episodes, v.seed, stream=Stream.VALIDATE))[0]
        for v in SIMULATORS[cfg.sim].validation(cfg)
    ]
    return _validation_row(rows)


def _validation_row(parts: list[dict]) -> dict[str, float]:
    """Mean return and desired-speed share over the cells' rows, total collisions and lane
    changes: the return weighs a crash against a whole scenario of speed."""
    return {
        "eval_return": float(np.mean([p["mean_return"] for p in parts])),
        "eval_collisions": int(sum(p["collisions"] for p in parts)),
        "eval_desired_speed_pct": float(np.mean([p["desired_speed_pct"] for p in parts])),
        "eval_lane_changes": int(sum(p["lane_changes"] for p in parts)),
    }


def train(
    cfg: TrainConfig,
    out: Path,
    command: str,
    validate_fn: Callable[[DoubleDQN, TrainConfig], dict[str, float]] = validate,
    progress: bool = True,
) -> dict:
    """Train and write model.pt, train_log.csv and learning_curve.png into ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    torch.set_num_threads(cfg.torch_threads)
    rng = np.random.default_rng(cfg.seed)
    total_updates = cfg.total_env_steps // cfg.num_envs * cfg.updates_per_step
    learner = DoubleDQN(cfg.learner, seed=cfg.seed, total_updates=total_updates)
    if cfg.init_model:
        learner.load_weights(load_checkpoint(cfg.init_model)[0])
    envs = make_envs(cfg)
    contract = learners_contract(cfg.learner)  # the one whose crash penalty the envs charge
    obs = [env.reset(seed=cfg.seed + 1000 * k)[0] for k, env in enumerate(envs)]
    buffer = make_buffer(cfg, obs[0].shape[1])
    n_step = [NStepTransitions(cfg.learner.n_step, cfg.learner.gamma, len(o)) for o in obs]
    n_per_step = sum(o.shape[0] for o in obs)

    log_path = out / "train_log.csv"
    log_file = log_path.open("w", newline="")
    writer = csv.DictWriter(log_file, fieldnames=LOG_FIELDS)
    writer.writeheader()
    rows: list[dict] = []
    best: dict | None = None
    start = time.perf_counter()
    commit = git_commit()  # the code that trains, not whatever HEAD is when a checkpoint lands
    env_steps, episodes, recent_returns, losses = 0, 0, [], []
    next_eval = cfg.eval_every_steps
    bar = tqdm(total=cfg.total_env_steps, unit="step", desc="train", disable=not progress)

    def checkpoint(env_steps: int, eps: float, best: dict | None) -> dict:
        """Validate, log a row, and keep the weights if they beat the best so far."""
        wall = time.perf_counter() - start
        row = {
            "env_steps": env_steps,
            "updates": learner.updates,
            "episodes": episodes,
            "epsilon": round(eps, 4),
            "train_return": float(np.mean(recent_returns[-200:])) if recent_returns else "",
            "loss": float(np.mean([x["loss"] for x in losses[-500:]])) if losses else "",
            "q_mean": float(np.mean([x["q_mean"] for x in losses[-500:]])) if losses else "",
            **validate_fn(learner, cfg),
            "steps_per_s": env_steps / wall if wall > 0 else 0.0,
            "wall_s": wall,
        }
        writer.writerow(row)
        log_file.flush()
        rows.append(row)
        bar.set_postfix(
            ret=f"{row['eval_return']:.0f}",
            col=row["eval_collisions"],
            des=f"{row['eval_desired_speed_pct']:.0f}%",
        )
        meta = {
            "command": command,
            "git_commit": commit,
            "train_config": asdict(cfg),
            "selected_at": row,
        }
        if cfg.keep_checkpoints:
            kept = out / "checkpoints" / f"step-{env_steps:08d}.pt"
            save_checkpoint(kept, learner.online, meta)
        if best is not None and not _better(row, best):
            return best
        save_checkpoint(out / "model.pt", learner.online, meta)
        return row

    if cfg.init_model:
        # Fine-tuning must beat where it starts: the initial weights are the first candidate.
        best = checkpoint(0, cfg.eps_start, best)
    while env_steps < cfg.total_env_steps:
        eps = epsilon_at(env_steps, cfg)
        for k, env in enumerate(envs):
            feasible = feasible_actions(obs[k])
            greedy = learner.greedy(obs[k], feasible)
            explore = rng.random(len(greedy)) < eps
            uniform_feasible = masked_argmax(rng.random(feasible.shape), feasible)
            actions = np.where(explore, uniform_feasible, greedy)
            next_obs, rewards, terminated, truncated, info = env.step(actions)
            real_next = next_obs
            done = terminated | truncated
            if "_final_obs" in info:
                done = np.asarray(info["_final_obs"], dtype=bool)
                real_next = next_obs.copy()
                for i in np.nonzero(done)[0]:  # the last state of each finished episode
                    real_next[i] = info["final_obs"][i]
                episodes += int(done.sum())
                recent_returns += [float(r) for r in np.asarray(info["episode"]["r"])[done]]
            rewards = charged_rewards(rewards, terminated, cfg.learner.crash_weight, contract)
            transitions = n_step[k].push(obs[k], actions, rewards, real_next, terminated, done)
            if transitions:
                buffer.add(*transitions)
            obs[k] = next_obs
        env_steps += n_per_step
        bar.update(n_per_step)
        if buffer.size >= cfg.learning_starts:
            buffer.set_progress(min(1.0, env_steps / cfg.total_env_steps))
            for _ in range(cfg.updates_per_step):
                batch = buffer.sample(cfg.batch_size)
                stats = learner.update(batch)
                buffer.update_priorities(batch.indices, stats.pop("td_abs"))
                losses.append(stats)
        out_of_time = cfg.max_wall_s > 0 and time.perf_counter() - start > cfg.max_wall_s
        if out_of_time:
            next_eval = env_steps  # one last validation, then stop
        if env_steps >= next_eval or env_steps >= cfg.total_env_steps:
            next_eval += cfg.eval_every_steps
            best = checkpoint(env_steps, eps, best)
            if out_of_time:
                break
    bar.close()
    log_file.close()
    for env in envs:  # SUMO's envs hold a SUMO and scenario files per subprocess
        env.close()
    plot_learning_curve(rows, out / "learning_curve.png")
    return {"best": best, "rows": rows}


def _better(row: dict, best: dict) -> bool:
    """A higher validation mean return: it weighs a crash against a whole scenario of speed."""
    return row["eval_return"] > best["eval_return"]


def plot_learning_curve(rows: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    steps = [r["env_steps"] for r in rows]
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6))
    axes[0].plot(steps, [r["eval_return"] for r in rows], marker=".", label="validation")
    train_ret = [
        (s, r["train_return"]) for s, r in zip(steps, rows, strict=True) if r["train_return"] != ""
    ]
    if train_ret:
        axes[0].plot(*zip(*train_ret, strict=True), alpha=0.6, label="training (epsilon-greedy)")
    axes[0].set(title="mean episode return", xlabel="environment steps")
    axes[0].legend()
    axes[1].plot(steps, [r["eval_collisions"] for r in rows], marker=".", color="tab:red")
    axes[1].set(title="validation collisions (all conditions)", xlabel="environment steps")
    axes[2].plot(steps, [r["eval_desired_speed_pct"] for r in rows], marker=".", color="tab:green")
    axes[2].set(title="validation time at desired speed (%)", xlabel="environment steps")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
