"""Demonstrations of the exact DP optimum for the learner's replay (DQfD, Hester et al., 2018).

The DP knows each scenario's future and never crashes; the learner sees only grids. Its own
epsilon-greedy experience holds few of the rare states where a late decision leads into a trap
a few seconds on, which is where the learned policy crashes. DP episodes show, on the same
traffic, decisions that avoid those traps; the learner replays them beside its own transitions
(n-step TD targets on the true rewards, plus a large-margin loss that ranks the demonstrated
action above the others). The policy that results still sees only the grid and acts in real
time; the DP stays the benchmark it is compared with.
"""

from dataclasses import dataclass

from tqdm import tqdm

from agent.contract import DrivingConfig
from agent.ddqn import NStepTransitions, ReplayBuffer
from agent.dp import DPPolicy
from agent.sim.freeway import FreewayBatch
from agent.sim.scenario import TrafficConfig

#: Demonstration scenarios come from this seed (plus the training seed): not validation's 999983,
#: not the tables' small seeds.
DEMO_SEED = 555_557


@dataclass(frozen=True)
class DemoConfig:
    #: DP episodes per trained condition; 0 = no demonstrations.
    episodes_per_condition: int = 0
    #: Share of every training batch drawn from the demonstrations.
    batch_fraction: float = 0.25
    #: Margin (in the net's output units, h of scaled return) of the large-margin loss.
    margin: float = 0.05
    loss_weight: float = 1.0


def dp_demonstrations(
    conditions: tuple[tuple[float, float], ...],
    episodes_per_condition: int,
    seed: int,
    n_step: int,
    gamma: float,
    cfg: DrivingConfig | None = None,
    progress: bool = True,
) -> ReplayBuffer:
    """Run the DP on fresh scenarios of each distinct condition; its n-step transitions."""
    cfg = cfg or DrivingConfig()
    distinct = list(dict.fromkeys(conditions))
    n_total = len(distinct) * episodes_per_condition * cfg.horizon_steps
    buffer = ReplayBuffer(n_total, cfg.grid.size, seed=seed)
    bar = tqdm(total=len(distinct) * episodes_per_condition, desc="DP demos", disable=not progress)
    for c, (interval, noise) in enumerate(distinct):
        traffic = TrafficConfig(entry_interval_s=interval, noise=noise)
        n = episodes_per_condition
        batch = FreewayBatch(n, traffic, cfg)
        episodes = range(c * n, (c + 1) * n)  # distinct traffic per condition
        dp = DPPolicy()
        dp.begin(batch.load_seeded(range(n), DEMO_SEED + seed, episodes), traffic, cfg)
        bar.update(n)
        n_step_queue = NStepTransitions(n_step, gamma, n)
        obs = batch.observe()
        for _ in range(cfg.horizon_steps):
            res = batch.step(dp.act(obs))
            if res.terminated.any():  # the optimum never crashes (tests/agent/test_dp.py)
                raise RuntimeError("a DP demonstration crashed: the DP is not exact")
            out = n_step_queue.push(
                obs, res.applied, res.reward, res.obs, res.terminated, res.truncated
            )
            if out:
                buffer.add(*out)
            obs = res.obs
    bar.close()
    return buffer
