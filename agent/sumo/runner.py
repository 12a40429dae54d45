"""The one module that talks to SUMO (libsumo or TraCI); everything else calls this facade.

Why a facade: libsumo and a TraCI connection share one API, but differ in how they start (a
library call vs. a process and a socket), how many simulations a process may hold (libsumo: one)
and what they raise when SUMO dies. Keeping that here lets the bridge, the gymnasium env and the
batch runner stay free of ``traci``/``libsumo`` imports and SUMO's camelCase.

One :class:`SumoRunner` is one SUMO, reused for many episodes with ``load``: reloading a
scenario is much cheaper than starting SUMO again.
"""

import contextlib
import io
import itertools
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import sumolib
import traci
import traci.constants as tc

from agent.contract.errors import UsageError
from agent.sumo.config import RunnerConfig, SumoMode, check_sumo_options

#: Variables of the ego read each step through a plain subscription.
EGO_VARS = (
    tc.VAR_POSITION,
    tc.VAR_ANGLE,
    tc.VAR_LANE_INDEX,
    tc.VAR_SPEED,
    tc.VAR_LENGTH,
    tc.VAR_DISTANCE,
    tc.VAR_LANEPOSITION,
    tc.VAR_ROAD_ID,
)
#: Variables of the ego's neighbours read through the context subscription; edge and lane
#: position place them in the ego's route coordinates (:mod:`agent.sumo.network`).
CONTEXT_VARS = (
    tc.VAR_POSITION,
    tc.VAR_LANE_INDEX,
    tc.VAR_SPEED,
    tc.VAR_LENGTH,
    tc.VAR_ROAD_ID,
    tc.VAR_LANEPOSITION,
)
#: Lane offsets of the context subscription. Two, not one: where lanes are added or dropped
#: (an on-ramp, a lane drop) SUMO's offset on the next edge is not the route's lateral offset;
#: the bridge maps every lane to the route's lateral coordinate and keeps only ego +-1.
CONTEXT_LANES = (-2, -1, 0, 1, 2)

_labels = itertools.count()
_libsumo_in_use = False


class SumoError(RuntimeError):
    """SUMO refused a command or died; ``fatal`` means the simulation is gone."""

    def __init__(self, message: str, fatal: bool = False):
        super().__init__(message)
        self.fatal = fatal


@dataclass(frozen=True)
class VehicleState:
    """One vehicle as SUMO reports it (x, y = front bumper centre)."""

    veh_id: str
    x: float
    y: float
    lane: int
    speed_mps: float
    length_m: float
    edge_id: str = ""
    lane_pos_m: float = 0.0


@dataclass(frozen=True)
class EgoState:
    veh_id: str
    x: float
    y: float
    angle_deg: float
    lane: int
    speed_mps: float
    length_m: float
    odometer_m: float
    lane_pos_m: float
    edge_id: str


def display_available() -> bool:
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


#: What sumo-gui needs to run without a click and end with the run.
GUI_ARGS = ["--start", "--quit-on-end"]
#: Seconds (one try a second) to find a SUMO to attach to before giving up.
ATTACH_RETRIES = 10


class SumoRunner:
    """One SUMO simulation, started once and reloaded per episode.

    :param cfg: mode (libsumo in-process, traci = own process, attach = someone else's
        ``sumo --remote-port``), port, GUI.
    """

    def __init__(self, cfg: RunnerConfig | None = None):
        self.cfg = cfg = cfg or RunnerConfig()
        if cfg.gui and cfg.mode is SumoMode.LIBSUMO:
            raise SumoError("sumo-gui needs --sumo-mode traci (libsumo has no GUI)")
        if cfg.gui and not display_available():
            raise SumoError("--gui needs a display (DISPLAY or WAYLAND_DISPLAY is not set)")
        if cfg.mode is SumoMode.ATTACH and cfg.port is None:
            raise SumoError("attach mode needs a port (--sumo-port)")
        if cfg.shared_dir is not None and cfg.mode is not SumoMode.ATTACH:
            raise SumoError("a folder shared with SUMO is for attach mode (--sumo-port)")
        self._sim: Any = None
        self._label = f"freeway-{os.getpid()}-{next(_labels)}"
        self.loads = 0
        self.command: list[str] = []

    # -- life cycle ----------------------------------------------------------------------------
    @property
    def running(self) -> bool:
        return self._sim is not None

    def binary(self) -> str:
        return sumolib.checkBinary("sumo-gui" if self.cfg.gui else "sumo")

    def load(self, args: Sequence[str]) -> None:
        """Start SUMO with ``args`` (first call) or reload it with them (every later call)."""
        args = list(args)
        shared = self.cfg.shared_dir
        outside = files_outside(args, shared) if shared is not None else []
        if outside:  # a bug of ours: that SUMO could not open them
            raise ValueError(
                f"the SUMO at port {self.cfg.port} sees only {shared} of this process's files, "
                f"not {', '.join(outside)}"
            )
        if self.cfg.gui:  # sumo-gui runs by itself (TraCI waits for its play button otherwise)
            args += GUI_ARGS  # and closes with us (traci.close waits for the window otherwise)
        #: The SUMO command line this episode ran, as the records name it: files by their
        #: names (a run's scratch folder is its own), so that the same episode reads the same.
        self.command = [Path(self.binary()).name, *_named(args)]
        try:
            if self._sim is None:
                self._start(args)
            else:
                self._sim.load(args)
        except (traci.TraCIException, traci.FatalTraCIError) as exc:
            self._drop()
            raise SumoError(f"SUMO could not load the scenario: {exc}", fatal=True) from exc
        except Exception as exc:  # libsumo raises its own exception types
            if _is_libsumo_error(exc):
                raise SumoError(f"SUMO could not load the scenario: {exc}", fatal=True) from exc
            raise
        self.loads += 1

    def _start(self, args: list[str]) -> None:
        global _libsumo_in_use
        if self.cfg.mode is SumoMode.LIBSUMO:
            if _libsumo_in_use:
                raise SumoError(
                    "libsumo holds one simulation per process; use --sumo-mode traci "
                    "or one process per environment"
                )
            import libsumo

            libsumo.start([self.binary(), *args])
            _libsumo_in_use = True
            self._sim = libsumo
        elif self.cfg.mode is SumoMode.TRACI:
            trace = str(self.cfg.trace_file) if self.cfg.trace_file else None
            try:
                with contextlib.redirect_stdout(io.StringIO()):  # traci prints every retry
                    traci.start([self.binary(), *args], label=self._label, traceFile=trace)
            except (traci.TraCIException, traci.FatalTraCIError, OSError) as exc:
                if self.cfg.gui:  # no retry helps a display that does not answer
                    display = os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
                    raise UsageError(
                        f"sumo-gui could not start on display {display}: {exc}"
                    ) from None
                raise
            self._sim = traci.getConnection(self._label)
        else:
            port = int(self.cfg.port)
            try:
                with contextlib.redirect_stdout(io.StringIO()):  # traci prints every retry
                    self._sim = traci.connect(
                        port=port, numRetries=ATTACH_RETRIES, label=self._label
                    )
            except (traci.FatalTraCIError, OSError):
                raise UsageError(
                    f"no SUMO answered on port {port} within {ATTACH_RETRIES} s; start one "
                    f"with `sumo -c FILE.sumocfg --remote-port {port}` or drop --sumo-port"
                ) from None
            self._sim.load(args)

    def close(self) -> None:
        """End the simulation (flushes SUMO's output files); safe to call twice."""
        if self._sim is None:
            return
        try:
            self._sim.close()
        except Exception:  # a dead SUMO cannot be closed more
            pass
        self._drop()

    def _drop(self) -> None:
        global _libsumo_in_use
        if self._sim is not None and self.cfg.mode is SumoMode.LIBSUMO:
            _libsumo_in_use = False
        self._sim = None

    def __enter__(self) -> "SumoRunner":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- commands ------------------------------------------------------------------------------
    def _call(self, fn, *args):
        try:
            return fn(*args)
        except traci.FatalTraCIError as exc:
            self._drop()
            raise SumoError(f"SUMO died: {exc}", fatal=True) from exc
        except traci.TraCIException as exc:
            raise SumoError(str(exc)) from exc
        except Exception as exc:
            if _is_libsumo_error(exc):
                raise SumoError(str(exc)) from exc
            raise

    @property
    def sim(self) -> Any:
        if self._sim is None:
            raise SumoError("SUMO is not running", fatal=True)
        return self._sim

    def step(self) -> None:
        self._call(self.sim.simulationStep)

    def time_s(self) -> float:
        return float(self._call(self.sim.simulation.getTime))

    def departed_ids(self) -> tuple[str, ...]:
        return tuple(self._call(self.sim.simulation.getDepartedIDList))

    def add_route(self, route_id: str, edges: Sequence[str]) -> None:
        self._call(self.sim.route.add, route_id, list(edges))

    def collisions(self) -> list[tuple[str, str]]:
        """(collider, victim) of every collision SUMO detected in the last step."""
        return [(c.collider, c.victim) for c in self._call(self.sim.simulation.getCollisions)]

    def lane_count(self, edge_id: str) -> int:
        return int(self._call(self.sim.edge.getLaneNumber, edge_id))

    def add_vehicle(
        self,
        veh_id: str,
        route_id: str,
        type_id: str,
        lane: int,
        depart_speed_mps: float,
        depart_pos: str = "base",
    ) -> None:
        """Insert now; ``depart_pos`` "base" puts the rear bumper at the start of the route."""
        self._call(
            lambda: self.sim.vehicle.add(
                veh_id,
                route_id,
                typeID=type_id,
                depart="now",
                departLane=str(lane),
                departPos=depart_pos,
                departSpeed=f"{depart_speed_mps:g}",
            )
        )

    def set_speed_mode(self, veh_id: str, mode: int) -> None:
        self._call(self.sim.vehicle.setSpeedMode, veh_id, mode)

    def set_lane_change_mode(self, veh_id: str, mode: int) -> None:
        self._call(self.sim.vehicle.setLaneChangeMode, veh_id, mode)

    def set_speed(self, veh_id: str, speed_mps: float) -> None:
        self._call(self.sim.vehicle.setSpeed, veh_id, float(speed_mps))

    def change_lane(self, veh_id: str, lane: int, duration_s: float) -> None:
        self._call(self.sim.vehicle.changeLane, veh_id, int(lane), float(duration_s))

    def lateral_offset(self, veh_id: str) -> float:
        """How far (m) a vehicle is off its lane's centre: non-zero while it changes lanes
        (SUMO's continuous lane change), the sign telling which way."""
        return float(self._call(self.sim.vehicle.getLateralLanePosition, veh_id))

    def follow(self, veh_id: str) -> None:
        """Keep sumo-gui's view on a vehicle (gui only)."""
        self._call(self.sim.gui.trackVehicle, "View #0", veh_id)

    def move_to(self, veh_id: str, lane_id: str, pos_m: float) -> None:
        """Place a vehicle (tests build hand-made scenes with this)."""
        self._call(self.sim.vehicle.moveTo, veh_id, lane_id, float(pos_m))

    # -- observation ---------------------------------------------------------------------------
    def subscribe_ego(self, veh_id: str, upstream_m: float, downstream_m: float) -> None:
        """Ego variables, plus a context subscription: lanes -2..+2, upstream/downstream."""
        v = self.sim.vehicle
        self._call(v.subscribe, veh_id, EGO_VARS)
        reach = max(upstream_m, downstream_m)
        self._call(v.subscribeContext, veh_id, tc.CMD_GET_VEHICLE_VARIABLE, reach, CONTEXT_VARS)
        self._call(
            lambda: v.addSubscriptionFilterLanes(
                list(CONTEXT_LANES),
                noOpposite=True,
                downstreamDist=downstream_m,
                upstreamDist=upstream_m,
            )
        )

    def ego(self, veh_id: str) -> EgoState | None:
        """The ego's subscribed state, ``None`` once it has left the network."""
        r = self._call(self.sim.vehicle.getSubscriptionResults, veh_id)
        if not r:
            return None
        x, y = r[tc.VAR_POSITION]
        return EgoState(
            veh_id=veh_id,
            x=x,
            y=y,
            angle_deg=r[tc.VAR_ANGLE],
            lane=r[tc.VAR_LANE_INDEX],
            speed_mps=r[tc.VAR_SPEED],
            length_m=r[tc.VAR_LENGTH],
            odometer_m=r[tc.VAR_DISTANCE],
            lane_pos_m=r[tc.VAR_LANEPOSITION],
            edge_id=r[tc.VAR_ROAD_ID],
        )

    def neighbours(self, veh_id: str) -> list[VehicleState]:
        """Vehicles of the context subscription, the ego excluded, sorted by id (determinism)."""
        r = self._call(self.sim.vehicle.getContextSubscriptionResults, veh_id) or {}
        out = []
        for vid in sorted(r):
            if vid == veh_id:
                continue
            d = r[vid]
            x, y = d[tc.VAR_POSITION]
            out.append(
                VehicleState(
                    vid,
                    x,
                    y,
                    d[tc.VAR_LANE_INDEX],
                    d[tc.VAR_SPEED],
                    d[tc.VAR_LENGTH],
                    d[tc.VAR_ROAD_ID],
                    d[tc.VAR_LANEPOSITION],
                )
            )
        return out


def _is_libsumo_error(exc: BaseException) -> bool:
    return type(exc).__module__.startswith("libsumo") or "TraCIException" in type(exc).__name__


#: SUMO options whose value names files (the input files' values are comma-separated lists).
FILE_OPTIONS = frozenset(
    "-c -n -r -a --net-file --route-files --additional-files --collision-output".split()
)


def files_outside(args: Sequence[str], folder: Path) -> list[str]:
    """The files that SUMO's command line ``args`` names and that do not lie in ``folder``."""
    root = Path(folder).resolve()
    return [
        name
        for option, value in zip(args, args[1:], strict=False)
        if option in FILE_OPTIONS
        for name in value.split(",")
        if not Path(name).resolve().is_relative_to(root)
    ]


def _named(args: Sequence[str]) -> list[str]:
    """``args`` with the values of :data:`FILE_OPTIONS` cut to their files' names."""
    out = list(args)
    for i in range(1, len(out)):
        if out[i - 1] in FILE_OPTIONS:
            out[i] = ",".join(Path(name).name for name in out[i].split(","))
    return out


def sumo_args(
    net: Path,
    routes: Path,
    additional: Path,
    seed: int,
    step_length_s: float,
    collision_output: Path | None,
    lane_change_s: float = 1.0,
    extra: Sequence[str] = (),
) -> list[str]:
    """The SUMO command line of one episode, as an explicit list (sumo-rl's habit).

    - ``--step-method.ballistic``: positions advance with the mean of old and new speed, so the
      bridge's linear speed ramps give exactly x0 + v0 t + a t^2 / 2, as in our simulator.
    - ``--collision.action warn`` keeps the vehicles where they are (the episode ends anyway);
      ``--collision.mingap-factor 1`` counts any gap below minGap (= delta0) as a collision.
    - ``--time-to-teleport -1``: no vehicle jumps away from a jam behind the ego.
    - ``--lanechange.duration`` (``lane_change_s``; 0: the paper's instantaneous changes):
      SUMO's own continuous lane change for every vehicle. A car changing lanes is in both for
      that long; SUMO's drivers and insertions respect it there and SUMO detects its collisions.
    - ``extra``: the user's own options (:func:`check_sumo_options`), last.
    """
    args = [
        "-n",
        str(net),
        "-r",
        str(routes),
        "-a",
        str(additional),
        "--seed",
        str(seed),
        "--step-length",
        f"{step_length_s:g}",
        "--step-method.ballistic",
        "true",
        "--collision.action",
        "warn",
        "--collision.mingap-factor",
        "1",
        "--collision.check-junctions",
        "false",
        "--time-to-teleport",
        "-1",
        "--no-step-log",
        "true",
        "--no-warnings",
        "true",
        "--duration-log.disable",
        "true",
    ]
    if lane_change_s > 0:
        args += ["--lanechange.duration", f"{lane_change_s:g}"]
    if collision_output is not None:
        args += ["--collision-output", str(collision_output)]
    return args + list(check_sumo_options(extra))
