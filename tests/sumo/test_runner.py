"""The one module that talks to SUMO, on the real SUMO through libsumo: the command line, the
life cycle, the subscriptions, clear errors."""

from dataclasses import replace
from pathlib import Path

import pytest

from agent.sumo import runner as runner_module
from agent.sumo.config import RESERVED_OPTIONS, RunnerConfig, SumoConfig, SumoMode
from agent.sumo.runner import SumoError, SumoRunner, sumo_args
from agent.sumo.scenario import ROUTE_ID, write_variant


def empty_freeway(tmp: Path):
    """Our freeway without traffic: only the vehicles a test adds."""
    cfg = SumoConfig()
    cfg = replace(cfg, traffic=replace(cfg.traffic, flow_veh_per_lane_h=0.0))
    return write_variant(tmp, cfg)


def args_of(files, tmp: Path, seed: int = 1, **kw) -> list[str]:
    return sumo_args(files.net, files.routes, files.additional, seed, 0.1, tmp / "c.xml", **kw)


def option(args: list[str], name: str) -> str:
    return args[args.index(name) + 1]


def test_the_command_line_is_explicit_and_the_users_options_come_last(tmp_path):
    files = empty_freeway(tmp_path)
    args = args_of(files, tmp_path, seed=42, extra=("--threads", "1"))
    assert option(args, "-n") == str(files.net) and option(args, "--seed") == "42"
    assert option(args, "--step-length") == "0.1"
    assert option(args, "--step-method.ballistic") == "true"
    assert option(args, "--collision.mingap-factor") == "1"
    assert option(args, "--lanechange.duration") == "1"
    assert option(args, "--collision-output") == str(tmp_path / "c.xml")
    assert args[-2:] == ["--threads", "1"]
    # each of its options (each with a value) is reserved: a user cannot give it a second time
    assert set(args[:-2][0::2]) <= RESERVED_OPTIONS


def test_instant_lane_changes_and_no_collision_file_leave_their_options_out(tmp_path):
    files = empty_freeway(tmp_path)
    args = sumo_args(files.net, files.routes, files.additional, 1, 0.1, None, 0.0)
    assert "--lanechange.duration" not in args and "--collision-output" not in args
    with pytest.raises(ValueError, match="--seed"):
        args_of(files, tmp_path, extra=("--seed", "3"))


@pytest.mark.parametrize(
    "cfg, message",
    [
        (RunnerConfig(mode=SumoMode.LIBSUMO, gui=True), "libsumo has no GUI"),
        (RunnerConfig(mode=SumoMode.ATTACH), "attach mode needs a port"),
        (RunnerConfig(mode=SumoMode.TRACI, shared_dir=Path(".")), "for attach mode"),
    ],
)
def test_impossible_runner_settings_are_refused_at_once(cfg, message):
    with pytest.raises(SumoError, match=message):
        SumoRunner(cfg)


def test_a_gui_without_a_display_is_refused(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(SumoError, match="needs a display"):
        SumoRunner(RunnerConfig(mode=SumoMode.TRACI, gui=True))


@pytest.fixture
def libsumo_free():
    if runner_module._libsumo_in_use:
        pytest.skip("another test of this process holds libsumo's one simulation")


def test_libsumo_runs_one_simulation_per_process_reloaded_per_episode(tmp_path, libsumo_free):
    files = empty_freeway(tmp_path)
    with SumoRunner(RunnerConfig(mode=SumoMode.LIBSUMO)) as sumo:
        sumo.load(args_of(files, tmp_path))
        assert sumo.running and sumo.loads == 1
        # the records name files by their names: the scratch folder is left out
        assert sumo.command[0] == "sumo" and option(sumo.command, "-n") == files.net.name
        with pytest.raises(SumoError, match="one simulation per process"):
            SumoRunner(RunnerConfig(mode=SumoMode.LIBSUMO)).load(args_of(files, tmp_path))
        for _ in range(5):
            sumo.step()
        assert sumo.time_s() == pytest.approx(0.5)
        sumo.load(args_of(files, tmp_path, seed=2))  # a reload starts the clock again
        assert sumo.loads == 2 and sumo.time_s() == 0.0
    assert not sumo.running
    sumo.close()  # twice is harmless
    with pytest.raises(SumoError, match="not running"):
        sumo.step()
    again = SumoRunner(RunnerConfig(mode=SumoMode.LIBSUMO))  # closed: the process may again
    again.load(args_of(files, tmp_path))
    again.close()


def test_the_ego_and_its_neighbours_as_subscribed(tmp_path, libsumo_free):
    """Three cars inserted on our freeway: the ego in lane 1, one ahead of it in lane 1, one
    ahead in lane 2, all at a set speed; the subscription reads them back, sorted by id."""
    files = empty_freeway(tmp_path)
    with SumoRunner(RunnerConfig(mode=SumoMode.LIBSUMO)) as sumo:
        sumo.load(args_of(files, tmp_path))
        for vid, lane, front in (("ego", 1, 100.0), ("zed", 1, 150.0), ("abe", 2, 130.0)):
            sumo.add_vehicle(vid, ROUTE_ID, "fast", lane, 20.0, f"{front:g}")
        sumo.step()
        assert set(sumo.departed_ids()) == {"ego", "zed", "abe"}
        for vid in ("ego", "zed", "abe"):
            sumo.set_speed_mode(vid, 0)
            sumo.set_lane_change_mode(vid, 0)
            sumo.set_speed(vid, 20.0)
        sumo.subscribe_ego("ego", 85.0, 110.0)
        sumo.step()
        ego = sumo.ego("ego")
        assert ego.lane == 1 and ego.speed_mps == pytest.approx(20.0)
        assert ego.edge_id == files.road.edge_id and ego.length_m == 5.0
        others = sumo.neighbours("ego")
        assert [v.veh_id for v in others] == ["abe", "zed"]
        gaps = {v.veh_id: v.lane_pos_m - ego.lane_pos_m for v in others}
        assert gaps == {"abe": pytest.approx(30.0, abs=0.1), "zed": pytest.approx(50.0, abs=0.1)}
        assert [v.lane for v in others] == [2, 1]
        assert sumo.lane_count(files.road.edge_id) == 3
        # a command SUMO refuses is an error of that command; the simulation goes on
        with pytest.raises(SumoError) as refused:
            sumo.set_speed("nobody", 10.0)
        assert not refused.value.fatal and sumo.running
        sumo.step()


def test_a_scenario_sumo_cannot_load_is_a_fatal_error_and_frees_libsumo(tmp_path, libsumo_free):
    files = empty_freeway(tmp_path)
    args = sumo_args(tmp_path / "missing.net.xml", files.routes, files.additional, 1, 0.1, None)
    sumo = SumoRunner(RunnerConfig(mode=SumoMode.LIBSUMO))
    with pytest.raises(SumoError, match="could not load the scenario") as failed:
        sumo.load(args)
    assert failed.value.fatal and not sumo.running and sumo.loads == 0
    with SumoRunner(RunnerConfig(mode=SumoMode.LIBSUMO)) as again:  # the process may start one
        again.load(args_of(files, tmp_path))
        again.step()
        assert again.time_s() == pytest.approx(0.1)
