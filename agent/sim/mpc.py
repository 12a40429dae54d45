"""A planner that knows only what is sensed now: the DP's recursion, receding (``mpc``).

Each second it plans, by the DP's exact backward recursion (:func:`agent.sim.dp.plan`), the rest
of the episode among the vehicles the list sensor shows now (:class:`~agent.contract.sensing.
SensedScene`: the grid's window, in every lane of the road), as if they kept their speed and
lane (our simulator's traffic does) and nothing else existed or would enter, and takes the
plan's first action. It is causal where the DP is not: the DP knows every vehicle that will
enter, the MPC none it has not sensed. Between the two it measures what the traffic's future
is worth, and beside the learner what a planner with the same window reaches (docs/results.md).
"""

import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace

import numpy as np

from agent.contract import DrivingConfig
from agent.contract.policies import PolicyName
from agent.contract.sensing import SensedScene
from agent.sim.dp import Traffic, plan


class MPCPolicy:
    """Plans every slot's next action from its sensed scene, in threads (the compiled
    recursion releases the GIL). The rollout hands :meth:`act` the env's scene."""

    name = PolicyName.MPC
    #: The rollout hands :meth:`act` the env's :class:`SensedScene`.
    reads_scene = True

    def __init__(self, workers: int | None = None, cfg: DrivingConfig | None = None):
        self.workers = workers or min(2, os.cpu_count() or 1)
        self.cfg = cfg or DrivingConfig()

    def act(self, grids: np.ndarray, scene: SensedScene) -> np.ndarray:
        """The first action of each slot's plan (the grids are not read: the scene holds
        more)."""
        with ThreadPoolExecutor(self.workers) as pool:
            actions = list(pool.map(lambda i: self.first_action(scene, i), range(len(grids))))
        return np.array(actions, dtype=np.int64)

    def first_action(self, scene: SensedScene, i: int) -> int:
        """The first action of the plan over the rest of scene ``i``'s episode."""
        known = scene.sensed[i]
        traffic = Traffic(
            lanes=scene.lane[i][known],
            speeds_mps=scene.speed_mps[i][known],
            front_m=scene.front_m[i][known],
            since_s=np.zeros(int(known.sum())),
        )
        # a slot past its last episode still asks: plan a step
        steps = max(int(scene.steps_left[i]), 1)
        cfg = (
            self.cfg if steps == self.cfg.horizon_steps else replace(self.cfg, horizon_steps=steps)
        )
        solution = plan(
            traffic,
            int(scene.ego_lane[i]),
            float(scene.ego_speed_mps[i]),
            int(scene.n_lanes[i]),
            cfg,
        )
        return int(solution.actions[0])
