"""Where a batch's jobs run: one interface, a local process pool or a Ray cluster.

- :class:`agent.evaluation.local_pool.LocalPool`: ``spawn``-ed processes here (the default).
- :class:`agent.evaluation.ray_pool.RayPool`: Ray actors on a running cluster (``--ray``).

Both start their workers and restart the ones that die by one rule
(:mod:`agent.evaluation.pool`); the names the evaluations use are gathered here. Training's envs
on Ray are the learner's (:mod:`agent.learn.ray_envs`).
"""

from collections.abc import Callable, Sequence
from typing import Any, Protocol

from agent.evaluation.local_pool import LocalPool
from agent.evaluation.pool import Outcome, PoolWorker, Workers, drain
from agent.evaluation.ray_pool import RayPool, parse_ray_address

__all__ = [
    "LocalPool",
    "Outcome",
    "PoolWorker",
    "RayPool",
    "Scheduler",
    "Workers",
    "drain",
    "parse_ray_address",
    "scheduler",
]


class Scheduler(Protocol):
    """A kind of place to run workers (:class:`LocalPool`, :class:`RayPool`)."""

    workers: int

    def start(self, make: Callable[..., PoolWorker], args: Sequence[Any], size: int) -> Workers:
        """``size`` workers, each ``make(*args)``."""
        ...

    def describe(self) -> str: ...

    def close(self) -> None:
        """Release what the scheduler holds (a cluster connection)."""
        ...


def scheduler(ray_address: str | None, workers: int) -> LocalPool | RayPool:
    """``--ray``'s scheduler, connected (so a bad address fails before any work), else the
    local pool of ``workers`` processes. With Ray, ``workers`` 0 means one per cluster CPU."""
    if ray_address is None:
        return LocalPool(max(1, workers))
    return RayPool(ray_address, workers).connect()
