"""The bridge over HTTP vs in-process: one action's latency, and one bridge step (a decision =
10 SUMO steps of 0.1 s) on the same episodes. Run: ``python bench/bench_remote.py [MODEL]``.

The service runs as its own process (``freeway serve``) on loopback, as ``make cosim`` runs it.
"""

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from agent.cli.cosim import free_port, http_ok
from agent.contract import GridSpec
from agent.evaluation.batch import BatchConfig, Worker, make_tasks
from agent.evaluation.conditions import SumoCondition
from agent.policy.policies import QPolicy
from agent.policy.registry import DEFAULT_SUMO_MODEL
from agent.policy.remote import ServicePolicy

EPISODES = 4
CALLS = 2000


def latency_us(act, grids: np.ndarray) -> tuple[float, float]:
    times = []
    for i in range(CALLS):
        t0 = time.perf_counter()
        act(grids[i % len(grids)][None])
        times.append(time.perf_counter() - t0)
    return float(np.percentile(times, 50) * 1e6), float(np.percentile(times, 99) * 1e6)


def episodes_s(cfg: BatchConfig) -> tuple[float, int]:
    """Wall time of EPISODES whole episodes (warm-up included) and their number of decisions."""
    worker = Worker(cfg)
    try:
        tasks = make_tasks(["rl"], [SumoCondition(18.0, 0.0)], EPISODES, seed=7)
        worker.run(tasks[0], 1)  # warm: SUMO started, policy built
        t0, steps = time.perf_counter(), 0
        for task in tasks:
            steps += sum(r.steps for r in worker.run(task, 1)["records"])
        return time.perf_counter() - t0, steps
    finally:
        worker.close()


def main() -> None:
    model = Path(sys.argv[1]) if len(sys.argv) > 1 else DEFAULT_SUMO_MODEL
    port = free_port()
    cmd = [sys.executable, "-m", "agent.cli", "serve", "--model", str(model), "--port", str(port)]
    server = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    url = f"http://127.0.0.1:{port}"
    try:
        while not http_ok(f"{url}/healthz"):
            if server.poll() is not None:
                sys.exit(f"freeway serve exited with code {server.returncode}")
            time.sleep(0.1)
        grids = np.random.default_rng(0).uniform(-1, 60, (256, GridSpec().size)).astype("f4")
        rows = [("in-process (numpy)", QPolicy.from_checkpoint(model).act)]
        for binary, label in ((True, "HTTP float32 body"), (False, "HTTP JSON body")):
            rows.append((label, ServicePolicy(url, binary=binary).act))
        print(f"one action, batch of 1, {CALLS} calls:")
        for label, act in rows:
            p50, p99 = latency_us(act, grids)
            print(f"  {label:20s} p50 {p50:7.1f} us   p99 {p99:7.1f} us")
        with tempfile.TemporaryDirectory() as tmp:
            local = BatchConfig(out=Path(tmp) / "local", model=model)
            remote = BatchConfig(out=Path(tmp) / "http", service_url=url)
            (t_local, n), (t_http, n_http) = episodes_s(local), episodes_s(remote)
            assert n == n_http, "the two sources drove different episodes"
            print(f"bridge, libsumo, {EPISODES} episodes of the same seeds ({n} decisions):")
            print(f"  in-process           {t_local * 1e3 / EPISODES:7.1f} ms per episode")
            print(f"  --service            {t_http * 1e3 / EPISODES:7.1f} ms per episode")
            print(f"  HTTP cost            {(t_http - t_local) * 1e3 / n:7.2f} ms per decision")
    finally:
        server.terminate()
        server.wait(timeout=10)


if __name__ == "__main__":
    main()
