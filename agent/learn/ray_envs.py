"""Training's vector env on a Ray cluster (``freeway train --sim sumo --ray``): one env per actor,
the learner in this process, stepped as gymnasium's ``AsyncVectorEnv`` steps its subprocesses.

It joins the cluster as a batch's :class:`agent.evaluation.ray_pool.RayPool` does (the same
address checks and errors) but does not restart its actors: an episode cut off has no
transitions to trust, so an actor that dies ends training.
"""

from collections.abc import Callable, Sequence
from contextlib import suppress
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space, concatenate, create_empty_array, iterate

from agent.contract.errors import UsageError
from agent.evaluation.pool import START_TIMEOUT_S, WorkerStartError
from agent.evaluation.ray_pool import RayPool, ray_error


class _EnvHost:
    """A Ray actor around one gymnasium env, reset in the step its episode ends, as the workers
    of gymnasium's ``AsyncVectorEnv`` do with ``AutoresetMode.SAME_STEP``."""

    def __init__(self, make_env: Callable[[], gym.Env]):
        self.env = make_env()

    def spaces(self) -> tuple[gym.Space, gym.Space, dict, str | None]:
        env = self.env
        return env.observation_space, env.action_space, dict(env.metadata), env.render_mode

    def reset(self, seed: int | None, options: dict | None) -> tuple[Any, dict]:
        return self.env.reset(seed=seed, options=options)

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict]:
        obs, reward, terminated, truncated, info = self.env.step(action)
        if terminated or truncated:
            final_obs, final_info = obs, info
            obs, info = self.env.reset()
            info = {"final_info": final_info, "final_obs": final_obs, **info}
        return obs, reward, terminated, truncated, info

    def call(self, name: str, args: tuple, kwargs: dict) -> Any:
        attr = getattr(self.env, name)
        return attr(*args, **kwargs) if callable(attr) else attr

    def close(self) -> None:
        self.env.close()


class RayVectorEnv(gym.vector.VectorEnv):
    """``len(env_fns)`` envs, each in its own Ray actor (one CPU, one SUMO) on the cluster at
    ``address``, stepped together: the same observations, rewards and infos as gymnasium's
    ``AsyncVectorEnv(env_fns, autoreset_mode=AutoresetMode.SAME_STEP)`` (env ``i`` reset with
    seed ``seed + i``), so the trainer in this process learns the same from either.

    A cluster that cannot be reached, or has fewer CPUs than envs, is a :class:`UsageError`
    naming it; an actor that dies as it starts a :class:`WorkerStartError`; one that dies
    later ends training with a ``RuntimeError`` (an episode cut off has no transitions to trust).
    """

    def __init__(
        self,
        env_fns: Sequence[Callable[[], gym.Env]],
        address: str,
        start_timeout_s: float = START_TIMEOUT_S,
    ):
        # an address that cannot be reached: exit 2, naming the training config's key
        self._pool = RayPool(address, given_as=f'ray = "{address}" (train\'s config)').connect()
        import ray

        self.num_envs = n = len(env_fns)
        if n > self._pool.workers:
            self._pool.close()
            raise UsageError(
                f"--num-envs {n}: the Ray cluster at {address} has {self._pool.workers} CPUs "
                "(one env actor each); ask for at most that many"
            )
        host = ray.remote(_EnvHost).options(num_cpus=1, max_restarts=0, max_task_retries=0)
        self.actors = [host.remote(fn) for fn in env_fns]
        try:
            spaces = ray.get([a.spaces.remote() for a in self.actors], timeout=start_timeout_s)
        except ray.exceptions.RayError as exc:
            self.close()
            why = ray_error(exc)
            if isinstance(exc, ray.exceptions.GetTimeoutError):
                why = f"not ready after {start_timeout_s:g} s"
            raise WorkerStartError(f"the Ray env actors could not start ({why})") from None
        obs_space, action_space, metadata, render_mode = spaces[0]
        if any(s[:2] != (obs_space, action_space) for s in spaces):
            self.close()
            raise RuntimeError("the envs' observation or action spaces differ")
        self.metadata = {**metadata, "autoreset_mode": AutoresetMode.SAME_STEP}
        self.render_mode = render_mode
        self.single_observation_space, self.single_action_space = obs_space, action_space
        self.observation_space = batch_space(obs_space, n)
        self.action_space = batch_space(action_space, n)

    def _gather(self, calls: list[Any]) -> list[Any]:
        """The calls' results in env order; an env's own exception is raised as it is."""
        import ray

        try:
            return ray.get(calls)
        except ray.exceptions.RayActorError:
            for i, call in enumerate(calls):  # which one
                try:
                    ray.get(call)
                except ray.exceptions.RayActorError as exc:
                    why = ray_error(exc)
                    raise RuntimeError(f"env {i}'s Ray actor died ({why})") from None
            raise

    def _observations(self, obs: Sequence[Any]) -> Any:
        space = self.single_observation_space
        return concatenate(space, obs, create_empty_array(space, self.num_envs))

    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict | None = None
    ) -> tuple[Any, dict[str, Any]]:
        super().reset(seed=seed if isinstance(seed, int) else None)
        if seed is None:
            seeds: list[int | None] = [None] * self.num_envs
        elif isinstance(seed, int):
            seeds = [seed + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
        results = self._gather(
            [a.reset.remote(s, options) for a, s in zip(self.actors, seeds, strict=True)]
        )
        infos: dict[str, Any] = {}
        for i, (_, info) in enumerate(results):
            infos = self._add_info(infos, info, i)
        return self._observations([r[0] for r in results]), infos

    def step(self, actions: Any) -> tuple[Any, np.ndarray, np.ndarray, np.ndarray, dict]:
        each = iterate(self.action_space, actions)
        calls = [a.step.remote(x) for a, x in zip(self.actors, each, strict=True)]
        results = self._gather(calls)
        infos: dict[str, Any] = {}
        for i, result in enumerate(results):
            infos = self._add_info(infos, result[4], i)
        obs, rewards, terminated, truncated, _ = zip(*results, strict=True)
        return (
            self._observations(obs),
            np.array(rewards, dtype=np.float64),
            np.array(terminated, dtype=np.bool_),
            np.array(truncated, dtype=np.bool_),
            infos,
        )

    def call(self, name: str, *args: Any, **kwargs: Any) -> tuple[Any, ...]:
        return tuple(self._gather([a.call.remote(name, args, kwargs) for a in self.actors]))

    def render(self) -> tuple[Any, ...] | None:
        return self.call("render")

    def close_extras(self, **kwargs: Any) -> None:
        import ray

        with suppress(ray.exceptions.RayError):
            ray.get([a.close.remote() for a in self.actors], timeout=30)
        for a in self.actors:
            ray.kill(a)
        self._pool.close()
