"""``freeway/Sumo-v0`` passes gymnasium's and stable-baselines3's checkers, runs several at once
in traci mode, renders, and takes the options of ``freeway scenario``."""

import gc

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as check_env_sb3

import agent  # noqa: F401  (registers the environments)
from agent.contract.feasible import feasible_actions
from agent.contract.render import NoDisplayError, display_available, render_grid
from agent.sumo.env import SumoEnv
from agent.sumo.scenario import NetworkError


def test_sumo_env_check_env_and_two_in_one_process():
    a = gym.make("freeway/Sumo-v0", sumo_mode="traci")
    b = gym.make("freeway/Sumo-v0", sumo_mode="traci", slow_speed_mps=16.0)
    try:
        check_env(a.unwrapped, skip_render_check=True)
        obs, info = b.reset(seed=2)
        assert obs.shape == (525,) and obs.dtype == np.float32
        assert info["action_mask"].shape == (7,)
        done, steps, total = False, 0, 0.0
        while not done:
            obs, r, term, trunc, info = b.step(6)
            total += r
            steps += 1
            done = term or trunc
        assert 1 <= steps <= 60
        assert a.unwrapped.observation_space.contains(obs)
    finally:
        a.close()
        b.close()


def test_on_our_freeway_the_grid_and_the_bridge_agree_on_feasible_actions():
    """The policy reads feasibility from the grid, the bridge from SUMO: one rule on our road.

    (On other networks the bridge may also refuse a change into a lane that does not lead along
    the route, or on a junction, which the grid cannot show; it then applies keep.)
    """
    env = gym.make("freeway/Sumo-v0")
    rng = np.random.default_rng(0)
    try:
        obs, info = env.reset(seed=3)
        for _ in range(60):
            assert np.array_equal(feasible_actions(obs[None])[0], info["action_mask"].astype(bool))
            obs, _, term, trunc, info = env.step(int(rng.integers(0, 7)))
            if term or trunc:
                obs, info = env.reset(seed=int(rng.integers(1000)))
    finally:
        env.close()


def test_an_env_that_is_never_closed_still_removes_its_scenario_files():
    env = gym.make("freeway/Sumo-v0").unwrapped
    env.reset(seed=0)
    tmp = env._tmp
    assert any(tmp.iterdir())
    del env
    gc.collect()
    assert not tmp.exists()


def test_stable_baselines3_check_env_passes_and_frames_show_the_grid():
    env = gym.make("freeway/Sumo-v0", sumo_mode="traci", render_mode="rgb_array")
    try:
        check_env_sb3(env.unwrapped)
        obs, _ = env.reset(seed=1)
        assert np.array_equal(env.render(), render_grid(obs, None, "t 0 s"))
        for action in (2, 0, 4):
            obs, _, term, trunc, info = env.step(action)
            assert not (term or trunc)
            frame = env.render()
            assert frame.shape == (96, 704, 3) and frame.dtype == np.uint8
            assert np.array_equal(frame[:72], render_grid(obs, info["applied_action"])[:72])
    finally:
        env.close()


def test_sumo_env_takes_the_options_freeway_scenario_has(nets, tmp_path):
    """net, route, routes, slow_speed_mps and sigma, as --net, --route, --routes, --slow-speed
    and --sigma; the older net_file still works."""
    routes = tmp_path / "own.rou.xml"
    routes.write_text(
        '<routes><flow id="main" begin="0" end="200" vehsPerHour="1800" from="A" to="C"'
        ' departLane="random" departSpeed="max"/></routes>'
    )
    env = gym.make(
        "freeway/Sumo-v0",
        net=nets["merge"],
        route="B,C",
        routes=routes,
        slow_speed_mps=16.0,
        sigma=0.5,
        sumo_mode="traci",
    ).unwrapped
    try:
        assert env.episode.route.edges == ("B", "C")
        assert env.episode.files.routes == routes.resolve()
        assert (env.sumo_cfg.traffic.slow_speed_mps, env.sumo_cfg.traffic.sigma) == (16.0, 0.5)
        obs, info = env.reset(seed=0)
        assert obs.shape == (525,) and info["action_mask"].shape == (7,)
    finally:
        env.close()
    env = SumoEnv(net_file=nets["curve"], route=["E1", "E2"], sumo_mode="traci")
    try:
        assert env.episode.route.edges == ("E1", "E2")
        env.reset(seed=0)
        env.step(6)
    finally:
        env.close()
    with pytest.raises(ValueError, match="give one of them"):
        SumoEnv(net=nets["curve"], net_file=nets["merge"])
    with pytest.raises(NetworkError, match="nowhere"):
        SumoEnv(net=nets["curve"], route="E1,nowhere")


def test_gui_needs_a_display_and_its_own_sumo(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    for kwargs in ({"gui": True}, {"render_mode": "human"}):
        with pytest.raises(NoDisplayError, match="sumo-gui .* needs a display.*DISPLAY"):
            gym.make("freeway/Sumo-v0", **kwargs)
    with pytest.raises(ValueError, match="sumo_port"):
        SumoEnv(gui=True, sumo_port=12345)


@pytest.mark.skipif(not display_available(), reason="sumo-gui needs a display")
def test_human_mode_runs_sumo_gui_without_a_click():
    env = gym.make("freeway/Sumo-v0", render_mode="human")
    try:
        assert env.unwrapped.runner.cfg.gui and env.unwrapped.runner.cfg.mode == "traci"
        env.reset(seed=0)
        for _ in range(3):
            env.step(6)
        assert env.render() is None  # sumo-gui draws it
    finally:
        env.close()
