"""SUMO scenario files, generated from :mod:`agent.sumo.config` rather than hand-copied.

The committed files in ``sumo_scenarios/`` are one output of these functions (slow 18 m/s,
sigma 0); every Table 3 condition writes its own variant into a scratch folder. A test
regenerates the committed files and compares them, so they can never go stale.
"""

import shutil
import subprocess
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import sumolib

from agent.contract import DrivingConfig
from agent.sumo.config import (
    DEFAULT_NET,
    SCENARIO_DIR,
    EgoDriver,
    EpisodeTiming,
    RoadConfig,
    SumoConfig,
    SumoTraffic,
)
from agent.sumo.network import (
    NetworkError,
    Route,
    check_routes_file,
    choose_route,
    lane_continues,
    load_network,
    passenger_lanes,
)

#: The contract as every manual driver keeps it (a learner may widen only its own ego's delta0).
CONTRACT = DrivingConfig()

#: Route id of the main road; the flows and the ego use it.
ROUTE_ID = "main"
MANUAL_DIST_ID = "manual"
#: The ego's vehicle type, by who drives it.
EGO_TYPES = {
    EgoDriver.POLICY: "ego_policy",
    EgoDriver.SUMO_DEFAULT: "ego_default",
    EgoDriver.SUMO_MANUAL: "ego_manual",
}
#: Route id of the ego when the traffic comes from the user's ``--routes`` file (added over TraCI,
#: so the user's file may define any routes of its own, ``main`` included).
EGO_ROUTE_ID = "freeway_ego_route"
#: Ids a user's routes file must not define, by element: ours would clash when SUMO loads both.
#: (Referencing our vTypes, e.g. ``type="slow"``, is fine: then --slow-speed/--sigma apply.)
_TYPE_IDS = frozenset({MANUAL_DIST_ID, "fast", "slow", *EGO_TYPES.values()})
RESERVED_IDS = {
    "vType": _TYPE_IDS,
    "vTypeDistribution": _TYPE_IDS,
    "route": frozenset({EGO_ROUTE_ID}),
    "vehicle": frozenset({"ego"}),
    "flow": frozenset({"ego"}),
    "trip": frozenset({"ego"}),
}


@dataclass(frozen=True)
class NetworkInfo:
    """The road a scenario runs on: the network, the route's first edge and entry lanes, its length.

    ``n_lanes`` (the entry lanes) is what episode specs and results count lanes by.
    """

    path: Path
    edge_id: str
    n_lanes: int
    length_m: float


# -- the plain network -----------------------------------------------------------------------
def nodes_xml(road: RoadConfig) -> str:
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        "<nodes>\n"
        '    <node id="start" x="0.00" y="0.00" type="priority"/>\n'
        f'    <node id="end" x="{road.length_m:.2f}" y="0.00" type="priority"/>\n'
        "</nodes>\n"
    )


def edges_xml(road: RoadConfig) -> str:
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        "<edges>\n"
        f'    <edge id="{road.edge_id}" from="start" to="end" numLanes="{road.n_lanes}" '
        f'speed="{road.speed_limit_mps:.2f}" width="{road.lane_width_m:.2f}"/>\n'
        "</edges>\n"
    )


def build_network(out_dir: Path, road: RoadConfig | None = None, stem: str = "freeway") -> Path:
    """Write the plain node/edge files and run netconvert on them; returns the .net.xml."""
    road = road or RoadConfig()
    out_dir.mkdir(parents=True, exist_ok=True)
    nod, edg, net = (out_dir / f"{stem}{ext}" for ext in (".nod.xml", ".edg.xml", ".net.xml"))
    nod.write_text(nodes_xml(road))
    edg.write_text(edges_xml(road))
    cmd = [
        sumolib.checkBinary("netconvert"),
        "--node-files",
        nod.name,
        "--edge-files",
        edg.name,
        "--output-file",
        net.name,
        "--no-turnarounds",
        "true",
        "--offset.disable-normalization",
        "true",
        "--no-warnings",
        "true",
    ]
    subprocess.run(cmd, cwd=out_dir, check=True, capture_output=True, text=True)
    return net


def strip_generated_header(text: str) -> str:
    """The network without netconvert's comment header (it carries the date and the paths)."""
    start = text.find("<net ")
    return text[start:] if start >= 0 else text


# -- vehicle types and demand ------------------------------------------------------------------
def _vtype(
    type_id: str,
    traffic: SumoTraffic,
    max_speed: float,
    sigma: float,
    lc: bool,
    probability: float | None = None,
    color: str = "1,1,0",
    sumo_driven: bool = True,
    min_gap_m: float = CONTRACT.delta0_m,
) -> str:
    """One passenger vType, the contract's length; ``lc=False`` switches off strategic and
    cooperative changes. Its minGap is the contract's delta0 but for a learner's widened one."""
    attrs = {
        "id": type_id,
        "vClass": "passenger",
        "length": f"{CONTRACT.vehicle_length_m:g}",
        "minGap": f"{min_gap_m:g}",
        "accel": f"{traffic.accel_mps2:g}",
        "decel": f"{traffic.decel_mps2:g}",
        "sigma": f"{sigma:g}",
        "maxSpeed": f"{max_speed:g}",
        "speedFactor": "1",
        "speedDev": "0",
        "color": color,
    }
    if sumo_driven:
        attrs["actionStepLength"] = f"{traffic.action_step_s:g}"
    if not lc:
        attrs["lcStrategic"] = f"{traffic.lc_strategic:g}"
        attrs["lcCooperative"] = f"{traffic.lc_cooperative:g}"
    if probability is not None:
        attrs["probability"] = f"{probability:g}"
    return "<vType " + " ".join(f'{k}="{v}"' for k, v in attrs.items()) + "/>"


def vtypes_xml(traffic: SumoTraffic, driving: DrivingConfig | None = None) -> str:
    """Manual drivers (fast/slow distribution) and the three ego types of Table 3."""
    driving = driving or DrivingConfig()
    s, vd = traffic.sigma, driving.desired_speed_mps
    fast = _vtype("fast", traffic, traffic.fast_speed_mps, s, False, traffic.fast_fraction)
    slow = _vtype(
        "slow",
        traffic,
        traffic.slow_speed_mps,
        s,
        False,
        1 - traffic.fast_fraction,
        color="0,0.6,1",
    )
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        "<additional>",
        f'    <vTypeDistribution id="{MANUAL_DIST_ID}">',
        f"        {fast}",
        f"        {slow}",
        "    </vTypeDistribution>",
        # The bridge sets the policy ego's speed itself; maxSpeed only caps it at v_max. SUMO
        # flags a collision when a follower's gap falls below the follower's own minGap, so
        # the policy ego's is delta0: the contract's 2 m, or more where training asks for a
        # margin (LearnerConfig.crash_margin_m).
        "    "
        + _vtype(
            EGO_TYPES[EgoDriver.POLICY],
            traffic,
            driving.max_speed_mps,
            0.0,
            False,
            None,
            "1,0,0",
            sumo_driven=False,
            min_gap_m=driving.delta0_m,
        ),
        "    " + _vtype(EGO_TYPES[EgoDriver.SUMO_DEFAULT], traffic, vd, s, True, None, "1,0,1"),
        "    " + _vtype(EGO_TYPES[EgoDriver.SUMO_MANUAL], traffic, vd, s, False, None, "1,0.5,0"),
        "</additional>",
    ]
    return "\n".join(lines) + "\n"


def routes_xml(
    edges: str | Sequence[str],
    lanes: int | Sequence[int],
    traffic: SumoTraffic,
    timing: EpisodeTiming,
) -> str:
    """One random flow per entry lane (Bernoulli each second, seeded by SUMO's --seed).

    ``edges``: the route (one edge id, or the ego's route on any network); ``lanes``: the entry
    lanes of its first edge (a count means 0..n-1). On any network this is the demand model
    Table 3 was calibrated with on our freeway, along the ego's own route.
    """
    edge_ids = edges if isinstance(edges, str) else " ".join(edges)
    entry = range(lanes) if isinstance(lanes, int) else list(lanes)
    p = traffic.flow_veh_per_lane_h / 3600.0
    end = timing.warmup_s + timing.max_insert_wait_s + 60.0 + 30.0
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        "<routes>",
        f'    <route id="{ROUTE_ID}" edges="{edge_ids}"/>',
    ]
    for lane in entry if p > 0 else ():
        lines.append(
            f'    <flow id="m{lane}" type="{MANUAL_DIST_ID}" route="{ROUTE_ID}" begin="0" '
            f'end="{end:g}" probability="{p:.6f}" departLane="{lane}" departPos="base" '
            'departSpeed="max"/>'
        )
    lines.append("</routes>")
    return "\n".join(lines) + "\n"


def sumocfg_xml(net: str, routes: str, additional: str, timing: EpisodeTiming) -> str:
    """A stand-alone configuration (``sumo -c``) of the committed scenario, for a human to run."""
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        "<configuration>\n"
        "    <input>\n"
        f'        <net-file value="{net}"/>\n'
        f'        <route-files value="{routes}"/>\n'
        f'        <additional-files value="{additional}"/>\n'
        "    </input>\n"
        "    <time>\n"
        '        <begin value="0"/>\n'
        f'        <end value="{timing.warmup_s + 60:g}"/>\n'
        f'        <step-length value="{timing.step_length_s:g}"/>\n'
        "    </time>\n"
        "    <processing>\n"
        '        <step-method.ballistic value="true"/>\n'
        '        <collision.action value="warn"/>\n'
        '        <collision.mingap-factor value="1"/>\n'
        '        <time-to-teleport value="-1"/>\n'
        "    </processing>\n"
        "</configuration>\n"
    )


@dataclass(frozen=True)
class ScenarioFiles:
    """The files one condition runs on, and the ego's route through the network."""

    net: Path
    additional: Path
    routes: Path
    #: ``edge_id``: the route's first edge; ``n_lanes``: its entry lanes; ``length_m``: the route's.
    road: NetworkInfo
    #: The ego's route and its coordinates (:mod:`agent.sumo.network`).
    route: Route
    #: Lanes of the first route edge the ego may enter on (those leading along the route).
    entry_lanes: tuple[int, ...]
    #: ``ROUTE_ID`` (defined in our generated routes) or ``EGO_ROUTE_ID`` (added over TraCI).
    ego_route_id: str = ROUTE_ID
    #: Speed limit of the first route edge: the ego departs at most this fast (SUMO refuses a
    #: departure speed above the limit; our freeway's 33.33 m/s leaves the 21 m/s untouched).
    entry_speed_limit_mps: float = float("inf")


def check_user_routes(net, path: Path) -> None:
    """A user's routes file: readable, known edges only, and none of our ids redefined."""
    check_routes_file(net, path)
    for el in ET.parse(path).iter():
        ident = el.get("id")
        if ident in RESERVED_IDS.get(el.tag, ()):
            raise NetworkError(
                f"{path}: <{el.tag} id={ident!r}> clashes with an id the product defines "
                f"for the ego or its vTypes; rename it"
            )


def write_variant(
    out_dir: Path,
    cfg: SumoConfig,
    driving: DrivingConfig | None = None,
    route_edges: Sequence[str] | None = None,
    routes_file: Path | None = None,
    self_contained: bool = False,
) -> ScenarioFiles:
    """vTypes and routes of one condition for ``cfg.net_file`` (default: our freeway).

    The ego's route is ``route_edges`` (checked) or the network's longest multi-lane route; the
    traffic is the user's ``routes_file`` as it is, or one Bernoulli flow per entry lane along the
    ego's route (on our one-edge freeway exactly the committed ``routes.rou.xml``).
    ``self_contained`` copies the network and the user's routes file into ``out_dir`` too, so
    that every file SUMO reads lies there (a folder shared with a SUMO elsewhere).
    Raises :class:`NetworkError` naming the problem.
    """
    path = Path(cfg.net_file or DEFAULT_NET)
    net = load_network(path)
    route = choose_route(net, route_edges)
    first = net.getEdge(route.edges[0])
    entry = tuple(i for i in passenger_lanes(first) if lane_continues(route, route.edges[0], i))
    if not entry:
        raise NetworkError(f"no lane of route edge {route.edges[0]!r} leads along the route")
    info = NetworkInfo(
        path=path, edge_id=route.edges[0], n_lanes=len(entry), length_m=route.length_m
    )
    out_dir.mkdir(parents=True, exist_ok=True)
    t = cfg.traffic
    stem = f"v{t.slow_speed_mps:g}_g{t.sigma:g}_f{t.fast_fraction:g}"
    add = out_dir / f"vtypes_{stem}.add.xml"
    add.write_text(vtypes_xml(t, driving))
    if routes_file is not None:
        check_user_routes(net, Path(routes_file))
        rou, ego_route = Path(routes_file).resolve(), EGO_ROUTE_ID
        if self_contained:
            rou = _copy_into(out_dir / "routes", rou)
    else:
        rou, ego_route = out_dir / f"routes_{stem}_{info.edge_id}.rou.xml", ROUTE_ID
        rou.write_text(routes_xml(route.edges, entry, t, cfg.timing))
    return ScenarioFiles(
        net=_copy_into(out_dir / "net", path.resolve()) if self_contained else path.resolve(),
        additional=add,
        routes=rou,
        road=info,
        route=route,
        entry_lanes=entry,
        ego_route_id=ego_route,
        entry_speed_limit_mps=min(first.getLane(i).getSpeed() for i in entry),
    )


def _copy_into(folder: Path, path: Path) -> Path:
    """``path`` copied into ``folder`` under its own name (the copy's path)."""
    folder.mkdir(parents=True, exist_ok=True)
    return Path(shutil.copyfile(path, folder / path.name))


def write_committed(out_dir: Path = SCENARIO_DIR, cfg: SumoConfig | None = None) -> list[Path]:
    """(Re)generate everything committed in ``sumo_scenarios/``."""
    cfg = cfg or SumoConfig()
    net = build_network(out_dir, cfg.road)
    add, rou, sumocfg = (
        out_dir / n for n in ("vtypes.add.xml", "routes.rou.xml", "freeway.sumocfg")
    )
    add.write_text(vtypes_xml(cfg.traffic))
    rou.write_text(routes_xml(cfg.road.edge_id, cfg.road.n_lanes, cfg.traffic, cfg.timing))
    sumocfg.write_text(sumocfg_xml(net.name, rou.name, add.name, cfg.timing))
    return [out_dir / "freeway.nod.xml", out_dir / "freeway.edg.xml", net, add, rou, sumocfg]
