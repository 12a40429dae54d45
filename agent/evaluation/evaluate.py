"""Evaluate policies on our simulator: the same seed gives the same scenarios for every policy."""

import json
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from agent.contract import ACTION_NAMES, DrivingConfig
from agent.evaluation.results import EpisodeRecord, ResultsDir
from agent.policy.policies import Policy
from agent.sim.freeway import FreewayBatch
from agent.sim.scenario import TrafficConfig


@dataclass(frozen=True)
class Condition:
    """One cell of Table 1 or 2."""

    entry_interval_s: float
    noise: float = 0.0

    def as_dict(self) -> dict:
        return {"entry_interval_s": self.entry_interval_s, "noise": self.noise}


def episode_id(policy: str, seed: int, condition: Condition, index: int) -> str:
    """Unique within an output folder; the same (seed, index) is the same traffic for all."""
    return f"{policy}-s{seed}-i{condition.entry_interval_s:g}-n{condition.noise:g}-e{index:04d}"


def _snapshot(batch: FreewayBatch, positions, i: int, action: int | None) -> dict:
    """One step of a trajectory file: the ego and the vehicles in its sensed area."""
    cfg = batch.cfg
    x, exists = positions
    rel = x[i] - batch.ego_x[i]
    sensed = (
        exists[i] & (rel - cfg.vehicle_length_m < cfg.grid.ahead_m) & (rel > -cfg.grid.behind_m)
    )
    return {
        "t": float(batch.t[i]),
        "ego": {
            "x": float(batch.ego_x[i]),
            "lane": int(batch.ego_lane[i]),
            "v": float(batch.ego_v[i]),
            "action": None if action is None else ACTION_NAMES[action],
        },
        "vehicles": [
            {
                "id": f"m{j}",
                "x": float(x[i, j]),
                "lane": int(batch.veh_lane[i, j]),
                "v": float(batch.veh_speed[i, j]),
                "length": cfg.vehicle_length_m,
            }
            for j in np.nonzero(sensed)[0]
        ],
    }


def run_condition(
    policy: Policy,
    condition: Condition,
    episodes: int,
    seed: int,
    cfg: DrivingConfig | None = None,
    results: ResultsDir | None = None,
    trajectories: bool | int = False,
    on_episodes: Callable[[int], None] | None = None,
    chunk: int = 256,
) -> list[EpisodeRecord]:
    """Run ``episodes`` scenarios of one condition in batches of ``chunk``; append as they end.

    ``trajectories``: True writes every episode's trajectory file, an integer the first n.
    """
    n_tracked = episodes if trajectories is True else int(trajectories)
    cfg = cfg or DrivingConfig()
    traffic = TrafficConfig(entry_interval_s=condition.entry_interval_s, noise=condition.noise)
    records: list[EpisodeRecord] = []
    records_by_index: dict[int, EpisodeRecord] = {}
    for start in range(0, episodes, chunk):
        idx = list(range(start, min(start + chunk, episodes)))
        batch = FreewayBatch(len(idx), traffic, cfg)
        scenarios = batch.load_seeded(range(len(idx)), seed, idx)
        if hasattr(policy, "begin"):
            policy.begin(scenarios, traffic, cfg)
        tracks: list[list[dict]] = [[] for _ in idx]
        tracked = np.array([i < n_tracked for i in idx])
        active = np.ones(len(idx), dtype=bool)
        obs = batch.observe()
        while active.any():
            actions = policy.act(obs)
            if tracked.any():
                now = batch.positions()
                for k in np.nonzero(active & tracked)[0]:
                    tracks[k].append(_snapshot(batch, now, k, int(actions[k])))
            res = batch.step(actions)
            obs = res.obs
            ended_at = active & (res.terminated | res.truncated)
            if tracked.any():
                now = batch.positions()
                for k in np.nonzero(ended_at & tracked)[0]:
                    tracks[k].append(_snapshot(batch, now, k, None))
            active &= ~ended_at
            # Finished slots keep stepping harmlessly; their records were taken when they ended.
            if ended_at.any():
                slots = np.nonzero(ended_at)[0]
                new = _finish(batch, slots, idx, seed, policy, condition)
                records += new
                records_by_index.update(zip((idx[k] for k in slots), new, strict=True))
                if results is not None:
                    results.append(new)
                if on_episodes is not None:
                    on_episodes(int(ended_at.sum()))
        if results is not None:
            for k in np.nonzero(tracked)[0]:
                record = records_by_index[idx[k]]
                header = _trajectory_header(record, cfg, traffic)
                path = results.trajectory_path(record.episode)
                path.write_text(json.dumps({"header": header, "steps": tracks[k]}))
    return records


def _trajectory_header(record: EpisodeRecord, cfg: DrivingConfig, traffic: TrafficConfig) -> dict:
    return {
        "episode": record.episode,
        "policy": record.policy,
        "condition": record.condition,
        **cfg.trajectory_fields(),
        "n_lanes": traffic.n_lanes,
        "collided": bool(record.collisions),
    }


def _finish(batch, slots, idx, seed, policy, condition) -> list[EpisodeRecord]:
    """Records of the episodes in ``slots``, which just ended."""
    s = batch.stats
    out = []
    for k in slots:
        steps = int(s.steps[k])
        out.append(
            EpisodeRecord(
                episode=episode_id(policy.name, seed, condition, idx[k]),
                seed=seed,
                policy=policy.name,
                condition=condition.as_dict(),
                steps=steps,
                collisions=int(s.collisions[k]),
                lane_changes=int(s.lane_changes[k]),
                desired_speed_pct=100.0 * s.at_desired_speed[k] / steps,
                mean_speed_mps=float(s.speed_sum[k] / steps),
                ret=float(s.ret[k]),
            )
        )
    return out
