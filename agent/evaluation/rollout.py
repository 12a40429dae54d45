"""The one rollout loop: any policy on any of our gymnasium vector envs, episode by episode.

Evaluation, the tables, SUMO batches and the trainer's validation all drive episodes through
:func:`rollout`, so a policy meets both simulators the same way. It relies on the envs' info
conventions (:mod:`agent.sim.env`, :mod:`agent.sumo.env`): ``episode_index`` names the scenario
a slot starts, ``episode`` carries a finished episode's metrics and ``trajectory`` its recorded
steps. Envs that autoreset in the same step (ours) and envs that do not (SUMO's, wrapped in a
``SyncVectorEnv`` with autoreset disabled, so no SUMO warms up an episode nobody asked for) are
both driven.
"""

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode

from agent.contract.road import RoadContext
from agent.policy.policies import Policy


@dataclass(frozen=True)
class EpisodeEnd:
    """A finished episode: its scenario's index, its metrics and its trajectory (if recorded)."""

    index: int
    metrics: dict[str, Any]
    trajectory: dict[str, Any] | None = None


def rollout(
    env: gym.vector.VectorEnv,
    policy: Policy,
    episodes: int,
    seed: int,
    first_episode: int = 0,
    on_episodes: Callable[[list[EpisodeEnd]], None] | None = None,
) -> list[EpisodeEnd]:
    """Drive episodes ``first_episode .. first_episode + episodes - 1`` of ``seed`` to their end.

    Episodes end in any order; each is reported once, through ``on_episodes`` with the others
    that ended in the same step, and in the returned list. Slots that start an episode beyond
    the last are left to idle.
    """
    last = first_episode + episodes
    same_step = env.metadata.get("autoreset_mode") == AutoresetMode.SAME_STEP
    obs, info = env.reset(seed=seed, options={"episode": first_episode})
    index = np.full(env.num_envs, -1, dtype=np.int64)
    _started(index, info, policy, last)
    next_episode = int(index.max()) + 1
    live = (index >= first_episode) & (index < last)
    ended: list[EpisodeEnd] = []
    finish = getattr(policy, "finish", None)  # a policy's own counts of a slot's episode
    # The road beyond the grid, kept only for a policy that reads it (rl-shield).
    road = RoadContext.from_info(info, env.num_envs) if _reads(policy, "road") else None
    while len(ended) < episodes:
        obs, _, terminated, truncated, info = env.step(_act(policy, obs, road, env))
        road = None if road is None else road.updated(info)
        done = (terminated | truncated) & live
        final = info.get("final_info", info)
        now = [
            EpisodeEnd(
                int(index[i]),
                {**_slot(final["episode"], i), **(finish(i) if finish else {})},
                _slot(final["trajectory"], i) if _has(final, "trajectory", i) else None,
            )
            for i in np.nonzero(done)[0]
        ]
        ended += now
        if now and on_episodes is not None:
            on_episodes(now)
        live &= ~done
        if same_step and "_episode_index" in info:
            _started(index, info, policy, last)
            live |= info["_episode_index"] & (index >= first_episode) & (index < last)
        elif not same_step:  # start the next scenario in each finished slot, one slot at a time
            for i in np.nonzero(done & (next_episode < last))[0]:
                mask = np.zeros(env.num_envs, dtype=bool)
                mask[i] = True
                fresh, info = env.reset(options={"reset_mask": mask, "episode": next_episode})
                obs[i] = fresh[i]
                road = None if road is None else road.updated(info)
                _started(index, info, policy, last)
                live[i] = True
                next_episode += 1
    return ended


def _reads(policy: Policy, what: str) -> bool:
    """Whether the policy reads the env's ``road`` or ``scene`` besides the grids."""
    return bool(getattr(policy, f"reads_{what}", False))


def _act(
    policy: Policy, obs: np.ndarray, road: RoadContext | None, env: gym.vector.VectorEnv
) -> np.ndarray:
    """The policy's actions; one that reads the road beyond the grid (``rl-shield``) gets the
    env's :class:`RoadContext`, one that reads the sensed traffic (``mpc``, ``rl-shield``'s
    plan of the lane ahead) the env's :class:`SensedScene` now, or None where the env has
    none (our simulator's vector env alone has one)."""
    kwargs = {}
    if _reads(policy, "scene"):
        scene = getattr(env.unwrapped, "scene", None)
        kwargs["scene"] = None if scene is None else scene()
    return policy.act(obs, **kwargs) if road is None else policy.act(obs, road, **kwargs)


def _started(index: np.ndarray, info: dict, policy: Policy, last: int) -> None:
    """Note which scenario each (re)started slot holds; tell a policy that plans per episode."""
    if "episode_index" not in info:
        return
    mask = np.asarray(info.get("_episode_index", np.ones(len(index), dtype=bool)), dtype=bool)
    index[mask] = np.asarray(info["episode_index"])[mask]
    start = getattr(policy, "start", None)
    wanted = mask & (index < last)
    if start is not None and mask.any():  # a restarted slot not wanted is idle from now on
        start(wanted, info)


def _has(info: dict, key: str, i: int) -> bool:
    return key in info and bool(np.asarray(info.get(f"_{key}", True)).reshape(-1)[i])


def _slot(value: Any, i: int) -> Any:
    """Slot ``i``'s share of a vector env's info entry (dicts of arrays, nested), as Python."""
    if isinstance(value, dict):
        return {k: _slot(v, i) for k, v in value.items() if not k.startswith("_")}
    if isinstance(value, np.ndarray):
        item = value[i]
        return item.item() if isinstance(item, np.generic) else item
    return value
