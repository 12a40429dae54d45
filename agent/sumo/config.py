"""Typed configuration of the SUMO experiments (paper, "Second set of experiments").

Every number the SUMO scenarios depend on lives here, in frozen dataclasses, so the scenario
files, the bridge, the batch runner and ``freeway/Sumo-v0`` cannot drift apart. ``docs/sumo.md``
explains each choice.
"""

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from enum import StrEnum
from pathlib import Path

from agent.contract.policies import PolicyName

#: Folder of the committed scenario (plain XML, generated network, vTypes, routes, .sumocfg)
#: and its network, our freeway.
SCENARIO_DIR = Path(__file__).resolve().parent.parent.parent / "sumo_scenarios"
DEFAULT_NET = SCENARIO_DIR / "freeway.net.xml"

#: Options of ours that the bridge's measurements depend on: a user's SUMO options may not set
#: them (the files, seed and collision output are the episode's; ``--lanechange.duration`` is
#: the contract's step, or 0 with ``--instant-lane-changes``).
RESERVED_OPTIONS = frozenset(
    "-n --net-file -r --route-files -a --additional-files -c --configuration-file --seed "
    "--step-length --step-method.ballistic --collision.action --collision.mingap-factor "
    "--collision-output --lanechange.duration --lateral-resolution --remote-port "
    "--collision.check-junctions --time-to-teleport --no-step-log --no-warnings "
    "--duration-log.disable".split()
)


def check_sumo_options(options: Sequence[str]) -> tuple[str, ...]:
    """A user's extra SUMO options, refused (ValueError naming it) where one is ours to set."""
    out = tuple(str(o) for o in options)
    for option in out:
        name = option.split("=", 1)[0]
        if name in RESERVED_OPTIONS:
            hint = " (--instant-lane-changes: the paper's instantaneous changes)"
            raise ValueError(
                f"the SUMO option {name} is the bridge's to set"
                f"{hint if name == '--lanechange.duration' else ''}; reserved: "
                f"{', '.join(sorted(RESERVED_OPTIONS))}"
            )
    return out


class SumoMode(StrEnum):
    """How we talk to SUMO."""

    #: SUMO as a library inside this process: fastest, one simulation per process, no GUI.
    LIBSUMO = "libsumo"
    #: ``sumo`` (or ``sumo-gui``) started as its own process, spoken to over a TraCI socket.
    TRACI = "traci"
    #: A SUMO someone else started with ``--remote-port P``; we connect and reload it.
    ATTACH = "attach"


class EgoDriver(StrEnum):
    """Who drives the ego: the bridge (a policy's actions) or one of SUMO's own models."""

    POLICY = "policy"
    #: SUMO's default car-following and lane-change models, desired speed 21 m/s.
    SUMO_DEFAULT = PolicyName.SUMO_DEFAULT.value
    #: Like a manual vehicle (safe car following) and no lane changes at all (Table 3 shows 0.0).
    SUMO_MANUAL = PolicyName.SUMO_MANUAL.value


@dataclass(frozen=True)
class RoadConfig:
    """The 3-lane straight freeway of ``sumo_scenarios/`` (plain XML -> netconvert)."""

    edge_id: str = "road"
    n_lanes: int = 3
    #: Ego departs at 0 and drives at most 25 m/s * 60 s = 1500 m, senses 100 m ahead: 2000 m
    #: leaves 400 m to spare, so the road's end never shows in the grid.
    length_m: float = 2000.0
    #: The lanes' limit sits above every desired speed; desired speeds are the vTypes' maxSpeed.
    speed_limit_mps: float = 33.33
    lane_width_m: float = 3.2


@dataclass(frozen=True)
class SumoTraffic:
    """Manual traffic: fast and slow drivers, all of SUMO's safety on, 600 veh/lane/h.

    What SUMO's traffic shares in meaning with our simulator's (:class:`agent.sim.scenario.
    TrafficConfig`) is not repeated here: every vehicle is the contract's ``vehicle_length_m``
    long and keeps the contract's ``delta0_m`` as its minGap (``DrivingConfig``), so SUMO's
    collision check (gap < minGap, ``--collision.mingap-factor 1``) is the contract's
    f(delta) > 1."""

    fast_speed_mps: float = 25.0
    slow_speed_mps: float = 18.0
    #: Share of fast drivers among the manual vehicles (the paper gives no figure; see docs).
    fast_fraction: float = 0.1
    sigma: float = 0.0
    flow_veh_per_lane_h: float = 600.0
    accel_mps2: float = 2.6
    decel_mps2: float = 4.5
    #: Their emergency brake: SUMO's default emergencyDecel of vClass passenger, which our
    #: vTypes leave as it is (sumo.dlr.de/docs/Vehicle_Type_Parameter_Defaults.html).
    emergency_decel_mps2: float = 9.0
    #: -1 disables strategic and cooperative lane changes entirely in LC2013 (SUMO 1.28);
    #: 0 would still allow them (lookahead 0 / changes that gain speed). Speed gain and keep-right
    #: stay at their defaults: the paper only forbids cooperative and strategic changes.
    lc_strategic: float = -1.0
    lc_cooperative: float = -1.0
    #: Manual drivers (and SUMO's egos) decide once per this many seconds, as with SUMO's
    #: default 1 s step: Krauss' dawdling (sigma) scales with the decision interval, so this
    #: keeps sigma 0.5 as strong as the paper's while the simulation itself runs at 0.1 s.
    action_step_s: float = 1.0

    def __post_init__(self) -> None:
        if not 0.0 <= self.fast_fraction <= 1.0:
            raise ValueError(f"fast_fraction must be in [0, 1], got {self.fast_fraction}")
        if not 0.0 <= self.sigma <= 1.0:
            raise ValueError(f"sigma must be in [0, 1], got {self.sigma}")
        if not 0.0 < self.slow_speed_mps <= self.fast_speed_mps:
            raise ValueError("need 0 < slow_speed_mps <= fast_speed_mps")


@dataclass(frozen=True)
class EpisodeTiming:
    """When the ego appears and when its 60 decisions start."""

    #: Simulation step (s): the bridge applies an action as 10 speed set-points per second.
    step_length_s: float = 0.1
    #: Traffic runs alone this long, so the first ~500 m of road carry steady traffic.
    warmup_s: float = 30.0
    #: The ego enters at the start of the road (like the 10th vehicle of our simulator) at
    #: this speed, its desired speed; SUMO delays the entry until that is safe.
    ego_depart_speed_mps: float = 21.0
    #: Give up (a failed episode) if the ego could not enter within this long after warm-up.
    max_insert_wait_s: float = 30.0

    @property
    def substeps(self) -> int:
        return int(round(1.0 / self.step_length_s))


@dataclass(frozen=True)
class SumoConfig:
    """Everything one SUMO scenario family needs; a condition of Table 3 varies ``traffic``."""

    road: RoadConfig = field(default_factory=RoadConfig)
    traffic: SumoTraffic = field(default_factory=SumoTraffic)
    timing: EpisodeTiming = field(default_factory=EpisodeTiming)
    #: Network file; ``None`` is our freeway in ``sumo_scenarios/``.
    net_file: Path | None = None
    #: The paper's SUMO: every lane change (the ego's and the manual drivers') is instantaneous.
    #: By default (False) every vehicle's change is SUMO's own continuous lane change, lasting
    #: the contract's step (``--lanechange.duration``): a changing car is in both lanes for that
    #: second, SUMO's drivers and insertions respect it there, and SUMO detects its collisions.
    instant_lane_changes: bool = False
    #: The user's own SUMO options, appended to every episode's command line; SUMO refuses an
    #: option given twice, so those the bridge sets are refused (``RESERVED_OPTIONS``).
    sumo_options: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "sumo_options", check_sumo_options(self.sumo_options))

    def for_condition(
        self, slow_speed_mps: float, sigma: float, net_file: Path | None = None
    ) -> "SumoConfig":
        """These settings with a condition's traffic (Table 3's row), on ``net_file`` if given:
        the one place a condition becomes SUMO's settings."""
        traffic = replace(self.traffic, slow_speed_mps=slow_speed_mps, sigma=sigma)
        return replace(self, traffic=traffic, net_file=net_file or self.net_file)

    @property
    def lane_changes_counted(self) -> str:
        """How a run's lane changes happened, as its run.json and summary say."""
        return "instant (the paper's)" if self.instant_lane_changes else "continuous (SUMO, 1 step)"


@dataclass(frozen=True)
class RunnerConfig:
    """How one worker runs SUMO."""

    mode: SumoMode = SumoMode.LIBSUMO
    port: int | None = None
    gui: bool = False
    #: TraCI command trace (traci mode only): the bridge's best debugging aid.
    trace_file: Path | None = None
    #: Attach mode: a folder that this process and the SUMO at ``port`` see under the same path
    #: (a volume both containers mount). Every file SUMO is told to read or write lies in it;
    #: None: SUMO sees this process's files (the same machine, the same temp folder).
    shared_dir: Path | None = None
