"""Plain SUMO stepping vs stepping with the bridge, per 0.1 s step (printed, not asserted).

Both run the same 600 veh/lane/h freeway on libsumo in this process: "plain" reloads and steps
with no ego control at all; "bridge" runs full episodes of the policy ego through Sumo-v0 and
the rollout loop (subscriptions, grid, policy, 10 speed set-points per second).
Usage: ``python bench/bench_sumo.py [EPISODES]``.
"""

import sys
import tempfile
import time
from pathlib import Path

from agent.evaluation.conditions import single_env
from agent.evaluation.rollout import rollout
from agent.policy.policies import KeepPolicy
from agent.sumo.bridge import SumoEpisode
from agent.sumo.config import EgoDriver, SumoConfig
from agent.sumo.env import SumoEnv
from agent.sumo.runner import SumoRunner, sumo_args
from agent.sumo.scenario import write_variant


def main(episodes: int = 20) -> None:
    cfg = SumoConfig()
    files = write_variant(Path(tempfile.mkdtemp()), cfg)
    runner = SumoRunner()
    dt = cfg.timing.step_length_s
    steps = int(round((cfg.timing.warmup_s + 60.0) / dt))
    t0 = time.perf_counter()
    for i in range(episodes):
        runner.load(sumo_args(files.net, files.routes, files.additional, i + 1, dt, None))
        for _ in range(steps):
            runner.step()
    plain_ms = 1e3 * (time.perf_counter() - t0) / (episodes * steps)
    env = single_env(SumoEnv(episode=SumoEpisode(runner, files, EgoDriver.POLICY, cfg)))
    policy, sim_steps = KeepPolicy(), 0
    t0 = time.perf_counter()
    for i in range(episodes):  # the rollout loop, one episode at a time, as the batch workers
        rollout(env, policy, 1, seed=0, first_episode=i)
        sim_steps += int(round((runner.time_s()) / dt))
    bridge_ms = 1e3 * (time.perf_counter() - t0) / sim_steps
    runner.close()
    print(f"plain SUMO step (libsumo, load included): {plain_ms:.3f} ms")
    print(f"SUMO step with the bridge (keep policy):  {bridge_ms:.3f} ms")
    print(
        f"bridge overhead: {bridge_ms - plain_ms:+.3f} ms per step "
        f"({100 * (bridge_ms / plain_ms - 1):+.0f} %)"
    )


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 20)
