"""Episode records and the files every evaluating command writes (BRIEF section 3).

Episodes are appended to ``episodes.jsonl`` one line at a time and flushed, so a batch that is
interrupted keeps every finished episode and ``--resume`` can skip them.
"""

import json
import math
import os
import shutil
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from statistics import NormalDist
from typing import Any

import numpy as np

from agent.contract import DrivingConfig
from agent.contract.errors import UsageError
from agent.contract.stats import METRICS, EpisodeMetrics, per_km
from agent.contract.streams import Stream
from agent.evaluation.conditions import Condition
from agent.evaluation.rollout import EpisodeEnd
from agent.policy.policies import Policy, policy_provenance


@dataclass(kw_only=True)
class EpisodeRecord(EpisodeMetrics):
    """One episode of a results folder: which (policy, condition, seed, episode id), its
    metrics (:class:`~agent.contract.stats.EpisodeMetrics`), and what its env and run add."""

    episode: str
    seed: int
    policy: str
    condition: dict[str, Any]
    extra: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """The identity first, the metrics (``ret`` as ``return``), then the extras."""
        d = {k: getattr(self, k) for k in ("episode", "seed", "policy", "condition")}
        d.update({k: getattr(self, k) for k in METRICS})
        d["return"] = d.pop("ret")
        return {**d, **self.extra}

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> "EpisodeRecord":
        d = dict(d)
        known = {k: d.pop(k) for k in list(d) if k in cls.__dataclass_fields__}
        return cls(ret=d.pop("return"), extra=d, **known)


def condition_key(condition: dict[str, Any]) -> str:
    return json.dumps(condition, sort_keys=True)


def episode_key(policy: str, condition: Condition, seed: int, index: int) -> tuple[str, str, str]:
    """The key (:func:`record_key`) that episode ``index`` of ``seed`` will have."""
    return (policy, condition_key(condition.as_dict()), condition.episode_id(policy, seed, index))


def record_key(record: EpisodeRecord) -> tuple[str, str, str]:
    """What makes an episode unique in an output folder (``--resume`` skips finished keys)."""
    return (record.policy, condition_key(record.condition), record.episode)


#: Keys of an env's ``info["episode"]`` that are not the record's own (gymnasium's r and l).
_ENV_ONLY = ("r", "l")


def episode_record(
    end: EpisodeEnd,
    policy: str,
    seed: int,
    condition: Condition,
    extra: dict[str, Any] | None = None,
) -> EpisodeRecord:
    """The record of a finished episode: the contract's metrics, then what its env adds."""
    m = end.metrics
    extras = {k: v for k, v in m.items() if k not in METRICS and k not in _ENV_ONLY}
    return EpisodeRecord(
        episode=condition.episode_id(policy, seed, end.index),
        seed=seed,
        policy=policy,
        condition=condition.as_dict(),
        **EpisodeMetrics.metrics_of(m),
        extra={**extras, **(extra or {})},
    )


def run_description(
    models: Mapping[str, str],
    seed: int,
    conditions: Sequence[Condition],
    command: str,
    stream: Stream = Stream.EVALUATE,
) -> dict[str, Any]:
    """What a run is, for its folder's ``run.json`` (see :meth:`ResultsDir.begin`).

    :param models: each policy's name and its weights' checksum (:func:`model_checksums`).
    """
    return {
        "policies": list(models),
        "seed": seed,
        "conditions": [c.as_dict() for c in conditions],
        "models": dict(models),
        "stream": str(stream),
        "command": command,
    }


def model_checksums(policies: Sequence[Policy]) -> dict[str, str]:
    """Each policy's name and the checksum of the weights it acts with ("none" without)."""
    return {p.name: policy_provenance(p)["model_sha256"] for p in policies}


def trajectory_file(
    record: EpisodeRecord, trajectory: dict[str, Any], cfg: DrivingConfig
) -> dict[str, Any]:
    """A trajectory file (BRIEF section 3): the episode, the contract, the env's header, steps."""
    header = {
        "episode": record.episode,
        "policy": record.policy,
        "condition": record.condition,
        **cfg.trajectory_fields(),
        **trajectory["header"],
        "collided": bool(record.collisions),
    }
    return {"header": header, "steps": trajectory["steps"]}


#: The normal quantile of a two-sided 95 % interval (1.96).
Z95 = NormalDist().inv_cdf(0.975)


def wilson_interval_pct(k: int, n: int) -> list[float]:
    """95 % Wilson score interval of the rate k/n, in %.

    With 100 episodes one collision moves a rate by a whole point, so a table's rates are shown
    with their uncertainty. Wilson's interval, unlike k/n +- 1.96 standard errors, stays inside
    [0, 100] and is not empty at k = 0 (no collision in 100 episodes still allows 3.7 %).
    """
    if n <= 0:
        raise ValueError(f"a rate needs at least one episode, not {n}")
    if not 0 <= k <= n:
        raise ValueError(f"{k} of {n} is not a rate")
    p, z2 = k / n, Z95 * Z95
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = Z95 * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n)
    low = 0.0 if k == 0 else centre - half  # exact ends, without rounding error
    high = 1.0 if k == n else centre + half
    return [100.0 * low, 100.0 * high]


def mean_interval(values: list[float]) -> list[float] | None:
    """95 % interval of a mean; None below two values.

    The normal approximation (z, not Student's t): right for the tables' 100 episodes a row,
    about 10 % too narrow at 10 and far too narrow at 3.
    """
    if len(values) < 2:
        return None
    x = np.asarray(values, dtype=float)
    mean, half = float(x.mean()), float(Z95 * x.std(ddof=1) / math.sqrt(len(x)))
    return [mean - half, mean + half]


def ratio_interval(numerators: list[float], denominators: list[float]) -> list[float] | None:
    """95 % interval of the pooled ratio sum(numerators) / sum(denominators) over episodes (a
    share of driven steps, say); None below two episodes or without a denominator.

    The ratio's standard error by linearisation, episodes as the independent units (the steps of
    an episode are not independent of each other; episodes are). With equal denominators it is
    :func:`mean_interval` of the episodes' own ratios.
    """
    y, x = np.asarray(numerators, dtype=float), np.asarray(denominators, dtype=float)
    if len(x) < 2 or x.sum() <= 0:
        return None
    ratio = float(y.sum() / x.sum())
    residual = y - ratio * x  # zero-sum by construction
    half = float(Z95 * residual.std(ddof=1) / (math.sqrt(len(x)) * x.mean()))
    return [ratio - half, ratio + half]


def _share_interval(records: list[EpisodeRecord]) -> list[float] | None:
    """The 95 % interval of the share of driven steps at the desired speed, in %, within
    [0, 100] (the normal approximation can reach past either end near them)."""
    at_desired = [r.desired_speed_pct * r.steps for r in records]  # % x steps
    ci = ratio_interval(at_desired, [r.steps for r in records])
    return None if ci is None else [max(0.0, ci[0]), min(100.0, ci[1])]


def summarize(records: Iterable[EpisodeRecord]) -> list[dict[str, Any]]:
    """One summary row per (policy, condition), in order of first appearance."""
    groups: dict[tuple[str, str], list[EpisodeRecord]] = {}
    for r in records:
        groups.setdefault((r.policy, condition_key(r.condition)), []).append(r)
    rows = []
    for (policy, _), recs in groups.items():
        n = len(recs)
        steps = sum(r.steps for r in recs)
        collisions = sum(r.collisions for r in recs)
        lane_changes = sum(r.lane_changes for r in recs)
        at_desired = sum(r.desired_speed_pct * r.steps / 100.0 for r in recs)
        crashed = sum(r.collisions > 0 for r in recs)
        rows.append(
            {
                "policy": policy,
                "condition": recs[0].condition,
                "episodes": n,
                "collisions": collisions,
                "collision_rate_pct": 100.0 * crashed / n,
                "collision_rate_ci95_pct": wilson_interval_pct(crashed, n),
                "lane_changes": lane_changes,
                "lane_changes_per_episode": lane_changes / n,
                "desired_speed_pct": float(100.0 * at_desired / steps) if steps else 0.0,
                "desired_speed_ci95_pct": _share_interval(recs),
                "mean_speed_mps": float(sum(r.mean_speed_mps for r in recs) / n),
                "mean_speed_ci95_mps": mean_interval([r.mean_speed_mps for r in recs]),
                "mean_return": float(sum(r.ret for r in recs) / n),
            }
        )
        rows[-1].update(_accounts(recs))
        rows[-1].update(_provenance(recs))
        if all("distance_km" in r.extra for r in recs):  # SUMO: per km of route driven
            km = sum(float(r.extra["distance_km"]) for r in recs)
            rows[-1].update({"km": km, **per_km(collisions, lane_changes, km)})
    return rows


def _accounts(records: list[EpisodeRecord]) -> dict[str, Any]:
    """Who caused the collisions (episodes with one the ego caused, % and interval), and how
    the supervisor (rl-shield) acted: interventions per episode, emergency brakes in all; each
    only where every record carries it (older files do not)."""
    n = len(records)
    out: dict[str, Any] = {}
    if all("collisions_at_fault" in r.extra for r in records):
        caused = sum(int(r.extra["collisions_at_fault"]) > 0 for r in records)
        out["at_fault_rate_pct"] = 100.0 * caused / n
        out["at_fault_rate_ci95_pct"] = wilson_interval_pct(caused, n)
    if all("collision_class" in r.extra for r in records):  # how many of each class
        kinds = [r.extra["collision_class"] for r in records if r.extra["collision_class"]]
        out["collision_classes"] = {k: kinds.count(k) for k in sorted(set(kinds))}
    if all("interventions" in r.extra for r in records):
        out["interventions_per_episode"] = sum(int(r.extra["interventions"]) for r in records) / n
        out["emergencies"] = sum(int(r.extra["emergencies"]) for r in records)
        out["emergency_brakes"] = sum(int(r.extra["emergency_brakes"]) for r in records)
    return out


#: What must agree for ``--resume`` to add episodes to a folder's run.
RUN_KEYS = ("policies", "seed", "conditions", "models", "stream", "lane_changes_counted")

#: What every episode and summary row names about where it came from (BRIEF section 3b).
PROVENANCE = ("model", "model_sha256", "stream", "commit", "command")


def _provenance(records: list[EpisodeRecord]) -> dict[str, Any]:
    """The provenance the records share; a key they disagree on lists every value (a resumed
    batch run by other code, say), one they lack (older files) is left out."""
    out: dict[str, Any] = {}
    for key in PROVENANCE:
        values = list(dict.fromkeys(str(r.extra[key]) for r in records if key in r.extra))
        if len(values) == 1 and all(key in r.extra for r in records):
            out[key] = values[0]
        elif values:
            out[key] = values
    return out


def rate_interval_text(row: dict[str, Any]) -> str:
    """A summary row's collision-rate interval as "lo-hi" (%), for the tables' markdown."""
    low, high = row["collision_rate_ci95_pct"]
    return f"{low:.1f}-{high:.1f}"


def fault_text(row: dict[str, Any]) -> str:
    """Episodes per 100 with a collision the ego caused (:mod:`agent.contract.blame`), and
    how many collisions of each class there were, e.g. "0.0 (2 rear_ended)". "—" for older
    files."""
    if "at_fault_rate_pct" not in row:
        return "—"
    classes = row.get("collision_classes") or {}
    counts = ", ".join(f"{n} {kind}" for kind, n in sorted(classes.items()))
    return f"{row['at_fault_rate_pct']:.1f}" + (f" ({counts})" if counts else "")


def supervisor_text(row: dict[str, Any]) -> str:
    """How the supervisor acted: interventions per episode, emergency brakes in all ("—" for
    policies without one)."""
    if "interventions_per_episode" not in row:
        return "—"
    return f"{row['interventions_per_episode']:.1f} / {row['emergency_brakes']}"


#: The supervisor's columns, explained under each table that has them.
SUPERVISOR_NOTE = (
    "At fault: episodes per 100 whose collision the ego caused, by responsibility-sensitive "
    "safety on the true scene (agent/contract/blame.py); in brackets each class: ego_changing "
    "(its lane change, at fault into an unsafe gap), cut_in (another's), appeared, rear_ended "
    "(never at fault), ahead (at fault). "
    "Supervisor: rl-shield's interventions per episode (its action differs from the network's) "
    "/ emergency brakes in all (docs/shield.md)."
)


def _with_half_width(value: float, interval: list[float] | None, digits: int) -> str:
    """A figure and the half-width of its interval, "20.69 ± 0.05"; the figure alone without
    one (a single episode, an older file)."""
    half = f" ± {(interval[1] - interval[0]) / 2:.{digits}f}" if interval else ""
    return f"{value:.{digits}f}{half}"


def speed_text(row: dict[str, Any]) -> str:
    """A summary row's average speed with the half-width of its interval: "20.69 ± 0.05"."""
    return _with_half_width(row["mean_speed_mps"], row["mean_speed_ci95_mps"], 2)


def desired_speed_text(row: dict[str, Any]) -> str:
    """A summary row's time at the desired speed (%) with the half-width of its interval:
    "58.8 ± 3.0" (the value alone for older files)."""
    return _with_half_width(row["desired_speed_pct"], row.get("desired_speed_ci95_pct"), 1)


#: The lines under the tables that say what their intervals are.
RATE_INTERVAL_NOTE = (
    "In brackets: the 95 % interval (Wilson) of the share of episodes with a collision, in %."
)
DESIRED_SPEED_INTERVAL_NOTE = (
    "Desired speed: the share of driven steps at the desired speed; after ±, the half-width of"
    " its 95 % interval (1.96 standard errors of the pooled share, episodes as the units)."
)
SPEED_INTERVAL_NOTE = (
    "After ±: the half-width of the 95 % interval of the average speed (1.96 standard errors"
    " of the episodes' mean speeds)."
)


class ResultsDir:
    """An output folder: append-only ``episodes.jsonl`` and a rewritten ``summary.json``."""

    def __init__(self, out: Path):
        self.out = Path(out)
        self.out.mkdir(parents=True, exist_ok=True)
        self.episodes_path = self.out / "episodes.jsonl"

    def load_episodes(self) -> list[EpisodeRecord]:
        """Finished episodes; a torn last line (a kill mid-write) is ignored."""
        if not self.episodes_path.exists():
            return []
        records = []
        for line in self.episodes_path.read_text().splitlines():
            try:
                records.append(EpisodeRecord.from_json(json.loads(line)))
            except (json.JSONDecodeError, KeyError, TypeError):
                continue
        return records

    def done_keys(self) -> set[tuple[str, str, str]]:
        return {record_key(r) for r in self.load_episodes()}

    def write_trajectory(self, record: EpisodeRecord, trajectory: dict, cfg: DrivingConfig) -> None:
        path = self.trajectory_path(record.episode)
        path.write_text(json.dumps(trajectory_file(record, trajectory, cfg)))

    def start_fresh(self) -> None:
        self.episodes_path.write_text("")

    def begin(self, run: dict[str, Any], resume: bool = False, overwrite: bool = False) -> None:
        """Start a run here, or resume the one here: two runs' episodes are never mixed.

        ``run`` describes the run (policies, seed, conditions, models, stream, command) and is
        kept as ``run.json``. A folder that holds episodes is refused unless ``resume`` (then the
        run must be the same in every key of :data:`RUN_KEYS`) or ``overwrite`` (then its results
        go first).
        """
        manifest = self.out / "run.json"
        held = len(self.load_episodes())
        if resume:
            old = json.loads(manifest.read_text()) if manifest.exists() else None
            if old is not None:
                differ = [k for k in RUN_KEYS if k in old and old[k] != run.get(k)]
                if differ:
                    details = "; ".join(f"{k}: {old[k]} there, {run.get(k)} now" for k in differ)
                    raise UsageError(
                        f"--resume: {self.out} holds another run ({details}); resume it with "
                        "the same options or choose another --out"
                    )
            manifest.write_text(json.dumps({**(old or {}), **run}, indent=2) + "\n")
            return
        if held and not overwrite:
            raise UsageError(
                f"{self.out} already holds {held} finished episodes; add --resume to finish that "
                "run, --overwrite to replace it, or choose another --out"
            )
        self.start_fresh()
        for stale in ("summary.json", "failures.jsonl"):
            (self.out / stale).unlink(missing_ok=True)
        for stale in ("trajectories", "collisions", "plots"):
            shutil.rmtree(self.out / stale, ignore_errors=True)
        manifest.write_text(json.dumps(run, indent=2) + "\n")

    def append(self, records: Iterable[EpisodeRecord]) -> None:
        with self.episodes_path.open("a") as fh:
            for r in records:
                fh.write(json.dumps(r.to_json()) + "\n")
            fh.flush()
            os.fsync(fh.fileno())

    def write_summary(
        self,
        seed: int,
        command: str,
        extra: dict[str, Any] | None = None,
        order: Sequence[tuple[str, str, str]] | None = None,
    ) -> dict:
        """``summary.json`` from the finished episodes; with ``order`` (episode keys), only
        those, once each and in that order, whatever order they finished in (a resumed batch
        summarises as an uninterrupted one)."""
        records = self.load_episodes()
        if order is not None:
            rank = {key: i for i, key in enumerate(order)}
            by_key: dict[tuple[str, str, str], EpisodeRecord] = {}
            for r in records:
                by_key.setdefault(record_key(r), r)
            records = sorted(
                (r for k, r in by_key.items() if k in rank), key=lambda r: rank[record_key(r)]
            )
        summary = {"rows": summarize(records), "seed": seed, "command": command}
        summary.update(extra or {})
        (self.out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
        return summary

    def trajectory_path(self, episode: str) -> Path:
        path = self.out / "trajectories" / f"{episode}.json"
        path.parent.mkdir(parents=True, exist_ok=True)
        return path
