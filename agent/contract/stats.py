"""How an episode is measured, once for both simulators (BRIEF section 2: "at desired speed").

:class:`EpisodeStats` holds running sums, as arrays of N episodes (our batched simulator) or as
plain numbers (one SUMO episode); :meth:`EpisodeStats.add_step` is the one place a driven second
is counted and :meth:`EpisodeStats.metrics` the one place the sums become an episode's metrics.
"""

from copy import copy
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from agent.contract.blame import CollisionClass
from agent.contract.config import DrivingConfig


@dataclass
class EpisodeMetrics:
    """The contract's metrics of one finished episode, as every results file names them: what
    :meth:`EpisodeStats.metrics` measures and every episode record
    (:class:`agent.evaluation.results.EpisodeRecord`) is made of; ``ret`` is the return."""

    steps: int
    collisions: int
    lane_changes: int
    desired_speed_pct: float
    mean_speed_mps: float
    ret: float

    @classmethod
    def metrics_of(cls, m: dict[str, Any]) -> dict[str, Any]:
        """These metrics of a measured episode (:meth:`EpisodeStats.metrics`), typed."""
        return {f.name: f.type(m[f.name]) for f in fields(cls)}


#: The metrics of one episode, as every results file names them.
METRICS = tuple(f.name for f in fields(EpisodeMetrics))


@dataclass
class EpisodeStats:
    """Running sums of one episode (numbers) or of N episodes (arrays of shape (N,))."""

    steps: Any = 0
    collisions: Any = 0
    #: Collisions the ego caused, by :mod:`agent.contract.blame`. Not in :data:`METRICS`:
    #: records carry it as an extra, so older results files still read.
    collisions_at_fault: Any = 0
    #: The first collision's :class:`CollisionClass`, as its index + 1 (0: none yet).
    collision_kind: Any = 0
    lane_changes: Any = 0
    at_desired_speed: Any = 0
    speed_sum: Any = 0.0
    ret: Any = 0.0

    @classmethod
    def zeros(cls, n: int) -> "EpisodeStats":
        """N episodes' sums as float64 arrays."""
        return cls(*(np.zeros(n, dtype=np.float64) for _ in fields(cls)))

    def reset(self, mask: np.ndarray) -> None:
        """Zero the sums of the episodes in ``mask`` (arrays only)."""
        for f in fields(self):
            getattr(self, f.name)[mask] = 0.0

    def add_step(
        self,
        reward: Any,
        collided: Any,
        lane_changes: Any,
        speed_mps: Any,
        cfg: DrivingConfig,
        at_fault: Any = None,
        kind: Any = 0,
    ) -> None:
        """Count one driven second: its reward, a collision (``at_fault``: whether the ego
        caused it, by default it did; ``kind``: its class, :func:`kind_code`), its lane changes
        (a bool counts one), the speed reached."""
        self.steps += 1
        self.collisions += collided
        self.collisions_at_fault += collided if at_fault is None else (collided & at_fault)
        first = (self.collision_kind == 0) & (np.asarray(collided) > 0)
        self.collision_kind = np.where(first, kind, self.collision_kind)
        if np.ndim(self.collision_kind) == 0:
            self.collision_kind = int(self.collision_kind)
        self.lane_changes += lane_changes
        self.at_desired_speed += (
            np.abs(speed_mps - cfg.desired_speed_mps) <= cfg.desired_speed_tolerance_mps
        )
        self.speed_sum += speed_mps
        self.ret += reward

    def metrics(self, i: int | None = None) -> dict[str, Any]:
        """The metrics (:data:`METRICS`) of episode ``i``, or of every episode held (arrays
        for a batch, numbers for one): copies, which later steps leave alone."""

        def at(name: str) -> Any:
            value = getattr(self, name)
            return copy(value) if i is None else value[i]

        driven = np.maximum(at("steps"), 1)
        return {
            "steps": at("steps"),
            "collisions": at("collisions"),
            "collisions_at_fault": at("collisions_at_fault"),
            "collision_class": _class_name(at("collision_kind")),
            "lane_changes": at("lane_changes"),
            "desired_speed_pct": 100.0 * at("at_desired_speed") / driven,
            "mean_speed_mps": at("speed_sum") / driven,
            "ret": at("ret"),
        }


_CLASSES = tuple(CollisionClass)


def kind_code(kind: CollisionClass | None) -> int:
    """A collision class as :attr:`EpisodeStats.collision_kind` holds it (0: none)."""
    return 0 if kind is None else _CLASSES.index(kind) + 1


def _class_name(code: Any) -> Any:
    """The class's name (None: no collision), per episode where ``code`` is an array."""
    if np.ndim(code):
        return np.array([_class_name(c) for c in code], dtype=object)
    return _CLASSES[int(code) - 1].value if code else None


def per_km(collisions: float, lane_changes: float, km: float) -> dict[str, float | None]:
    """Collisions and lane changes per km of route driven (None: nothing driven), as an
    episode's record and a summary row both give them."""
    return {
        "collisions_per_km": collisions / km if km > 0 else None,
        "lane_changes_per_km": lane_changes / km if km > 0 else None,
    }
