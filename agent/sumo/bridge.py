"""The bridge: once per second, SUMO's scene -> tile grid -> action -> ego controls.

It places every sensed vehicle in the ego's route coordinates (:mod:`agent.sumo.network`), so
any network looks like the straight road the policy knows, builds the grid with the contract's
builder, and applies the action as a lane change or as ten speed set-points (SUMO step 0.1 s,
ballistic), so that the ego moves exactly as in our simulator. A lane change is SUMO's own
continuous change lasting the contract's step (``--lanechange.duration``, for every vehicle), so
SUMO's drivers and insertions see a changing car in both lanes. Collisions are SUMO's own: with
every minGap = delta0 and ``--collision.mingap-factor 1`` it flags exactly the contract's f > 1,
and the first one involving the ego ends the episode with the crash penalty; the contract's
blame (:mod:`agent.contract.blame`) classifies it on the true scene. Why: docs/sumo.md.
"""

import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from agent.contract import (
    DrivingConfig,
    build_grid,
    step_reward,
)
from agent.contract.actions import (
    MAX_BRAKE_MPS2,
    SUPERVISOR_ACTION_NAMES,
    step_acceleration,
    step_lane_delta,
)
from agent.contract.blame import RSS, Blame, CollisionScene, classify
from agent.contract.feasible import SPEED_SLACK_MPS, applied_actions, feasible_mask
from agent.contract.grid import VehicleView
from agent.contract.sensing import in_window
from agent.contract.stats import EpisodeStats, kind_code, per_km
from agent.contract.streams import Stream, seed_sequence
from agent.sumo.config import EgoDriver, SumoConfig
from agent.sumo.network import GRID_EGO_LANE, GRID_LANES, lane_change_target_ok, road_mask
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
#: changeLane keeps its request this long; the change itself starts in the next 0.1 s step and
#: lasts the contract's step (SUMO's ``--lanechange.duration``), or is instant (the paper's).
LANE_CHANGE_DURATION_S = 1.0
#: A vehicle this far (m) off its lane's centre is between lanes (SUMO's continuous change).
BETWEEN_LANES_M = 0.01


@dataclass(frozen=True)
class EpisodeSpec:
    """What makes an episode: its id, SUMO's seed and the ego's entry lane."""

    episode_id: str
    sumo_seed: int
    ego_lane: int


def episode_spec(
    episode_id: str, seed: int, index: int, n_lanes: int, stream: Stream | str = Stream.TRAIN
) -> EpisodeSpec:
    """The same (stream, seed, index) gives the same traffic and entry lane for every policy."""
    rng = np.random.default_rng(seed_sequence(stream, seed, index, 3))
    return EpisodeSpec(episode_id, int(rng.integers(1, 2**31 - 1)), int(rng.integers(n_lanes)))


@dataclass
class SumoEpisodeEnd:
    """What SUMO tells of an episode beyond the contract's metrics."""

    collided_with: list[str] = field(default_factory=list)
    #: Metres driven along the route (for the per-km metrics).
    distance_m: float = 0.0
    #: Why the episode ended: "time", "collision", "route_end" or "left_route" ("" while running).
    end: str = ""
    #: Seconds that ended with the ego above its lane's speed limit.
    speeding_s: int = 0
    #: The first collision's blame (:mod:`agent.contract.blame`), None without one.
    blame: Blame | None = None

    def as_dict(self, collisions: int, lane_changes: int) -> dict[str, Any]:
        """The end, the distance and the collisions and lane changes per km of route driven."""
        km = self.distance_m / 1000.0
        return {
            "collided_with": list(self.collided_with),
            "end": self.end,
            "distance_km": round(km, 6),
            **per_km(collisions, lane_changes, km),
            "speeding_s": self.speeding_s,
            "collision_entered": self.blame.entered if self.blame else None,
        }


@dataclass(frozen=True)
class Observation:
    grid: np.ndarray  # (3, 175) float32
    ego: EgoState
    x_m: float  # ego front along its route (route coordinate)
    #: (vehicle, front relative to the ego's along the route, lane relative to the ego's: +1 left)
    #: for the vehicles in the ego's lane and its two neighbours.
    vehicles: tuple[tuple[VehicleState, float, int], ...]
    #: The same for every vehicle of the context subscription on the route (two lanes each
    #: side, 85 m behind, 110 m ahead): the true scene the blame of a collision is judged on.
    scene: dict[str, tuple[VehicleState, float, int]] = field(default_factory=dict)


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
        self.route = files.route
        self.stats = EpisodeStats()
        self.end = SumoEpisodeEnd()
        self.spec: EpisodeSpec | None = None
        self.depart_time_s = math.nan
        self._x_start = 0.0
        self._obs: Observation | None = None
        self._change: tuple[int, Observation, int] | None = None

    # -- episode start -------------------------------------------------------------------------
    def collision_file(self, episode_id: str) -> Path | None:
        if self.collision_dir is None:
            return None
        self.collision_dir.mkdir(parents=True, exist_ok=True)
        return self.collision_dir / f"{episode_id}.xml"

    def reset(self, spec: EpisodeSpec) -> Observation:
        """Reload SUMO, let traffic warm up, insert the ego; t = 0 of its 60 s is its entry."""
        self.spec = spec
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
                0.0 if self.sumo_cfg.instant_lane_changes else self.cfg.step_s,
                self.sumo_cfg.sumo_options,
            )
        )
        for _ in range(int(round(t.warmup_s / self.dt))):
            self.runner.step()
        lane = f.entry_lanes[spec.ego_lane % len(f.entry_lanes)]
        if f.ego_route_id != ROUTE_ID:  # the user's routes file: the ego's route comes from us
            self.runner.add_route(f.ego_route_id, self.route.edges)
        speed = min(t.ego_depart_speed_mps, f.entry_speed_limit_mps)
        self.runner.add_vehicle(EGO_ID, f.ego_route_id, EGO_TYPES[self.driver], lane, speed)
        for _ in range(int(round(t.max_insert_wait_s / self.dt))):
            self.runner.step()
            if EGO_ID in self.runner.departed_ids():
                break
        else:
            raise SumoError(f"the ego could not enter within {t.max_insert_wait_s:g} s")
        return self.attach_ego()

    def attach_ego(self) -> Observation:
        """Take over the ego just inserted: its modes, its subscriptions; t = 0 starts now."""
        self.stats, self.end = EpisodeStats(), SumoEpisodeEnd()
        #: The ego's last lane change: (the step it began in, the observation then, +1 left
        #: / -1 right), for the blame of a collision in the lane it came into.
        self._change: tuple[int, Observation, int] | None = None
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
        obs = self.observe()
        self._x_start = obs.x_m
        return obs

    # -- observation ---------------------------------------------------------------------------
    def n_lanes(self, edge_id: str) -> int:
        if edge_id not in self._lanes:
            self._lanes[edge_id] = self.runner.lane_count(edge_id)
        return self._lanes[edge_id]

    def ego_x(self, ego: EgoState) -> float | None:
        """The ego's front along its route; None if it is on a lane off the route."""
        return self.route.route_x(ego.edge_id, ego.lane, ego.lane_pos_m)

    def observe(self) -> Observation:
        """The ego, its sensed neighbours (in route coordinates) and the grid."""
        ego = self.runner.ego(EGO_ID)
        if ego is None:
            raise SumoError("the ego has left the network")
        x = self.ego_x(ego)
        if x is None:
            raise SumoError(f"the ego is off its route (lane {ego.edge_id}_{ego.lane})")
        route = self.route
        scene = {}
        for v in self.runner.neighbours(EGO_ID):
            d = route.lateral_index(v.edge_id, v.lane, ego.edge_id, ego.lane)
            vx = route.route_x(v.edge_id, v.lane, v.lane_pos_m)
            if d is not None and vx is not None:  # else off the route
                scene[v.veh_id] = (v, vx - x, d)
        vehicles = [entry for entry in scene.values() if abs(entry[2]) <= 1]  # the 3 rows
        views = [
            VehicleView(GRID_EGO_LANE + d, x + rel, v.length_m, v.speed_mps)
            for v, rel, d in vehicles
        ]
        # The builder sees three lanes, the ego in the middle; the road mask alone says which
        # tiles are off the road (outer lanes, lanes that end or begin within the window).
        grid = build_grid(
            GRID_EGO_LANE,
            x,
            ego.speed_mps,
            views,
            n_lanes=GRID_LANES,
            ego_length_m=ego.length_m,
            road_mask=road_mask(route, x, ego.lane, ego.edge_id, spec=self.cfg.grid),
            spec=self.cfg.grid,
        )
        self._obs = Observation(grid, ego, x, tuple(vehicles), scene)
        return self._obs

    @property
    def last(self) -> Observation:
        if self._obs is None:
            raise RuntimeError("reset() first")
        return self._obs

    def action_mask(self) -> np.ndarray:
        """The contract's rule (:func:`agent.contract.feasible.feasible_mask`) with the route's
        lanes: a change is feasible where the target lane exists and leads along the route (on
        our freeway 0 <= lane < 3; on a junction none; see
        :func:`agent.sumo.network.lane_change_target_ok`)."""
        o = self.last
        left, right = (
            lane_change_target_ok(self.route, o.ego.edge_id, o.ego.lane, delta) for delta in (1, -1)
        )
        return feasible_mask(np.array([o.ego.speed_mps]), left, right, self.cfg)[0]

    def road(self) -> dict[str, float]:
        """What the bridge knows beyond the grid (:class:`agent.contract.road.RoadContext`):
        the lowest limit within the ego's reach (a second, then braking at the contract's
        2 m/s^2: a lower limit ahead is met at or below it) and the others' driving as RSS
        models it: a leader may brake at its emergency deceleration, a follower accelerate at
        its drivers' accel during its reaction, then brake at their deceleration."""
        o = self.last
        v = o.ego.speed_mps
        reach = v * self.cfg.step_s + v * v / (2 * MAX_BRAKE_MPS2)
        traffic = self.sumo_cfg.traffic
        return {
            "speed_limit_mps": self.route.speed_limit(o.x_m, reach),
            "others_decel_mps2": traffic.decel_mps2,
            "leaders_decel_mps2": traffic.emergency_decel_mps2,
            "others_accel_mps2": traffic.accel_mps2,
        }

    def driving_here(self) -> DrivingConfig:
        """The contract where the ego is: its desired speed capped by the lane's limit."""
        limit = self.route.speed_limit(self.last.x_m)
        if limit >= self.cfg.desired_speed_mps:
            return self.cfg
        return replace(self.cfg, desired_speed_mps=limit)

    # -- one decision step -----------------------------------------------------------------------
    def applied_action(self, action: int | None) -> int | None:
        """What :meth:`step` will do with ``action`` now: an infeasible one acts as keep; the
        supervisor's brakes always act."""
        if action is None:
            return None
        return int(applied_actions([int(action)], self.action_mask()[None])[0])

    def step(self, action: int | None) -> StepOutcome:
        """Apply ``action`` over one second (``None``: SUMO drives the ego) and score it."""
        before = self.last
        v0, lane0 = before.ego.speed_mps, before.ego.lane
        applied = self.applied_action(action)
        accel, delta = 0.0, 0
        if applied is not None:
            accel = float(step_acceleration([applied], [v0], self.cfg.step_s)[0])
            delta = int(step_lane_delta([applied])[0])
            if delta:
                self.runner.change_lane(EGO_ID, lane0 + delta, LANE_CHANGE_DURATION_S)
        cfg = self.driving_here()
        partners: list[str] = []
        route = self.route
        # Lane changes are counted in the route's lateral coordinate: crossing from A_0 onto
        # B_1 at an on-ramp is no lane change, a SUMO lane index that changes on one edge is.
        lateral = route.lateral_of(before.ego.edge_id, lane0)
        lane_changes = 0
        gone = ""
        last_x = before.x_m
        for k in range(1, self.substeps + 1):
            if accel:
                self.runner.set_speed(EGO_ID, v0 + accel * self.cfg.step_s * k / self.substeps)
            self.runner.step()
            for collider, victim in self.runner.collisions():
                if EGO_ID in (collider, victim):
                    partners.append(victim if collider == EGO_ID else collider)
            ego = self.runner.ego(EGO_ID)
            if ego is None:  # arrived at the end of its route (teleports are off)
                gone = "route_end"
                break
            x = self.ego_x(ego)
            if x is None:
                gone = "left_route"
                break
            last_x = x
            lat = route.lateral_of(ego.edge_id, ego.lane)
            if lat != lateral:
                lane_changes += 1
                lateral = lat
            # A collision does not cut the second short: it is scored on the state the second
            # ends in, as in our simulator (SUMO's --collision.action warn keeps everyone going).
        s, end = self.stats, self.end
        collided = sorted(set(partners))
        if gone:
            # The ego left its route (its end, within this second): the episode ends here; the
            # unfinished second is not scored, the metres up to the end are counted.
            end_x = route.length_m if gone == "route_end" else last_x
            end.distance_m = max(end_x - self._x_start, 0.0)
            s.lane_changes += lane_changes
            end.end = gone
            return StepOutcome(0.0, {}, False, True, applied, ())
        direction = delta or lateral - route.lateral_of(before.ego.edge_id, lane0)
        if lane_changes:  # a change began this second: its start is what blame looks at
            self._change = (s.steps, before, direction)
        after = self.observe()
        blame = None
        if collided:
            changing = bool(delta or lane_changes) or self._between_lanes(EGO_ID)
            # several in one second: the ego's fault if any is, else the first SUMO detected
            blames = [
                self._blame(p, before, after, changing, direction) for p in dict.fromkeys(partners)
            ]
            blame = next((b for b in blames if b.at_fault), blames[0])
        v = after.ego.speed_mps
        gaps = [
            abs(rel) - (veh.length_m if rel > 0 else after.ego.length_m)
            for veh, rel, d in after.vehicles
            if d == 0 and self._sensed(rel, veh.length_m)
        ]
        steps_left = self.cfg.horizon_steps - (s.steps + 1)
        if v > self.route.speed_limit(after.x_m) + SPEED_SLACK_MPS:
            end.speeding_s += 1
        terms = step_reward(
            end_gap_m=np.array([gaps or [0.0]]),
            end_gap_valid=np.array([[True] * len(gaps) or [False]]),
            collisions=np.array([float(len(collided))]),
            speed_mps=np.array([v]),
            prev_speed_mps=np.array([v0]),
            lane_changed=np.array([lane_changes > 0]),
            cfg=cfg,
        )
        reward = float(terms.total[0])
        at_fault = blame is not None and blame.at_fault
        kind = kind_code(blame.kind if blame else None)
        s.add_step(reward, bool(collided), lane_changes, v, cfg, at_fault, kind)
        if blame is not None and end.blame is None:
            end.blame = blame
        end.collided_with += collided
        end.distance_m = max(after.x_m - self._x_start, 0.0)
        terminated = bool(collided)
        truncated = not terminated and (steps_left <= 0 or after.x_m >= route.length_m)
        if terminated or truncated:
            end.end = "collision" if terminated else ("time" if steps_left <= 0 else "route_end")
        named = {k: float(val[0]) for k, val in terms._asdict().items()}
        return StepOutcome(reward, named, terminated, truncated, applied, tuple(collided))

    def _between_lanes(self, veh_id: str) -> bool:
        return abs(self.runner.lateral_offset(veh_id)) > BETWEEN_LANES_M

    def _blame(
        self,
        partner: str,
        before: Observation,
        after: Observation,
        ego_changing: bool,
        direction: int = 0,
    ) -> Blame:
        """The contract's blame of a collision with ``partner``, judged on the true scene at
        the start of the second (the subscription's, wider than the grid): where each was, how
        fast, who was between lanes, and whether the partner was there at all. Within the
        partner's response time after the ego came into its lane, on the scene the ego's
        change began in (RSS's cut-in)."""
        if not ego_changing and self._change is not None:
            began, start, change_direction = self._change
            seen = start.scene.get(partner)
            within = (self.stats.steps - began) * self.cfg.step_s < RSS.other_response_s
            if within and seen is not None and seen[2] == change_direction:
                ego_changing, before, direction = True, start, change_direction
        seen = before.scene.get(partner)
        if seen is None:  # inserted since the last decision, or beyond the subscription
            # the lane was free where the ego went when it began any change of this second
            speed = before.ego.speed_mps
            scene = CollisionScene(math.inf, True, speed, 0.0, ego_changing, False, True)
            return classify(scene)
        veh, rel, d = seen
        now = after.scene.get(partner)  # where the second left it
        lane_now = None if now is None else self.route.lateral_of(now[0].edge_id, now[0].lane)
        lane_then = self.route.lateral_of(veh.edge_id, veh.lane)
        other_changing = lane_now != lane_then or self._between_lanes(partner)
        if ego_changing and direction and d not in (0, direction):
            # it was in neither lane of the ego's change: it came into the lane the ego went
            # to (two changing into one lane); the gap the ego changed into was free of it
            ego_changing, other_changing = False, True
        ahead = rel > 0
        gap = rel - veh.length_m if ahead else -rel - before.ego.length_m
        scene = CollisionScene(
            gap,
            ahead,
            before.ego.speed_mps,
            veh.speed_mps,
            ego_changing,
            other_changing,
            # when the ego changes: in the lane it goes to (the direction unknown: not in its own)
            other_in_new_lane=d == direction if direction else d != 0,
        )
        return classify(scene)

    def _sensed(self, rel_m: float, length_m: float) -> bool:
        g = self.cfg.grid
        return bool(in_window(rel_m, length_m, g.ahead_m, g.behind_m))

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
                "action": None if action is None else SUPERVISOR_ACTION_NAMES[action],
            },
            "vehicles": [
                {
                    "id": v.veh_id,
                    "x": o.x_m + rel,
                    "lane": v.lane,
                    "v": v.speed_mps,
                    "length": v.length_m,
                }
                for v, rel, _ in o.vehicles
                if self._sensed(rel, v.length_m)
            ],
        }
