"""The training loop: batched environments, epsilon-greedy exploration, Double-DQN updates.

Every artefact of a run lands in ``out``: ``model.pt`` (the best checkpoint on held-out
validation scenarios), ``train_log.csv`` and ``learning_curve.png``.
"""

import csv
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch
from tqdm import tqdm

from agent.contract import DrivingConfig, crash_penalty
from agent.contract.feasible import feasible_actions
from agent.evaluation.evaluate import Condition, run_condition
from agent.evaluation.results import summarize
from agent.learn.ddqn import (
    DoubleDQN,
    LearnerConfig,
    NStepTransitions,
    PrioritizedReplayBuffer,
    ReplayBuffer,
    join_batches,
)
from agent.learn.demos import DemoBuffer, DemoConfig, add_demonstrations, new_demo_buffer
from agent.policy.checkpoint import git_commit, load_checkpoint, save_checkpoint
from agent.policy.policies import Policy, QPolicy, masked_argmax

#: Validation scenarios come from this seed, which no table uses by default.
VALIDATION_SEED = 999_983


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


@dataclass(frozen=True)
class TrainConfig:
    sim: str = "freeway"
    total_env_steps: int = 3_000_000
    num_envs: int = 64
    #: (entry interval s, noise) of the trained traffic, one share of the envs each: the paper
    #: trains at one vehicle every 2 s; the mix adds the other densities and sensor noise.
    conditions: tuple[tuple[float, float], ...] = (
        (2.0, 0.0),
        (2.0, 0.0),
        (1.0, 0.0),
        (4.0, 0.0),
        (8.0, 0.0),
        (2.0, 0.1),
        (1.0, 0.05),
        (2.0, 0.15),
    )
    buffer_size: int = 300_000
    batch_size: int = 256
    learning_starts: int = 10_000
    updates_per_step: int = 4
    #: Prioritised replay (alpha 0 = uniform); beta anneals from ``per_beta_start`` to 1.
    per_alpha: float = 0.6
    per_beta_start: float = 0.4
    eps_start: float = 1.0
    eps_end: float = 0.02
    eps_fraction: float = 0.25
    eval_every_steps: int = 100_000
    eval_episodes: int = 100
    seed: int = 0
    torch_threads: int = 1
    #: Stop early after this many seconds of wall time (0 = no limit); for equal-time benchmarks.
    max_wall_s: float = 0.0
    #: Also keep every validated checkpoint as ``checkpoints/step-NNNNNNNN.pt``: validation
    #: is noisy, so a run's candidates can be compared again on more episodes afterwards.
    keep_checkpoints: bool = False
    #: Start from this checkpoint's weights (fine-tuning, e.g. in SUMO from our simulator's model).
    init_model: str | None = None
    learner: LearnerConfig = field(default_factory=LearnerConfig)
    #: Demonstrations of the DP optimum (our simulator only: the DP needs its known futures).
    demos: DemoConfig = field(default_factory=DemoConfig)

    def __post_init__(self) -> None:
        if self.sim == "sumo" and self.learner.mirror:
            raise ValueError(MIRROR_IN_SUMO)
        if self.sim == "sumo" and self.demos.episodes_per_condition:
            raise ValueError(DEMOS_IN_SUMO)
        if self.demos.episodes_per_condition and self.learner.crash_margin_m:
            raise ValueError(DEMOS_WITH_MARGIN)


MIRROR_IN_SUMO = (
    "mirrored replay needs left-right symmetric traffic, and SUMO's drivers keep right and "
    "overtake on the left"
)


DEMOS_WITH_MARGIN = (
    "the DP plans and rewards its demonstrations with the contract's delta0, not with the "
    "learner's widened one"
)


DEMOS_IN_SUMO = (
    "demonstrations come from the DP optimum of our simulator, which needs the traffic's future"
)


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
    """One batched env per trained density; SUMO's is built by agent.sumo when asked for."""
    delta0 = learners_contract(cfg.learner).delta0_m
    if cfg.sim == "sumo":
        from agent.sumo.env import make_vector_env  # imported late: SUMO only when needed

        return [make_vector_env(cfg.num_envs, seed=cfg.seed, delta0_m=delta0)]
    share = max(1, cfg.num_envs // len(cfg.conditions))
    return [
        gym.make_vec(
            "freeway/Freeway-v0",
            num_envs=share,
            entry_interval_s=interval,
            noise=noise,
            delta0_m=delta0,
        )
        for interval, noise in cfg.conditions
    ]


def validate(learner: DoubleDQN, cfg: TrainConfig) -> dict[str, float]:
    """Greedy policy on held-out scenarios of every distinct trained condition.

    Returns and desired-speed shares are means over the conditions, collisions and lane
    changes totals: selecting on one density alone picked models that crash at the others.
    """
    policy = QPolicy(learner.policy_net)
    if cfg.sim == "sumo":
        from agent.sumo.env import validation_rollouts

        episodes = validation_rollouts(policy, cfg.eval_episodes, VALIDATION_SEED)
        return _validation_row([{**e, "mean_return": e["ret"]} for e in episodes])
    rows = [
        summarize(run_condition(policy, Condition(*c), cfg.eval_episodes, VALIDATION_SEED))[0]
        for c in dict.fromkeys(cfg.conditions)
    ]
    return _validation_row(rows)


def _validation_row(parts: list[dict]) -> dict[str, float]:
    """Mean return and desired-speed share, total collisions and lane changes, over ``parts``."""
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
    total_updates += cfg.demos.pretrain_updates * (1 + cfg.demos.dagger_rounds)
    learner = DoubleDQN(cfg.learner, seed=cfg.seed, total_updates=total_updates)
    if cfg.init_model:
        learner.load_weights(load_checkpoint(cfg.init_model)[0])
    envs = make_envs(cfg)
    contract = learners_contract(cfg.learner)  # the one whose crash penalty the envs charge
    obs = [env.reset(seed=cfg.seed + 1000 * k)[0] for k, env in enumerate(envs)]
    buffer = make_buffer(cfg, obs[0].shape[1])
    demos = make_demos(cfg, obs[0].shape[1], progress)

    n_step = [
        NStepTransitions(cfg.learner.n_step, cfg.learner.gamma, len(o), cfg.learner.n_step_cut)
        for o in obs
    ]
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
            save_checkpoint(kept, learner.policy_net, meta)
        if best is not None and not _better(row, best):
            return best
        save_checkpoint(out / "model.pt", learner.policy_net, meta)
        return row

    if demos is not None:
        losses += pretrain(learner, demos, cfg, progress)
        per, first = cfg.demos.dagger_episodes_per_condition, cfg.demos.episodes_per_condition
        for r in range(cfg.demos.dagger_rounds):
            driver = QPolicy(learner.policy_net)
            fill_demos(demos, cfg, per, first + r * per, f"DAgger {r + 1}", progress, driver)
            losses += pretrain(learner, demos, cfg, progress)
    if cfg.init_model or (demos is not None and cfg.demos.pretrain_updates):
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
            transitions = n_step[k].push(
                obs[k], actions, rewards, real_next, terminated, done, actions != greedy
            )
            if transitions:
                buffer.add(*transitions)
            obs[k] = next_obs
        env_steps += n_per_step
        bar.update(n_per_step)
        if buffer.size >= cfg.learning_starts:
            buffer.set_progress(min(1.0, env_steps / cfg.total_env_steps))
            n_demo = demo_share(cfg, env_steps) if demos is not None else 0
            for _ in range(cfg.updates_per_step):
                batch = buffer.sample(cfg.batch_size - n_demo)
                if n_demo:
                    batch = join_batches(batch, demos.sample(n_demo))
                stats = learner.update(batch)
                td_abs = stats.pop("td_abs")
                buffer.update_priorities(batch.indices, td_abs[: len(batch.indices)])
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


def demo_share(cfg: TrainConfig, step: int) -> int:
    """Demonstrations per batch at ``step``: linear from the start's share to the end's."""
    d = cfg.demos
    frac = min(1.0, step / cfg.total_env_steps)
    return round(
        cfg.batch_size * (d.batch_fraction + frac * (d.batch_fraction_end - d.batch_fraction))
    )


def make_demos(cfg: TrainConfig, obs_size: int, progress: bool) -> DemoBuffer | None:
    """The DP's demonstrations on every trained condition, or None when there are none."""
    per = cfg.demos.episodes_per_condition
    if not per:
        return None
    demos = new_demo_buffer(len(cfg.conditions), cfg.demos, obs_size, cfg.seed)
    fill_demos(demos, cfg, per, 0, "DP demos", progress)
    return demos


def fill_demos(
    demos: DemoBuffer,
    cfg: TrainConfig,
    per_condition: int,
    first_episode: int,
    desc: str,
    progress: bool,
    driver: Policy | None = None,
) -> None:
    """Add ``per_condition`` labelled scenarios of every trained condition, with a progress bar."""
    total = per_condition * len(cfg.conditions)
    with tqdm(total=total, unit="scenario", desc=desc, disable=not progress) as bar:
        add_demonstrations(
            demos,
            cfg.conditions,
            cfg.demos,
            cfg.learner.n_step,
            cfg.learner.gamma,
            cfg.seed,
            per_condition,
            first_episode=first_episode,
            driver=driver,
            on_episodes=bar.update,
        )


def pretrain(learner: DoubleDQN, demos: DemoBuffer, cfg: TrainConfig, progress: bool) -> list:
    """DQfD's pre-training: ``pretrain_updates`` updates on demonstrations alone."""
    stats = []
    for _ in tqdm(range(cfg.demos.pretrain_updates), desc="pre-train", disable=not progress):
        row = learner.update(demos.sample(cfg.batch_size))
        row.pop("td_abs")
        stats.append(row)
    return stats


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
