"""The bridge: once per second, SUMO's scene -> tile grid -> action -> ego controls.

It reads the ego's surroundings with a context subscription (ego lane +-1, 75 m upstream,
100 m downstream), builds the grid with the contract's builder (the same picture our simulator
hands the policy), and applies the action as ten speed set-points over the next second (SUMO step
0.1 s) or as a lane change. Collisions are SUMO's own detections; the first one involving the ego
ends the episode and the undriven steps are charged :func:`agent.contract.crash_step_penalty`
each, exactly as in our simulator, so crashing never pays.

How SUMO's collision relates to the contract's ``f(delta) >= 1``: every vehicle's minGap is
delta0 (2 m) and SUMO runs with ``--collision.mingap-factor 1``, so SUMO registers a collision
exactly when a gap in a lane falls below delta0, i.e. ``f > 1``, checked every 0.1 s. That is
the only collision count we use; the f term itself still enters the reward (danger penalty).
"""

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from agent.contract import (
    ACCELERATION_MPS2,
    ACTION_NAMES,
    LANE_DELTA,
    Action,
    DrivingConfig,
    build_grid,
    step_reward,
)
from agent.contract.grid import VehicleView
from agent.sumo.config import EgoDriver, SumoConfig
from agent.sumo.runner import EgoState, SumoError, SumoRunner, VehicleState, sumo_args
from agent.sumo.scenario import EGO_TYPES, ROUTE_ID, ScenarioFiles

EGO_ID = "ego"

#: Speed mode 0 = no safe-speed, no acceleration, no deceleration and no right-of-way checks:
#: the paper disables every SUMO safety mechanism for the autonomous vehicle, and the bridge's
#: set-points must take effect exactly (a +2 m/s^2 action gives +2 m/s after 1 s).
SPEED_MODE_UNCHECKED = 0
#: Lane-change mode 0 = no lane changes of SUMO's own (strategic, cooperative, speed gain, keep
#: right) and TraCI requests carried out without regard for other drivers: only the policy
#: changes lanes, and it may change into a gap that is too small, as the paper's RL ego can.
#: The sumo-manual ego uses it too, to make no lane changes at all.
LANE_CHANGE_MODE_TRACI_ONLY = 0
#: changeLane keeps its request this long; the change itself happens in the next 0.1 s step.
LANE_CHANGE_DURATION_S = 1.0


@dataclass(frozen=True)
class EpisodeSpec:
    """What makes an episode: its id, SUMO's seed and the ego's entry lane."""

    episode_id: str
    sumo_seed: int
    ego_lane: int


def episode_spec(episode_id: str, seed: int, index: int, n_lanes: int) -> EpisodeSpec:
    """The same (seed, index) gives the same traffic and entry lane for every policy."""
    rng = np.random.default_rng(np.random.SeedSequence([seed, index, 3]))
    return EpisodeSpec(episode_id, int(rng.integers(1, 2**31 - 1)), int(rng.integers(n_lanes)))


@dataclass
class EpisodeStats:
    steps: int = 0
    collisions: int = 0
    lane_changes: int = 0
    at_desired_speed: int = 0
    speed_sum: float = 0.0
    ret: float = 0.0
    collided_with: list[str] = field(default_factory=list)


@dataclass(frozen=True)
class Observation:
    grid: np.ndarray  # (3, 175) float32
    ego: EgoState
    x_m: float  # ego front along its route
    vehicles: tuple[tuple[VehicleState, float], ...]  # (vehicle, relative front position)


@dataclass(frozen=True)
class StepOutcome:
    reward: float
    terms: dict[str, float]
    terminated: bool
    truncated: bool
    applied: int | None
    collided_with: tuple[str, ...]


class SumoEpisode:
    """One ego episode after another on one :class:`SumoRunner`."""

    def __init__(
        self,
        runner: SumoRunner,
        files: ScenarioFiles,
        driver: EgoDriver,
        sumo_cfg: SumoConfig | None = None,
        cfg: DrivingConfig | None = None,
        collision_dir: Path | None = None,
    ):
        self.runner, self.files, self.driver = runner, files, driver
        self.sumo_cfg = sumo_cfg = sumo_cfg or SumoConfig()
        self.cfg = cfg = cfg or DrivingConfig()
        self.collision_dir = collision_dir
        self.dt = sumo_cfg.timing.step_length_s
        self.substeps = sumo_cfg.timing.substeps
        g = cfg.grid
        # Filter distances are front-to-front; a vehicle whose rear is inside the window still
        # covers tiles, so look one vehicle length further; build_grid clips to the window.
        self._downstream_m = g.ahead_m + 2 * cfg.vehicle_length_m
        self._upstream_m = g.behind_m + 2 * cfg.vehicle_length_m
        self._lanes: dict[str, int] = {}
        self.stats = EpisodeStats()
        self.spec: EpisodeSpec | None = None
        self.depart_time_s = math.nan
        self._x_origin = 0.0
        self._obs: Observation | None = None

    # -- episode start -------------------------------------------------------------------------
    def collision_file(self, episode_id: str) -> Path | None:
        if self.collision_dir is None:
            return None
        self.collision_dir.mkdir(parents=True, exist_ok=True)
        return self.collision_dir / f"{episode_id}.xml"

    def reset(self, spec: EpisodeSpec) -> Observation:
        """Reload SUMO, let traffic warm up, insert the ego; t = 0 of its 60 s is its entry."""
        self.spec, self.stats = spec, EpisodeStats()
        t = self.sumo_cfg.timing
        f = self.files
        self.runner.load(
            sumo_args(
                f.net,
                f.routes,
                f.additional,
                spec.sumo_seed,
                self.dt,
                self.collision_file(spec.episode_id),
            )
        )
        for _ in range(int(round(t.warmup_s / self.dt))):
            self.runner.step()
        type_key = "policy" if self.driver is EgoDriver.POLICY else self.driver.value
        lane = spec.ego_lane % f.road.n_lanes
        self.runner.add_vehicle(EGO_ID, ROUTE_ID, EGO_TYPES[type_key], lane, t.ego_depart_speed_mps)
        for _ in range(int(round(t.max_insert_wait_s / self.dt))):
            self.runner.step()
            if EGO_ID in self.runner.departed_ids():
                break
        else:
            raise SumoError(f"the ego could not enter within {t.max_insert_wait_s:g} s")
        return self.attach_ego()

    def attach_ego(self) -> Observation:
        """Take over the ego just inserted: its modes, its subscriptions; t = 0 starts now."""
        self.stats = EpisodeStats()
        self.depart_time_s = self.runner.time_s()
        self.runner.subscribe_ego(EGO_ID, self._upstream_m, self._downstream_m)
        ego = self.runner.ego(EGO_ID)
        if ego is None:
            raise SumoError("the ego is not in the simulation")
        if self.driver is EgoDriver.POLICY:
            self.runner.set_speed_mode(EGO_ID, SPEED_MODE_UNCHECKED)
            self.runner.set_lane_change_mode(EGO_ID, LANE_CHANGE_MODE_TRACI_ONLY)
            self.runner.set_speed(EGO_ID, ego.speed_mps)  # held until an action changes it
        elif self.driver is EgoDriver.SUMO_MANUAL:
            self.runner.set_lane_change_mode(EGO_ID, LANE_CHANGE_MODE_TRACI_ONLY)
        self._x_origin = ego.lane_pos_m - ego.odometer_m
        return self.observe()

    # -- observation ---------------------------------------------------------------------------
    def n_lanes(self, edge_id: str) -> int:
        if edge_id not in self._lanes:
            self._lanes[edge_id] = self.runner.lane_count(edge_id)
        return self._lanes[edge_id]

    def observe(self) -> Observation:
        """The ego, its sensed neighbours (positions along the ego's heading) and the grid."""
        ego = self.runner.ego(EGO_ID)
        if ego is None:
            raise SumoError("the ego has left the network")
        a = math.radians(ego.angle_deg)  # SUMO: degrees clockwise from north
        hx, hy = math.sin(a), math.cos(a)
        vehicles = tuple(
            (v, (v.x - ego.x) * hx + (v.y - ego.y) * hy) for v in self.runner.neighbours(EGO_ID)
        )
        views = [VehicleView(v.lane, rel, v.length_m, v.speed_mps) for v, rel in vehicles]
        grid = build_grid(
            ego.lane,
            0.0,
            ego.speed_mps,
            views,
            n_lanes=self.n_lanes(ego.edge_id),
            ego_length_m=ego.length_m,
            spec=self.cfg.grid,
        )
        x = self._x_origin + ego.odometer_m
        self._obs = Observation(grid, ego, x, vehicles)
        return self._obs

    @property
    def last(self) -> Observation:
        if self._obs is None:
            raise RuntimeError("reset() first")
        return self._obs

    def feasible(self, action: int) -> bool:
        """An action is feasible if its lane exists and its speed stays in [0, v_max]."""
        o = self.last
        lane = o.ego.lane + int(LANE_DELTA[action])
        v = o.ego.speed_mps + float(ACCELERATION_MPS2[action]) * self.cfg.step_s
        n = self.n_lanes(o.ego.edge_id)
        return 0 <= lane < n and -1e-9 <= v <= self.cfg.max_speed_mps + 1e-9

    def action_mask(self) -> np.ndarray:
        return np.array([self.feasible(a) for a in range(len(Action))], dtype=np.int8)

    # -- one decision step -----------------------------------------------------------------------
    def step(self, action: int | None) -> StepOutcome:
        """Apply ``action`` over one second (``None``: SUMO drives the ego) and score it."""
        before = self.last
        v0, lane0 = before.ego.speed_mps, before.ego.lane
        applied: int | None = None
        accel = 0.0
        if action is not None:
            applied = int(action) if self.feasible(int(action)) else int(Action.KEEP)
            accel = float(ACCELERATION_MPS2[applied])
            if LANE_DELTA[applied]:
                self.runner.change_lane(
                    EGO_ID, lane0 + int(LANE_DELTA[applied]), LANE_CHANGE_DURATION_S
                )
        partners: list[str] = []
        lane_changes, lane = 0, lane0
        gone = False
        for k in range(1, self.substeps + 1):
            if accel:
                self.runner.set_speed(EGO_ID, v0 + accel * self.cfg.step_s * k / self.substeps)
            self.runner.step()
            partners += [
                b if a == EGO_ID else a for a, b in self.runner.collisions() if EGO_ID in (a, b)
            ]
            ego = self.runner.ego(EGO_ID)
            if ego is None:
                gone = True
                break
            if ego.lane != lane:
                lane_changes += 1
                lane = ego.lane
            if partners:
                break
        s = self.stats
        s.steps += 1
        collided = sorted(set(partners))
        if gone:
            # The ego drove off the end of the network (a short custom net): end, uncounted.
            return StepOutcome(0.0, {}, False, True, applied, ())
        after = self.observe()
        v = after.ego.speed_mps
        gaps = [
            abs(rel) - (veh.length_m if rel > 0 else after.ego.length_m)
            for veh, rel in after.vehicles
            if veh.lane == after.ego.lane and self._sensed(rel, veh.length_m)
        ]
        steps_left = self.cfg.horizon_steps - s.steps
        terms = step_reward(
            end_gap_m=np.array([gaps or [0.0]]),
            end_gap_valid=np.array([[True] * len(gaps) or [False]]),
            collisions=np.array([float(len(collided))]),
            speed_mps=np.array([v]),
            prev_speed_mps=np.array([v0]),
            lane_changed=np.array([lane_changes > 0]),
            steps_left=np.array([float(steps_left)]),
            cfg=self.cfg,
        )
        reward = float(terms.total[0])
        s.collisions += bool(collided)
        s.collided_with += collided
        s.lane_changes += lane_changes
        s.at_desired_speed += abs(v - self.cfg.desired_speed_mps) <= (
            self.cfg.desired_speed_tolerance_mps
        )
        s.speed_sum += v
        s.ret += reward
        terminated = bool(collided)
        truncated = not terminated and steps_left <= 0
        named = {k: float(val[0]) for k, val in terms._asdict().items()}
        return StepOutcome(reward, named, terminated, truncated, applied, tuple(collided))

    def _sensed(self, rel_m: float, length_m: float) -> bool:
        g = self.cfg.grid
        return rel_m - length_m < g.ahead_m and rel_m > -g.behind_m

    # -- trajectories ------------------------------------------------------------------------
    def snapshot(self, action: int | None) -> dict:
        """One step of a trajectory file (BRIEF section 3): the ego and its sensed vehicles."""
        o = self.last
        return {
            "t": float(self.stats.steps * self.cfg.step_s),
            "sim_time_s": self.runner.time_s(),
            "ego": {
                "x": o.x_m,
                "lane": o.ego.lane,
                "v": o.ego.speed_mps,
                "action": None if action is None else ACTION_NAMES[action],
            },
            "vehicles": [
                {
                    "id": v.veh_id,
                    "x": o.x_m + rel,
                    "lane": v.lane,
                    "v": v.speed_mps,
                    "length": v.length_m,
                }
                for v, rel in o.vehicles
                if self._sensed(rel, v.length_m)
            ],
        }
