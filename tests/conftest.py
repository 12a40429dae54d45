"""Fixtures of the SUMO tests: a test checkpoint, networks made with netgenerate/netconvert, and
hand-made scenes on the real SUMO."""

import subprocess
import xml.etree.ElementTree as ET
from dataclasses import replace
from pathlib import Path
from types import SimpleNamespace

import pytest
import sumolib
import torch

from agent.contract import DrivingConfig
from agent.policy.checkpoint import save_checkpoint
from agent.policy.model import QNetwork
from agent.sumo.bridge import EGO_ID, SumoEpisode
from agent.sumo.config import EgoDriver, RunnerConfig, SumoConfig, SumoMode
from agent.sumo.runner import SumoRunner, sumo_args
from agent.sumo.scenario import EGO_TYPES, ROUTE_ID, write_variant


@pytest.fixture(scope="module")
def ray_head():
    """A Ray head in this process (two CPUs, no dashboard) for one test module; its address,
    for the pools and other drivers. Per module, so that no other test finds Ray connected."""
    import ray

    ray.init(address="local", num_cpus=2, include_dashboard=False, logging_level="WARNING")
    try:
        yield ray.get_runtime_context().gcs_address
    finally:
        ray.shutdown()


@pytest.fixture(scope="session")
def model_path(tmp_path_factory) -> Path:
    torch.manual_seed(0)
    path = tmp_path_factory.mktemp("model") / "model.pt"
    save_checkpoint(path, QNetwork(), {"command": "test"})
    return path


def run_tool(tool: str, *args: str) -> None:
    subprocess.run([sumolib.checkBinary(tool), *args], check=True, capture_output=True, text=True)


def plain_net(tmp: Path, name: str, nodes: str, edges: str, cons: str = "") -> Path:
    """netconvert a plain-XML network (nodes, edges, optional connections) into tmp/name.net.xml."""
    (tmp / f"{name}.nod.xml").write_text(f"<nodes>{nodes}</nodes>")
    (tmp / f"{name}.edg.xml").write_text(f"<edges>{edges}</edges>")
    args = ["-n", str(tmp / f"{name}.nod.xml"), "-e", str(tmp / f"{name}.edg.xml")]
    if cons:
        (tmp / f"{name}.con.xml").write_text(f"<connections>{cons}</connections>")
        args += ["-x", str(tmp / f"{name}.con.xml")]
    out = tmp / f"{name}.net.xml"
    run_tool("netconvert", *args, "-o", str(out))
    return out


def grid_net(tmp: Path, name: str, lanes: int, junctions: int, length: float) -> Path:
    """A straight two-way road from netgenerate (turnarounds kept: the route must not use them)."""
    out = tmp / f"{name}.net.xml"
    run_tool(
        "netgenerate",
        "--grid",
        "--grid.x-number",
        str(junctions),
        "--grid.y-number",
        "1",
        "--grid.x-length",
        str(length),
        "-L",
        str(lanes),
        "-o",
        str(out),
    )
    return out


def fcd_tracks(fcd: Path) -> dict[str, list[tuple[str, float, float]]]:
    """Each vehicle's ``(lane id, pos, speed)`` per step, in order, from sumo's --fcd-output."""
    tracks: dict[str, list[tuple[str, float, float]]] = {}
    for step in ET.parse(fcd).getroot():
        for v in step:
            tracks.setdefault(v.get("id"), []).append(
                (v.get("lane"), float(v.get("pos")), float(v.get("speed")))
            )
    return tracks


@pytest.fixture(scope="session")
def sumo_tools() -> SimpleNamespace:
    """The network builders, for tests that make networks of their own, and the fcd reader."""
    return SimpleNamespace(run=run_tool, plain=plain_net, grid=grid_net, fcd_tracks=fcd_tracks)


@pytest.fixture(scope="session")
def nets(tmp_path_factory) -> dict[str, Path]:
    """Small networks made with netgenerate/netconvert, built once per test session."""
    tmp = tmp_path_factory.mktemp("nets")
    return {
        "four": grid_net(tmp, "four", 4, 3, 400.0),
        "two": grid_net(tmp, "two", 2, 2, 300.0),
        "one": grid_net(tmp, "one", 1, 3, 200.0),
        "curve": plain_net(
            tmp,
            "curve",
            '<node id="c0" x="0" y="0"/><node id="c1" x="200" y="0"/>'
            '<node id="c2" x="300" y="100"/><node id="c3" x="300" y="300"/>',
            '<edge id="E1" from="c0" to="c1" numLanes="3" speed="30"/>'
            '<edge id="E2" from="c1" to="c2" numLanes="3" speed="30"'
            ' shape="200,0 270.71,29.29 300,100"/>'
            '<edge id="E3" from="c2" to="c3" numLanes="3" speed="30"/>',
        ),
        # 3 lanes (A), a 1-lane on-ramp R joins as the new lane 0 of B (4 lanes), which ends
        # (lane drop) where B meets C (3 lanes).
        "merge": plain_net(
            tmp,
            "merge",
            '<node id="n0" x="0" y="0"/><node id="n1" x="500" y="0"/>'
            '<node id="r0" x="300" y="-40"/><node id="n2" x="800" y="0"/>'
            '<node id="n3" x="1200" y="0"/>',
            '<edge id="A" from="n0" to="n1" numLanes="3" speed="33.33"/>'
            '<edge id="R" from="r0" to="n1" numLanes="1" speed="25"/>'
            '<edge id="B" from="n1" to="n2" numLanes="4" speed="33.33"/>'
            '<edge id="C" from="n2" to="n3" numLanes="3" speed="33.33"/>',
            '<connection from="A" to="B" fromLane="0" toLane="1"/>'
            '<connection from="A" to="B" fromLane="1" toLane="2"/>'
            '<connection from="A" to="B" fromLane="2" toLane="3"/>'
            '<connection from="R" to="B" fromLane="0" toLane="0"/>',
        ),
    }


class Scene:
    """An empty network (default: our freeway) on which a test places vehicles by hand.

    ``edge`` in :meth:`place` and :meth:`start` puts a vehicle on a later edge of the ego's route
    (default: its first edge); ``front_m`` is the lane position of its front bumper there.
    """

    def __init__(
        self,
        tmp: Path,
        mode: SumoMode = SumoMode.TRACI,
        net_file: Path | None = None,
        route_edges: tuple[str, ...] | None = None,
        driving: DrivingConfig | None = None,
        instant_lane_changes: bool = False,
    ):
        cfg = SumoConfig(net_file=net_file, instant_lane_changes=instant_lane_changes)
        self.cfg = replace(cfg, traffic=replace(cfg.traffic, flow_veh_per_lane_h=0.0))
        self.files = write_variant(tmp, self.cfg, driving, route_edges=route_edges)
        self.route = self.files.route
        self.runner = SumoRunner(RunnerConfig(mode=mode))
        self.runner.load(
            sumo_args(
                self.files.net,
                self.files.routes,
                self.files.additional,
                1,
                self.cfg.timing.step_length_s,
                tmp / "collisions.xml",
                0.0 if instant_lane_changes else 1.0,
            )
        )
        self.episode = SumoEpisode(self.runner, self.files, EgoDriver.POLICY, self.cfg, driving)

    def _route_from(self, edge: str | None) -> str:
        """A route id that starts at ``edge`` and follows the ego's route to its end."""
        edges = self.route.edges
        if edge is None or edge == edges[0]:
            return ROUTE_ID
        route_id = f"from_{edge}"
        if route_id not in self.runner.sim.route.getIDList():
            self.runner.add_route(route_id, edges[edges.index(edge) :])
        return route_id

    def place(
        self, veh_id: str, lane: int, front_m: float, speed_mps: float, edge: str | None = None
    ) -> None:
        """A manual vehicle held at constant speed (its own safety off, so it never brakes)."""
        route_id = self._route_from(edge)
        self.runner.add_vehicle(veh_id, route_id, "fast", lane, speed_mps, f"{front_m:g}")

    def start(self, lane: int, front_m: float, speed_mps: float, edge: str | None = None):
        """Insert the ego (on the full route, moved to ``edge`` if given) and take it over."""
        pos = f"{front_m:g}" if edge is None else "base"
        self.runner.add_vehicle(EGO_ID, ROUTE_ID, EGO_TYPES["policy"], lane, speed_mps, pos)
        self.runner.step()
        departed = self.runner.departed_ids()
        assert EGO_ID in departed, "SUMO found the ego's place unsafe for insertion"
        if edge is not None:
            self.runner.move_to(EGO_ID, f"{edge}_{lane}", front_m)
            self.runner.set_speed_mode(EGO_ID, 0)
            self.runner.set_speed(EGO_ID, speed_mps)
        for vid in departed:
            if vid != EGO_ID:
                self.runner.set_speed_mode(vid, 0)
                self.runner.set_lane_change_mode(vid, 0)
                self.runner.set_speed(vid, self.runner.sim.vehicle.getSpeed(vid))
        return self.episode.attach_ego()

    def close(self) -> None:
        self.runner.close()


@pytest.fixture
def scene(tmp_path):
    s = Scene(tmp_path)
    yield s
    s.close()


@pytest.fixture
def scene_on(tmp_path):
    """``scene_on(net_file, route_edges=None, driving=None, instant_lane_changes=False)``: a
    :class:`Scene` on another network (None: our freeway), with another contract (a training
    margin's delta0) or with the paper's instantaneous lane changes."""
    scenes = []

    def make(
        net: Path | None,
        route_edges=None,
        driving: DrivingConfig | None = None,
        instant_lane_changes: bool = False,
    ) -> Scene:
        scenes.append(
            Scene(
                tmp_path,
                net_file=net,
                route_edges=route_edges,
                driving=driving,
                instant_lane_changes=instant_lane_changes,
            )
        )
        return scenes[-1]

    yield make
    for s in scenes:
        s.close()
