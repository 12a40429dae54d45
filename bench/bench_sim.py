"""Benchmarks of our simulator, the DP and the trainer; prints figures, asserts nothing.

    .venv/bin/python bench/bench_sim.py [--train-seconds 120]

1. environment steps per second, random actions (so many episodes end in a crash and the next
   scenario is drawn at once): our batched simulator raw (1,024 scenarios), the same through
   gymnasium (``gym.make_vec("freeway/Freeway-v0", num_envs=1024)``, autoreset and infos
   included: what the trainer and the rollout loop drive), our single env, and highway-env's
   ``highway-fast-v0`` (the field's usual Python simulator), same machine, same run;
2. the exact DP: seconds per 60 s scenario on one core;
3. our Double DQN against stable-baselines3's DQN on our env at equal wall time, both evaluated
   on the same 100 scenarios.
"""

import argparse
import os
import tempfile
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

import agent  # noqa: F401
from agent.evaluation.conditions import FreewayCondition
from agent.evaluation.evaluate import run_condition
from agent.evaluation.results import summarize
from agent.sim.freeway import FreewayBatch
from agent.sim.scenario import TrafficConfig


def steps_per_s_batched(n: int = 1024, seconds: float = 5.0) -> float:
    """The raw batch doing the vector env's work: random actions, and every finished scenario
    replaced by the next one (drawn from its seed) and observed in the same step."""
    batch = FreewayBatch(n)
    batch.load_seeded(range(n), 0, range(n))
    rng = np.random.default_rng(0)
    steps, next_episode, t = 0, n, time.perf_counter()
    while time.perf_counter() - t < seconds:
        res = batch.step(rng.integers(0, 7, size=n))
        done = np.nonzero(res.terminated | res.truncated)[0]
        if len(done):
            batch.load_seeded(done, 0, range(next_episode, next_episode + len(done)))
            next_episode += len(done)
            batch.observe(slots=done)
        steps += n
    return steps / (time.perf_counter() - t)


def steps_per_s_vector(n: int = 1024, seconds: float = 5.0) -> float:
    """Random actions through the gymnasium vector API; finished envs reset in the same step."""
    env = gym.make_vec("freeway/Freeway-v0", num_envs=n)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    steps, t = 0, time.perf_counter()
    while time.perf_counter() - t < seconds:
        env.step(rng.integers(0, 7, size=n))
        steps += n
    return steps / (time.perf_counter() - t)


def steps_per_s_env(env: gym.Env, seconds: float = 5.0) -> float:
    env.reset(seed=0)
    n, t = 0, time.perf_counter()
    while time.perf_counter() - t < seconds:
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        n += 1
        if terminated or truncated:
            env.reset()
    return n / (time.perf_counter() - t)


def highway_env_steps_per_s() -> float | None:
    try:
        import highway_env  # noqa: F401
    except ImportError:
        return None
    return steps_per_s_env(gym.make("highway-fast-v0"), seconds=10.0)


def dp_seconds(interval: float, n: int = 8) -> float:
    from agent.sim.dp import solve

    traffic = TrafficConfig(entry_interval_s=interval)
    batch = FreewayBatch(n, traffic)
    scenarios = batch.load_seeded(range(n), 0, range(n))
    solve(scenarios[0], traffic)  # compile (cached on disk after the first run)
    t = time.perf_counter()
    for sc in scenarios:
        solve(sc, traffic)
    return (time.perf_counter() - t) / n


class SB3Policy:
    name = "sb3-dqn"

    def __init__(self, model):
        self.model = model

    def act(self, grids):
        return self.model.predict(grids, deterministic=True)[0]


def equal_time_training(seconds: float) -> dict[str, dict]:
    """Our trainer and SB3's DQN, each given ``seconds`` of wall time on our env."""
    from agent.learn.train import TrainConfig, train
    from agent.policy.policies import QPolicy

    out: dict[str, dict] = {}
    cond = FreewayCondition(2.0)
    with tempfile.TemporaryDirectory() as tmp:
        cfg = TrainConfig(
            max_wall_s=seconds,
            total_env_steps=10**9,
            eval_every_steps=10**9,
            eps_fraction=0.1,
            torch_threads=2,
        )
        t = time.perf_counter()
        train(cfg, Path(tmp), "bench", progress=False)
        policy = QPolicy.from_checkpoint(Path(tmp) / "model.pt")
        wall = time.perf_counter() - t
    out["ours (Double DQN, batched env)"] = {
        **summarize(run_condition(policy, cond, 100, seed=0))[0],
        "wall_s": wall,
    }
    try:
        import torch
        from stable_baselines3 import DQN
        from stable_baselines3.common.callbacks import BaseCallback
    except ImportError:
        return out

    class TimeLimit(BaseCallback):
        def _on_training_start(self):
            self.t0 = time.perf_counter()

        def _on_step(self):
            return time.perf_counter() - self.t0 < seconds

    torch.set_num_threads(2)
    model = DQN(
        "MlpPolicy",
        gym.make("freeway/Freeway-v0"),
        policy_kwargs={"net_arch": [256, 128]},
        learning_starts=10_000,
        exploration_fraction=0.1,
        seed=0,
        verbose=0,
    )
    t = time.perf_counter()
    model.learn(total_timesteps=10**9, callback=TimeLimit())
    out["stable-baselines3 DQN (single env)"] = {
        **summarize(run_condition(SB3Policy(model), cond, 100, seed=0))[0],
        "wall_s": time.perf_counter() - t,
        "env_steps": model.num_timesteps,
    }
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--train-seconds", type=float, default=120.0)
    parser.add_argument("--skip-training", action="store_true")
    args = parser.parse_args()
    print(f"# Simulator, DP and trainer benchmark ({os.cpu_count()} cores)\n")
    ours_batched = steps_per_s_batched()
    ours_vector = steps_per_s_vector()
    ours_single = steps_per_s_env(gym.make("freeway/Freeway-v0"))
    highway = highway_env_steps_per_s()
    print("| simulator | env steps/s | vs highway-fast-v0 |\n| --- | --- | --- |")
    for name, sps in (
        ("ours, batched (1,024 envs), raw FreewayBatch", ours_batched),
        ("ours, gymnasium make_vec (1,024 envs)", ours_vector),
        ("ours, single env", ours_single),
    ):
        ratio = f"{sps / highway:,.0f}x" if highway else "n/a"
        print(f"| {name} | {sps:,.0f} | {ratio} |")
    print(
        f"| highway-env highway-fast-v0 | {highway:,.1f} | 1x |"
        if highway
        else "| highway-env | not installed (pip install -e '.[bench]') | |"
    )
    print("\n| DP, one 60 s scenario | seconds |\n| --- | --- |")
    for interval in (2.0, 1.0):
        print(f"| 1 veh./{interval:g} s | {dp_seconds(interval):.3f} |")
    if args.skip_training:
        return
    print(
        f"\n| learner, {args.train_seconds:g} s wall time | collisions / 100 | desired speed %"
        " | mean return |\n| --- | --- | --- | --- |"
    )
    for name, row in equal_time_training(args.train_seconds).items():
        print(
            f"| {name} | {row['collisions']} | {row['desired_speed_pct']:.1f} |"
            f" {row['mean_return']:.1f} |"
        )


if __name__ == "__main__":
    main()
