"""A SUMO batch on the local pool and on Ray, 1 and 2 workers (printed, not asserted).

The same episodes (the shipped SUMO model, Table 3's first condition, one seed) run through
``run_batch`` four ways: the local process pool with 1 and 2 workers, then Ray actors with 1 and
2 workers on a Ray head this script starts in-process (``ray.init(num_cpus=2)``, loopback). Each
wall time includes starting the workers (and their SUMOs); Ray's includes neither the head's
start nor the driver's connection. Each is the best of ``REPEATS`` rounds (the four ways in
turn), as a machine shared with other work is noisy. Last, a 100-node sweep extrapolated from
the 1-worker Ray figure and from what the driver spends per episode (appending its record,
fsync'd), under the assumption printed with it.
Usage: ``python bench/bench_ray.py [EPISODES] [CORES_PER_NODE]`` (default 96 episodes, 16 cores).
"""

import sys
import tempfile
import time
from pathlib import Path

import ray

from agent.evaluation.batch import BatchConfig, make_tasks, run_batch
from agent.evaluation.conditions import SumoCondition
from agent.evaluation.results import ResultsDir
from agent.evaluation.schedulers import LocalPool, RayPool, Scheduler

#: Table 3's twelve rows at the README's 300 episodes each.
SWEEP_EPISODES = 12 * 300
#: Rounds of the four ways; each figure is the best.
REPEATS = 3


def timed(scheduler: Scheduler, workers: int, episodes: int) -> float:
    """Wall seconds of one batch of ``episodes`` rl episodes on ``workers`` workers."""
    tasks = make_tasks(["rl"], [SumoCondition(18.0, 0.0)], episodes, seed=0)
    with tempfile.TemporaryDirectory(prefix="bench-ray-") as out:
        result = run_batch(tasks, BatchConfig(out=Path(out)), workers=workers, scheduler=scheduler)
        assert len(result.records) == episodes, "a bench batch lost episodes"
        driver_s = driver_seconds_per_episode(Path(out))
    return result.wall_s, driver_s


def driver_seconds_per_episode(out: Path, n: int = 200) -> float:
    """What the driver spends on a finished episode: appending its record (fsync'd)."""
    results = ResultsDir(out / "again")
    record = ResultsDir(out).load_episodes()[0]
    t0 = time.perf_counter()
    for _ in range(n):
        results.append([record])
    return (time.perf_counter() - t0) / n


def main(episodes: int = 96, cores_per_node: int = 16) -> None:
    ray.init(address="local", num_cpus=2, include_dashboard=False, logging_level="WARNING")
    address = ray.get_runtime_context().gcs_address
    walls: dict[tuple[str, int], float] = {}
    driver = []
    try:
        for _ in range(REPEATS):
            for name, make in (("local", LocalPool), ("ray", lambda w: RayPool(address, w))):
                for workers in (1, 2):
                    wall, driver_s = timed(make(workers), workers, episodes)
                    walls[name, workers] = min(wall, walls.get((name, workers), wall))
                    driver.append(driver_s)
    finally:
        ray.shutdown()
    print(
        f"{episodes} SUMO episodes (rl, slow 18 m/s, sigma 0), wall s incl. worker start, "
        f"best of {REPEATS}:"
    )
    for (name, workers), wall in walls.items():
        speedup = walls[name, 1] / wall
        print(
            f"  {name:5s} {workers} worker(s): {wall:6.1f} s  {episodes / wall:5.2f} ep/s  "
            f"speed-up {speedup:.2f}x"
        )
    for workers in (1, 2):
        ratio = walls["ray", workers] / walls["local", workers]
        print(f"  ray / local at {workers} worker(s): {ratio:.2f}x the wall time")
    per_worker_s = walls["ray", 1] / episodes  # a Ray worker with a core to itself
    driver_s = min(driver)
    print(f"  driver: {1e3 * driver_s:.2f} ms per episode (append + fsync of its record)")
    nodes = 100
    for sweep in (SWEEP_EPISODES, 100 * SWEEP_EPISODES):
        compute_s = sweep * per_worker_s / (nodes * cores_per_node)
        wall_s = max(compute_s, sweep * driver_s)  # the driver appends every episode alone
        print(
            f"extrapolated: {sweep} episodes on {nodes} nodes x {cores_per_node} cores: "
            f"{wall_s:.1f} s of wall time ({'driver' if wall_s > compute_s else 'workers'}-bound;"
            f" workers alone {compute_s:.1f} s, the driver alone {sweep * driver_s:.1f} s), "
            f"{nodes * wall_s / 3600:.2f} node-hours"
        )
    print(
        f"assumes: one worker per core at this machine's {per_worker_s:.3f} s per episode (the "
        "1-worker Ray figure, its start-up spread over the episodes), episodes independent and "
        "spread evenly, one driver appending every record; the cluster's start-up left out"
    )


if __name__ == "__main__":
    args = [int(a) for a in sys.argv[1:3]]
    main(*args)
