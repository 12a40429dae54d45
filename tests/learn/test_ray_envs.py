"""Training's envs as Ray actors, on a head this module starts in-process (two CPUs): stepped as
gymnasium's own vector env steps them, and an actor that dies ends training naming its env."""

import time
from functools import partial
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
import ray
from gymnasium.vector import AutoresetMode, SyncVectorEnv

from agent.contract.errors import UsageError
from agent.evaluation.pool import WorkerStartError
from agent.learn.ray_envs import RayVectorEnv

#: A cheap env whose episodes end within the run, so that resets in the step are compared too.
CARTPOLE = partial(gym.make, "CartPole-v1")


def _broken() -> gym.Env:
    raise OSError("no SUMO on this node")


def _same(a: Any, b: Any) -> bool:
    """Equal, arrays and dicts of them included."""
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, np.ndarray) and a.dtype == object:
        return a.shape == b.shape and all(_same(x, y) for x, y in zip(a, b, strict=True))
    return bool(np.array_equal(a, b))


def _run(env: gym.vector.VectorEnv, steps: int) -> list[tuple]:
    """What ``env`` gives from seed 5 under a fixed action pattern."""
    out: list[tuple] = [env.reset(seed=5)]
    for t in range(steps):
        out.append(env.step(np.array([t % 2, (t // 3) % 2])))
    env.close()
    return out


def test_ray_actors_give_what_gymnasiums_own_vector_env_gives(ray_head):
    here = _run(SyncVectorEnv([CARTPOLE] * 2, autoreset_mode=AutoresetMode.SAME_STEP), 40)
    there = _run(RayVectorEnv([CARTPOLE] * 2, ray_head), 40)
    assert any(step[2].any() for step in here[1:])  # an episode ended, and its env was reset
    for i, (ours, theirs) in enumerate(zip(there, here, strict=True)):
        assert len(ours) == len(theirs) and all(map(_same, ours, theirs)), f"step {i}"


def test_more_envs_than_cpus_is_refused_naming_the_cluster(ray_head):
    with pytest.raises(UsageError, match="--num-envs 3: the Ray cluster at .* has 2 CPUs"):
        RayVectorEnv([CARTPOLE] * 3, ray_head)


def test_an_env_that_cannot_be_built_is_a_start_error_naming_why(ray_head):
    with pytest.raises(WorkerStartError, match="OSError: no SUMO on this node"):
        RayVectorEnv([CARTPOLE, _broken], ray_head)


def test_an_actor_that_dies_ends_training_naming_its_env(ray_head):
    """``ray.kill`` is asynchronous: a step sent before the kill lands may still be answered
    (a fresh clone's CI saw that once). The first step that meets the dead actor says which
    env's it was, and one does within 30 s."""
    env = RayVectorEnv([CARTPOLE] * 2, ray_head)
    try:
        env.reset(seed=1)
        ray.kill(env.actors[1])
        deadline = time.monotonic() + 30
        with pytest.raises(RuntimeError, match="env 1's Ray actor died"):
            while time.monotonic() < deadline:
                env.step(np.array([0, 0]))
    finally:
        env.close()
