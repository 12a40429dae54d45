"""Fixtures of the SUMO tests: a test checkpoint and hand-made scenes on the real SUMO."""

from dataclasses import replace
from pathlib import Path

import pytest
import torch

from agent.checkpoint import save_checkpoint
from agent.model import QNetwork
from agent.sumo.bridge import EGO_ID, SumoEpisode
from agent.sumo.config import EgoDriver, RunnerConfig, SumoConfig, SumoMode
from agent.sumo.runner import SumoRunner, sumo_args
from agent.sumo.scenario import EGO_TYPES, ROUTE_ID, write_variant


@pytest.fixture(scope="session")
def model_path(tmp_path_factory) -> Path:
    torch.manual_seed(0)
    path = tmp_path_factory.mktemp("model") / "model.pt"
    save_checkpoint(path, QNetwork(), {"command": "test"})
    return path


class Scene:
    """An empty freeway on which a test places the ego and other vehicles by hand."""

    def __init__(self, tmp: Path, mode: SumoMode = SumoMode.TRACI):
        cfg = SumoConfig()
        self.cfg = replace(cfg, traffic=replace(cfg.traffic, flow_veh_per_lane_h=0.0))
        self.files = write_variant(tmp, self.cfg)
        self.runner = SumoRunner(RunnerConfig(mode=mode))
        self.runner.load(
            sumo_args(
                self.files.net,
                self.files.routes,
                self.files.additional,
                1,
                self.cfg.timing.step_length_s,
                tmp / "collisions.xml",
            )
        )
        self.episode = SumoEpisode(self.runner, self.files, EgoDriver.POLICY, self.cfg)

    def place(self, veh_id: str, lane: int, front_m: float, speed_mps: float) -> None:
        """A manual vehicle held at constant speed (its own safety off, so it never brakes)."""
        self.runner.add_vehicle(veh_id, ROUTE_ID, "fast", lane, speed_mps, f"{front_m:g}")

    def start(self, lane: int, front_m: float, speed_mps: float):
        self.runner.add_vehicle(
            EGO_ID, ROUTE_ID, EGO_TYPES["policy"], lane, speed_mps, f"{front_m:g}"
        )
        self.runner.step()
        departed = self.runner.departed_ids()
        assert EGO_ID in departed, "SUMO found the ego's place unsafe for insertion"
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
