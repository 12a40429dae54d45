"""A planner that knows only what is sensed now: the DP's recursion, receding (``mpc``).

Each second it plans, by the DP's exact backward recursion (:func:`agent.sim.dp.plan`), the rest
of the episode among the vehicles the list sensor shows now (:class:`~agent.contract.sensing.
SensedScene`: the grid's window, in every lane of the road), as if they kept their speed and
lane (our simulator's traffic does) and nothing else existed or would enter, and takes the
plan's first action. It is causal where the DP is not: the DP knows every vehicle that will
enter, the MPC none it has not sensed. Between the two it measures what the traffic's future
is worth, and beside the learner what a planner with the grid's window, in every lane, reaches
(docs/results.md).
"""

import numpy as np

from agent.contract import Action, DrivingConfig
from agent.contract.policies import PolicyName
from agent.contract.sensing import SensedScene
from agent.sim.dp import Traffic, default_workers, in_threads, plan


class MPCPolicy:
    """Plans every live slot's next action from its sensed scene, in threads. The rollout hands
    :meth:`act` the env's scene, and :meth:`start` the slots that begin an episode."""

    name = PolicyName.MPC
    #: The rollout hands :meth:`act` the env's :class:`SensedScene`.
    reads_scene = True

    def __init__(self, workers: int | None = None, cfg: DrivingConfig | None = None):
        self.workers = workers or default_workers()
        self.cfg = cfg or DrivingConfig()
        #: Per slot: it holds an episode somebody asked for (a slot past the last one idles).
        self.live = np.zeros(0, dtype=bool)

    def start(self, slots: np.ndarray, info: dict) -> None:
        """Episodes begin in ``slots``; a slot the env restarted beyond them idles (keeps)."""
        slots = np.asarray(slots, dtype=bool)
        if len(self.live) != len(slots):
            self.live = np.zeros(len(slots), dtype=bool)
        restarted = np.asarray(info.get("_episode_index", slots), dtype=bool)
        self.live[restarted] = False
        self.live[slots] = True

    def act(self, grids: np.ndarray, scene: SensedScene | None = None) -> np.ndarray:
        """The first action of each live slot's plan, keep elsewhere (the grids are not read:
        the scene holds more). Without :meth:`start` every slot is live."""
        if scene is None:
            raise ValueError(f"{self.name} plans over a sensed scene, which this env lacks")
        n = len(grids)
        live = self.live if len(self.live) == n else np.ones(n, dtype=bool)
        actions = np.full(n, int(Action.KEEP), dtype=np.int64)
        slots = np.flatnonzero(live)
        actions[slots] = in_threads(lambda i: self.first_action(scene, i), slots, self.workers)
        return actions

    def first_action(self, scene: SensedScene, i: int) -> int:
        """The first action of the plan over the rest of scene ``i``'s episode."""
        solution = plan(
            Traffic.sensed(scene, i),
            int(scene.ego_lane[i]),
            float(scene.ego_speed_mps[i]),
            int(scene.n_lanes[i]),
            self.cfg,
            steps=int(scene.steps_left[i]),
        )
        return int(solution.actions[0])
