"""The cost of rl-shield's supervisor per decision, beside the network alone; prints a markdown
table, asserts nothing.

    .venv/bin/python bench/bench_shield.py [--intervals 1,0.25] [--episodes 8] [--no-service]

Grids are real: our simulator's scenarios (train stream, seed 0) at each entry interval (1 s is
the paper's densest condition, 1 veh./s; 0.25 s is 4 veh./s), driven by the supervised shipped
model itself, finished slots reloaded at once as the vector env does. Rows, per traffic and
batch size (1: one scenario at a time; 64: 64 scenarios stepped together, the per-decision
figure being the step's time over 64):

- ``ShieldedPolicy.act``: what the rollout calls in-process (the tracker and the plan of the
  lane ahead over the list sensor's scene included), timed while it drives;
- ``shield.decide``: the supervisor on each grid alone (no tracker: what the service runs), on
  the grids and scenes the drive saw, with the plan of the lane ahead and without it (the
  supervisor before ``plan_ahead``: the same inputs, so the difference is the plan's cost);
- ``QPolicy.act``: the network alone (numpy forward pass, best feasible action), same grids;
- through the service: ``freeway serve`` on a free loopback port, its own process, asked by
  ``ServicePolicy`` (float32 bodies, keep-alive) with ``?shield=true`` (``rl-shield``) and
  without (``rl``), same grids.

Median and p90 are over the calls (microseconds per decision). In-process rows run with one
BLAS thread (``--blas-threads``), as the service does (``FREEWAY_BLAS_THREADS``): OpenBLAS's
default threads spin and stall beside a busy core. numba compiles the search on first use
(cached on disk after); the warm-up is not timed.
"""

import argparse
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # run as a script from anywhere

from agent.contract.road import RoadContext  # noqa: E402
from agent.contract.sensing import SensedScene  # noqa: E402
from agent.policy.policies import QPolicy  # noqa: E402
from agent.policy.registry import DEFAULT_MODEL  # noqa: E402
from agent.policy.shield import ShieldedPolicy, decide  # noqa: E402
from agent.sim.freeway import FreewayBatch  # noqa: E402
from agent.sim.scenario import TrafficConfig  # noqa: E402

SEED = 0
STEPS = 60
SERVICE_SHIELD = "service `?shield=true` (`ServicePolicy` rl-shield)"
SERVICE_PLAIN = "service, network alone (`ServicePolicy` rl)"


def drive(
    policy: ShieldedPolicy, interval: float, n: int, steps: int
) -> tuple[np.ndarray, list[SensedScene], list[float]]:
    """``steps`` decisions of ``n`` slots driven by ``policy``; the grids (steps, n, 525) and
    scenes it saw and each call's seconds per decision."""
    batch = FreewayBatch(n, TrafficConfig(entry_interval_s=interval))
    batch.load_seeded(range(n), SEED, range(n))
    next_episode = n
    obs = batch.observe()
    policy.start(np.ones(n, dtype=bool), {})
    road = RoadContext.open_road(n)
    grids, scenes, per_decision = [], [], []
    for _ in range(steps):
        grids.append(obs.copy())
        scenes.append(batch.scene())
        t0 = time.perf_counter()
        actions = policy.act(obs, road, scenes[-1])
        per_decision.append((time.perf_counter() - t0) / n)
        res = batch.step(actions)
        obs = res.obs
        done = np.flatnonzero(res.terminated | res.truncated)
        if len(done):
            batch.load_seeded(done, SEED, range(next_episode, next_episode + len(done)))
            next_episode += len(done)
            obs[done] = batch.observe(slots=done)
            mask = np.zeros(n, dtype=bool)
            mask[done] = True
            policy.start(mask, {})
    return np.stack(grids), scenes, per_decision


def timed(
    call: Callable[..., object], grids: np.ndarray, scenes: list[SensedScene] | None = None
) -> list[float]:
    """Seconds per decision of ``call`` on each batch of ``grids`` (calls, n, 525), and its
    scene if given."""
    out = []
    for i, g in enumerate(grids):
        told = () if scenes is None else (scenes[i],)
        t0 = time.perf_counter()
        call(g, *told)
        out.append((time.perf_counter() - t0) / len(g))
    return out


def figures(seconds: list[float]) -> tuple[float, float]:
    us = np.asarray(seconds) * 1e6
    return float(np.median(us)), float(np.percentile(us, 90))


def start_service(model: Path):
    """``freeway serve`` on a free loopback port, once healthy; (process, url)."""
    from agent.cli.cosim import free_port, http_ok

    port = free_port()
    cmd = [sys.executable, "-m", "agent.cli", "serve", "--model", str(model), "--port", str(port)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    url = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 60
    while not http_ok(f"{url}/healthz"):
        if proc.poll() is not None or time.monotonic() > deadline:
            proc.kill()
            sys.exit(f"freeway serve did not come up (exit code {proc.poll()})")
        time.sleep(0.1)
    return proc, url


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--intervals", default="1,0.25", help="entry intervals (s), comma-separated"
    )
    parser.add_argument("--episodes", type=int, default=8, help="scenarios driven at batch 1")
    parser.add_argument("--batch", type=int, default=64)
    parser.add_argument("--model", type=Path, default=DEFAULT_MODEL.with_suffix(".npz"))
    parser.add_argument("--no-service", action="store_true", help="in-process rows only")
    parser.add_argument("--blas-threads", type=int, default=1, help="in-process BLAS threads")
    args = parser.parse_args()
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=args.blas_threads, user_api="blas"):
        rows = measure(args)
    print(f"# rl-shield: cost per decision ({args.model}, seed {SEED})\n")
    print("| what | traffic | batch | median us/decision | p90 us/decision |")
    print("| --- | --- | --- | --- | --- |")
    for what, traffic, n, (p50, p90) in rows:
        print(f"| {what} | {traffic} | {n} | {p50:,.1f} | {p90:,.1f} |")


def traffic_label(interval: float) -> str:
    return f"1 veh./{interval:g} s" if interval >= 1 else f"{1 / interval:g} veh./s"


def measure(args: argparse.Namespace) -> list[tuple[str, str, int, tuple[float, float]]]:
    """Every row of the table: (what, traffic, batch size, (median, p90) us per decision)."""
    intervals = [float(x) for x in args.intervals.split(",")]
    base = QPolicy.from_checkpoint(args.model)
    drive(ShieldedPolicy(base), intervals[0], 2, 2)  # numba compiles the search (or loads it)

    rows: list[tuple[str, str, int, tuple[float, float]]] = []

    def add(what: str, interval: float, n: int, seconds: list[float]) -> None:
        rows.append((what, traffic_label(interval), n, figures(seconds)))

    seen: dict[tuple[float, int], np.ndarray] = {}
    for interval in intervals:
        for n in (1, args.batch):
            steps = STEPS * args.episodes if n == 1 else STEPS
            grids, scenes, per = drive(ShieldedPolicy(base), interval, n, steps)
            seen[(interval, n)] = grids
            add("`ShieldedPolicy.act` (in-process, tracker, plan ahead)", interval, n, per)

            def alone(g: np.ndarray, scene: SensedScene | None = None) -> np.ndarray:
                return decide(base, g, RoadContext.open_road(len(g)), scene=scene).actions

            planned = timed(alone, grids, scenes)
            add("`shield.decide` (each grid alone, plan ahead)", interval, n, planned)
            add(
                "`shield.decide` (each grid alone, no plan ahead)", interval, n, timed(alone, grids)
            )
            add("`QPolicy.act` (the network alone)", interval, n, timed(base.act, grids))
    if args.no_service:
        return rows

    from agent.policy.remote import ServicePolicy

    proc, url = start_service(args.model)
    try:
        with ServicePolicy(url, name="rl-shield") as shielded, ServicePolicy(url) as plain:
            for (interval, n), grids in seen.items():
                road = RoadContext.open_road(n)
                shielded.act(grids[0], road)  # warm: the service's numba loads its search too

                def ask(g: np.ndarray, road: RoadContext = road) -> np.ndarray:
                    return shielded.act(g, road)

                add(SERVICE_SHIELD, interval, n, timed(ask, grids))
                add(SERVICE_PLAIN, interval, n, timed(plain.act, grids))
    finally:
        proc.terminate()
        proc.wait(timeout=10)
    return rows


if __name__ == "__main__":
    main()
