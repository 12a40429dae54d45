"""The committed scenario is what the generator makes; bad networks are refused with exit 2."""

import subprocess
import sys
import xml.etree.ElementTree as ET
from dataclasses import replace

import pytest

from agent.cli import main
from agent.contract import DrivingConfig
from agent.sumo.config import RoadConfig, SumoTraffic
from agent.sumo.scenario import (
    EGO_TYPES,
    SCENARIO_DIR,
    build_network,
    strip_generated_header,
    vtypes_xml,
    write_committed,
)


def test_committed_scenario_is_regenerated_identically(tmp_path):
    for path in write_committed(tmp_path):
        committed = (SCENARIO_DIR / path.name).read_text()
        fresh = path.read_text()
        if path.name.endswith(".net.xml"):
            committed, fresh = strip_generated_header(committed), strip_generated_header(fresh)
        assert fresh == committed, f"{path.name} is stale: run python -m sumo_scenarios.build"


def test_manual_drivers_make_no_strategic_or_cooperative_changes():
    root = ET.parse(SCENARIO_DIR / "vtypes.add.xml").getroot()
    manual = root.find("vTypeDistribution").findall("vType")
    assert {v.get("id") for v in manual} == {"fast", "slow"}
    for v in manual:
        assert v.get("lcStrategic") == "-1" and v.get("lcCooperative") == "-1"
        assert v.get("speedDev") == "0"
    speeds = {v.get("id"): float(v.get("maxSpeed")) for v in manual}
    assert speeds == {"fast": 25.0, "slow": 18.0}


def test_a_training_margin_widens_only_the_policy_egos_min_gap():
    root = ET.fromstring(vtypes_xml(SumoTraffic(), replace(DrivingConfig(), delta0_m=3.0)))
    gaps = {v.get("id"): v.get("minGap") for v in root.iter("vType")}
    assert gaps.pop(EGO_TYPES["policy"]) == "3"
    assert set(gaps.values()) == {"2"}  # manual drivers and SUMO's own egos keep 2 m
    default = ET.fromstring(vtypes_xml(SumoTraffic()))
    assert {v.get("minGap") for v in default.iter("vType")} == {"2"}


def _exit_code(argv, capsys) -> tuple[int, str]:
    with pytest.raises(SystemExit) as exc:
        main(argv)
    return exc.value.code, capsys.readouterr().err


@pytest.mark.parametrize("kind", ["missing", "garbage", "one_lane", "not_a_net"])
def test_bad_network_exits_2(kind, tmp_path, capsys):
    net = tmp_path / "bad.net.xml"
    if kind == "garbage":
        net.write_bytes(b"\x00\x01 not xml <<<")
    elif kind == "one_lane":
        net = build_network(tmp_path, RoadConfig(n_lanes=1), stem="one")
    elif kind == "not_a_net":
        net.write_text("<routes/>")
    argv = [
        "scenario",
        "--net",
        str(net),
        "--policy",
        "sumo-manual",
        "--episodes",
        "1",
        "--out",
        str(tmp_path / "out"),
    ]
    code, err = _exit_code(argv, capsys)
    assert code == 2
    assert str(net) in err or "two lanes" in err
    if kind == "one_lane":
        assert "at least two lanes" in err


def test_gui_without_display_exits_2(tmp_path, monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    argv = ["scenario", "--policy", "sumo-manual", "--gui", "--out", str(tmp_path)]
    code, err = _exit_code(argv, capsys)
    assert code == 2 and "display" in err


def test_help_works():
    out = subprocess.run(
        [sys.executable, "-m", "agent.cli", "table3", "--help"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert out.returncode == 0 and "--policies" in out.stdout
